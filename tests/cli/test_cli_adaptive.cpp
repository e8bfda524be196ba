// `render --adaptive TOL` and `sweep --adaptive LIST` on the command line (docs/SAMPLING.md "Adaptive sampling"): a
// bad tolerance is refused before anything is loaded, with a message naming the option and its value (exit code 2)
// and no output left behind; a good one renders and reports what it did in the --stats JSON.
#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace phongcl::cli_test {
namespace {

using CliAdaptive = CliTest;

TEST_F(CliAdaptive, BadTolerancesAreRefusedBeforeTheScene) {
  const auto f = write("broken.json", "{ this is not JSON");
  for (const std::string bad : {"-1", "abc", "1e-3x", "nan", "inf", "1e999", "''"}) {
    const CliRun r = run("render " + f.string() + " -o " + path("out.png") + " --adaptive " + bad);
    EXPECT_EQ(r.code, 2) << bad << ": " << r.output;
    EXPECT_TRUE(contains(r.output, "--adaptive")) << r.output;
    EXPECT_TRUE(contains(r.output, "0: follow every edge")) << r.output;  // the message says what is expected
    EXPECT_FALSE(contains(r.output, "JSON")) << "the scene was read: " << r.output;
  }
  const CliRun neg = run("render " + f.string() + " -o " + path("out.png") + " --adaptive -1");
  EXPECT_TRUE(contains(neg.output, "--adaptive -1: expected a tolerance >= 0")) << neg.output;
  const CliRun word = run("render " + f.string() + " -o " + path("out.png") + " --adaptive abc");
  EXPECT_TRUE(contains(word.output, "--adaptive abc: expected a number")) << word.output;
  // The sweep's list: each item checked the same way.
  const auto g = write("area.json", scene(sphere(), area_light()));
  const CliRun s = run("sweep " + g.string() + " --samples 4 --repeat 1 --adaptive 1e-3,-2");
  EXPECT_EQ(s.code, 2) << s.output;
  EXPECT_TRUE(contains(s.output, "--adaptive -2: expected a tolerance >= 0")) << s.output;
  expect_only({"broken.json", "area.json"});
}

TEST_F(CliAdaptive, RendersAndReportsInStats) {
  const auto f = write("area.json", scene(sphere(), area_light()));
  const CliRun r = run("render " + f.string() + " -o " + path("out.exr") + " -q --samples 1024 --adaptive 1e-3" +
                       " --stats " + path("stats.json"));
  ASSERT_EQ(r.code, 0) << r.output;
  std::ifstream in(dir_ / "stats.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  ASSERT_TRUE(j.contains("adaptive")) << j.dump();
  const auto& a = j["adaptive"];
  EXPECT_DOUBLE_EQ(a["tolerance"].get<double>(), static_cast<double>(1e-3f));
  EXPECT_EQ(a["lights"], 1);
  EXPECT_EQ(a["adapted_lights"], 1);
  EXPECT_EQ(a["full_samples_per_pixel"], 1024);
  // Every lit pixel traces at least its cells' 64 probes (1024 samples: 8 x 8 cells) and at most every ray.
  EXPECT_GE(a["mean_samples_per_pixel_per_light"].get<double>(), 64.0);
  EXPECT_LE(a["mean_samples_per_pixel_per_light"].get<double>(), 1024.0);
  EXPECT_GT(a["lit_pixels"].get<long>(), 0);
  EXPECT_EQ(j["nonfinite_pixels"], 0);
  bool define_on = false;
  for (const auto& d : j["defines"]) define_on |= d == "PHONGCL_ADAPTIVE=1";
  EXPECT_TRUE(define_on);
  // Without the option: no "adaptive" entry and the feature off.
  const CliRun p =
      run("render " + f.string() + " -o " + path("plain.exr") + " -q --samples 1024 --stats " + path("plain.json"));
  ASSERT_EQ(p.code, 0) << p.output;
  std::ifstream pin(dir_ / "plain.json");
  const nlohmann::json pj = nlohmann::json::parse(pin);
  EXPECT_FALSE(pj.contains("adaptive"));
}

TEST_F(CliAdaptive, WarnsWithoutSampledLights) {
  const auto f = write("point.json", scene());
  const CliRun r = run("render " + f.string() + " -o " + path("out.png") + " --adaptive 1e-3");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "warning: --adaptive does nothing")) << r.output;
}

TEST_F(CliAdaptive, SweepHasAdaptiveRows) {
  const auto f = write("area.json", scene(sphere(), area_light()));
  const CliRun r = run("sweep " + f.string() + " --samples 4 --repeat 1 --reference-samples 64 --adaptive 0,1e30" +
                       " --csv " + path("s.csv") + " -q");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "adaptive:0 ")) << r.output;
  EXPECT_TRUE(contains(r.output, "adaptive:1e+30 ")) << r.output;
  std::ifstream in(dir_ / "s.csv");
  std::string header, row;
  std::getline(in, header);
  EXPECT_EQ(header,
            "sampling,samples,point_lights,shadow_rays,median_seconds,rmse,max_abs,psnr,error_target,predicted_rmse,"
            "pilot_seconds");
  int adaptive_rows = 0;
  while (std::getline(in, row)) adaptive_rows += row.rfind("adaptive:", 0) == 0 ? 1 : 0;
  EXPECT_EQ(adaptive_rows, 2);
}

}  // namespace
}  // namespace phongcl::cli_test
