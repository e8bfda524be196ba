// The phongcl binary end to end: bad input gives its exit code and a message naming the file and JSON path or line,
// and leaves no output file; a good render writes the image and the --stats JSON; SIGINT leaves nothing.
#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstring>
#include <limits>
#include <fstream>
#include <regex>
#include <thread>

#include <nlohmann/json.hpp>

#include "cli_support.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;

using cli_test::CliRun;
using cli_test::run;

class Cli : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("phongcl-cli-" + std::to_string(getpid()) + "-" +
                                        ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  fs::path write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name) << text;
    return dir_ / name;
  }
  // Only the inputs remain: no output image, no temporary file.
  void expect_no_output() {
    for (const auto& e : fs::directory_iterator(dir_)) {
      const auto ext = e.path().extension();
      EXPECT_TRUE(ext == ".json" || ext == ".off") << "left behind: " << e.path();
    }
  }
  std::string scene(const std::string& objects, const std::string& materials = R"({"m": {"kd": [1, 1, 1]}})",
                    const std::string& camera_size = R"("width": 16, "height": 12)") {
    return R"({"format": "phongcl-scene/1",
      "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, )" + camera_size + R"(},
      "materials": )" + materials + R"(, "objects": [)" + objects + R"(],
      "lights": [{"type": "point", "position": [0, 2, 2], "intensity": [5, 5, 5]}]})";
  }
  std::string render_args(const fs::path& scene_file) {
    return "render " + scene_file.string() + " -o " + (dir_ / "out.png").string();
  }
  // Rendering scene_file is bad input: exit code 3, a message containing `named` (the file or the JSON path), no
  // output file.
  void expect_bad_input(const fs::path& scene_file, const std::string& named) {
    const CliRun r = run(render_args(scene_file));
    EXPECT_EQ(r.code, 3) << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << r.output;
    expect_no_output();
  }
  fs::path dir_;
};

const char* sphere = R"({"shape": "sphere", "center": [0, 0, 0], "radius": 1, "subdivisions": 0, "material": "m"})";

