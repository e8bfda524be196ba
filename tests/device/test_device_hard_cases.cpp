// Numerical hard cases of the kernels (docs/ROBUSTNESS.md): the image does not depend on where the scene is or how
// big it is, and spot cones from 0.01 to 179.99 degrees match the contract evaluated in double.
// - Translating a whole scene by up to 1e7, or scaling it by 1e-6 ... 1e6 (inverse-square intensities scaled by
//   k^2, so the image is the same), changes the render by at most 1e-4 RMSE against the untransformed one, and the
//   untransformed one matches the double reference (so its self-shadows are there).
// - Hard and soft spots of cutoff 0.01, 0.5, 90, 179.5 and 179.99 degrees match the double reference within
//   1e-4 + 1e-4 |ref| on every pixel that is not within one pixel of a cone edge; each lit (or unlit) disk and each
//   soft ramp spans at least 50 pixels.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "device_support.h"
#include "image/image_compare.h"
#include "reference/reference_renderer.h"
#include "scene/scene_reader.h"

namespace phongcl {
namespace {

using glm::dvec3;

// A bunny on a floor with every light kind that has a position or a direction: point, spot, directional and a
// grid-sampled rect light, shadows on.
const char* const bunny_scene = R"({
  "format": "phongcl-scene/1",
  "camera": {"eye": [0, 0.4, 2.6], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 128, "height": 128},
  "render": {"shadows": true, "ambient": [0.02, 0.02, 0.02], "background": [0.1, 0.1, 0.1]},
  "materials": {
    "clay":  {"ka": [1, 1, 1], "kd": [0.7, 0.6, 0.5], "ks": [0.3, 0.3, 0.3], "shininess": 32},
    "floor": {"ka": [1, 1, 1], "kd": [0.5, 0.5, 0.5], "ks": [0.1, 0.1, 0.1], "shininess": 8}
  },
  "objects": [
    {"mesh": "cgal/bunny00.off", "material": "clay", "shading": "phong", "normals": "angle"},
    {"shape": "quad", "corner": [-2, -0.5, -2], "u": [0, 0, 4], "v": [4, 0, 0], "material": "floor", "shading": "flat"}
  ],
  "lights": [
    {"type": "point", "position": [1.2, 1.8, 1.0], "intensity": [1.5, 1.4, 1.3]},
    {"type": "spot", "position": [-1.5, 2.0, 0.8], "direction": [1.5, -2.3, -0.8], "intensity": [2.5, 2.2, 2.0],
     "cutoff": 20, "soft_edge": 5},
    {"type": "directional", "direction": [-0.4, -1, -0.3], "intensity": [0.25, 0.25, 0.3]},
    {"type": "area", "shape": "rect", "corner": [-0.4, 2, -0.4], "u": [0.8, 0, 0], "v": [0, 0, 0.8],
     "radiance": [1.5, 1.5, 1.5], "samples": 16, "sampling": "grid"}
  ]
})";

Scene bunny() { return parse_scene(bunny_scene, test::data_dir(), "hard-case bunny"); }

dvec3 map_point(const dvec3& p, double k, const dvec3& t) { return k * p + t; }

// The same scene moved as a whole: every length times k, then translated by t. Inverse-square intensities (point,
// spot, volume) are multiplied by k^2 so that the image stays the same; an area light's radiance stays, its area
// grows with k^2.
Scene similar(Scene s, double k, const dvec3& t) {
  Camera& c = s.camera;
  c.eye = map_point(c.eye, k, t);
  c.target = map_point(c.target, k, t);
  auto move = [&](Transform& tr) {
    tr.scale *= k;  // uniform: commutes with the rotation, so M' = T(t + k t0) R S(k s0)
    tr.translate = map_point(tr.translate, k, t);
  };
  for (Object& o : s.objects) move(o.transform);
  for (Light& l : s.lights) {
    l.position = map_point(l.position, k, t);
    l.corner = map_point(l.corner, k, t);
    l.u *= k;
    l.v *= k;
    l.center = map_point(l.center, k, t);
    l.radius *= k;
    l.p0 = map_point(l.p0, k, t);
    l.p1 = map_point(l.p1, k, t);
    l.p2 = map_point(l.p2, k, t);
    l.min = map_point(l.min, k, t);
    l.max = map_point(l.max, k, t);
    move(l.transform);
    const bool inverse_square = l.type == LightType::volume || l.type == LightType::spot ||
                                (l.type == LightType::point && l.inverse_square);
    if (inverse_square) l.intensity *= k * k;
  }
  return s;
}

