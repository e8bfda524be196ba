// Closed-form irradiance from Lambertian polygon and disk emitters (docs/FORMAT.md "Lights", area lights), the
// exact values that area-light renders converge to. See analytic_irradiance.h for the formulas and sources.
#include "reference/analytic_irradiance.h"

#include <cmath>

#include "core/error.h"

namespace phongcl::ref {

namespace {

// Sutherland and Hodgman 1974 ("Reentrant Polygon Clipping") against the half-space n . (q - o) >= 0.
std::vector<dvec3> clip_to_half_space(const std::vector<dvec3>& poly, const dvec3& o, const dvec3& n) {
  std::vector<dvec3> out;
  const std::size_t m = poly.size();
  for (std::size_t i = 0; i < m; ++i) {
    const dvec3& a = poly[i];
    const dvec3& b = poly[(i + 1) % m];
    const double da = glm::dot(n, a - o), db = glm::dot(n, b - o);
    if (da >= 0.0) out.push_back(a);
    if ((da >= 0.0) != (db >= 0.0)) out.push_back(a + (da / (da - db)) * (b - a));
  }
  return out;
}

dvec3 newell_normal(const std::vector<dvec3>& poly) {
  dvec3 n(0.0);
  for (std::size_t i = 0; i < poly.size(); ++i) n += glm::cross(poly[i], poly[(i + 1) % poly.size()]);
  return n;
}

}  // namespace

double polygon_irradiance(const std::vector<dvec3>& polygon, const dvec3& point, const dvec3& normal,
                          bool two_sided) {
  PHONGCL_CHECK(polygon.size() >= 3, "polygon_irradiance needs at least 3 vertices");
  const dvec3 n_emitter = newell_normal(polygon);
  if (!two_sided && !(glm::dot(n_emitter, point - polygon[0]) > 0.0)) return 0.0;  // behind a one-sided emitter
  const std::vector<dvec3> clipped = clip_to_half_space(polygon, point, normal);
  if (clipped.size() < 3) return 0.0;
  double sum = 0.0;
  for (std::size_t i = 0; i < clipped.size(); ++i) {
    const dvec3 d0 = clipped[i] - point, d1 = clipped[(i + 1) % clipped.size()] - point;
    if (glm::length(d0) == 0.0 || glm::length(d1) == 0.0) continue;  // a vertex at the point: no edge term
    const dvec3 a = glm::normalize(d0), b = glm::normalize(d1);
    const dvec3 c = glm::cross(a, b);
    const double s = glm::length(c);
    if (s == 0.0) continue;  // collinear consecutive vertices (clipping can make them): the edge subtends nothing
    const double theta = std::atan2(s, glm::dot(a, b));  // accurate for small and for obtuse angles
    sum += theta * glm::dot(normal, c / s);
  }
  // The clipped polygon is planar and lies on one side of the point, so every term has the same orientation sign.
  return 0.5 * std::abs(sum);
}

double rect_irradiance(const dvec3& corner, const dvec3& u, const dvec3& v, const dvec3& point, const dvec3& normal,
                       bool two_sided) {
  return polygon_irradiance({corner, corner + u, corner + u + v, corner + v}, point, normal, two_sided);
}

double triangle_irradiance(const dvec3& p0, const dvec3& p1, const dvec3& p2, const dvec3& point,
                           const dvec3& normal, bool two_sided) {
  return polygon_irradiance({p0, p1, p2}, point, normal, two_sided);
}

double disk_irradiance_on_axis(double radius, double h) {
  return M_PI * radius * radius / (radius * radius + h * h);
}

double disk_irradiance(const dvec3& center, const dvec3& disk_normal, double radius, const dvec3& point,
                       const dvec3& normal, bool two_sided, int segments) {
  PHONGCL_CHECK(segments >= 3, "disk_irradiance needs at least 3 segments");
  const dvec3 n = glm::normalize(disk_normal);
  const dvec3 w = std::abs(n.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0);
  const dvec3 t = glm::normalize(glm::cross(w, n)), b = glm::cross(n, t);
  // A regular polygon of area n/2 R'^2 sin(2 pi / n) equal to pi R^2; counter-clockwise about n (t, b, n right-
  // handed), so its Newell normal is +n.
  const double step = 2.0 * M_PI / segments;
  const double rp = radius * std::sqrt(2.0 * M_PI / (segments * std::sin(step)));
  std::vector<dvec3> poly(segments);
  for (int i = 0; i < segments; ++i)
    poly[i] = center + rp * (std::cos(i * step) * t + std::sin(i * step) * b);
  return polygon_irradiance(poly, point, normal, two_sided);
}

}  // namespace phongcl::ref
