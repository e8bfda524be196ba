// `phongcl render --exact` and `sweep --reference exact` (app/exact_image.h, docs/SAMPLING.md "Exact references"):
// the kernels converge to the exact image as the sample count grows, the shadows' part reports its own error, and
// the options are checked before anything renders.
#include <gtest/gtest.h>

#include "cli_support.h"

namespace phongcl {
namespace {

using cli_test::CliRun;
using cli_test::CliTest;
using cli_test::contains;
using cli_test::read_json;
using cli_test::run;

class CliExact : public CliTest {};

TEST_F(CliExact, KernelRendersConvergeToTheExactImage) {
  const auto scene = write("s.json", CliTest::scene(sphere(), area_light(), R"("width": 24, "height": 18)",
                                                    R"({"shadows": false})"));
  const CliRun exact = run("render " + scene.string() + " --exact -o " + path("exact.exr") + " --stats " +
                           path("exact.json") + " -q");
  ASSERT_EQ(exact.code, 0) << exact.output;
  const auto e = read_json(path("exact.json"));
  ASSERT_TRUE(e.contains("exact")) << e.dump(2);
  EXPECT_GT(e["exact"]["evaluations"].get<long>(), 0);
  EXPECT_EQ(e["exact"]["unconverged"].get<long>(), 0);
  EXPECT_FALSE(e["exact"].contains("visibility"));  // no shadows: nothing was sampled
  EXPECT_LT(e["exact"]["quadrature_error"]["max"].get<double>(), 1e-5);

  // Stratified sampling of a smooth integrand: the error falls at least as 1/sqrt(N), in fact about as 1/N.
  double rmse[2];
  const char* counts[2] = {"16", "4096"};
  for (int i = 0; i < 2; ++i) {
    const std::string stats = path(std::string("k") + counts[i] + ".json");
    const CliRun k = run("render " + scene.string() + " --samples " + counts[i] + " -o " + path("k.exr") +
                         " --reference " + path("exact.exr") + " --stats " + stats + " -q");
    ASSERT_EQ(k.code, 0) << k.output;
    rmse[i] = read_json(stats)["reference"]["rmse"].get<double>();
  }
  EXPECT_GT(rmse[0], 0.0);
  EXPECT_LT(rmse[1], rmse[0] / 16.0) << "16 samples: " << rmse[0] << ", 4096: " << rmse[1];
  EXPECT_LT(rmse[1], 1e-4);
}

TEST_F(CliExact, ShadowsAreEstimatedWithTheirOwnError) {
  const auto scene = write("s.json", CliTest::scene(sphere(), area_light(), R"("width": 20, "height": 15)"));
  const CliRun r = run("render " + scene.string() + " --exact --exact-samples 256 -o " + path("e.exr") +
                       " --stats " + path("e.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "shadows from 256 stratified samples x 2 seeds")) << r.output;
  const auto j = read_json(path("e.json"));
  ASSERT_TRUE(j["exact"].contains("visibility")) << j.dump(2);
  EXPECT_EQ(j["exact"]["visibility"]["samples"].get<int>(), 256);
  // The small sphere shadows the big one: some pixels are in penumbra, so the two seeds differ.
  const double rms = j["exact"]["visibility"]["rms_error"].get<double>();
  EXPECT_GT(rms, 0.0);
  EXPECT_LT(rms, 0.05);
}

TEST_F(CliExact, OptionsAreCheckedBeforeRendering) {
  const auto scene = write("s.json", CliTest::scene(sphere(), area_light()));
  const CliRun without = run("render " + scene.string() + " --exact-samples 64 -o " + path("a.png"));
  EXPECT_NE(without.code, 0);
  EXPECT_TRUE(contains(without.output, "--exact")) << without.output;
  const CliRun crop = run("render " + scene.string() + " --exact --crop 0,0,4,4 -o " + path("b.png"));
  EXPECT_EQ(crop.code, 2);
  EXPECT_TRUE(contains(crop.output, "--crop")) << crop.output;
  const CliRun zero = run("render " + scene.string() + " --exact --exact-samples 0 -o " + path("c.png"));
  EXPECT_EQ(zero.code, 2);
  const CliRun tol = run("render " + scene.string() + " --exact --exact-tolerance 2 -o " + path("d.png"));
  EXPECT_EQ(tol.code, 2);
  EXPECT_TRUE(contains(tol.output, "--exact-tolerance")) << tol.output;
  expect_only({"s.json"});
}

TEST_F(CliExact, SweepAgainstTheExactImage) {
  const auto scene = write("s.json", CliTest::scene(sphere(), area_light(), R"("width": 16, "height": 12)",
                                                    R"({"shadows": false})"));
  const CliRun r = run("sweep " + scene.string() + " --samples 4,64 --sampling grid --reference exact --repeat 1" +
                       " --json " + path("sweep.json") + " -q");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "error against the exact image")) << r.output;
  const auto j = read_json(path("sweep.json"));
  ASSERT_TRUE(j["reference"].contains("rms_error")) << j.dump(2);
  const double ref_error = j["reference"]["rms_error"].get<double>();
  const double e4 = j["points"][0]["rmse"].get<double>(), e64 = j["points"][1]["rmse"].get<double>();
  EXPECT_LT(ref_error, 1e-3 * e64);  // the reference is far below what it measures
  EXPECT_LT(e64, e4);
}

}  // namespace
}  // namespace phongcl
