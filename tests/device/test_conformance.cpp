// The conformance references of tests/data/reference/ (rendered by an independent implementation of the format,
// docs/FORMAT.md) match within 1e-4 + 1e-4 |ref| per channel on at least 99.5 % of pixels: every listed pixel of
// the CSV tables and the whole EXR images (the tolerance is the reference README's). The scenes name CGAL's
// bunny00.off and fandisk.off as meshes/..., links into data/cgal/ (data/fetch_meshes.sh).
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "device_support.h"
#include "image/image_compare.h"
#include "image/image_io.h"

namespace phongcl {
namespace {

struct CsvPixel {
  int x, y;
  float rgb[3];
};

std::vector<CsvPixel> read_pixels(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);  // header x,y,r,g,b
  std::vector<CsvPixel> out;
  while (std::getline(in, line)) {
    std::replace(line.begin(), line.end(), ',', ' ');
    std::istringstream s(line);
    CsvPixel p{};
    if (s >> p.x >> p.y >> p.rgb[0] >> p.rgb[1] >> p.rgb[2]) out.push_back(p);
  }
  return out;
}

bool within(float a, float ref) { return std::fabs(a - ref) <= 1e-4 + 1e-4 * std::fabs(ref); }

}  // namespace

class Conformance : public ::testing::TestWithParam<std::string> {};

TEST_P(Conformance, MatchesIndependentImplementation) {
  const auto dir = test::reference_dir();
  const std::string name = GetParam();
  ASSERT_TRUE(std::filesystem::exists(dir / (name + ".json"))) << "missing " << dir / (name + ".json");
  for (const auto& mesh : std::filesystem::directory_iterator(dir / "meshes"))
    ASSERT_TRUE(std::filesystem::exists(mesh.path()))
        << mesh.path() << " links to " << std::filesystem::read_symlink(mesh.path())
        << ", which is missing: run data/fetch_meshes.sh to fetch CGAL's meshes";
  PreparedScene scene = test::load_scene(dir / (name + ".json"));
  RenderStats stats;
  const Image out = test::render_device(scene, {}, &stats);
  EXPECT_EQ(stats.nonfinite_pixels, 0u);

  const auto pixels = read_pixels(dir / (name + ".pixels.csv"));
  ASSERT_GT(pixels.size(), 500u);
  std::size_t ok = 0;
  for (const auto& p : pixels) {
    const float* v = out.pixel(p.x, p.y);
    const bool good = within(v[0], p.rgb[0]) && within(v[1], p.rgb[1]) && within(v[2], p.rgb[2]);
    ok += good;
    if (!good)
      std::printf("  %s pixel (%d,%d): %.6g %.6g %.6g vs %.6g %.6g %.6g\n", name.c_str(), p.x, p.y, v[0], v[1], v[2],
                  p.rgb[0], p.rgb[1], p.rgb[2]);
  }
  const double csv_fraction = double(ok) / pixels.size();

  const Image ref = read_image(dir / (name + ".exr"));
  ASSERT_EQ(ref.width, out.width);
  ASSERT_EQ(ref.height, out.height);
  const ToleranceResult r = count_within(out, ref, 1e-4, 1e-4);
  const ImageError e = compare_images(out, ref);
  std::printf("%s: CSV %zu/%zu within; EXR %.4f%% within, RMSE %.3g, max %.3g at (%d,%d)\n", name.c_str(), ok,
              pixels.size(), 100.0 * r.fraction_within(), e.rmse, e.max_abs, e.max_x, e.max_y);
  EXPECT_GE(csv_fraction, 0.995);
  EXPECT_GE(r.fraction_within(), 0.995);
  if (r.fraction_within() < 0.995) test::save_failure_images("conformance-" + name, out, ref);
}

INSTANTIATE_TEST_SUITE_P(Reference, Conformance,
                         ::testing::Values("example", "conformance", "conformance-blinn", "anisotropic",
                                           "supersampled"), [](const auto& info) {
                           std::string n = info.param;
                           std::replace(n.begin(), n.end(), '-', '_');
                           return n;
                         });

}  // namespace phongcl
