// Kernel renders against closed forms and invariants: a quad under a point light (kd I cos(theta) / r^2, with and
// without falloff), a spot light (zero outside its cone), no self-shadowing under grazing light, and identical bits
// across runs and local sizes. docs/FORMAT.md "Camera", "Shading", "Lights".
#include <gtest/gtest.h>

#include <cstring>

#include "device_support.h"
#include "image/image_compare.h"
#include "reference/analytic_irradiance.h"
#include "reference/reference_renderer.h"
#include "scene/scene_reader.h"

namespace phongcl {
namespace {

PreparedScene from_json(const std::string& json) {
  return prepare_scene(parse_scene(json, test::data_dir() / "scenes", "test scene"));
}

// The camera ray of docs/FORMAT.md "Camera" in double, hit with the plane y = 0.
glm::dvec3 plane_hit(const Camera& c, int x, int y) {
  const glm::dvec3 f = glm::normalize(c.target - c.eye);
  const glm::dvec3 r = glm::normalize(glm::cross(f, c.up));
  const glm::dvec3 u = glm::cross(r, f);
  const double ty = std::tan(glm::radians(c.fov_y) / 2), tx = ty * c.width / c.height;
  const glm::dvec3 d = glm::normalize(f + (2.0 * (x + 0.5) / c.width - 1.0) * tx * r +
                                      (1.0 - 2.0 * (y + 0.5) / c.height) * ty * u);
  return c.eye + d * (-c.eye.y / d.y);
}

const char* quad_scene = R"({
  "format": "phongcl-scene/1",
  "camera": {"eye": [0.3, 2, 1.5], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 50, "width": 64, "height": 48},
  "render": {"shadows": true},
  "materials": {"m": {"kd": [0.8, 0.5, 0.25]}},
  "objects": [{"shape": "quad", "corner": [-3, 0, 3], "u": [6, 0, 0], "v": [0, 0, -6], "material": "m",
               "shading": "flat"}],
  "lights": [LIGHT]
})";

std::string with_light(const std::string& light) {
  std::string s = quad_scene;
  s.replace(s.find("LIGHT"), 5, light);
  return s;
}

}  // namespace

TEST(DeviceClosedForm, QuadUnderPointLightInverseSquare) {
  const glm::dvec3 lp(0.4, 1.3, -0.2), I(2.0, 1.5, 1.0), kd(0.8, 0.5, 0.25);
  PreparedScene s = from_json(with_light(R"({"type": "point", "position": [0.4, 1.3, -0.2],
                                              "intensity": [2, 1.5, 1]})"));
  const Image img = test::render_device(s);
  double worst = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const glm::dvec3 P = plane_hit(s.scene.camera, x, y);
      if (std::fabs(P.x) > 2.9 || std::fabs(P.z) > 2.9) continue;  // off the quad or at its border
      const glm::dvec3 d = lp - P;
      const double r2 = glm::dot(d, d), cos_t = d.y / std::sqrt(r2);
      for (int c = 0; c < 3; ++c) {
        const double expect = kd[c] * I[c] * cos_t / r2;
        // float32 shading: a few ulps of each factor; 1e-5 relative is ~100 ulps of headroom.
        worst = std::max(worst, std::fabs(img.pixel(x, y)[c] - expect) / expect);
        EXPECT_NEAR(img.pixel(x, y)[c], expect, 1e-5 * expect) << x << "," << y;
      }
    }
  std::printf("worst relative error %.3g\n", worst);
}

TEST(DeviceClosedForm, QuadUnderPointLightNoFalloff) {
  const glm::dvec3 lp(-0.5, 0.8, 0.3), I(0.7, 0.7, 0.7), kd(0.8, 0.5, 0.25);
  PreparedScene s = from_json(with_light(R"({"type": "point", "position": [-0.5, 0.8, 0.3],
                                              "intensity": [0.7, 0.7, 0.7], "falloff": "none"})"));
  const Image img = test::render_device(s);
  for (int y = 0; y < img.height; y += 3)
    for (int x = 0; x < img.width; x += 3) {
      const glm::dvec3 P = plane_hit(s.scene.camera, x, y);
      if (std::fabs(P.x) > 2.9 || std::fabs(P.z) > 2.9) continue;
      const glm::dvec3 l = glm::normalize(lp - P);
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(img.pixel(x, y)[c], kd[c] * I[c] * l.y, 1e-5 * kd[c] * I[c]);
    }
}

