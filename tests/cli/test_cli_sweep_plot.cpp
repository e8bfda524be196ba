// `phongcl sweep --plot` (bench/sweep_plot.h): the fitted slopes and the Pareto front on points whose answers are
// known, and the binary end to end: a PNG gnuplot drew at the documented size, and bad plot paths refused before
// anything renders.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <filesystem>

#include <OpenImageIO/imageio.h>

#include "bench/sweep_plot.h"
#include "cli_support.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;

SweepPoint point(const std::string& sampling, std::uint32_t n, double seconds, double rmse) {
  SweepPoint p;
  p.sampling = sampling;
  p.samples_requested = n;
  p.median_seconds = seconds;
  p.error.rmse = rmse;
  return p;
}

TEST(SweepPlot, FittedSlopeOfPowerLaws) {
  std::vector<SweepPoint> pts;
  for (std::uint32_t n : {4u, 16u, 64u, 256u}) {
    pts.push_back(point("grid", n, 0.01 * n, 0.3 / n));                 // 1/N
    pts.push_back(point("random", n, 0.01 * n, 0.2 / std::sqrt(n)));    // 1/sqrt(N)
  }
  pts.push_back(point("grid", 1024, 10.0, 0.0));  // an exact match has no logarithm: left out of the fit
  EXPECT_NEAR(fitted_slope(pts, "grid"), -1.0, 1e-12);
  EXPECT_NEAR(fitted_slope(pts, "random"), -0.5, 1e-12);
  EXPECT_TRUE(std::isnan(fitted_slope(pts, "sobol")));
  EXPECT_TRUE(std::isnan(fitted_slope({point("grid", 4, 1.0, 0.1)}, "grid")));
}

TEST(SweepPlot, ParetoFrontKeepsTheUnbeatenPoints) {
  const std::vector<SweepPoint> pts = {point("a", 4, 1.0, 0.10), point("a", 16, 2.0, 0.05), point("b", 4, 1.5, 0.20),
                                       point("b", 16, 3.0, 0.01), point("c", 4, 0.5, 0.30), point("c", 16, 2.5, 0.06)};
  // c4 (fastest), a4, a16, b16; b4 is slower and worse than a4, c16 slower and worse than a16.
  EXPECT_EQ(pareto_front(pts), (std::vector<std::size_t>{4, 0, 1, 3}));
}

using cli_test::CliRun;
using cli_test::run;

fs::path scratch(const char* name) {
  const fs::path d = fs::temp_directory_path() / ("phongcl-plot-test-" + std::to_string(getpid()) + "-" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

TEST(SweepPlot, DrawsThePng) {
  const fs::path dir = scratch("draw");
  const fs::path png = dir / "sweep.png";
  const CliRun r = run(std::string("sweep ") + PHONGCL_DATA_DIR + "/scenes/area_lights.json --width 16 --height 12 "
                    "--samples 4,16,64 --sampling stratified,random --reference-samples 256 --repeat 1 --plot " +
                    png.string());
  ASSERT_EQ(r.code, 0) << r.output;
  auto in = OIIO::ImageInput::open(png.string());
  ASSERT_TRUE(in) << "no readable PNG at " << png;
  EXPECT_EQ(in->spec().width, 1400);
  EXPECT_EQ(in->spec().height, 600);
  in->close();
  // Nothing else left: the temporary PNG was renamed.
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir)) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(SweepPlot, BadPathsAreRefusedBeforeRendering) {
  const fs::path dir = scratch("bad");
  const std::string scene = std::string(PHONGCL_DATA_DIR) + "/scenes/area_lights.json --width 16 --height 12 ";
  CliRun r = run("sweep " + scene + "--plot " + (dir / "sweep.jpg").string());
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("--plot " + (dir / "sweep.jpg").string() + ": expected a .png file"), std::string::npos)
      << r.output;
  r = run("sweep " + scene + "--plot " + (dir / "nodir" / "sweep.png").string());
  EXPECT_EQ(r.code, 3) << r.output;  // the same as a missing folder for -o or --csv
  EXPECT_NE(r.output.find("does not exist"), std::string::npos) << r.output;
  // Refused before the sweep: no table was printed.
  EXPECT_EQ(r.output.find("sampling"), std::string::npos) << r.output;
  EXPECT_TRUE(fs::is_empty(dir));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace phongcl