struct Moved {
  double k;
  dvec3 t;
  const char* name;
};

class SceneMoved : public ::testing::TestWithParam<Moved> {};

const Image& bunny_at_origin() {
  static const Image image = test::render_device(prepare_scene(bunny()));
  return image;
}

TEST(HardCases, BunnyAtOriginMatchesDoubleReference) {
  // The untransformed render the moved ones are compared with has its self-shadows and contact shadows: it agrees
  // with the double reference (which keeps world coordinates) as the example scenes do.
  PreparedScene s = prepare_scene(bunny());
  const Image ref = render_reference(s.scene, s.geometry, s.lights);
  const ToleranceResult r = count_within(bunny_at_origin(), ref, 1e-4, 1e-4);
  std::printf("bunny at the origin: %.4f%% within 1e-4 + 1e-4 |ref| of the double reference\n",
              100.0 * r.fraction_within());
  EXPECT_GE(r.fraction_within(), 0.999);
}

TEST_P(SceneMoved, ImageDoesNotChange) {
  const Moved m = GetParam();
  const Image out = test::render_device(prepare_scene(similar(bunny(), m.k, m.t)));
  const ImageError e = compare_images(out, bunny_at_origin());
  std::printf("%s: RMSE %.3g, max %.3g at (%d,%d)\n", m.name, e.rmse, e.max_abs, e.max_x, e.max_y);
  for (float v : out.rgb) ASSERT_TRUE(std::isfinite(v));
  EXPECT_LE(e.rmse, 1e-4) << m.name;
  if (e.rmse > 1e-4) test::save_failure_images(std::string("moved-") + m.name, out, bunny_at_origin());
}

INSTANTIATE_TEST_SUITE_P(
    Bunny, SceneMoved,
    ::testing::Values(Moved{1.0, dvec3(1e5, 1e5, 1e5), "translated_1e5"},
                      Moved{1.0, dvec3(1e6, 1e6, 1e6), "translated_1e6"},
                      Moved{1.0, dvec3(1e7, -1e7, 1e7), "translated_1e7"},
                      Moved{1.0, dvec3(-1e7, 0, 3e6), "translated_1e7_x"},
                      Moved{1e-6, dvec3(0.0), "scaled_1em6"}, Moved{1e-4, dvec3(0.0), "scaled_1em4"},
                      Moved{0.37, dvec3(0.0), "scaled_0_37"}, Moved{1e4, dvec3(0.0), "scaled_1e4"},
                      Moved{1e6, dvec3(0.0), "scaled_1e6"}, Moved{1e-3, dvec3(2e4, -3e4, 1e4), "scaled_translated"}),
    [](const auto& info) { return std::string(info.param.name); });

// One spot over a floor, seen from straight above, framed on its cone edge. Narrow cones (cutoff <= 90) point
// down and light a disk; wide ones point up and leave an unlit disk under the light; 90 points sideways and lights
// the half-plane x > 0. The light is 1 above the floor, the camera 0.5 (both on the y axis, so the light's
// position is exact in the kernels' camera-relative floats and the test measures the cone arithmetic), and the
// floor quad just covers the view.
struct Cone {
  double cutoff, soft;
  const char* name;
};

constexpr double deg = 3.14159265358979323846 / 180.0;

// The disk's radius on the floor (narrow and wide) or, at 90 degrees, the ramp's width; the view's half width.
double edge_radius(const Cone& c) {
  if (c.cutoff == 90.0) return std::tan(c.soft > 0 ? c.soft * deg : 10.0 * deg);
  return c.cutoff < 90.0 ? std::tan(c.cutoff * deg) : std::tan((180.0 - c.cutoff) * deg);
}

