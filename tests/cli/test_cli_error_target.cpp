// `phongcl render --error-target E` (app/error_target.h, docs/SAMPLING.md "Error targets"): on three scenes with
// shadows (a rect light's soft shadows, a disk light over a mesh, a volume light), the RMSE achieved against the
// exact image is within 50 % of E; the counts are reported and the option is checked.
#include <gtest/gtest.h>

#include "cli_support.h"

namespace phongcl {
namespace {

using cli_test::CliRun;
using cli_test::CliTest;
using cli_test::contains;
using cli_test::read_json;
using cli_test::run;

class CliErrorTarget : public CliTest, public ::testing::WithParamInterface<const char*> {};

// At 64x64 (a quarter of the scenes' pixels, the same framing) so that the exact reference, made once per scene with
// 16384 visibility samples per light, costs seconds. Its own error (printed, and below 2e-5 on these scenes) is a
// small part of the 1e-3 tolerance band.
TEST_P(CliErrorTarget, AchievesTheTargetWithinHalf) {
  const std::string scene = std::string(PHONGCL_SOURCE_DIR) + "/tests/data/error_target/" + GetParam();
  const std::string size = " --width 64 --height 64";
  const CliRun exact = run("render " + scene + size + " --exact -o " + path("exact.exr") + " --stats " +
                           path("exact.json") + " -q");
  ASSERT_EQ(exact.code, 0) << exact.output;
  const double reference_error = read_json(path("exact.json"))["exact"]["visibility"]["rms_error"].get<double>();
  EXPECT_LT(reference_error, 5e-5);
  for (const double target : {1e-2, 1e-3}) {
    SCOPED_TRACE(testing::Message() << "target " << target);
    const std::string stats = path("t.json");
    const CliRun r = run("render " + scene + size + " --error-target " + std::to_string(target) + " -o " +
                         path("t.exr") + " --reference " + path("exact.exr") + " --stats " + stats);
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_TRUE(contains(r.output, "error target")) << r.output;
    const auto j = read_json(stats);
    ASSERT_TRUE(j.contains("error_target")) << j.dump(2);
    const auto& e = j["error_target"];
    ASSERT_EQ(e["lights"].size(), 1u);
    EXPECT_EQ(e["lights"][0]["scene_samples"].get<int>(), 256);
    EXPECT_EQ(j["samples_used"][0].get<int>() > 0, true);
    const double achieved = e["achieved_rmse"].get<double>();
    EXPECT_GT(achieved, 0.5 * target) << r.output;
    EXPECT_LT(achieved, 1.5 * target) << r.output;
    EXPECT_GT(e["predicted_rmse"].get<double>(), 0.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, CliErrorTarget,
                         ::testing::Values("rect_soft_shadows.json", "disk_over_mesh.json", "volume_light.json"));

TEST_F(CliTest, ErrorTargetOptionIsChecked) {
  const auto scene = write("s.json", CliTest::scene(sphere(), area_light()));
  const CliRun zero = run("render " + scene.string() + " --error-target 0 -o " + path("a.png"));
  EXPECT_EQ(zero.code, 2);
  EXPECT_TRUE(contains(zero.output, "--error-target")) << zero.output;
  const CliRun with_samples =
      run("render " + scene.string() + " --error-target 1e-3 --samples 64 -o " + path("b.png"));
  EXPECT_EQ(with_samples.code, 2);
  EXPECT_TRUE(contains(with_samples.output, "--samples")) << with_samples.output;
  const auto point_only = write("p.json", CliTest::scene());
  const CliRun none = run("render " + point_only.string() + " --error-target 1e-3 -o " + path("c.png"));
  EXPECT_NE(none.code, 0);
  EXPECT_TRUE(contains(none.output, "no area or volume light")) << none.output;
  expect_only({"s.json", "p.json"});
}

}  // namespace
}  // namespace phongcl
