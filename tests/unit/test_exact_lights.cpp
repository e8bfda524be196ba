// The exact light integrals (docs/SAMPLING.md "Exact references"): the adaptive cubature against closed forms, each
// emitter and volume shape against a closed form or an extrapolated sum, and the exact image of an unshadowed scene
// with every kind of area and volume light and every specular model against the double-precision reference at 2^20
// samples per light.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include "lights/light_samples.h"
#include "reference/adaptive_cubature.h"
#include "reference/analytic_irradiance.h"
#include "reference/exact_lights.h"
#include "reference/reference_renderer.h"
#include "mesh/scene_geometry.h"
#include "scene/scene_reader.h"

namespace phongcl {
namespace {

using glm::dvec3;
using ref::ExactLight;
using ref::ExactTolerance;
using ref::integrate_unit_cube;

constexpr double pi = 3.14159265358979323846;

// ---- the cubature ------------------------------------------------------------------------------------------------

TEST(AdaptiveCubature, IntegratesDegreeSevenPolynomialsInOneRegion) {
  // x^3 y^4 + 2 (degree 7): the degree-7 rule is exact; the degree-5 rule is not, so it refines, but the value must
  // be exact to rounding from the first region on.
  const auto r = integrate_unit_cube(
      2, [](const double* x, double* o) { o[0] = std::pow(x[0], 3) * std::pow(x[1], 4) + 2.0; }, 1e-14, 0.0, 17);
  EXPECT_EQ(r.evaluations, 17);
  EXPECT_NEAR(r.value[0], 0.05 + 2.0, 1e-14);
  EXPECT_EQ(r.value[1], 0.0);
}

TEST(AdaptiveCubature, SmoothThreeDimensionalIntegrandToTheTolerance) {
  const double e = std::exp(1.0);
  const double exact = (e - 1.0) * (e * e - 1.0) / 2.0 * (e * e * e - 1.0) / 3.0;
  const auto r = integrate_unit_cube(
      3,
      [](const double* x, double* o) {
        o[0] = std::exp(x[0] + 2.0 * x[1] + 3.0 * x[2]);
        o[1] = 1.0;
      },
      1e-10, 0.0, 10000000);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.value[0], exact, 1e-10 * exact);
  EXPECT_NEAR(r.value[1], 1.0, 1e-12);
  // The estimate is an upper bound in practice for a smooth integrand.
  EXPECT_GE(r.error[0] + r.error[1], std::abs(r.value[0] - exact));
}

TEST(AdaptiveCubature, NarrowPeakFoundAndItsErrorBounded) {
  // A Gaussian of sigma 0.02 at (0.3, 0.6): its integral over the square is 2 pi sigma^2 (the tails beyond the
  // square are below 1e-100). The first rule sees almost nothing of it; refinement must find it.
  const double s = 0.02, exact = 2.0 * pi * s * s;
  const auto r = integrate_unit_cube(
      2,
      [s](const double* x, double* o) {
        const double dx = x[0] - 0.3, dy = x[1] - 0.6;
        o[0] = std::exp(-(dx * dx + dy * dy) / (2 * s * s));
      },
      1e-8, 0.0, 10000000);
  ASSERT_TRUE(r.converged);
  EXPECT_NEAR(r.value[0], exact, 1e-7 * exact);
  EXPECT_GE(r.error[0], std::abs(r.value[0] - exact));
}

TEST(AdaptiveCubature, StopsAtTheEvaluationCapAndSaysSo) {
  // A jump along a diagonal: the error falls only as the cells along it shrink.
  const auto r = integrate_unit_cube(
      2, [](const double* x, double* o) { o[0] = x[0] + 0.37 * x[1] < 0.61 ? 1.0 : 0.0; }, 1e-12, 0.0, 2000);
  EXPECT_FALSE(r.converged);
  EXPECT_LE(r.evaluations, 2000);
  EXPECT_GT(r.error[0], 0.0);
}

// ---- the light shapes --------------------------------------------------------------------------------------------

Light area_light(LightShape shape) {
  Light l;
  l.type = LightType::area;
  l.shape = shape;
  l.radiance = dvec3(1.0);
  return l;
}

// With the "specular factor" spec(l) = N.l, the cubature's Sp integrates exactly D's integrand: it must equal the
// closed form. Receivers above the light's plane, tilted so that the horizon cuts the light, and facing away.
struct Receiver {
  dvec3 p, n;
};
const Receiver receivers[] = {
    {{0.1, 0.0, 0.2}, {0.0, 1.0, 0.0}},
    {{0.3, 0.5, -0.4}, glm::normalize(dvec3(0.3, 1.0, 0.2))},
    {{0.0, 0.9, 0.0}, glm::normalize(dvec3(1.0, 0.2, 0.0))},    // the horizon cuts the light
    {{-0.7, 0.4, 0.6}, glm::normalize(dvec3(0.6, 0.3, -0.5))},  // the horizon cuts the light
    {{0.0, 0.5, 0.0}, {0.0, -1.0, 0.0}},                         // facing away: 0
};

void expect_specular_equals_closed_form(const Light& light, double rel) {
  const ExactLight exact(light);
  ExactTolerance tol;
  tol.relative = 1e-9;
  tol.max_evaluations = 5000000;
  for (const Receiver& r : receivers) {
    const auto t = exact.integrate(r.p, r.n, [&](const dvec3& l) { return glm::dot(r.n, l); }, tol);
    SCOPED_TRACE(testing::Message() << "receiver at " << r.p.x << ", " << r.p.y << ", " << r.p.z);
    EXPECT_TRUE(t.converged);
    EXPECT_NEAR(t.specular, t.diffuse, rel * std::max(t.diffuse, 1e-12));
    EXPECT_GE(t.diffuse, 0.0);
  }
}

TEST(ExactLights, RectCubatureMatchesLambertsFormula) {
  Light l = area_light(LightShape::rect);
  l.corner = {-0.5, 1.0, -0.3};
  l.u = {0.0, 0.0, 0.7};  // u x v points down, towards the receivers
  l.v = {1.1, 0.0, 0.0};
  expect_specular_equals_closed_form(l, 1e-8);
  // The closed form itself (analytic_irradiance.h, tested against the on-axis disk formula elsewhere).
  const ExactLight exact(l);
  const auto t = exact.integrate(receivers[0].p, receivers[0].n, {}, {});
  EXPECT_DOUBLE_EQ(t.diffuse, ref::rect_irradiance(l.corner, l.u, l.v, receivers[0].p, receivers[0].n));
  EXPECT_EQ(t.specular, 0.0);
}

TEST(ExactLights, TriangleAndMirroredOrderMatchLambertsFormula) {
  Light l = area_light(LightShape::triangle);
  l.p0 = {-0.5, 1.2, -0.4};
  l.p1 = {0.6, 1.2, -0.2};
  l.p2 = {0.1, 1.1, 0.5};  // (p1 - p0) x (p2 - p0) points down
  ASSERT_LT(glm::cross(l.p1 - l.p0, l.p2 - l.p0).y, 0.0);
  expect_specular_equals_closed_form(l, 1e-8);
}

TEST(ExactLights, DiskCubatureMatchesTheConvergedPolygon) {
  Light l = area_light(LightShape::disk);
  l.center = {0.0, 1.2, 0.1};
  l.normal = {0.2, -1.0, 0.1};
  l.radius = 0.45;
  // The disk's closed form is the 4096-gon of equal area, relative error about 1e-7.
  expect_specular_equals_closed_form(l, 3e-7);
  // On its axis, the exact formula.
  Light on_axis = area_light(LightShape::disk);
  on_axis.center = {0.0, 2.0, 0.0};
  on_axis.normal = {0.0, -1.0, 0.0};
  on_axis.radius = 0.5;
  const auto t = ExactLight(on_axis).integrate({0.0, 0.0, 0.0}, {0.0, 1.0, 0.0}, {}, {});
  EXPECT_NEAR(t.diffuse, ref::disk_irradiance_on_axis(0.5, 2.0), 2e-7 * t.diffuse);
}

TEST(ExactLights, OneSidedEmittersLightOnlyTheirFrontAndTwoSidedBoth) {
  Light l = area_light(LightShape::rect);
  l.corner = {-0.5, 1.0, -0.5};
  l.u = {1.0, 0.0, 0.0};
  l.v = {0.0, 0.0, 1.0};  // u x v = -y: emits downwards
  const dvec3 above(0.0, 2.0, 0.0), below(0.0, 0.0, 0.0);
  const auto spec = [](const dvec3&) { return 1.0; };
  EXPECT_EQ(ExactLight(l).integrate(above, {0, -1, 0}, spec, {}).diffuse, 0.0);
  EXPECT_EQ(ExactLight(l).integrate(above, {0, -1, 0}, spec, {}).specular, 0.0);
  const auto front = ExactLight(l).integrate(below, {0, 1, 0}, spec, {});
  EXPECT_GT(front.diffuse, 0.0);
  l.two_sided = true;
  const auto back = ExactLight(l).integrate(above, {0, -1, 0}, spec, {});
  EXPECT_NEAR(back.diffuse, front.diffuse, 1e-14);
  EXPECT_NEAR(back.specular, front.specular, 1e-9 * front.specular);
  // A receiver in the emitter's plane gets nothing (f_e = 0), as the samples give.
  EXPECT_EQ(ExactLight(l).integrate({2.0, 1.0, 0.0}, {-1, 0, 0}, spec, {}).diffuse, 0.0);
}

// The mean of 1/r^2 over a ball of radius R seen from distance d > R: the shells' integrals
// (2 pi s / d) ln((d + s) / (d - s)) integrated over s, divided by the volume.
double ball_mean_inverse_square(double R, double d) {
  const double integral = 2.0 * pi / d * ((R * R - d * d) / 2.0 * std::log((d + R) / (d - R)) + d * R);
  return integral / (4.0 / 3.0 * pi * R * R * R);
}

TEST(ExactLights, SphereVolumeMatchesTheShellFormula) {
  Light l;
  l.type = LightType::volume;
  l.shape = LightShape::sphere;
  l.center = {0.2, 1.5, -0.1};
  l.radius = 0.3;
  const dvec3 p(0.0, 0.0, 0.0);
  // A normal towards the centre, and spec = 1: Sp is the mean of 1/r^2 (N.l > 0 over the whole ball).
  const dvec3 n = glm::normalize(l.center - p);
  ExactTolerance tol;
  tol.relative = 1e-9;
  tol.max_evaluations = 10000000;
  const auto t = ExactLight(l).integrate(p, n, [](const dvec3&) { return 1.0; }, tol);
  EXPECT_TRUE(t.converged);
  const double expected = ball_mean_inverse_square(0.3, glm::length(l.center - p));
  EXPECT_NEAR(t.specular, expected, 1e-8 * expected);
  EXPECT_LT(t.diffuse, t.specular);  // k < 1 off the axis
}

TEST(ExactLights, BoxVolumeMatchesAnExtrapolatedMidpointSum) {
  Light l;
  l.type = LightType::volume;
  l.shape = LightShape::box;
  l.min = {-0.3, 1.0, -0.2};
  l.max = {0.4, 1.3, 0.1};
  const dvec3 p(0.1, 0.0, 0.3), n = glm::normalize(dvec3(0.1, 1.0, -0.2));
  // The k^3 midpoint sum of N.l / r^2 errs by c / k^2 + O(k^-4): Richardson's (4 M(2k) - M(k)) / 3 removes the
  // first term, leaving about 1e-9 at k = 64.
  auto midpoint = [&](int k) {
    double sum = 0.0;
    for (int z = 0; z < k; ++z)
      for (int y = 0; y < k; ++y)
        for (int x = 0; x < k; ++x) {
          const dvec3 q = l.min + (dvec3(x, y, z) + 0.5) / double(k) * (l.max - l.min);
          const dvec3 d = q - p;
          sum += std::max(0.0, glm::dot(n, glm::normalize(d))) / glm::dot(d, d);
        }
    return sum / (double(k) * k * k);
  };
  const double expected = (4.0 * midpoint(128) - midpoint(64)) / 3.0;
  ExactTolerance tol;
  tol.relative = 1e-9;
  tol.max_evaluations = 10000000;
  const auto t = ExactLight(l).integrate(p, n, {}, tol);
  EXPECT_TRUE(t.converged);
  EXPECT_NEAR(t.diffuse, expected, 1e-7 * expected);
}

// ---- the exact image against the double reference at 2^20 samples per light ------------------------------------

// data/scenes/exact_lights.json: rect, triangle, disk, mesh, box and ball lights over Phong, anisotropic (gouraud)
// and floor materials, no shadows. Each light alone (the image is linear in the lights; the ambient term is the same
// in both and cancels), at 3x3 pixels of the same framing; the reference with 2^20 stratified samples (k = 1024)
// for two seeds, whose difference measures its own error.
void expect_exact_matches_reference(SpecularModel model) {
  const Scene base = read_scene(std::filesystem::path(PHONGCL_DATA_DIR) / "scenes" / "exact_lights.json");
  ASSERT_FALSE(base.render.shadows);
  for (std::size_t li = 0; li < base.lights.size(); ++li) {
    Scene s = base;
    s.render.specular_model = model;
    s.camera.width = s.camera.height = 3;
    s.lights = {base.lights[li]};
    SCOPED_TRACE(testing::Message() << "light " << base.lights[li].json_path);
    const SceneGeometry geometry = build_scene_geometry(s);
    const ExpandedLights lights = expand_lights(s);
    ReferenceOptions exact_options;
    exact_options.exact_lights = true;
    ExactReport report;
    const Image exact = render_reference(s, geometry, lights, 0, exact_options, &report);
    EXPECT_EQ(report.unconverged, 0);
    Image sampled[2];
    for (int seed = 0; seed < 2; ++seed) {
      Scene t = s;
      t.lights[0].samples = 1u << 20;
      // Stratified, but sobol for the mesh emitter: with grid and stratified, each face's count is rounded to k_t^2
      // while every point keeps the weight A/M, a bias of about 1/k relative (docs/SAMPLING.md "Exact references")
      // that 2^20 samples would not hide.
      if (t.lights[0].sampling != Sampling::sobol) t.lights[0].sampling = Sampling::stratified;
      t.lights[0].seed = 11 + seed;
      sampled[seed] = render_reference(t, geometry, expand_lights(t), 0);
    }
    double diff2 = 0.0, noise2 = 0.0, peak = 0.0;
    for (std::size_t i = 0; i < exact.rgb.size(); ++i) {
      const double mean = 0.5 * (double(sampled[0].rgb[i]) + sampled[1].rgb[i]);
      diff2 += (exact.rgb[i] - mean) * (exact.rgb[i] - mean);
      const double half = 0.5 * (double(sampled[0].rgb[i]) - sampled[1].rgb[i]);
      noise2 += half * half;
      peak = std::max(peak, std::abs(mean));
    }
    const double n = static_cast<double>(exact.rgb.size());
    const double rms = std::sqrt(diff2 / n), noise = std::sqrt(noise2 / n);
    // The exact image differs from the mean of the two sample sums by their own error (RMS `noise`, estimated from
    // their difference; 4 of it leaves room for the estimate's own spread over 27 values), the quadrature's
    // estimated error, float rounding of the stored pixels (2^-24 relative), and for the mesh its dealing.
    // A mesh emitter's N points are dealt to its faces as floor(N A_t / A) plus one for the largest remainders, all
    // of weight A/N: each face's share is off its area share by less than 1/N, a bias the seeds do not see.
    const double dealing = base.lights[li].shape == LightShape::mesh ? 16.0 / (1 << 20) * peak : 0.0;
    const double bound = 4.0 * noise + report.rms_error + 1e-7 * peak + dealing;
    std::printf("%s %s: RMS |exact - 2^20 samples| %.3g, the samples' own error %.3g, quadrature estimate %.3g, "
                "peak %.4g, %ld evaluations\n",
                base.lights[li].json_path.c_str(), to_string(model), rms, noise, report.rms_error, peak,
                report.evaluations);
    EXPECT_LE(rms, bound) << "noise " << noise << ", quadrature " << report.rms_error << ", peak " << peak;
    EXPECT_GT(peak, 0.0);
    // And the sample sums at 2^20 are themselves within 1e-5 of the peak: the comparison is not vacuous.
    EXPECT_LT(noise, 1e-5 * peak);
  }
}

TEST(ExactImage, MatchesTheReferenceAtTwoToTheTwentySamplesPhong) {
  expect_exact_matches_reference(SpecularModel::phong);
}

TEST(ExactImage, MatchesTheReferenceAtTwoToTheTwentySamplesBlinn) {
  expect_exact_matches_reference(SpecularModel::blinn);
}

// ---- convergence of the grid pattern ------------------------------------------------------------------------------

// The error of a k x k grid (the midpoint rule) on a flat unoccluded receiver falls as k^-2 = 1/N for a rect and
// for a disk (its concentric map is smooth inside each of its four sectors). The fitted log-log slope over N = 64
// ... 4096 must be -1.0 +- 0.1 (docs/SAMPLING.md "Exact references").
double grid_slope(const Light& light) {
  Scene s;
  s.camera.eye = {0.0, 3.0, 2.5};
  s.camera.target = {0.0, 0.0, 0.0};
  s.camera.fov_y = 50.0;
  s.camera.width = s.camera.height = 12;
  s.render.shadows = false;
  Material m;
  m.kd = dvec3(0.8);
  s.materials.push_back(m);
  Object floor;
  floor.kind = ShapeKind::quad;
  floor.corner = {-3.0, 0.0, 3.0};
  floor.u = {6.0, 0.0, 0.0};
  floor.v = {0.0, 0.0, -6.0};
  floor.shading = Shading::flat;
  s.objects.push_back(floor);
  s.lights.push_back(light);
  const SceneGeometry geometry = build_scene_geometry(s);
  ReferenceOptions eo;
  eo.exact_lights = true;
  eo.tolerance.relative = 1e-10;
  const Image exact = render_reference(s, geometry, expand_lights(s), 0, eo);
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  int points = 0;
  for (std::uint32_t n = 64; n <= 4096; n *= 4) {
    Scene t = s;
    t.lights[0].samples = n;
    t.lights[0].sampling = Sampling::grid;
    const Image img = render_reference(t, geometry, expand_lights(t), 0);
    double e2 = 0.0;
    for (std::size_t i = 0; i < img.rgb.size(); ++i) e2 += std::pow(double(img.rgb[i]) - exact.rgb[i], 2);
    const double x = std::log(double(n)), y = std::log(std::sqrt(e2 / img.rgb.size()));
    sx += x;
    sy += y;
    sxx += x * x;
    sxy += x * y;
    ++points;
  }
  return (points * sxy - sx * sy) / (points * sxx - sx * sx);
}

TEST(ExactImage, GridErrorFallsAsOneOverNForRectAndDiskLights) {
  Light rect = area_light(LightShape::rect);
  rect.corner = {-0.6, 1.5, -0.4};
  rect.u = {1.2, 0.0, 0.0};
  rect.v = {0.0, 0.0, 0.8};  // u x v = -y: towards the floor
  rect.radiance = dvec3(2.0);
  const double rect_slope = grid_slope(rect);
  std::printf("grid slope, rect light over a floor: %.3f\n", rect_slope);
  EXPECT_NEAR(rect_slope, -1.0, 0.1);
  Light disk = area_light(LightShape::disk);
  disk.center = {0.2, 1.4, 0.0};
  disk.normal = {0.1, -1.0, 0.2};
  disk.radius = 0.5;
  disk.radiance = dvec3(2.0);
  const double disk_slope = grid_slope(disk);
  std::printf("grid slope, disk light over a floor: %.3f\n", disk_slope);
  EXPECT_NEAR(disk_slope, -1.0, 0.1);
}

}  // namespace
}  // namespace phongcl
