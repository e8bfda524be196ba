// Anisotropic highlights in the kernels (docs/FORMAT.md "Anisotropic highlights"): equal exponents give Blinn's
// image bit for bit (both specular models, every shading mode, packet and scalar light loops), the kernels agree
// with the double reference on scenes built for it, and only scenes that use the feature get its code and buffer.
#include <gtest/gtest.h>

#include <cstring>

#include "device_support.h"
#include "image/image_compare.h"
#include "reference/reference_renderer.h"
#include "scene/scene_reader.h"

namespace phongcl {
namespace {

PreparedScene from_json(const std::string& json) {
  return prepare_scene(parse_scene(json, test::data_dir() / "scenes", "test scene"));
}

// Every shading mode (flat, gouraud with its vertex stage, phong), a back face seen from behind (a quad whose
// normal points away from the eye), a floor with a highlight too, and more than 16 light samples of four kinds so
// that the packet loop runs several chunks, shadows on. MODEL: the specular model; METAL: the metal's exponent keys.
const char* limit_scene = R"({
  "format": "phongcl-scene/1",
  "camera": {"eye": [0.4, 1.2, 4.2], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 96, "height": 64},
  "render": {"ambient": [0.02, 0.02, 0.02], "background": [0.1, 0.1, 0.12], "specular_model": "MODEL"},
  "materials": {
    "metal": {"ka": [0.5, 0.5, 0.5], "kd": [0.3, 0.25, 0.2], "ks": [0.8, 0.7, 0.6], METAL}
  },
  "objects": [
    {"shape": "sphere", "center": [-1.3, 0, 0], "radius": 0.55, "subdivisions": 2, "material": "metal",
     "shading": "flat"},
    {"shape": "sphere", "center": [0, 0, 0], "radius": 0.55, "subdivisions": 2, "material": "metal",
     "shading": "gouraud", "normals": "area"},
    {"shape": "sphere", "center": [1.3, 0, 0], "radius": 0.55, "subdivisions": 3, "material": "metal",
     "shading": "phong", "transform": {"scale": [1, 0.8, 1.2], "rotate": [20, 0, 30]}},
    {"shape": "quad", "corner": [-0.8, 0.7, -1.5], "u": [1.6, 0, 0], "v": [0, 0.9, 0.4], "material": "metal",
     "shading": "phong"},
    {"shape": "quad", "corner": [-4, -0.55, -4], "u": [0, 0, 8], "v": [8, 0, 0], "material": "metal",
     "shading": "flat"}
  ],
  "lights": [
    {"type": "point", "position": [2, 3, 3], "intensity": [1.2, 1.2, 1.2], "falloff": "none"},
    {"type": "directional", "direction": [0.3, -1, -0.4], "intensity": [0.3, 0.3, 0.3]},
    {"type": "spot", "position": [-2, 2.5, 2], "direction": [2, -2.5, -2], "intensity": [4, 4, 4], "cutoff": 25,
     "soft_edge": 5},
    {"type": "area", "shape": "rect", "corner": [-0.5, 2.5, 0.5], "u": [1, 0, 0], "v": [0, 0, 0.8],
     "radiance": [3, 3, 3], "samples": 25, "sampling": "grid"}
  ]
})";

// s with its one occurrence of `from` replaced by `to`.
std::string replaced(const std::string& s, const std::string& from, const std::string& to) {
  const std::size_t at = s.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at == std::string::npos) return s;
  return s.substr(0, at) + to + s.substr(at + from.size());
}

std::string limit_json(const std::string& model, const std::string& metal) {
  return replaced(replaced(limit_scene, "MODEL", model), "METAL", metal);
}

// The largest difference in float ulps between two images (0: the same bits).
std::int64_t max_ulps(const Image& a, const Image& b) {
  std::int64_t worst = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) {
    std::int32_t x, y;
    std::memcpy(&x, &a.rgb[i], 4);
    std::memcpy(&y, &b.rgb[i], 4);
    worst = std::max<std::int64_t>(worst, std::llabs(std::int64_t{x} - std::int64_t{y}));
  }
  return worst;
}

}  // namespace

// docs/FORMAT.md: shininess_u = shininess_v = s gives e = s exactly, hence exactly Blinn's spec with shininess s,
// whatever the specular model. The kernels compute Blinn's N.H for both with one function
// (lighting.cl blinn_cosine) and the exponent su + (sv - su) r, which is su
// exactly: the images are the same bits.
TEST(DeviceAnisotropy, EqualExponentsRenderBlinnBitForBit) {
  const char* s = "37.5";
  const std::string plain_metal = std::string(R"("shininess": )") + s;
  const std::string aniso_metal =
      std::string(R"("anisotropy": {"axis": [0.3, 1, 0.2], "shininess_u": )") + s + R"(, "shininess_v": )" + s + "}";
  for (bool packets : {true, false}) {
    PreparedScene blinn = from_json(limit_json("blinn", plain_metal));
    ASSERT_FALSE(blinn.packed.features.anisotropy);
    blinn.packed.features.packets = packets;
    const Image want = test::render_device(blinn);
    for (const char* model : {"blinn", "phong"}) {
      PreparedScene aniso = from_json(limit_json(model, aniso_metal));
      ASSERT_TRUE(aniso.packed.features.anisotropy);
      aniso.packed.features.packets = packets;
      const Image got = test::render_device(aniso);
      ASSERT_EQ(got.rgb.size(), want.rgb.size());
      const std::int64_t ulps = max_ulps(got, want);
      std::printf("%s loop, specular_model %s: anisotropic 37.5/37.5 vs Blinn 37.5: max %lld ulps\n",
                  packets ? "packet" : "scalar", model, static_cast<long long>(ulps));
      EXPECT_EQ(ulps, 0) << (packets ? "packets" : "scalar") << ", specular_model " << model;
    }
  }
}

