// Closed forms for tests (docs/FORMAT.md "Lights", area lights): the irradiance E at a receiver point from a
// uniformly emitting Lambertian emitter of unit radiance. With the contract's sample weights, the sum over an area
// light's samples of I_i k / r^2 is a Monte Carlo estimate of exactly this E (times the radiance), so a white
// diffuse surface lit by one area light (kd = 1, ks = 0, no ambient, no shadow) has pixel value L_e * E.
#pragma once
#include <vector>

#include <glm/glm.hpp>

namespace phongcl::ref {

using glm::dvec3;

// Lambert's formula for a planar polygon (Lambert 1760; Arvo 1995, "Applications of Irradiance Tensors to the
// Simulation of Non-Lambertian Phenomena", eq. 2): E = 1/2 |sum_i Theta_i (n . Gamma_i)|, Theta_i the angle
// between the unit vectors v_i, v_{i+1} from the point to consecutive vertices and Gamma_i = normalize(v_i x
// v_{i+1}). The polygon is first clipped to the receiver's upper half-space n . (q - point) >= 0 (the contract's
// max(0, N.l)), so a polygon straddling the horizon is handled. One-sided (two_sided false): the emitter radiates
// only towards its normal, which follows the vertex order by the right-hand rule (Newell's normal); a point behind
// it gets 0. `normal` must be unit. Per unit radiance.
double polygon_irradiance(const std::vector<dvec3>& polygon, const dvec3& point, const dvec3& normal,
                          bool two_sided = false);

// A rect light (corner c, u, v; emitting along u x v) and a triangle light (emitting along (p1-p0) x (p2-p0)).
double rect_irradiance(const dvec3& corner, const dvec3& u, const dvec3& v, const dvec3& point, const dvec3& normal,
                       bool two_sided = false);
double triangle_irradiance(const dvec3& p0, const dvec3& p1, const dvec3& p2, const dvec3& point,
                           const dvec3& normal, bool two_sided = false);

// A disk of radius R seen from a point on its axis at distance h, facing it: E = pi R^2 / (R^2 + h^2).
double disk_irradiance_on_axis(double radius, double h);
// Any point and orientation: Lambert's formula over a regular polygon with `segments` sides and the disk's area
// (its circumradius scaled so the areas match); the relative error is O(segments^-2), about 1e-7 at 4096.
double disk_irradiance(const dvec3& center, const dvec3& disk_normal, double radius, const dvec3& point,
                       const dvec3& normal, bool two_sided = false, int segments = 4096);

}  // namespace phongcl::ref
