// Exact area and volume light integrals (reference/exact_lights.h).
#include "reference/exact_lights.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"
#include "lights/emitter_mesh.h"
#include "reference/adaptive_cubature.h"
#include "reference/analytic_irradiance.h"

namespace phongcl::ref {

namespace {

// Sutherland and Hodgman against n . (q - p) >= 0 (the receiver's upper half-space), as analytic_irradiance does.
std::vector<dvec3> clip_polygon(const std::vector<dvec3>& poly, const dvec3& p, const dvec3& n) {
  std::vector<dvec3> out;
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const dvec3& a = poly[i];
    const dvec3& b = poly[(i + 1) % poly.size()];
    const double da = glm::dot(n, a - p), db = glm::dot(n, b - p);
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (da / (da - db)) * (b - a));
  }
  return out;
}

void add(ExactTerms& t, const CubatureResult& c) {
  t.diffuse += c.value[0];
  t.specular += c.value[1];
  t.error += c.error[0] + c.error[1];
  t.evaluations += c.evaluations;
  t.converged = t.converged && c.converged;
}

}  // namespace

ExactLight::ExactLight(const Light& light, const std::filesystem::path& scene_file) : shape_(light.shape) {
  PHONGCL_CHECK(light.type == LightType::area || light.type == LightType::volume,
                "ExactLight: only area and volume lights are integrated");
  area_ = light.type == LightType::area;
  two_sided_ = light.two_sided;
  auto add_triangle = [&](dvec3 a, dvec3 b, dvec3 c, const dvec3& unit_normal) {
    // Wound so that its own normal is the emitting side (a mirrored mesh emitter's normals are negated).
    if (glm::dot(glm::cross(b - a, c - a), unit_normal) < 0.0) std::swap(b, c);
    triangles_.push_back({a, b, c});
    face_normals_.push_back(unit_normal);
  };
  switch (light.shape) {
    case LightShape::rect: {
      const dvec3 n = glm::normalize(glm::cross(light.u, light.v));
      add_triangle(light.corner, light.corner + light.u, light.corner + light.u + light.v, n);
      add_triangle(light.corner, light.corner + light.u + light.v, light.corner + light.v, n);
      break;
    }
    case LightShape::triangle:
      add_triangle(light.p0, light.p1, light.p2, glm::normalize(glm::cross(light.p1 - light.p0, light.p2 - light.p0)));
      break;
    case LightShape::mesh: {
      const EmitterMesh mesh = load_emitter_mesh(light, scene_file);
      for (std::size_t i = 0; i < mesh.triangles.size(); ++i)
        add_triangle(mesh.triangles[i][0], mesh.triangles[i][1], mesh.triangles[i][2], mesh.normals[i]);
      break;
    }
    case LightShape::disk: {
      center_ = light.center;
      normal_ = glm::normalize(light.normal);
      radius_ = light.radius;
      const DiskFrame f = disk_frame(normal_);
      t_ = f.t;
      b_ = f.b;
      break;
    }
    case LightShape::box:
      min_ = light.min;
      max_ = light.max;
      break;
    case LightShape::sphere:
      center_ = light.center;
      radius_ = light.radius;
      break;
    case LightShape::none:
      PHONGCL_CHECK(false, "ExactLight: a light without a shape");
  }
}

