// render.supersampling in the kernels (docs/FORMAT.md "Camera"): sub-sample (i, j) of pixel (x, y) is the ray of
// pixel (k x + i, k y + j) of the image k times as large, so a supersampled render is that large image box-filtered
// (sum in the order j k + i, divided by k^2) bit for bit; the bits do not depend on the run, the local size or the
// band height; the gouraud vertex stage runs once; and scenes without it get no supersampling code.
#include <gtest/gtest.h>

#include <cstring>

#include "device_support.h"
#include "image/image_compare.h"
#include "reference/reference_renderer.h"
#include "scene/scene_reader.h"

namespace phongcl {
namespace {

// shading_modes.json (flat, gouraud and phong spheres, shadows, Blinn) at w x h with supersampling k.
PreparedScene shading_modes(int w, int h, int k) {
  Scene scene = read_scene(test::data_dir() / "scenes" / "shading_modes.json");
  scene.camera.width = w;
  scene.camera.height = h;
  scene.render.supersampling = k;
  return prepare_scene(scene);
}

// The k x k box filter of a (k w) x (k h) image, summed in float in the kernels' order (j outer, i inner), divided
// by k^2 once.
Image box_filter(const Image& big, int k) {
  Image out(big.width / k, big.height / k);
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < 3; ++c) {
        float sum = 0.0f;
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i) sum += big.pixel(k * x + i, k * y + j)[c];
        out.pixel(x, y)[c] = sum / static_cast<float>(k * k);
      }
  return out;
}

}  // namespace

TEST(DeviceSupersampling, IsTheBoxFilteredLargerImageBitForBit) {
  const int w = 40, h = 20;
  // k = 2 and 4: the larger camera's t_x = t_y (k w) / (k h) is then the same double as t_y w / h (a power of two
  // scales exactly), so the two renders trace the same rays; k = 3 has no such guarantee and is compared with the
  // double reference instead (below).
  for (int k : {2, 4}) {
    PreparedScene ss = shading_modes(w, h, k);
    ASSERT_TRUE(ss.packed.features.supersampling);
    RenderStats st;
    const Image got = test::render_device(ss, {}, &st);
    EXPECT_EQ(st.primary_rays, static_cast<std::uint64_t>(w * h * k * k));
    PreparedScene big = shading_modes(k * w, k * h, 1);
    ASSERT_FALSE(big.packed.features.supersampling);
    RenderStats big_st;
    const Image want = box_filter(test::render_device(big, {}, &big_st), k);
    // The same rays, so the same shadow rays: the gouraud vertex stage (run once, shared by every sub-sample)
    // included.
    EXPECT_EQ(st.shadow_rays, big_st.shadow_rays) << k;
    ASSERT_EQ(got.rgb.size(), want.rgb.size());
    EXPECT_EQ(std::memcmp(got.rgb.data(), want.rgb.data(), got.rgb.size() * 4), 0) << "k = " << k;
  }
}

TEST(DeviceSupersampling, SameBitsAcrossRunsLocalSizesAndBands) {
  PreparedScene s = shading_modes(48, 24, 3);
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
  EXPECT_EQ(std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * 4), 0) << "two runs differ";
  EXPECT_EQ(std::memcmp(a.rgb.data(), c.rgb.data(), a.rgb.size() * 4), 0) << "8x8 and 16x16 differ";
  EXPECT_EQ(std::memcmp(a.rgb.data(), d.rgb.data(), a.rgb.size() * 4), 0) << "8x8 and 4x2, 5-row bands differ";
}

TEST(DeviceSupersampling, KernelsMatchDoubleReference) {
  for (int k : {2, 3}) {
    PreparedScene s = shading_modes(64, 32, k);
    for (bool packets : {true, false}) {
      s.packed.features.packets = packets;
      const Image out = test::render_device(s);
      const Image ref = render_reference(s.scene, s.geometry, s.lights);
      const ToleranceResult r = count_within(out, ref, 1e-4, 1e-4);
      std::printf("k = %d, %s: %.4f%% within 1e-4 + 1e-4|ref|\n", k, packets ? "packets" : "scalar",
                  100.0 * r.fraction_within());
      EXPECT_GE(r.fraction_within(), 0.999) << "k = " << k;
    }
  }
}

TEST(DeviceSupersampling, OnlyScenesThatUseItGetTheFeature) {
  const PreparedScene one = shading_modes(16, 8, 1);
  EXPECT_FALSE(one.packed.features.supersampling);
  EXPECT_EQ(one.packed.camera.samples, 1u);
  bool define_off = false;
  for (const auto& d : one.packed.features.defines()) define_off |= d == "PHONGCL_SUPERSAMPLING=0";
  EXPECT_TRUE(define_off);
  const PreparedScene three = shading_modes(16, 8, 3);
  EXPECT_TRUE(three.packed.features.supersampling);
  EXPECT_EQ(three.packed.camera.samples, 3u);
  EXPECT_EQ(three.packed.camera.sub, 0u);
}

}  // namespace phongcl