TEST_F(Cli, RendersAndWritesStats) {
  const auto f = write("ok.json", scene(sphere));
  const CliRun r = run(render_args(f) + " --stats " + (dir_ / "stats.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_TRUE(fs::exists(dir_ / "out.png"));
  // The one closing line: size, point lights, seconds, Mrays/s, output path.
  EXPECT_TRUE(std::regex_search(r.output, std::regex(R"(16x12, 1 point lights, [0-9.]+ s, [0-9.]+ Mrays/s, wrote )")))
      << r.output;
  std::ifstream in(dir_ / "stats.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  for (const char* key : {"version", "command", "device", "platform_version", "triangles", "point_lights",
                          "samples_used", "primary_rays", "shadow_rays", "nonfinite_pixels", "defines", "seconds"})
    EXPECT_TRUE(j.contains(key)) << key;
  for (const char* key : {"load", "normals", "lights", "bvh", "build_kernels", "render", "total"})
    EXPECT_TRUE(j["seconds"].contains(key)) << key;
  EXPECT_EQ(j["primary_rays"], 16 * 12);
  EXPECT_EQ(j["triangles"], 20);
  EXPECT_EQ(j["nonfinite_pixels"], 0);
  EXPECT_TRUE(j["version"]["commit"].is_string());
}

TEST_F(Cli, QuietPrintsNothing) {
  const auto f = write("ok.json", scene(sphere));
  const CliRun r = run(render_args(f) + " -q");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(r.output, "");
}

TEST_F(Cli, UnknownKeyNamesJsonPath) {
  const auto f = write("bad.json", scene(R"({"shape": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m",
                                              "colour": [1, 0, 0]})"));
  const CliRun r = run(render_args(f));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("/objects/0/colour"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("bad.json"), std::string::npos) << r.output;
  expect_no_output();
}

TEST_F(Cli, MissingMeshNamesFile) {
  const auto f = write("bad.json", scene(R"({"mesh": "nowhere.off", "material": "m"})"));
  expect_bad_input(f, "nowhere.off");
}

TEST_F(Cli, MalformedOffNamesFile) {
  write("broken.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 x\n");
  const auto f = write("bad.json", scene(R"({"mesh": "broken.off", "material": "m"})"));
  expect_bad_input(f, "broken.off");
}

TEST_F(Cli, EmptyMeshIsAnError) {
  write("empty.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n");
  const auto f = write("bad.json", scene(R"({"mesh": "empty.off", "material": "m"})"));
  expect_bad_input(f, "empty.off");
}

TEST_F(Cli, NegativeShininessNamesJsonPath) {
  const auto f = write("bad.json", scene(sphere, R"({"m": {"kd": [1, 1, 1], "shininess": -4}})"));
  expect_bad_input(f, "/materials/m/shininess");
}

TEST_F(Cli, ZeroSizeImage) {
  const auto f = write("bad.json", scene(sphere, R"({"m": {"kd": [1, 1, 1]}})", R"("width": 0, "height": 12)"));
  expect_bad_input(f, "/camera/width");
  // The same through the command line is a usage error.
  const auto g = write("ok.json", scene(sphere));
  const CliRun u = run(render_args(g) + " --width 0");
  EXPECT_EQ(u.code, 2) << u.output;
  expect_no_output();
}

TEST_F(Cli, UsageErrors) {
  EXPECT_EQ(run("").code, 2);
  EXPECT_EQ(run("render").code, 2);
  EXPECT_EQ(run("frobnicate").code, 2);
  const auto g = write("ok.json", scene(sphere));
  EXPECT_EQ(run(render_args(g) + " --sampling sideways").code, 2);
  expect_no_output();
}

TEST_F(Cli, NormalsShuffleNamesTheOrderInTableAndCsv) {
  const fs::path csv = dir_ / "n.csv";
  const CliRun r = run("normals --surface torus --resolution 8 --repeat 1 --weights angle --shuffle --seed 3 --csv " +
                       csv.string());
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("torus (irregular shuffled): 192 vertices"), std::string::npos) << r.output;
  std::ifstream in(csv);
  std::string header, line;
  std::getline(in, header);
  std::getline(in, line);
  EXPECT_EQ(line.rfind("torus,irregular shuffled,192,angle,", 0), 0u) << line;
  const CliRun bad = run("normals --convergence --shuffle");
  EXPECT_EQ(bad.code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--shuffle"), std::string::npos) << bad.output;
}

TEST_F(Cli, NoMatchingDeviceIsExitCode5) {
  const auto g = write("ok.json", scene(sphere));
  const CliRun r = run(render_args(g) + " --device no-such-device-anywhere");
  EXPECT_EQ(r.code, 5) << r.output;
  EXPECT_NE(r.output.find("no OpenCL device matches"), std::string::npos) << r.output;
  expect_no_output();
}

TEST_F(Cli, DevicesListsPocl) {
  const CliRun r = run("devices");
  EXPECT_EQ(r.code, 0) << r.output;
  EXPECT_NE(r.output.find("platform 0:"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("device 0:"), std::string::npos) << r.output;
}

TEST_F(Cli, UnknownOutputFormatLeavesNothing) {
  const auto g = write("ok.json", scene(sphere));
  const CliRun r = run("render " + g.string() + " -o " + (dir_ / "out.unknownext").string());
  EXPECT_EQ(r.code, 3) << r.output;
  expect_no_output();
}

TEST_F(Cli, KernelBuildFailureReportsLogAndOptions) {
  // A kernel folder with a broken entry file: exit 4 with the options and the build log.
  fs::create_directories(dir_ / "k");
  for (const auto& e : fs::recursive_directory_iterator(fs::path(PHONGCL_SOURCE_DIR) / "kernels")) {
    const auto rel = fs::relative(e.path(), fs::path(PHONGCL_SOURCE_DIR) / "kernels");
    if (e.is_directory()) fs::create_directories(dir_ / "k" / rel);
    else fs::copy_file(e.path(), dir_ / "k" / rel);
  }
  std::ofstream(dir_ / "k" / "phongcl.cl", std::ios::app) << "\nthis is not OpenCL C;\n";
  const auto g = write("ok.json", scene(sphere));
  const CliRun r = run(render_args(g) + " --kernel-dir " + (dir_ / "k").string());
  fs::remove_all(dir_ / "k");
  EXPECT_EQ(r.code, 4) << r.output;
  EXPECT_NE(r.output.find("PHONGCL_SHADOWS=1"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("phongcl.cl:"), std::string::npos) << "the log names the file and line: " << r.output;
  expect_no_output();
}

TEST_F(Cli, InterruptLeavesNoOutput) {
  // A render that takes seconds; SIGINT once its first band is done.
  const auto g = write("slow.json", scene(R"({"shape": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m",
                                               "subdivisions": 6})", R"({"m": {"kd": [1, 1, 1]}})",
                                          R"("width": 1024, "height": 1024)")
                                        .replace(0, 0, ""));
  // Many lights so the shading stage runs long enough.
  std::string text;
  {
    std::ifstream in(g);
    text.assign(std::istreambuf_iterator<char>(in), {});
  }
  text.replace(text.find(R"({"type": "point")"), 0,
               R"({"type": "area", "shape": "rect", "corner": [-1, 3, -1], "u": [2, 0, 0], "v": [0, 0, 2],
                   "radiance": [1, 1, 1], "samples": 4096, "sampling": "grid"}, )");
  std::ofstream(g) << text;
  // The readiness signal is the first progress line on stderr (--progress prints one per band even into a pipe):
  // the render has then started, whatever the machine's load; SIGINT then, not after a guessed delay.
  int err[2];
  ASSERT_EQ(pipe(err), 0);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    const std::string out = (dir_ / "out.png").string();
    close(err[0]);
    dup2(err[1], STDERR_FILENO);
    execl(PHONGCL_BINARY, PHONGCL_BINARY, "render", g.c_str(), "-o", out.c_str(), "-q", "--progress", nullptr);
    _exit(127);
  }
  close(err[1]);
  std::string seen;
  char buf[256];
  ssize_t n;
  while (seen.find("rendering") == std::string::npos && (n = read(err[0], buf, sizeof buf)) > 0) seen.append(buf, n);
  ASSERT_NE(seen.find("rendering"), std::string::npos) << "no progress line: " << seen;
  kill(pid, SIGINT);
  while ((n = read(err[0], buf, sizeof buf)) > 0) seen.append(buf, n);
  close(err[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 130);
  expect_no_output();
}