std::string cone_scene(const Cone& c, int size) {
  const double half = 2.0 * edge_radius(c);  // the view: the disk (or the ramp) and as much again around it
  const double fov = 2.0 * std::atan(half / 0.5) / deg;
  const double q = 1.5 * half;
  const char* dir = c.cutoff < 90.0 ? "[0, -1, 0]" : c.cutoff > 90.0 ? "[0, 1, 0]" : "[1, 0, 0]";
  char buf[2048];
  std::snprintf(buf, sizeof buf, R"({
  "format": "phongcl-scene/1",
  "camera": {"eye": [0, 0.5, 0], "target": [0, 0, 0], "up": [0, 0, -1], "fov_y": %.17g, "width": %d, "height": %d},
  "render": {"shadows": true, "ambient": [0, 0, 0], "background": [0, 0, 0]},
  "materials": {"floor": {"kd": [0.8, 0.8, 0.8], "ks": [0.2, 0.2, 0.2], "shininess": 10}},
  "objects": [{"shape": "quad", "corner": [%.17g, 0, %.17g], "u": [0, 0, %.17g], "v": [%.17g, 0, 0],
               "material": "floor", "shading": "flat"}],
  "lights": [{"type": "spot", "position": [0, 1, 0], "direction": %s, "intensity": [0.6, 0.6, 0.6],
              "cutoff": %.17g, "soft_edge": %.17g}]
})",
                fov, size, size, -q, -q, 2 * q, 2 * q, dir, c.cutoff, c.soft);
  return buf;
}

// Which part of the spot factor a floor point is in: 0 outside the cone, 1 on the soft ramp, 2 inside.
int cone_region(const Cone& c, const dvec3& p) {
  const dvec3 axis = c.cutoff < 90.0 ? dvec3(0, -1, 0) : c.cutoff > 90.0 ? dvec3(0, 1, 0) : dvec3(1, 0, 0);
  const dvec3 u = glm::normalize(p - dvec3(0, 1, 0));
  const double angle = std::acos(std::clamp(glm::dot(axis, u), -1.0, 1.0)) / deg;
  if (angle > c.cutoff) return 0;
  return angle > c.cutoff - c.soft ? 1 : 2;
}

// The floor point under the centre of pixel (x, y) (the contract's camera, in double).
dvec3 floor_point(const Camera& cam, double x, double y) {
  const dvec3 f = glm::normalize(cam.target - cam.eye), r = glm::normalize(glm::cross(f, cam.up));
  const dvec3 u = glm::cross(r, f);
  const double ty = std::tan(cam.fov_y * deg / 2.0), tx = ty * cam.width / cam.height;
  const double sx = 2.0 * (x + 0.5) / cam.width - 1.0, sy = 1.0 - 2.0 * (y + 0.5) / cam.height;
  const dvec3 d = f + sx * tx * r + sy * ty * u;
  return cam.eye + d * (-cam.eye.y / d.y);
}

class SpotCone : public ::testing::TestWithParam<Cone> {};

TEST_P(SpotCone, MatchesDoubleReferenceAwayFromEdges) {
  const Cone c = GetParam();
  const int size = 320;
  PreparedScene s = prepare_scene(parse_scene(cone_scene(c, size), test::data_dir(), c.name));
  const Image out = test::render_device(s);
  const Image ref = render_reference(s.scene, s.geometry, s.lights);
  std::vector<int> region(size * size);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) region[y * size + x] = cone_region(c, floor_point(s.scene.camera, x, y));
  int lit = 0, ramp = 0, checked = 0, bad = 0;
  double worst = 0.0;
  int wx = -1, wy = -1;
  for (int y = 1; y + 1 < size; ++y) {
    lit += c.cutoff > 90.0 ? region[y * size + size / 2] == 0 : region[y * size + size / 2] != 0;
    ramp += region[y * size + size / 2] == 1;
    for (int x = 1; x + 1 < size; ++x) {
      bool near_edge = false;
      for (int dy = -1; dy <= 1; ++dy)
        for (int dx = -1; dx <= 1; ++dx) near_edge |= region[(y + dy) * size + x + dx] != region[y * size + x];
      if (near_edge) continue;
      ++checked;
      for (int k = 0; k < 3; ++k) {
        const double a = out.pixel(x, y)[k], b = ref.pixel(x, y)[k];
        const double excess = std::fabs(a - b) / (1e-4 + 1e-4 * std::fabs(b));
        if (excess > worst) {
          worst = excess;
          wx = x;
          wy = y;
        }
        if (excess > 1.0) ++bad;
      }
    }
  }
  std::printf("%s: %d checked pixels, %d channels off, worst |out - ref| / (1e-4 + 1e-4 |ref|) = %.3g at (%d,%d); "
              "disk %d px, ramp %d px along the centre column\n",
              c.name, checked, bad, worst, wx, wy, lit, ramp);
  // The framing gives each disk and each ramp at least 50 pixels (at 90 degrees: the lit half-plane).
  if (c.cutoff != 90.0) {
    EXPECT_GE(lit, 50);
    if (c.soft > 0.0) {
      EXPECT_GE(ramp, 2 * 50);  // the ramp crosses the centre column twice
    }
  }
  EXPECT_EQ(bad, 0) << c.name;
  if (bad) test::save_failure_images(std::string("cone-") + c.name, out, ref);
}

