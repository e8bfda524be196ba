// Every example scene of data/scenes/ rendered by the kernels agrees with the double-precision CPU reference
// (host/reference/) within 1e-4 + 1e-4 |ref| per channel on at least 99.9 % of pixels, with no non-finite pixel.
// Rendered at reduced size (the samples of each light as the scene gives them) to keep the suite fast;
// `phongcl render SCENE --oracle` runs the same check at full size.
#include <gtest/gtest.h>

#include "device_support.h"
#include "image/image_compare.h"
#include "reference/reference_renderer.h"

namespace phongcl {
namespace {

std::vector<std::filesystem::path> example_scenes() {
  std::vector<std::filesystem::path> files;
  for (const auto& e : std::filesystem::directory_iterator(test::data_dir() / "scenes"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace

TEST(DeviceScenes, AtLeastEightExamples) { EXPECT_GE(example_scenes().size(), 8u); }

class ExampleScene : public ::testing::TestWithParam<std::filesystem::path> {};

TEST_P(ExampleScene, KernelsMatchDoubleReference) {
  const auto file = GetParam();
  // 128 pixels wide, the scene's aspect ratio kept.
  PreparedScene probe = test::load_scene(file);
  const int w = 128;
  const int h = std::max(1, probe.scene.camera.height * w / probe.scene.camera.width);
  PreparedScene scene = test::load_scene(file, w, h);
  RenderStats stats;
  const Image out = test::render_device(scene, {}, &stats);
  const Image ref = render_reference(scene.scene, scene.geometry, scene.lights);
  EXPECT_EQ(stats.nonfinite_pixels, 0u);
  for (float v : out.rgb) ASSERT_TRUE(std::isfinite(v));
  const ToleranceResult r = count_within(out, ref, 1e-4, 1e-4);
  const ImageError e = compare_images(out, ref);
  std::printf("%s: %dx%d, %zu lights, %.4f%% within, RMSE %.3g, max %.3g at (%d,%d)\n",
              file.filename().c_str(), w, h, scene.lights.samples.size(), 100.0 * r.fraction_within(), e.rmse,
              e.max_abs, e.max_x, e.max_y);
  // The rest are silhouette and shadow-edge pixels where float and double pick different triangles.
  EXPECT_GE(r.fraction_within(), 0.999) << file;
  if (r.fraction_within() < 0.999) test::save_failure_images("scene-" + file.stem().string(), out, ref);
}

INSTANTIATE_TEST_SUITE_P(DataScenes, ExampleScene, ::testing::ValuesIn(example_scenes()),
                         [](const auto& info) {
                           std::string n = info.param.stem().string();
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

}  // namespace phongcl