TEST_F(Cli, MalformedObjAndStlAreBadInputWithLineOrByte) {
  // The meshes sit in a sub-folder, so only the scene and that folder may be left in the test folder.
  fs::create_directories(dir_ / "meshes");
  std::ofstream(dir_ / "meshes" / "zero.obj") << "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n";
  std::string stl(84, '\0');
  stl[80] = 1;  // one triangle whose first coordinate is NaN
  std::string tri(50, '\0');
  const float nan = std::numeric_limits<float>::quiet_NaN();
  std::memcpy(&tri[12], &nan, 4);
  std::ofstream(dir_ / "meshes" / "nan.stl", std::ios::binary) << stl + tri;
  using Case = std::pair<std::string, std::string>;  // the mesh file, where its message says it is wrong
  for (const auto& [mesh, where] : {Case{"zero.obj", "line 4"}, Case{"nan.stl", "byte 96"}}) {
    const auto f = write("bad.json", scene(R"({"mesh": "meshes/)" + mesh + R"(", "material": "m"})"));
    const CliRun r = run(render_args(f));
    EXPECT_EQ(r.code, 3) << r.output;
    EXPECT_NE(r.output.find(mesh + ": " + where + ": "), std::string::npos) << r.output;
    EXPECT_NE(r.output.find("/objects/0/mesh"), std::string::npos) << r.output;
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_TRUE(e.path().filename() == "bad.json" || e.path().filename() == "meshes") << "left behind: " << e.path();
  }
}

TEST_F(Cli, UnknownSubcommandNamesTheWordAndTheNearest) {
  const CliRun r = run("rendr x.json");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_NE(r.output.find("unknown command 'rendr'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("did you mean 'render'?"), std::string::npos) << r.output;
  const CliRun n = run("normal --surface torus");
  EXPECT_EQ(n.code, 2) << n.output;
  EXPECT_NE(n.output.find("did you mean 'normals'?"), std::string::npos) << n.output;
  const CliRun far = run("frobnicate");
  EXPECT_EQ(far.code, 2) << far.output;
  EXPECT_NE(far.output.find("unknown command 'frobnicate'"), std::string::npos) << far.output;
  EXPECT_EQ(far.output.find("did you mean"), std::string::npos) << far.output;
}

TEST_F(Cli, HelpAndVersion) {
  const CliRun h = run("help");
  EXPECT_EQ(h.code, 0) << h.output;
  EXPECT_NE(h.output.find("render"), std::string::npos) << h.output;
  EXPECT_NE(h.output.find("Usage: phongcl"), std::string::npos) << h.output;
  const CliRun v = run("--version");
  EXPECT_EQ(v.code, 0) << v.output;
  const std::regex version(R"(^phongcl [0-9]+\.[0-9]+\.[0-9]+ \(commit ([0-9a-f]+|unknown)\)\n$)");
  EXPECT_TRUE(std::regex_search(v.output, version)) << v.output;
}

TEST_F(Cli, FileNormalsOnAMeshWithoutNormalsNamesSceneJsonPathAndMesh) {
  write("plain.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n");
  const auto f = write("bad.json", scene(std::string(sphere) + R"(, {"mesh": "plain.off", "material": "m",
                                                                    "normals": "file"})"));
  const CliRun r = run(render_args(f));
  EXPECT_EQ(r.code, 3) << r.output;
  EXPECT_NE(r.output.find("bad.json: /objects/1/normals: "), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("plain.off"), std::string::npos) << r.output;
  expect_no_output();
}

}  // namespace
}  // namespace phongcl
