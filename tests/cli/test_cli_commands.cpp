// The output of `info`, `diff`, `render --scale`, `render --crop` and `render --progress`: what they print, what
// they write, and (for --crop and --scale) that the pixels are the same bits as the full or resized render.
#include <regex>

#include "cli_support.h"
#include "image/image_io.h"

namespace phongcl::cli_test {
namespace {

using CliCommands = CliTest;

TEST_F(CliCommands, InfoReportsWhatTheRenderWillDo) {
  const auto f = write("area.json", scene(sphere(), area_light()));
  const CliRun r = run("info " + f.string());
  ASSERT_EQ(r.code, 0) << r.output;
  for (const char* line : {"image: 16x12, 1 x 1 camera rays per pixel\n", "kernel defines: PHONGCL_",
                           "triangles: 400 in 2 objects\n", "lights: 1 in the scene, 16 point lights after expansion\n",
                           "primary rays: 192 (exact)\n", "(upper bound: every camera ray hits",
                           "shadow rays: at most 3072 ", "(pilot estimate)\n", "render time: about "})
    EXPECT_TRUE(contains(r.output, line)) << line << "\n" << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(features: shadows, .*area/volume lights)"))) << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(device memory: [0-9.]+ MiB \(scene buffers [0-9.]+ MiB)")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(pilot: 16x12 in [0-9.]+ s)"))) << r.output;
  // The overrides are those of render; --no-pilot skips the estimate.
  const CliRun s = run("info " + f.string() + " --width 64 --height 32 --samples 4 --no-pilot");
  ASSERT_EQ(s.code, 0) << s.output;
  EXPECT_TRUE(contains(s.output, "image: 64x32,")) << s.output;
  EXPECT_TRUE(contains(s.output, "4 point lights after expansion")) << s.output;
  EXPECT_FALSE(contains(s.output, "pilot")) << s.output;
  EXPECT_EQ(run("info " + f.string() + " --width 0").code, 2);
  expect_only({"area.json"});
}

TEST_F(CliCommands, DiffReportsErrorsAndExitCodes) {
  const auto f = write("ok.json", scene());
  const auto g =
      write("dim.json", scene(sphere(), R"({"type": "point", "position": [0, 2, 2], "intensity": [4, 5, 5]})"));
  ASSERT_EQ(run("render " + f.string() + " -o " + path("a.exr") + " -q").code, 0);
  ASSERT_EQ(run("render " + f.string() + " -o " + path("a2.exr") + " -q").code, 0);
  ASSERT_EQ(run("render " + g.string() + " -o " + path("b.exr") + " -q").code, 0);
  ASSERT_EQ(run("render " + f.string() + " -o " + path("small.exr") + " --width 8 -q").code, 0);

  const CliRun same = run("diff " + path("a.exr") + " " + path("a2.exr"));
  EXPECT_EQ(same.code, 0) << same.output;
  EXPECT_TRUE(contains(same.output, "RMSE 0, ")) << same.output;
  EXPECT_TRUE(contains(same.output, "within 0: 100.0000% of pixels (192 of 192): the images compare")) << same.output;

  const CliRun differ = run("diff " + path("a.exr") + " " + path("b.exr") + " --heatmap " + path("heat.png"));
  EXPECT_EQ(differ.code, 1) << differ.output;
  EXPECT_TRUE(std::regex_search(
      differ.output, std::regex(R"(RMSE [0-9.e-]+, PSNR [0-9.]+ dB, max abs error [0-9.e-]+ at \([0-9]+, [0-9]+\))")))
      << differ.output;
  EXPECT_TRUE(contains(differ.output, "the images differ")) << differ.output;
  EXPECT_TRUE(contains(differ.output, "wrote " + path("heat.png"))) << differ.output;
  const Image heat = read_image(dir_ / "heat.png");
  EXPECT_EQ(heat.width, 16);
  EXPECT_EQ(heat.height, 12);
  // A tolerance above the largest error, or allowing every pixel to differ, compares.
  EXPECT_EQ(run("diff " + path("a.exr") + " " + path("b.exr") + " --tolerance 10").code, 0);
  EXPECT_EQ(run("diff " + path("a.exr") + " " + path("b.exr") + " --allow 1 -q").code, 0);
  const CliRun q = run("diff " + path("a.exr") + " " + path("b.exr") + " -q");
  EXPECT_EQ(q.code, 1);
  EXPECT_EQ(q.output, "");

  const CliRun size = run("diff " + path("a.exr") + " " + path("small.exr"));
  EXPECT_EQ(size.code, 3) << size.output;
  EXPECT_TRUE(contains(size.output, "is 16x12 but " + path("small.exr") + " is 8x12")) << size.output;
  const CliRun missing = run("diff " + path("a.exr") + " " + path("nothing.png"));
  EXPECT_EQ(missing.code, 3) << missing.output;
  EXPECT_TRUE(contains(missing.output, "nothing.png")) << missing.output;
  const CliRun bad_heat = run("diff " + path("a.exr") + " " + path("b.exr") + " --heatmap " + path("no/h.png"));
  EXPECT_EQ(bad_heat.code, 3) << bad_heat.output;
  EXPECT_EQ(run("diff " + path("a.exr") + " " + path("b.exr") + " --tolerance -1").code, 2);
  expect_only({"ok.json", "dim.json", "a.exr", "a2.exr", "b.exr", "small.exr", "heat.png"});
}

TEST_F(CliCommands, ScaleIsTheSameRenderAtTheScaledSize) {
  const auto f = write("area.json", scene(sphere(), area_light(), R"("width": 40, "height": 30)"));
  const CliRun r = run("render " + f.string() + " -o " + path("half.exr") + " --scale 0.5");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(contains(r.output, "20x15, 16 point lights")) << r.output;
  // --scale applies after --width/--height: 64x48 at 0.25 is 16x12.
  ASSERT_EQ(run("render " + f.string() + " -o " + path("q.exr") + " --width 64 --height 48 --scale 0.25 -q").code, 0);
  EXPECT_EQ(read_image(dir_ / "q.exr").width, 16);
  EXPECT_EQ(read_image(dir_ / "q.exr").height, 12);
  // The same framing: the scaled render is the render at that size, bit for bit.
  ASSERT_EQ(run("render " + f.string() + " -o " + path("direct.exr") + " --width 20 --height 15 -q").code, 0);
  const CliRun d = run("diff " + path("half.exr") + " " + path("direct.exr"));
  EXPECT_EQ(d.code, 0) << d.output;
  EXPECT_TRUE(contains(d.output, "RMSE 0,")) << d.output;
}

TEST_F(CliCommands, CropIsTheSamePixelsAsTheFullRender) {
  // Shadows, an area light and 2 x 2 supersampling; windows that do and do not align with the local size.
  const auto f =
      write("area.json", scene(sphere(), area_light(), R"("width": 48, "height": 40)", R"({"supersampling": 2})"));
  ASSERT_EQ(run("render " + f.string() + " -o " + path("full.exr") + " -q").code, 0);
  const Image full = read_image(dir_ / "full.exr");
  struct Window {
    int x, y, w, h;
    const char* local;
  };
  for (const Window& c : {Window{0, 0, 48, 40, "8x8"}, Window{5, 3, 17, 21, "8x8"}, Window{40, 33, 8, 7, "4x16"},
                          Window{13, 0, 1, 1, "16x16"}}) {
    const std::string crop =
        std::to_string(c.x) + "," + std::to_string(c.y) + "," + std::to_string(c.w) + "," + std::to_string(c.h);
    const CliRun r = run("render " + f.string() + " -o " + path("crop.exr") + " --crop " + crop + " --local-size " +
                         c.local + " --stats " + path("crop_stats.json"));
    ASSERT_EQ(r.code, 0) << crop << "\n" << r.output;
    EXPECT_TRUE(contains(r.output, std::to_string(c.w) + "x" + std::to_string(c.h) + ", ")) << r.output;
    const Image part = read_image(dir_ / "crop.exr");
    ASSERT_EQ(part.width, c.w);
    ASSERT_EQ(part.height, c.h);
    std::size_t differ = 0;
    for (int y = 0; y < c.h; ++y)
      for (int x = 0; x < c.w; ++x)
        for (int k = 0; k < 3; ++k) differ += part.pixel(x, y)[k] != full.pixel(c.x + x, c.y + y)[k];
    EXPECT_EQ(differ, 0u) << "crop " << crop << " local size " << c.local;
    std::ifstream in(dir_ / "crop_stats.json");
    const std::string stats((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    EXPECT_TRUE(contains(stats, "\"primary_rays\": " + std::to_string(4 * c.w * c.h))) << stats;
  }
}

TEST_F(CliCommands, ProgressLineOnRequestWithElapsedTime) {
  const auto f = write("ok.json", scene(sphere(), area_light(), R"("width": 64, "height": 200)"));
  const CliRun r = run("render " + f.string() + " -o " + path("out.png") + " -q --progress");
  ASSERT_EQ(r.code, 0) << r.output;
  // 200 rows in bands of 64: four lines, the last one at 100 %.
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(rendering +[0-9]+%, [0-9.]+ s, about [0-9.]+ s left\n)")))
      << r.output;
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(rendering 100%, [0-9.]+ s\n$)"))) << r.output;
}

}  // namespace
}  // namespace phongcl::cli_test