ExactTerms ExactLight::integrate(const dvec3& p, const dvec3& n, const SpecularFactor& spec,
                                 const ExactTolerance& tol) const {
  ExactTerms out;
  // The integrand at light point q, times the map's Jacobian j: f_e k / r^2 and f_e spec / r^2 (f_e = 1 for a
  // volume), nothing where N.l <= 0 or r = 0.
  auto terms = [&](const dvec3& q, double j, double emitter_dot, double* o) {
    const dvec3 d = q - p;
    const double r2 = glm::dot(d, d);
    if (!(r2 > 0.0)) return;
    const double r = std::sqrt(r2);
    const dvec3 l = d / r;
    const double k = glm::dot(n, l);
    if (!(k > 0.0)) return;
    const double fe = area_ ? std::abs(emitter_dot) / r : 1.0;  // |n_L . (p - q)| / r: the side was checked
    const double w = j * fe / r2;
    o[0] = w * k;
    if (spec) o[1] = w * spec(l);
  };

  if (!triangles_.empty()) {
    for (std::size_t f = 0; f < triangles_.size(); ++f) {
      const auto& t = triangles_[f];
      const dvec3& nl = face_normals_[f];
      const double side = glm::dot(nl, p - t[0]);
      if (!(two_sided_ ? side != 0.0 : side > 0.0)) continue;  // behind a one-sided face, or in its plane
      out.diffuse += triangle_irradiance(t[0], t[1], t[2], p, n, two_sided_);
      if (!spec) continue;
      // The specular integral over the part above the receiver's horizon, cut into a fan of triangles.
      const std::vector<dvec3> poly = clip_polygon({t[0], t[1], t[2]}, p, n);
      for (std::size_t i = 1; i + 1 < poly.size(); ++i) {
        const dvec3 a = poly[0], b = poly[i], c = poly[i + 1];
        const double twice_area = glm::length(glm::cross(b - a, c - a));
        if (!(twice_area > 0.0)) continue;
        // Duffy: q = a + x (b - a) + x y (c - b), dA = 2 A x dx dy.
        CubatureResult c_spec = integrate_unit_cube(
            2,
            [&](const double* x, double* o) {
              const dvec3 q = a + x[0] * (b - a) + x[0] * x[1] * (c - b);
              terms(q, twice_area * x[0], side, o);
              o[0] = 0.0;  // D is the closed form above
            },
            tol.relative, tol.absolute + tol.relative * out.diffuse, tol.max_evaluations);
        add(out, c_spec);
      }
    }
    return out;
  }

  if (shape_ == LightShape::disk) {
    const double side = glm::dot(normal_, p - center_);
    if (!(two_sided_ ? side != 0.0 : side > 0.0)) return out;
    out.diffuse = disk_irradiance(center_, normal_, radius_, p, n, two_sided_);
    if (!spec) return out;
    // Polar: q = c + R x (cos 2 pi y t + sin 2 pi y b), dA = 2 pi R^2 x dx dy.
    const CubatureResult c = integrate_unit_cube(
        2,
        [&](const double* x, double* o) {
          const double phi = 2.0 * M_PI * x[1];
          const dvec3 q = center_ + radius_ * x[0] * (std::cos(phi) * t_ + std::sin(phi) * b_);
          terms(q, 2.0 * M_PI * radius_ * radius_ * x[0], side, o);
          o[0] = 0.0;
        },
        tol.relative, tol.absolute + tol.relative * out.diffuse, tol.max_evaluations);
    add(out, c);
    return out;
  }

  // Volumes: the mean over the region, both terms by cubature.
  CubatureResult c;
  if (shape_ == LightShape::box) {
    c = integrate_unit_cube(
        3,
        [&](const double* x, double* o) {
          terms(min_ + dvec3(x[0], x[1], x[2]) * (max_ - min_), 1.0, 0.0, o);
        },
        tol.relative, tol.absolute, tol.max_evaluations);
  } else {
    // Spherical: r = R x, cos(theta) = 1 - 2 y, phi = 2 pi z; dV / V = 3 x^2 dx dy dz.
    c = integrate_unit_cube(
        3,
        [&](const double* x, double* o) {
          const double z = 1.0 - 2.0 * x[1], s = std::sqrt(std::max(0.0, 1.0 - z * z)), phi = 2.0 * M_PI * x[2];
          const dvec3 q = center_ + radius_ * x[0] * dvec3(s * std::cos(phi), s * std::sin(phi), z);
          terms(q, 3.0 * x[0] * x[0], 0.0, o);
        },
        tol.relative, tol.absolute, tol.max_evaluations);
  }
  add(out, c);
  return out;
}

}  // namespace phongcl::ref