TEST(DeviceClosedForm, SpotLightIsZeroOutsideItsCone) {
  const glm::dvec3 lp(0, 1.5, 0), dir = glm::normalize(glm::dvec3(0.3, -1, 0.1));
  const double cutoff = 20;
  PreparedScene s = from_json(with_light(R"({"type": "spot", "position": [0, 1.5, 0], "direction": [0.3, -1, 0.1],
                                              "intensity": [3, 3, 3], "cutoff": 20})"));
  const Image img = test::render_device(s);
  int inside = 0, outside = 0;
  for (int y = 0; y < img.height; ++y)
    for (int x = 0; x < img.width; ++x) {
      const glm::dvec3 P = plane_hit(s.scene.camera, x, y);
      if (std::fabs(P.x) > 2.9 || std::fabs(P.z) > 2.9) continue;
      const double c = glm::dot(dir, glm::normalize(P - lp));
      const double margin = 1e-4;  // pixels within float rounding of the cone's edge can go either way
      if (c < std::cos(glm::radians(cutoff)) - margin) {
        ++outside;
        EXPECT_EQ(img.pixel(x, y)[0], 0.0f) << x << "," << y;
      } else if (c > std::cos(glm::radians(cutoff)) + margin) {
        ++inside;
        EXPECT_GT(img.pixel(x, y)[0], 0.0f) << x << "," << y;
      }
    }
  EXPECT_GT(inside, 50);
  EXPECT_GT(outside, 50);
}

namespace {
// Count of pixels that differ between a render with shadows and one without: on a convex object (flat shading,
// so N = Ng) nothing can be shadowed, so every differing pixel is self-shadowing acne. Everything (camera, object,
// lights) is moved by `offset` along x, to test the shadow-ray offset far from the origin.
int speckles(const std::string& object, double offset) {
  auto num = [](double v) { return std::to_string(v); };
  const std::string ox = num(offset);
  auto scene = [&](bool shadows) {
    return R"({"format": "phongcl-scene/1",
      "camera": {"eye": [)" + num(offset) + R"(, 3, 4], "target": [)" + ox + R"(, 0, 0], "up": [0, 1, 0],
                 "fov_y": 45, "width": 96, "height": 72},
      "render": {"shadows": )" + (shadows ? "true" : "false") + R"(},
      "materials": {"m": {"kd": [0.7, 0.7, 0.7], "ks": [0.3, 0.3, 0.3], "shininess": 8}},
      "objects": [)" + object + R"(, "transform": {"translate": [)" + ox + R"(, 0, 0]}}],
      "lights": [
        {"type": "directional", "direction": [-0.99939, -0.0349, 0], "intensity": [1, 1, 1]},
        {"type": "directional", "direction": [0.5, -0.0349, -0.866], "intensity": [1, 1, 1]},
        {"type": "point", "position": [)" + num(offset - 40) + R"(, 1.4, 10], "intensity": [1500, 1500, 1500]},
        {"type": "area", "shape": "rect", "corner": [)" + num(offset + 30) + R"(, 0.8, -5], "u": [0, 0, 10],
         "v": [0, 0.5, 0], "radiance": [40, 40, 40], "samples": 16, "sampling": "grid"}]})";
  };
  PreparedScene a = from_json(scene(true)), b = from_json(scene(false));
  const Image ia = test::render_device(a), ib = test::render_device(b);
  int n = 0, lit = 0;
  for (std::size_t i = 0; i < ia.rgb.size(); i += 3) {
    n += std::memcmp(&ia.rgb[i], &ib.rgb[i], 12) != 0;
    lit += ib.rgb[i] > 0.0f;
  }
  EXPECT_GT(lit, 1000) << "the test scene must light many pixels";
  return n;
}
// Lights 2 degrees above the plane's horizon (sin 2 deg = 0.0349), from several azimuths; an area light too.
const char* plane = R"({"shape": "quad", "corner": [-3, 0, 3], "u": [6, 0, 0], "v": [0, 0, -6], "material": "m",
                        "shading": "flat")";
const char* sphere = R"({"shape": "sphere", "center": [0, 0.5, 0], "radius": 1.2, "subdivisions": 5,
                         "material": "m", "shading": "flat")";
}  // namespace

