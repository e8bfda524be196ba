// Adaptive light sampling (render --adaptive TOL; docs/SAMPLING.md "Adaptive sampling"): with tolerance 0 no light
// ever stops, so the image is the full-count image up to the order of the float sums and traces the same rays; a
// large tolerance stops every light at its first test, traces fewer rays and stays finite and close; the bits do
// not depend on the run or the local size; the scalar variant compiles and agrees; scenes without the option get
// none of it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>

#include "device_support.h"
#include "image/image_compare.h"
#include "render/adaptive_lights.h"

namespace phongcl {
namespace {

// A scene of data/scenes at w x h with `samples` samples per area and volume light (their own patterns).
PreparedScene scene_with(const char* name, int w, int h, std::uint32_t samples) {
  SceneOverrides ov;
  ov.width = w;
  ov.height = h;
  ov.samples = samples;
  return prepare_scene(test::data_dir() / "scenes" / name, ov);
}

PreparedScene adaptive(PreparedScene p, double tolerance) {
  make_adaptive(p.packed, p.lights, AdaptiveOptions{tolerance});
  return p;
}

double mean_value(const Image& im) {
  double s = 0;
  for (float v : im.rgb) s += v;
  return s / static_cast<double>(im.rgb.size());
}

bool all_finite(const Image& im) {
  for (float v : im.rgb)
    if (!std::isfinite(v)) return false;
  return true;
}

}  // namespace

// Tolerance 0: every light visits every chunk (the test is err < 0, never true) and M / m = 1, so each pixel sums
// exactly the full-count image's terms in another order. Each lane adds at most 64 terms in sequence and the lanes
// are added as a tree of 4 levels, all terms >= 0, so the relative rounding error of either sum is below
// (64 + 4) * 2^-24 = 4.1e-6; 1e-5 relative (plus 1e-7 absolute for pixels near 0) is twice the worst case.
TEST(DeviceAdaptive, ToleranceZeroIsTheFullCountImage) {
  for (const char* name : {"area_lights.json", "mesh_and_volume_lights.json", "default.json"}) {
    const std::uint32_t samples = 1024;
    PreparedScene full = scene_with(name, 48, 36, samples);
    ASSERT_FALSE(full.packed.features.adaptive);
    RenderStats full_st, st;
    const Image want = test::render_device(full, {}, &full_st);
    PreparedScene a = adaptive(scene_with(name, 48, 36, samples), 0.0);
    ASSERT_TRUE(a.packed.features.adaptive);
    const Image got = test::render_device(a, {}, &st);
    EXPECT_EQ(st.shadow_rays, full_st.shadow_rays) << name;
    EXPECT_EQ(st.nonfinite_pixels, 0u) << name;
    ASSERT_GT(st.adaptive.lit_pixels, 0u) << name;
    EXPECT_EQ(st.adaptive.samples_visited, st.adaptive.lit_pixels * st.adaptive.full_samples_per_pixel) << name;
    const ToleranceResult r = count_within(got, want, 1e-7, 1e-5);
    EXPECT_EQ(r.fraction_within(), 1.0) << name;
    if (r.fraction_within() != 1.0) test::save_failure_images(std::string("adaptive_tol0_") + name, got, want);
  }
}

// A tolerance far above any error stops every light of 64 chunks (1024 samples) at its first test (16 chunks) or,
// where the light is partly hidden, its second (32): at most half the samples and rays, every pixel finite, and
// the image's mean close to the full one's: within 2 %, five times the 0.13 % (area_lights) and 0.38 % (default)
// measured at 48x36.
TEST(DeviceAdaptive, LargeToleranceTracesFewerRaysAndStaysFinite) {
  for (const char* name : {"area_lights.json", "default.json"}) {
    PreparedScene full = scene_with(name, 48, 36, 1024);
    RenderStats full_st, st;
    const Image want = test::render_device(full, {}, &full_st);
    const Image got = test::render_device(adaptive(scene_with(name, 48, 36, 1024), 1e30), {}, &st);
    EXPECT_LE(st.shadow_rays, full_st.shadow_rays / 2) << name;
    EXPECT_GT(st.shadow_rays, 0u) << name;
    EXPECT_EQ(st.nonfinite_pixels, 0u) << name;
    EXPECT_TRUE(all_finite(got)) << name;
    EXPECT_LE(st.adaptive.samples_visited * 2, st.adaptive.lit_pixels * st.adaptive.full_samples_per_pixel) << name;
    EXPECT_GE(st.adaptive.samples_visited, st.adaptive.lit_pixels * 16 * 16) << name;
    std::printf("%s: mean %.6g against %.6g, rays %.3f of the full count\n", name, mean_value(got), mean_value(want),
                static_cast<double>(st.shadow_rays) / static_cast<double>(full_st.shadow_rays));
    EXPECT_NEAR(mean_value(got), mean_value(want), 0.02 * mean_value(want)) << name;
  }
}

// A tolerance between the two: some lights stop, some refine; the same bits for every run and local size.
TEST(DeviceAdaptive, SameBitsAcrossRunsAndLocalSizes) {
  const PreparedScene s = adaptive(scene_with("default.json", 40, 30, 1024), 1e-2);
  RenderStats st;
  const Image a = test::render_device(s, {}, &st);
  const Image b = test::render_device(s);
  LaunchOptions other;
  other.local_x = 16;
  other.local_y = 4;
  other.band_rows = 5;
  const Image c = test::render_device(s, other);
  EXPECT_EQ(std::memcmp(a.rgb.data(), b.rgb.data(), a.rgb.size() * 4), 0) << "two runs differ";
  EXPECT_EQ(std::memcmp(a.rgb.data(), c.rgb.data(), a.rgb.size() * 4), 0) << "8x8 and 16x4, 5-row bands differ";
  // Between the extremes: fewer samples than the full count, more than every light stopping at its first test.
  EXPECT_LT(st.adaptive.samples_visited, st.adaptive.lit_pixels * st.adaptive.full_samples_per_pixel);
  EXPECT_GT(st.adaptive.samples_visited, st.adaptive.lit_pixels * 16 * 16);
}

// The scalar variant (one lane) runs the same adaptive loop: at tolerance 0 it is the full-count image too (its
// shadow rays use the same triangle test, so only summation order differs: the bound above).
TEST(DeviceAdaptive, ScalarVariantAgrees) {
  PreparedScene full = scene_with("area_lights.json", 32, 24, 256);
  const Image want = test::render_device(full);
  PreparedScene s = adaptive(scene_with("area_lights.json", 32, 24, 256), 0.0);
  s.packed.features.packets = false;
  const Image got = test::render_device(s);
  EXPECT_EQ(count_within(got, want, 1e-7, 1e-5).fraction_within(), 1.0);
}

// Without the option: no PHONGCL_ADAPTIVE code, no ranges, and the light buffer pack_scene makes.
TEST(DeviceAdaptive, OnlyTheOptionTurnsItOn) {
  const PreparedScene plain = scene_with("area_lights.json", 16, 12, 64);
  EXPECT_FALSE(plain.packed.features.adaptive);
  EXPECT_TRUE(plain.packed.light_ranges.empty());
  bool define_off = false;
  for (const auto& d : plain.packed.features.defines()) define_off |= d == "PHONGCL_ADAPTIVE=0";
  EXPECT_TRUE(define_off);
  const PreparedScene a = adaptive(scene_with("area_lights.json", 16, 12, 64), 1e-3);
  // Three area lights of 64 samples: each its own range of 4 chunks holding all its samples.
  ASSERT_EQ(a.packed.light_ranges.size(), 3u);
  for (const PclLightRange& r : a.packed.light_ranges) {
    EXPECT_EQ(r.samples, 64u);
    EXPECT_EQ(r.chunks, 4u);
    EXPECT_EQ(r.exact, 0u);
  }
}

}  // namespace phongcl
