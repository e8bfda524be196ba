// Tests of the closed-form area-light irradiance (reference/analytic_irradiance.h, docs/FORMAT.md "Lights" area
// lights): each closed form against a brute-force numeric integral of L cos(theta) cos(theta_L) / r^2 over the
// emitter, plus limits with known values.
#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "reference/analytic_irradiance.h"

namespace phongcl {
namespace {

using glm::dvec3;
constexpr double pi = 3.14159265358979323846;

// Midpoint rule over the parameter square of an emitter map q(a, b) with area element jac(a, b) da db, integrand
// max(0, n . l) * (one-sided: max(0, n_L . -l); two-sided: |n_L . l|) / r^2: exactly what the contract's sample
// sum estimates. n x n cells: the rule's error is O(1/n^2), ~1e-7 relative at n = 2000 for these smooth emitters.
double brute_force(const std::function<dvec3(double, double)>& q, const std::function<double(double, double)>& jac,
                   const dvec3& n_l, const dvec3& x, const dvec3& n, bool two_sided, int cells = 2000) {
  double sum = 0.0;
  for (int j = 0; j < cells; ++j)
    for (int i = 0; i < cells; ++i) {
      const double a = (i + 0.5) / cells, b = (j + 0.5) / cells;
      const dvec3 d = q(a, b) - x;
      const double r2 = glm::dot(d, d);
      const dvec3 l = d / std::sqrt(r2);
      const double cr = std::max(0.0, glm::dot(n, l));
      const double ce = two_sided ? std::abs(glm::dot(n_l, l)) : std::max(0.0, -glm::dot(n_l, l));
      sum += cr * ce / r2 * jac(a, b);
    }
  return sum / (static_cast<double>(cells) * cells);
}

double brute_rect(const dvec3& c, const dvec3& u, const dvec3& v, const dvec3& x, const dvec3& n, bool two_sided) {
  const double area = glm::length(glm::cross(u, v));
  return brute_force([&](double a, double b) { return c + a * u + b * v; }, [&](double, double) { return area; },
                     glm::cross(u, v) / area, x, n, two_sided);
}

// Duffy's map of the square onto the triangle: q = p0 + a (p1 - p0) + a b (p2 - p1), dA = a |(p1-p0) x (p2-p1)|.
double brute_triangle(const dvec3& p0, const dvec3& p1, const dvec3& p2, const dvec3& x, const dvec3& n,
                      bool two_sided) {
  const dvec3 c = glm::cross(p1 - p0, p2 - p1);
  const double twice = glm::length(c);
  return brute_force([&](double a, double b) { return p0 + a * (p1 - p0) + a * b * (p2 - p1); },
                     [&](double a, double) { return a * twice; }, c / twice, x, n, two_sided);
}

// Polar coordinates: q = c + R a (cos 2 pi b t + sin 2 pi b s), dA = 2 pi R^2 a.
double brute_disk(const dvec3& c, const dvec3& nd, double radius, const dvec3& x, const dvec3& n, bool two_sided) {
  const dvec3 t = glm::normalize(glm::cross(std::abs(nd.x) < 0.9 ? dvec3(1, 0, 0) : dvec3(0, 1, 0), nd));
  const dvec3 s = glm::cross(nd, t);
  return brute_force(
      [&](double a, double b) { return c + radius * a * (std::cos(2 * pi * b) * t + std::sin(2 * pi * b) * s); },
      [&](double a, double) { return 2 * pi * radius * radius * a; }, nd, x, n, two_sided);
}

// 1e-5 relative: 100x the midpoint rule's error at 2000^2 cells, far below any formula mistake (a missing cosine,
// a wrong half, a sign error in one edge term all change E by percent or more).
constexpr double tol = 1e-5;

TEST(AnalyticIrradiance, RectMatchesNumericIntegral) {
  const dvec3 c(-0.4, 1.5, -0.3), u(0.9, 0, 0.1), v(0.05, -0.1, 0.7);
  ASSERT_LT(glm::cross(u, v).y, 0.0);  // emits downwards
  for (const dvec3& x : {dvec3(0, 0, 0), dvec3(1.3, 0.2, -0.7), dvec3(-2, -1, 3)}) {
    const dvec3 n = glm::normalize(dvec3(0.1, 1, -0.2));
    const double e = ref::rect_irradiance(c, u, v, x, n);
    EXPECT_NEAR(e, brute_rect(c, u, v, x, n, false), tol * e);
    EXPECT_GT(e, 0.0);
  }
}

// A receiver whose horizon cuts through the emitter: the polygon is clipped to the upper half-space.
TEST(AnalyticIrradiance, RectStraddlingTheHorizon) {
  const dvec3 c(-1, 1, -1), u(2, 0, 0), v(0, 0, 2);  // u x v = (0, -4, 0): emits down
  const dvec3 x(0.2, 0, 0.1);
  for (const dvec3& n : {glm::normalize(dvec3(1, 0.4, 0)), glm::normalize(dvec3(-0.3, 0.2, 1)), dvec3(1, 0, 0)}) {
    const double e = ref::rect_irradiance(c, u, v, x, n);
    // The integrand has a kink along the horizon line, so the midpoint rule is a little less accurate.
    EXPECT_NEAR(e, brute_rect(c, u, v, x, n, false), 5 * tol * e);
    EXPECT_GT(e, 0.0);
    // The part below the horizon adds nothing: the full (unclipped) hemisphere value is larger.
    EXPECT_LT(e, ref::rect_irradiance(c, u, v, x, dvec3(0, 1, 0)) * 1.5);
  }
  // Entirely below the horizon: 0.
  EXPECT_EQ(ref::rect_irradiance(c, u, v, x, dvec3(0, -1, 0)), 0.0);
}

TEST(AnalyticIrradiance, OneAndTwoSided) {
  const dvec3 c(-0.5, 1, -0.5), u(1, 0, 0), v(0, 0, 1);  // emits down (-y)
  const dvec3 above(0.1, 2.5, 0.2), n_down(0, -1, 0);
  // Above the emitter, looking down at its back: nothing one-sided; two-sided it matches the brute force and, by
  // symmetry, the front value for the mirrored receiver.
  EXPECT_EQ(ref::rect_irradiance(c, u, v, above, n_down), 0.0);
  const double two = ref::rect_irradiance(c, u, v, above, n_down, true);
  EXPECT_NEAR(two, brute_rect(c, u, v, above, n_down, true), tol * two);
  EXPECT_NEAR(two, ref::rect_irradiance(c, u, v, dvec3(0.1, -0.5, 0.2), dvec3(0, 1, 0)), 1e-12);
  // Reversing the vertex order flips the emitting side.
  EXPECT_NEAR(ref::rect_irradiance(c, v, u, above, n_down), two, 1e-12);
}

TEST(AnalyticIrradiance, TriangleMatchesNumericIntegral) {
  const dvec3 p0(-0.5, 1.5, 0.4), p1(0.6, 1.6, -0.4), p2(0.3, 1.2, 0.6);
  const dvec3 nt = glm::cross(p1 - p0, p2 - p0);
  ASSERT_LT(nt.y, 0.0);
  for (const dvec3& x : {dvec3(0, 0, 0), dvec3(0.8, 0.3, 0.5), dvec3(-1.5, -0.2, -1)}) {
    const dvec3 n = glm::normalize(dvec3(-0.2, 1, 0.1));
    const double e = ref::triangle_irradiance(p0, p1, p2, x, n);
    EXPECT_NEAR(e, brute_triangle(p0, p1, p2, x, n, false), tol * e);
    EXPECT_GT(e, 0.0);
    EXPECT_EQ(ref::triangle_irradiance(p0, p2, p1, x, n), 0.0);  // reversed: faces away
  }
}

TEST(AnalyticIrradiance, DiskOnAxisAndGeneral) {
  // On the axis, facing the disk: pi R^2 / (R^2 + h^2), the brute force and the polygon form agree.
  const dvec3 c(0.3, 2.0, -0.1), nd(0, -1, 0);
  const double radius = 0.7, h = 2.0;
  const double closed = ref::disk_irradiance_on_axis(radius, h);
  EXPECT_NEAR(closed, pi * 0.49 / 4.49, 1e-15);
  const dvec3 below = c + dvec3(0, -h, 0);
  EXPECT_NEAR(brute_disk(c, nd, radius, below, dvec3(0, 1, 0), false), closed, tol * closed);
  EXPECT_NEAR(ref::disk_irradiance(c, nd, radius, below, dvec3(0, 1, 0)), closed, 1e-6 * closed);
  // Off axis, tilted disk and receiver.
  const dvec3 nd2 = glm::normalize(dvec3(0.3, -1, 0.2));
  for (const dvec3& q : {dvec3(1, 0, 0.5), dvec3(-0.8, 0.4, -1.2)}) {
    const dvec3 n = glm::normalize(dvec3(0.2, 1, -0.3));
    const double e = ref::disk_irradiance(c, nd2, radius, q, n);
    EXPECT_NEAR(e, brute_disk(c, nd2, radius, q, n, false), tol * e);
    EXPECT_GT(e, 0.0);
  }
}

// Known limits: a huge emitter (half-space) gives E = pi L; a tiny one at distance d gives A cos cos / d^2.
TEST(AnalyticIrradiance, Limits) {
  const double big = 1e5;
  const double e = ref::rect_irradiance({-big, 1, -big}, {2 * big, 0, 0}, {0, 0, 2 * big}, {0, 0, 0}, {0, 1, 0});
  EXPECT_NEAR(e, pi, pi * 1e-4);  // the missing rim beyond 1e5 subtends ~1e-5 of the projected hemisphere
  EXPECT_NEAR(ref::disk_irradiance_on_axis(1e6, 1.0), pi, 1e-11);
  const double s = 1e-3, d = 3.0;
  const double tiny = ref::rect_irradiance({-s / 2, d, -s / 2}, {0, 0, s}, {s, 0, 0}, {0, 0, 0}, {0, 1, 0}, true);
  EXPECT_NEAR(tiny, s * s / (d * d), 1e-6 * s * s / (d * d));
}

}  // namespace
}  // namespace phongcl
