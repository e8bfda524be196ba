// Adaptive shadow rays (render --adaptive TOL; docs/SAMPLING.md "Adaptive sampling"): under a light that nothing
// hides only the probes are traced and the image is the full-count image up to the order of the float sums; on the
// default scene the image is within a few per cent of the full-count image's error for a third of its rays; the
// bits do not depend on the run or the local size; the scalar variant makes the same decisions; lights that are
// not sampled on a grid trace every ray; scenes without the option get none of it.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>

#include "device_support.h"
#include "image/image_compare.h"
#include "render/adaptive_lights.h"

namespace phongcl {
namespace {

// A scene of data/scenes at w x h with `samples` samples per area and volume light (their own patterns).
PreparedScene scene_with(const std::filesystem::path& file, int w, int h, std::uint32_t samples) {
  SceneOverrides ov;
  ov.width = w;
  ov.height = h;
  ov.samples = samples;
  return prepare_scene(file, ov);
}
PreparedScene example(const char* name, int w, int h, std::uint32_t samples) {
  return scene_with(test::data_dir() / "scenes" / name, w, h, samples);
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

double rmse(const Image& a, const Image& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.rgb.size(); ++i) s += (double(a.rgb[i]) - b.rgb[i]) * (double(a.rgb[i]) - b.rgb[i]);
  return std::sqrt(s / static_cast<double>(a.rgb.size()));
}

bool all_finite(const Image& im) {
  for (float v : im.rgb)
    if (!std::isfinite(v)) return false;
  return true;
}

// A floor under a rect light of 1024 stratified samples (32 x 32, so 8 x 8 cells), nothing else: every ray gets
// through.
std::filesystem::path open_floor_scene() {
  const auto file = std::filesystem::temp_directory_path() / "phongcl_adaptive_open_floor.json";
  std::ofstream(file) << R"({"format": "phongcl-scene/1",
    "camera": {"eye": [0, 2, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 50, "width": 40, "height": 30},
    "materials": {"floor": {"ka": [1, 1, 1], "kd": [0.5, 0.5, 0.5]}},
    "objects": [{"shape": "quad", "corner": [-3, 0, 3], "u": [6, 0, 0], "v": [0, 0, -6], "material": "floor"}],
    "lights": [{"type": "area", "shape": "rect", "corner": [-0.5, 2, -0.5], "u": [1, 0, 0], "v": [0, 0, 1],
                "radiance": [4, 4, 4], "samples": 1024, "sampling": "stratified", "seed": 5}]})";
  return file;
}

}  // namespace

// Nothing hides the light: every probe gets through, no cell is next to a change, so each shaded point traces
// exactly the probes (the cells' 64 and the border's) and shades the other samples as lit. The sum is that of the
// full-count image's terms in another order: each lane adds at most 64 terms in sequence and the lanes are added
// as a tree of 4 levels, all terms >= 0, so the relative rounding error of either sum is below
// (64 + 4) * 2^-24 = 4.1e-6; 1e-5 relative (plus 1e-7 absolute) is twice the worst case.
TEST(DeviceAdaptive, UnhiddenLightTracesOnlyTheProbes) {
  const auto file = open_floor_scene();
  PreparedScene full = scene_with(file, 40, 30, 0);
  RenderStats full_st, st;
  const Image want = test::render_device(full, {}, &full_st);
  const PreparedScene a = adaptive(scene_with(file, 40, 30, 0), 0.0);
  ASSERT_EQ(a.packed.light_ranges.size(), 1u);
  const PclLightRange& r = a.packed.light_ranges[0];
  EXPECT_EQ(r.lattice, 8u);
  EXPECT_EQ(r.probes, 64u);
  EXPECT_GT(r.border, 30u);  // every third of the 124 border strata and the corners
  EXPECT_LT(r.border, 48u);
  const Image got = test::render_device(a, {}, &st);
  ASSERT_GT(st.adaptive.lit_pixels, 0u);
  EXPECT_EQ(st.shadow_rays, st.adaptive.lit_pixels * (r.probes + r.border));
  EXPECT_EQ(full_st.shadow_rays, st.adaptive.lit_pixels * 1024u);
  const ToleranceResult c = count_within(got, want, 1e-7, 1e-5);
  EXPECT_EQ(c.fraction_within(), 1.0);
  if (c.fraction_within() != 1.0) test::save_failure_images("adaptive_open_floor", got, want);
}

// The default scene (a bunny's soft shadow and self-shadows): at tolerance 0 the image is the full-count image
// wherever the probes and the followed edges found every visibility change. Measured at 64x48 against 4096
// stratified samples: RMSE 1.001x the full-count image's with 0.155 of its rays, 99.5 % of the pixels the same up
// to rounding (docs/SAMPLING.md has 512x512). Asserted: within 5 % of the full-count image's RMSE, at most half its
// rays, and 90 % of the pixels.
TEST(DeviceAdaptive, ToleranceZeroKeepsTheFullCountError) {
  const Image ref = test::render_device(example("default.json", 64, 48, 4096));
  RenderStats full_st, st;
  const Image full = test::render_device(example("default.json", 64, 48, 1024), {}, &full_st);
  const Image got = test::render_device(adaptive(example("default.json", 64, 48, 1024), 0.0), {}, &st);
  const double e_full = rmse(full, ref), e = rmse(got, ref);
  std::printf("RMSE %.4g against %.4g (%.4f), rays %.3f of the full count, %.4f of pixels as the full image\n", e,
              e_full, e / e_full, double(st.shadow_rays) / double(full_st.shadow_rays),
              count_within(got, full, 1e-7, 1e-5).fraction_within());
  EXPECT_LE(e, 1.05 * e_full);
  EXPECT_LE(st.shadow_rays * 2, full_st.shadow_rays);
  EXPECT_GE(count_within(got, full, 1e-7, 1e-5).fraction_within(), 0.9);
  EXPECT_EQ(st.nonfinite_pixels, 0u);
}

