// Running the phongcl binary from a test: its exit code and output, and a per-test folder that is checked for left
// behind files (tests/test_cli_*.cpp).
#pragma once
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

namespace phongcl::cli_test {

namespace fs = std::filesystem;

struct CliRun {
  int code = -1;
  std::string output;  // stdout and stderr together
};

// Runs `phongcl ARGS` through the shell (ARGS are shell words).
inline CliRun run(const std::string& args, bool with_stderr = true) {
  CliRun r;
  const std::string cmd = std::string(PHONGCL_BINARY) + " " + args + (with_stderr ? " 2>&1" : " 2>/dev/null");
  FILE* p = popen(cmd.c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// A JSON file the binary wrote (--stats, --json).
inline nlohmann::json read_json(const fs::path& file) {
  std::ifstream in(file);
  return nlohmann::json::parse(in);
}

inline bool contains(const std::string& text, const std::string& part) {
  return text.find(part) != std::string::npos;
}

class CliTest : public ::testing::Test {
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
  // Only the inputs remain (the files the test wrote itself): no output, no temporary file.
  void expect_only(std::initializer_list<std::string> inputs) {
    for (const auto& e : fs::directory_iterator(dir_)) {
      bool input = false;
      for (const auto& name : inputs) input = input || e.path().filename() == name;
      EXPECT_TRUE(input) << "left behind: " << e.path();
    }
  }
  // A 16x12 scene: `objects` (JSON objects), one point light unless `lights` says otherwise.
  static std::string scene(
      const std::string& objects = sphere(),
      const std::string& lights = R"({"type": "point", "position": [0, 2, 2], "intensity": [5, 5, 5]})",
      const std::string& camera_size = R"("width": 16, "height": 12)", const std::string& render = "") {
    return R"({"format": "phongcl-scene/1",
      "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, )" +
           camera_size + R"(},)" + (render.empty() ? "" : R"("render": )" + render + ",") + R"(
      "materials": {"m": {"kd": [1, 0.8, 0.6], "ks": [0.5, 0.5, 0.5], "shininess": 20}}, "objects": [)" +
           objects + R"(], "lights": [)" + lights + "]}";
  }
  static std::string sphere() {
    return R"({"shape": "sphere", "center": [0, 0, 0], "radius": 1, "subdivisions": 2, "material": "m"},
              {"shape": "sphere", "center": [0.8, 0.9, 0.8], "radius": 0.3, "subdivisions": 1, "material": "m"})";
  }
  static std::string area_light() {
    return R"({"type": "area", "shape": "rect", "corner": [-1, 3, -1], "u": [2, 0, 0], "v": [0, 0, 2],
               "radiance": [1, 1, 1], "samples": 16, "sampling": "stratified"})";
  }
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

}  // namespace phongcl::cli_test