// Kernels against the double reference where the anisotropic exponent matters: unequal exponents both ways, an axis
// through a rotation and a non-uniform scale, an axis along the normal at the poles of the spheres, gouraud with the
// negated vertex normal on the back of the panel, both specular models, both light loops.
TEST(DeviceAnisotropy, KernelsMatchDoubleReference) {
  const std::string metals[] = {R"("anisotropy": {"axis": [0, 1, 0], "shininess_u": 6, "shininess_v": 240})",
                                R"("anisotropy": {"axis": [1, 0.2, 0.5], "shininess_u": 300, "shininess_v": 9})"};
  for (int mi = 0; mi < 2; ++mi)
    for (const char* model : {"phong", "blinn"})
      for (bool packets : {true, false}) {
        const std::string& metal = metals[mi];
        // The panel gouraud-shaded as well, so that a gouraud back face is seen.
        const std::string json = replaced(limit_json(model, metal), R"("v": [0, 0.9, 0.4], "material": "metal",
     "shading": "phong")",
                                          R"("v": [0, 0.9, 0.4], "material": "metal", "shading": "gouraud")");
        PreparedScene s = from_json(json);
        s.packed.features.packets = packets;
        RenderStats st;
        const Image out = test::render_device(s, {}, &st);
        const Image ref = render_reference(s.scene, s.geometry, s.lights);
        EXPECT_EQ(st.nonfinite_pixels, 0u);
        const ToleranceResult r = count_within(out, ref, 1e-4, 1e-4);
        const ImageError e = compare_images(out, ref);
        std::printf("metal %d, %s, %s: %.4f%% within, RMSE %.3g, max %.3g\n", mi, model, packets ? "packets" : "scalar",
                    100.0 * r.fraction_within(), e.rmse, e.max_abs);
        EXPECT_GE(r.fraction_within(), 0.999) << metal << " " << model << (packets ? " packets" : " scalar");
        if (r.fraction_within() < 0.999) test::save_failure_images("anisotropy", out, ref);
      }
}

// Specialisation: the anisotropy code and its per-object buffer only for scenes whose anisotropic materials have a
// highlight to show (ks != 0); the axis is M3 axis normalised, in world space.
TEST(DeviceAnisotropy, OnlyScenesThatUseItGetTheFeature) {
  const PreparedScene plain = from_json(limit_json("phong", R"("shininess": 8)"));
  EXPECT_FALSE(plain.packed.features.anisotropy);
  EXPECT_TRUE(plain.packed.anisotropy.empty());
  bool define_off = false;
  for (const auto& d : plain.packed.features.defines()) define_off |= d == "PHONGCL_ANISOTROPY=0";
  EXPECT_TRUE(define_off);

  const PreparedScene aniso =
      from_json(limit_json("phong", R"("anisotropy": {"axis": [0, 2, 0], "shininess_u": 4, "shininess_v": 64})"));
  EXPECT_TRUE(aniso.packed.features.anisotropy);
  ASSERT_EQ(aniso.packed.anisotropy.size(), aniso.packed.objects.size());
  // Object 2: scale (1, 0.8, 1.2) then Rx(20), Rz(30): M3 (0, 2, 0) = 1.6 Rz(30) Rx(20) (0, 1, 0).
  const double a = glm::radians(20.0), c = glm::radians(30.0);
  const glm::dvec3 rx(0, std::cos(a), std::sin(a));
  const glm::dvec3 want(std::cos(c) * rx.x - std::sin(c) * rx.y, std::sin(c) * rx.x + std::cos(c) * rx.y, rx.z);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(aniso.packed.anisotropy[2].axis[k], want[k], 1e-7) << k;
  EXPECT_FLOAT_EQ(aniso.packed.anisotropy[0].axis[1], 1.0f);
  EXPECT_FLOAT_EQ(aniso.packed.anisotropy[0].shininess_v, 64.0f);
  EXPECT_FLOAT_EQ(aniso.packed.objects[0].shininess, 4.0f);
  EXPECT_EQ(aniso.packed.objects[0].anisotropic, 1u);

  // No specular colour: nothing to show, no code.
  const std::string matte =
      replaced(limit_json("phong", R"("anisotropy": {"axis": [0, 2, 0], "shininess_u": 4, "shininess_v": 64})"),
               R"("ks": [0.8, 0.7, 0.6])", R"("ks": [0, 0, 0])");
  const PreparedScene m = from_json(matte);
  EXPECT_FALSE(m.packed.features.anisotropy);
  EXPECT_TRUE(m.packed.anisotropy.empty());
}

}  // namespace phongcl
