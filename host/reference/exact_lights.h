// The exact contribution of an area or volume light at a shading point, for unshadowed lighting
// (docs/SAMPLING.md "Exact references"): the integrals that the sum over a light's M samples (docs/FORMAT.md
// "Lights") estimates, in double.
//
// Area light of radiance L_e over a surface S: the samples sum to L_e (kd D + ks Sp) with
//   D  = integral over S of f_e max(0, N.l) / r^2 dA     (the irradiance; analytic_irradiance.h, closed form)
//   Sp = integral over S of f_e [N.l > 0] spec(l) / r^2 dA
// f_e = max(0, n_L.(-l)), or |n_L.l| when two-sided. Volume light of intensity I over a region R of volume V:
// I (kd D + ks Sp) with D, Sp the same integrands (without f_e) averaged over R, (1/V) integral dV.
//
// D is Lambert's closed form for rect, triangle and mesh emitters (each face one-sided along its own normal) and the
// 4096-gon of the same area for a disk (relative error about 1e-7). Sp, and both terms of volume lights, come from
// adaptive cubature (adaptive_cubature.h): over the emitter polygon clipped to the receiver's half-space N.l > 0
// (so the integrand is smooth) and cut into triangles mapped from the square by Duffy's map, over a disk in polar
// coordinates, over a box directly and over a ball in spherical coordinates.
#pragma once
#include <array>
#include <filesystem>
#include <functional>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace phongcl::ref {

using glm::dvec3;

struct ExactTolerance {
  double relative = 1e-6;             // of |D| + |Sp|, per light and shading point
  double absolute = 1e-14;            // per unit radiance or intensity
  long max_evaluations = 400000;      // per light and shading point; beyond it the estimate is reported as is
};

struct ExactTerms {
  double diffuse = 0.0, specular = 0.0;  // D and Sp, per unit radiance (area) or intensity (volume)
  double error = 0.0;                     // the estimated absolute error of D + Sp (0 for closed forms)
  long evaluations = 0;
  bool converged = true;
};

// spec(l): the material's specular factor for the unit direction l towards the light point, called only where
// N.l > 0 (docs/FORMAT.md "Shading", "Anisotropic highlights").
using SpecularFactor = std::function<double(const dvec3& l)>;

class ExactLight {
 public:
  // An area or volume light; a mesh emitter's file is read here, relative to scene_file's folder as the scene
  // reader resolved it.
  ExactLight(const Light& light, const std::filesystem::path& scene_file = {});

  bool is_area() const { return area_; }
  // At point p with unit shading normal n. spec may be empty (a material without a specular term: Sp = 0).
  ExactTerms integrate(const dvec3& p, const dvec3& n, const SpecularFactor& spec,
                       const ExactTolerance& tolerance) const;

 private:
  LightShape shape_ = LightShape::none;
  bool area_ = false, two_sided_ = false;
  std::vector<std::array<dvec3, 3>> triangles_;  // rect (two), triangle (one) or mesh faces, world space
  std::vector<dvec3> face_normals_;              // unit n_L per triangle
  dvec3 center_{0.0}, normal_{0.0}, t_{0.0}, b_{0.0}, min_{0.0}, max_{0.0};
  double radius_ = 0.0;
};

}  // namespace phongcl::ref