INSTANTIATE_TEST_SUITE_P(
    Cutoffs, SpotCone,
    ::testing::Values(Cone{0.01, 0.0, "cutoff_0_01_hard"}, Cone{0.01, 0.0075, "cutoff_0_01_soft"},
                      Cone{0.5, 0.0, "cutoff_0_5_hard"}, Cone{0.5, 0.375, "cutoff_0_5_soft"},
                      Cone{90.0, 0.0, "cutoff_90_hard"}, Cone{90.0, 10.0, "cutoff_90_soft"},
                      Cone{179.5, 0.0, "cutoff_179_5_hard"}, Cone{179.5, 0.375, "cutoff_179_5_soft"},
                      Cone{179.99, 0.0, "cutoff_179_99_hard"}, Cone{179.99, 0.0075, "cutoff_179_99_soft"}),
    [](const auto& info) { return std::string(info.param.name); });

// Hard cases that pass: each scene renders with no NaN or infinity and agrees with the double reference within
// 1e-4 + 1e-4 |ref| on at least `fraction` of its pixels (the rest: silhouette pixels, where float and double pick
// different triangles); `background` counts the pixels that must not show the background (the camera inside a
// closed sphere sees nothing else).
struct HardScene {
  const char* name;
  std::string json;
  double fraction;
  bool no_background = false;
};

std::string scene_json(const std::string& camera, const std::string& materials, const std::string& objects,
                       const std::string& lights) {
  return R"({"format": "phongcl-scene/1", "camera": )" + camera +
         R"(, "render": {"shadows": true, "ambient": [0.01, 0.01, 0.01], "background": [0.25, 0.5, 0.75]},
            "materials": )" + materials + R"(, "objects": [)" + objects + R"(], "lights": [)" + lights + "]}";
}

const char* const matte = R"({"m": {"ka": [1, 1, 1], "kd": [0.6, 0.6, 0.6], "ks": [0.3, 0.3, 0.3], "shininess": 16},
                               "sharp": {"kd": [0.4, 0.4, 0.4], "ks": [0.6, 0.6, 0.6], "shininess": 10000},
                               "dull": {"kd": [0.4, 0.4, 0.4], "ks": [0.6, 0.6, 0.6], "shininess": 0.01}})";
const char* const view = R"({"eye": [0, 1.5, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 45, "width": 96,
                             "height": 96})";
const char* const floor_quad = R"({"shape": "quad", "corner": [-3, -0.5, 3], "u": [6, 0, 0], "v": [0, 0, -6],
                                   "material": "m", "shading": "flat"})";