TEST(DeviceRobustness, NoSelfShadowingOnAPlane) { EXPECT_EQ(speckles(plane, 0.0), 0); }
TEST(DeviceRobustness, NoSelfShadowingOnAPlaneFarFromOrigin) { EXPECT_EQ(speckles(plane, 1000.0), 0); }
TEST(DeviceRobustness, NoSelfShadowingOnASphere) { EXPECT_EQ(speckles(sphere, 0.0), 0); }
TEST(DeviceRobustness, NoSelfShadowingOnASphereFarFromOrigin) { EXPECT_EQ(speckles(sphere, 1000.0), 0); }

TEST(DeviceDeterminism, SameBitsAcrossRunsAndLocalSizes) {
  // A scene with every shading mode, gouraud vertex stage and shadows.
  PreparedScene s = test::load_scene(test::data_dir() / "scenes" / "shading_modes.json", 96, 48);
  const Image a = test::render_device(s);
  const Image b = test::render_device(s);
  LaunchOptions big;
  big.local_x = big.local_y = 16;
  const Image c = test::render_device(s, big);
  LaunchOptions odd;
  odd.local_x = 4;
  odd.local_y = 2;
  odd.band_rows = 5;
  const Image d = test::render_device(s, odd);
  ASSERT_EQ(a.rgb.size(), b.rgb.size());
  EXPECT_EQ(std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * 4), 0) << "two runs differ";
  EXPECT_EQ(std::memcmp(a.rgb.data(), c.rgb.data(), a.rgb.size() * 4), 0) << "8x8 and 16x16 differ";
  EXPECT_EQ(std::memcmp(a.rgb.data(), d.rgb.data(), a.rgb.size() * 4), 0) << "8x8 and 4x2 differ";
}

}  // namespace phongcl

namespace phongcl {

// The irradiance under a rect, a disk and a triangle light, through the whole pipeline (scene reader, light
// expansion, kernels), against Lambert's closed form (host/reference/analytic_irradiance.h): a white diffuse floor
// has pixel value L * E. With k x k grid samples the error must fall as k grows.
TEST(DeviceClosedForm, AreaLightIrradianceConvergesToClosedForm) {
  const char* lights[3] = {
      R"({"type": "area", "shape": "rect", "corner": [-0.4, 1.5, -0.3], "u": [0.9, 0, 0], "v": [0, 0, 0.7],
          "radiance": [3, 2, 1], "samples": N, "sampling": "grid"})",
      R"({"type": "area", "shape": "triangle", "p0": [-0.5, 1.5, 0.4], "p1": [0.6, 1.5, -0.4], "p2": [0.3, 1.5, 0.6],
          "radiance": [3, 2, 1], "samples": N, "sampling": "grid"})",
      R"({"type": "area", "shape": "disk", "center": [0.1, 1.5, 0.2], "normal": [0, -1, 0], "radius": 0.5,
          "radiance": [3, 2, 1], "samples": N, "sampling": "grid"})"};
  // Final (k = 32) relative errors the midpoint rule reaches here, with 2x headroom for float32: the rect's
  // integrand is smooth (error ~1/k^2), the triangle's and disk's maps have kinks.
  const double final_tolerance[3] = {2e-4, 2e-3, 5e-4};
  const glm::dvec3 L(3, 2, 1), up(0, 1, 0);
  for (int shape = 0; shape < 3; ++shape) {
    double first = 0, last = 0;
    for (int k : {1, 2, 4, 8, 16, 32}) {
      std::string light = lights[shape];
      light.replace(light.find("N"), 1, std::to_string(k * k));
      const std::string json = R"({"format": "phongcl-scene/1",
        "camera": {"eye": [0, 4, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 9, "height": 9},
        "materials": {"white": {"kd": [1, 1, 1]}},
        "objects": [{"shape": "quad", "corner": [-4, 0, -4], "u": [0, 0, 8], "v": [8, 0, 0], "material": "white",
                     "shading": "flat"}],
        "lights": [)" + light + "]}";
      PreparedScene s = from_json(json);
      ASSERT_EQ(s.lights.samples.size(), static_cast<std::size_t>(k * k));
      const Image img = test::render_device(s);
      double err = 0;
      for (int y = 0; y < 9; ++y)
        for (int x = 0; x < 9; ++x) {
          const glm::dvec3 q = plane_hit(s.scene.camera, x, y);
          const double e =
              shape == 0   ? ref::rect_irradiance({-0.4, 1.5, -0.3}, {0.9, 0, 0}, {0, 0, 0.7}, q, up)
              : shape == 1 ? ref::triangle_irradiance({-0.5, 1.5, 0.4}, {0.6, 1.5, -0.4}, {0.3, 1.5, 0.6}, q, up)
                           : ref::disk_irradiance({0.1, 1.5, 0.2}, {0, -1, 0}, 0.5, q, up);
          for (int c = 0; c < 3; ++c) err = std::max(err, std::fabs(img.pixel(x, y)[c] - L[c] * e) / (L[c] * e));
        }
      if (k == 1) first = err;
      last = err;
      std::printf("shape %d, k = %2d: max relative error %.3g\n", shape, k, err);
    }
    EXPECT_LT(last, first / 20) << "shape " << shape;
    EXPECT_LT(last, final_tolerance[shape]) << "shape " << shape;
  }
}

}  // namespace phongcl