// A tolerance far above any estimate traces only the probes and the cells whose probe was not traced: fewer rays
// than at tolerance 0, every pixel finite, and the image's mean close to the full one's (within 2 %; measured
// 0.17 % at 48x36, with 0.10 of the rays).
TEST(DeviceAdaptive, LargeToleranceTracesFewerRaysAndStaysFinite) {
  RenderStats full_st, zero_st, st;
  const Image want = test::render_device(example("default.json", 48, 36, 1024), {}, &full_st);
  test::render_device(adaptive(example("default.json", 48, 36, 1024), 0.0), {}, &zero_st);
  const Image got = test::render_device(adaptive(example("default.json", 48, 36, 1024), 1e30), {}, &st);
  EXPECT_LT(st.shadow_rays, zero_st.shadow_rays);
  EXPECT_GT(st.shadow_rays, 0u);
  EXPECT_EQ(st.nonfinite_pixels, 0u);
  EXPECT_TRUE(all_finite(got));
  std::printf("mean %.6g against %.6g, rays %.3f of the full count\n", mean_value(got), mean_value(want),
              static_cast<double>(st.shadow_rays) / static_cast<double>(full_st.shadow_rays));
  EXPECT_NEAR(mean_value(got), mean_value(want), 0.02 * mean_value(want));
}

// The same bits for every run and local size (every pixel's decisions are its own; sums in a fixed order).
TEST(DeviceAdaptive, SameBitsAcrossRunsAndLocalSizes) {
  const PreparedScene s = adaptive(example("default.json", 40, 30, 1024), 1e-3);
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
  EXPECT_LT(st.adaptive.samples_visited, st.adaptive.lit_pixels * st.adaptive.full_samples_per_pixel);
  EXPECT_GE(st.adaptive.samples_visited, st.adaptive.lit_pixels * 64u);
}

// The scalar variant (one lane) runs the same passes and decides the same: the same rays, and the same image up to
// the order of the sums (the bound above). area_lights.json at 1024 samples: a grid rect, a stratified disk (both
// adapt) and a Halton triangle (traced in full).
TEST(DeviceAdaptive, ScalarVariantDecidesTheSame) {
  RenderStats packet_st, scalar_st;
  const PreparedScene s = adaptive(example("area_lights.json", 32, 24, 1024), 0.0);
  const Image want = test::render_device(s, {}, &packet_st);
  PreparedScene scalar = s;
  scalar.packed.features.packets = false;
  const Image got = test::render_device(scalar, {}, &scalar_st);
  EXPECT_EQ(scalar_st.shadow_rays, packet_st.shadow_rays);
  EXPECT_EQ(count_within(got, want, 1e-7, 1e-5).fraction_within(), 1.0);
}

// Lights not sampled on a grid (a mesh emitter, volume lights, Halton, Sobol) keep every ray: the full-count image
// up to summation order, whatever the tolerance.
TEST(DeviceAdaptive, LightsNotOnAGridTraceEveryRay) {
  RenderStats full_st, st;
  const Image want = test::render_device(example("mesh_and_volume_lights.json", 40, 30, 0), {}, &full_st);
  const PreparedScene a = adaptive(example("mesh_and_volume_lights.json", 40, 30, 0), 1e30);
  for (const PclLightRange& r : a.packed.light_ranges) EXPECT_EQ(r.lattice, 0u);
  const Image got = test::render_device(a, {}, &st);
  EXPECT_EQ(st.shadow_rays, full_st.shadow_rays);
  EXPECT_EQ(count_within(got, want, 1e-7, 1e-5).fraction_within(), 1.0);
}

// Without the option: no PHONGCL_ADAPTIVE code, no ranges, and the light buffer pack_scene makes. With it, every
// light on a k x k grid (k >= 8) has its range; the rest share one.
TEST(DeviceAdaptive, OnlyTheOptionTurnsItOn) {
  const PreparedScene plain = example("area_lights.json", 16, 12, 64);
  EXPECT_FALSE(plain.packed.features.adaptive);
  EXPECT_TRUE(plain.packed.light_ranges.empty());
  bool define_off = false;
  for (const auto& d : plain.packed.features.defines()) define_off |= d == "PHONGCL_ADAPTIVE=0";
  EXPECT_TRUE(define_off);
  // 64 samples each: the grid rect and the stratified disk are 8 x 8 grids (2 x 2 cells), the Halton triangle not.
  const PreparedScene a = adaptive(example("area_lights.json", 16, 12, 64), 1e-3);
  ASSERT_EQ(a.packed.light_ranges.size(), 3u);
  EXPECT_EQ(a.packed.light_ranges[0].lattice, 0u);
  EXPECT_EQ(a.packed.light_ranges[0].samples, 64u);
  for (int i = 1; i <= 2; ++i) {
    const PclLightRange& r = a.packed.light_ranges[i];
    EXPECT_EQ(r.lattice, 2u);
    EXPECT_EQ(r.samples, 64u);
    EXPECT_EQ(r.probes, 4u);
    // The probe chunks, the border's, then one chunk per cell.
    EXPECT_EQ(r.chunks, 1u + (r.border + 15u) / 16u + 4u);
  }
}

}  // namespace phongcl