std::vector<HardScene> hard_scenes() {
  return {
      {"grazing_light", scene_json(view, matte, floor_quad,
                                   R"({"type": "point", "position": [-4, -0.498, 0], "intensity": [30, 30, 30]})"),
       0.999},
      {"light_on_a_vertex", scene_json(view, matte, floor_quad,
                                       R"({"type": "point", "position": [-3, -0.5, 3], "intensity": [3, 3, 3]},
                                          {"type": "point", "position": [0.5, -0.4999, 0.2], "intensity": [1, 1, 1]})"),
       0.995},
      {"shininess_1e4_and_0_01",
       scene_json(view, matte,
                  std::string(R"({"shape": "sphere", "center": [-0.6, 0.1, 0], "radius": 0.5, "subdivisions": 4,
                                  "material": "sharp", "shading": "phong"},
                                 {"shape": "sphere", "center": [0.6, 0.1, 0], "radius": 0.5, "subdivisions": 4,
                                  "material": "dull", "shading": "phong"},)") + floor_quad,
                  R"({"type": "point", "position": [1, 3, 3], "intensity": [8, 8, 8]})"),
       0.999},
      {"camera_inside_a_sphere",
       scene_json(R"({"eye": [0.1, 0.2, 0.05], "target": [1, 0, 0], "up": [0, 1, 0], "fov_y": 120, "width": 96,
                      "height": 96})",
                  matte, R"({"shape": "sphere", "center": [0, 0, 0], "radius": 2, "subdivisions": 3,
                             "material": "m", "shading": "phong"})",
                  R"({"type": "point", "position": [-0.5, 0.5, 0.3], "intensity": [2, 2, 2]})"),
       0.999, true},
      {"eye_in_the_plane_of_a_quad",
       scene_json(R"({"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 45, "width": 96,
                      "height": 96})",
                  matte, R"({"shape": "quad", "corner": [-1, 0, 1], "u": [2, 0, 0], "v": [0, 0, -2],
                             "material": "m", "shading": "flat"},
                            {"shape": "sphere", "center": [0, 0.4, 0], "radius": 0.3, "subdivisions": 3,
                             "material": "m", "shading": "phong"})",
                  R"({"type": "point", "position": [0, 2, 2], "intensity": [4, 4, 4]})"),
       0.999},
      {"degenerate_mesh",
       scene_json(R"({"eye": [0.3, 0.6, 1.5], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 50, "width": 96,
                      "height": 96})",
                  matte, R"({"mesh": "cgal/degtri_sliding.off", "material": "m", "shading": "phong"},
                            {"mesh": "cgal/torus_quad.off", "material": "m", "shading": "gouraud",
                             "transform": {"scale": [0.3, 0.3, 0.3], "translate": [0.4, 0, 0]}})",
                  R"({"type": "point", "position": [1, 2, 2], "intensity": [3, 3, 3]},
                     {"type": "area", "shape": "rect", "corner": [-0.5, 1.5, -0.5], "u": [1, 0, 0], "v": [0, 0, 1],
                      "radiance": [1, 1, 1], "samples": 16})"),
       0.995},
      {"65536_samples",
       scene_json(R"({"eye": [0, 1.5, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 45, "width": 16,
                      "height": 16})",
                  matte, std::string(R"({"shape": "sphere", "center": [0, 0, 0], "radius": 0.4, "subdivisions": 2,
                                         "material": "m", "shading": "phong"},)") + floor_quad,
                  R"({"type": "area", "shape": "rect", "corner": [-0.5, 2, -0.5], "u": [1, 0, 0], "v": [0, 0, 1],
                      "radiance": [2, 2, 2], "samples": 65536, "sampling": "stratified", "seed": 3})"),
       1.0},
  };
}

class HardScenes : public ::testing::TestWithParam<HardScene> {};

TEST_P(HardScenes, FiniteAndMatchDoubleReference) {
  const HardScene& h = GetParam();
  PreparedScene s = prepare_scene(parse_scene(h.json, test::data_dir(), h.name));
  RenderStats stats;
  const Image out = test::render_device(s, {}, &stats);
  const Image ref = render_reference(s.scene, s.geometry, s.lights);
  EXPECT_EQ(stats.nonfinite_pixels, 0u);
  int nonfinite = 0, background = 0;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x) {
      const float* p = out.pixel(x, y);
      nonfinite += !(std::isfinite(p[0]) && std::isfinite(p[1]) && std::isfinite(p[2]));
      background += p[0] == 0.25f && p[1] == 0.5f && p[2] == 0.75f;
    }
  const ToleranceResult r = count_within(out, ref, 1e-4, 1e-4);
  std::printf("%s: %.4f%% within, %d non-finite, %d background pixels\n", h.name, 100.0 * r.fraction_within(),
              nonfinite, background);
  EXPECT_EQ(nonfinite, 0);
  EXPECT_GE(r.fraction_within(), h.fraction) << h.name;
  if (h.no_background) {
    EXPECT_EQ(background, 0);
  }
  if (r.fraction_within() < h.fraction) test::save_failure_images(std::string("hard-") + h.name, out, ref);
}

INSTANTIATE_TEST_SUITE_P(Passing, HardScenes, ::testing::ValuesIn(hard_scenes()),
                         [](const auto& info) { return std::string(info.param.name); });

}  // namespace
}  // namespace phongcl