namespace phongcl {

// The packet light loop (16 samples per float16 packet, the production variant) and the scalar loop (one sample at
// a time, the other kernel variant `phongcl bench` times) agree: they differ only in summation order and in the
// triangle test used for shadow rays (edge functions vs the watertight shear test), so only rays through an
// occluder's exact edge may decide differently.
TEST(DeviceVariants, PacketAndScalarLightLoopsAgree) {
  for (const char* name : {"area_lights.json", "mesh_and_volume_lights.json", "spot_stage.json"}) {
    PreparedScene s = test::load_scene(test::data_dir() / "scenes" / name, 96, 72);
    const Image packets = test::render_device(s);
    s.packed.features.packets = false;
    const Image scalar = test::render_device(s);
    const ToleranceResult r = count_within(packets, scalar, 1e-5, 1e-5);
    std::printf("%s: %.4f%% of pixels within 1e-5 + 1e-5|ref|\n", name, 100.0 * r.fraction_within());
    EXPECT_GE(r.fraction_within(), 0.999) << name;
  }
}

}  // namespace phongcl

namespace phongcl {

// Degenerate input end to end: CGAL's degtri_sliding.off (needle and zero-area triangles, where naive angle and
// uniform weights give NaN) shaded phong and gouraud, plus a fan of needles far from the origin: no pixel is NaN
// or infinite, and the kernels still agree with the double reference.
TEST(DeviceRobustness, DegenerateTrianglesRenderFinite) {
  for (const char* shading : {"phong", "gouraud", "flat"}) {
    const std::string mesh = (test::data_dir() / "cgal" / "degtri_sliding.off").string();
    const std::string json = std::string(R"({"format": "phongcl-scene/1",
      "camera": {"eye": [3.5, 0, 6], "target": [3.5, 0, 0], "up": [0, 1, 0], "fov_y": 60, "width": 64, "height": 48},
      "materials": {"m": {"kd": [0.7, 0.6, 0.5], "ks": [0.3, 0.3, 0.3], "shininess": 20}},
      "objects": [{"mesh": ")") + mesh + R"(", "material": "m", "shading": ")" + shading + R"(",
                   "normals": "angle"},
                  {"mesh": ")" + mesh + R"(", "material": "m", "shading": ")" + shading + R"(", "normals": "uniform",
                   "transform": {"scale": 0.5, "translate": [0.5, -1, 1]}}],
      "lights": [{"type": "point", "position": [3, 2, 4], "intensity": [20, 20, 20]},
                 {"type": "area", "shape": "disk", "center": [4, -1, 3], "normal": [0, 0, -1], "radius": 1,
                  "radiance": [2, 2, 2], "samples": 32, "sampling": "sobol", "two_sided": true}]})";
    PreparedScene s = from_json(json);
    RenderStats st;
    const Image img = test::render_device(s, {}, &st);
    EXPECT_EQ(st.nonfinite_pixels, 0u) << shading;
    for (float v : img.rgb) ASSERT_TRUE(std::isfinite(v)) << shading;
    const Image ref = render_reference(s.scene, s.geometry, s.lights);
    const ToleranceResult r = count_within(img, ref, 1e-4, 1e-4);
    // Edge-on needles: a float and a double ray may pick different slivers; allow 1 % of pixels.
    EXPECT_GE(r.fraction_within(), 0.99) << shading;
    int lit = 0;
    for (std::size_t i = 0; i < img.rgb.size(); i += 3) lit += img.rgb[i] > 0.0f;
    EXPECT_GT(lit, 100) << "the strip must be visible: " << shading;
  }
}

}  // namespace phongcl
