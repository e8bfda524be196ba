// render and sweep over MPI ranks (host/mpi/), run through mpirun on this machine: 2 and 3 ranks give the same image
// bits, ray counts and sweep rows as one process; a bad scene gives exit 3 and one message; a killed rank or SIGINT
// leaves no output file; --stats has one entry per rank. Built only where CMake found MPI.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstring>
#include <fstream>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>

#include "image/image_io.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;

struct ProcessRun {
  int code = -1;
  std::string output;  // stdout and stderr
};

ProcessRun run(const std::string& cmd) {
  ProcessRun r;
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  char buf[4096];
  std::size_t n;
  while ((n = fread(buf, 1, sizeof buf, p)) > 0) r.output.append(buf, n);
  const int status = pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

// mpirun as root on a machine with fewer cores than ranks.
std::string mpirun(int ranks) {
  return std::string(PHONGCL_MPIEXEC) + " --allow-run-as-root --oversubscribe -np " + std::to_string(ranks) + " ";
}

std::string binary() {
  return PHONGCL_BINARY;
}

std::vector<fs::path> example_scenes() {
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(fs::path(PHONGCL_DATA_DIR) / "scenes"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  return files;
}

nlohmann::json read_json(const fs::path& f) {
  std::ifstream in(f);
  return nlohmann::json::parse(in);
}

class Mpi : public ::testing::Test {
 protected:
  void SetUp() override {
    std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
    std::replace(name.begin(), name.end(), '/', '_');
    dir_ = fs::temp_directory_path() / ("phongcl-mpi-" + std::to_string(getpid()) + "-" + name);
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  // Nothing but the inputs (.json) is left: no image, no temporary file.
  void expect_no_output() {
    for (const auto& e : fs::directory_iterator(dir_))
      EXPECT_EQ(e.path().extension(), ".json") << "left behind: " << e.path();
  }
  fs::path dir_;
};

class MpiScene : public Mpi, public ::testing::WithParamInterface<fs::path> {};

// The linear image (EXR, 32-bit floats) and the ray counts of 1, 2 and 3 ranks are the same, bit for bit; each
// rank's entry in --stats adds up to the totals.
TEST_P(MpiScene, SameBitsAsOneProcess) {
  const fs::path scene = GetParam();
  const std::string size = " --width 64 --height 40";
  const std::string one = (dir_ / "one.exr").string();
  ProcessRun r =
      run(binary() + " render " + scene.string() + " -o " + one + size + " -q --stats " + (dir_ / "one.json").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const Image ref = read_image(one);
  const nlohmann::json ref_stats = read_json(dir_ / "one.json");
  EXPECT_FALSE(ref_stats.contains("ranks"));
  for (int ranks : {2, 3}) {
    const std::string out = (dir_ / ("np" + std::to_string(ranks) + ".exr")).string();
    const fs::path stats = dir_ / ("np" + std::to_string(ranks) + ".json");
    r = run(mpirun(ranks) + binary() + " render " + scene.string() + " -o " + out + size + " -q --threads 1 --stats " +
            stats.string());
    ASSERT_EQ(r.code, 0) << r.output;
    EXPECT_EQ(r.output, "") << "-q prints nothing on any rank";
    const Image img = read_image(out);
    ASSERT_EQ(img.width, ref.width);
    ASSERT_EQ(img.height, ref.height);
    ASSERT_EQ(img.rgb.size(), ref.rgb.size());
    EXPECT_EQ(std::memcmp(img.rgb.data(), ref.rgb.data(), ref.rgb.size() * sizeof(float)), 0)
        << ranks << " ranks: the image differs from one process's";
    const nlohmann::json j = read_json(stats);
    EXPECT_EQ(j["primary_rays"], ref_stats["primary_rays"]);
    EXPECT_EQ(j["shadow_rays"], ref_stats["shadow_rays"]);
    EXPECT_EQ(j["nonfinite_pixels"], ref_stats["nonfinite_pixels"]);
    ASSERT_TRUE(j.contains("ranks"));
    ASSERT_EQ(j["ranks"].size(), static_cast<std::size_t>(ranks));
    std::uint64_t primary = 0, bands = 0;
    for (const auto& e : j["ranks"]) {
      primary += e["primary_rays"].get<std::uint64_t>();
      bands += e["bands"].get<std::uint64_t>();
      EXPECT_GE(e["busy_seconds"].get<double>(), 0.0);
    }
    EXPECT_EQ(primary, ref_stats["primary_rays"].get<std::uint64_t>());
    EXPECT_GE(bands, static_cast<std::uint64_t>(ranks));  // at least as many bands as ranks at this size
    EXPECT_GE(j["imbalance"].get<double>(), 1.0);
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, MpiScene, ::testing::ValuesIn(example_scenes()),
                         [](const auto& info) { return info.param.stem().string(); });

TEST_F(Mpi, BadSceneIsExitThreeWithOneMessage) {
  const fs::path bad = dir_ / "bad.json";
  std::ofstream(bad) << R"({"format": "phongcl-scene/1", "camera": {"eye": [0, 0, 3], "target": [0, 0, 0],
    "up": [0, 1, 0], "fov_y": 40, "width": 16, "height": 12, "colour": 1}, "materials": {}, "objects": [],
    "lights": []})";
  for (int ranks : {2, 3}) {
    const ProcessRun r =
        run(mpirun(ranks) + binary() + " render " + bad.string() + " -o " + (dir_ / "out.png").string());
    EXPECT_EQ(r.code, 3) << r.output;
    std::istringstream lines(r.output);
    std::string line;
    int messages = 0;
    while (std::getline(lines, line))
      if (line.rfind("phongcl:", 0) == 0) {
        ++messages;
        EXPECT_NE(line.find("/camera/colour"), std::string::npos) << line;
        EXPECT_EQ(line.find("rank "), std::string::npos) << "rank 0's own message: " << line;
      }
    EXPECT_EQ(messages, 1) << r.output;
    expect_no_output();
  }
}

TEST_F(Mpi, UsageErrorIsOneMessage) {
  const ProcessRun r =
      run(mpirun(2) + binary() + " render " + (fs::path(PHONGCL_DATA_DIR) / "scenes/default.json").string() + " -o " +
          (dir_ / "out.png").string() + " --width 0");
  EXPECT_EQ(r.code, 2) << r.output;
  EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n') >= 1, true);
  std::size_t messages = 0;
  for (std::size_t at = r.output.find("phongcl: --width"); at != std::string::npos;
       at = r.output.find("phongcl: --width", at + 1))
    ++messages;
  EXPECT_EQ(messages, 1u) << r.output;
  expect_no_output();
}

// The table's rows (every column but the timing) are those of one process.
TEST_F(Mpi, SweepRowsEqualOneProcess) {
  const std::string args = " sweep " + (fs::path(PHONGCL_DATA_DIR) / "scenes/area_lights.json").string() +
                           " --width 48 --height 36 --samples 1,4,16 --sampling stratified,sobol,grid"
                           " --reference-samples 64 --repeat 1 --csv ";
  auto rows_of = [](const fs::path& csv) {
    std::ifstream in(csv);
    std::vector<std::string> rows;
    std::string line;
    while (std::getline(in, line)) {
      // sampling,samples,point_lights,shadow_rays,median_seconds,rmse,max_abs,psnr,error_target,predicted_rmse,
      // pilot_seconds: drop the two timings
      std::vector<std::string> f;
      std::stringstream s(line);
      std::string x;
      while (std::getline(s, x, ',')) f.push_back(x);
      if (f.size() != 11) return std::vector<std::string>{"malformed: " + line};
      f.erase(f.begin() + 10);
      f.erase(f.begin() + 4);
      std::string row;
      for (const auto& v : f) row += v + ",";
      rows.push_back(row);
    }
    return rows;
  };
  ProcessRun r = run(binary() + args + (dir_ / "one.csv").string());
  ASSERT_EQ(r.code, 0) << r.output;
  const auto one = rows_of(dir_ / "one.csv");
  ASSERT_EQ(one.size(), 10u);
  r = run(mpirun(3) + binary() + args + (dir_ / "np3.csv").string() + " --threads 1");
  ASSERT_EQ(r.code, 0) << r.output;
  EXPECT_EQ(rows_of(dir_ / "np3.csv"), one);
  // One table, printed once (by rank 0).
  std::size_t headers = 0;
  for (std::size_t at = r.output.find("sampling "); at != std::string::npos; at = r.output.find("sampling ", at + 1))
    ++headers;
  EXPECT_EQ(headers, 1u) << r.output;
}

fs::path slow_scene(const fs::path& dir) {
  const fs::path f = dir / "slow.json";
  std::ofstream(f) << R"({"format": "phongcl-scene/1",
    "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 1024, "height": 1024},
    "materials": {"m": {"kd": [1, 1, 1]}},
    "objects": [{"shape": "sphere", "center": [0, 0, 0], "radius": 1, "material": "m", "subdivisions": 6}],
    "lights": [{"type": "area", "shape": "rect", "corner": [-1, 3, -1], "u": [2, 0, 0], "v": [0, 0, 2],
                "radiance": [1, 1, 1], "samples": 4096, "sampling": "grid"}]})";
  return f;
}

// The pids of the processes whose parent is `parent` and whose environment says OMPI_COMM_WORLD_RANK=rank.
pid_t rank_pid(pid_t parent, int rank) {
  const std::string want = "OMPI_COMM_WORLD_RANK=" + std::to_string(rank);
  for (const auto& e : fs::directory_iterator("/proc")) {
    const std::string name = e.path().filename();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(e.path() / "stat");
    std::string line;
    std::getline(stat, line);
    const auto close = line.rfind(')');
    if (close == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != parent) continue;
    std::ifstream env(e.path() / "environ", std::ios::binary);
    std::string text((std::istreambuf_iterator<char>(env)), {});
    std::size_t at = 0;
    while (at < text.size()) {
      const std::size_t end = text.find('\0', at);
      if (text.compare(at, end - at, want) == 0) return std::stoi(name);
      if (end == std::string::npos) break;
      at = end + 1;
    }
  }
  return -1;
}

// Starts `mpirun -np 2 phongcl render slow.json`, waits until both ranks exist and two seconds more (set-up done,
// bands rendering), then sends sig to rank 1 (kill_rank) or to mpirun; returns mpirun's wait status.
int interrupt_long_render(const fs::path& dir, bool kill_rank, int sig) {
  const fs::path scene = slow_scene(dir);
  const std::string out = (dir / "out.png").string();
  const pid_t pid = fork();
  if (pid == 0) {
    execl(PHONGCL_MPIEXEC, PHONGCL_MPIEXEC, "--allow-run-as-root", "--oversubscribe", "-np", "2", PHONGCL_BINARY,
          "render", scene.c_str(), "-o", out.c_str(), "-q", "--threads", "1", nullptr);
    _exit(127);
  }
  pid_t target = -1;
  for (int i = 0; i < 300 && target < 0; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    if (rank_pid(pid, 0) > 0) target = rank_pid(pid, 1);
  }
  std::this_thread::sleep_for(std::chrono::seconds(2));
  kill(kill_rank ? target : pid, sig);
  int status = 0;
  waitpid(pid, &status, 0);
  return target > 0 ? status : -1;
}

TEST_F(Mpi, KilledRankEndsMpirunWithErrorAndNoOutput) {
  const int status = interrupt_long_render(dir_, true, SIGKILL);
  ASSERT_NE(status, -1) << "rank 1 never appeared";
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "mpirun ended without error";
  expect_no_output();
}

TEST_F(Mpi, InterruptLeavesNoOutput) {
  const int status = interrupt_long_render(dir_, false, SIGINT);
  ASSERT_NE(status, -1) << "rank 1 never appeared";
  EXPECT_FALSE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << "mpirun ended without error";
  expect_no_output();
}

}  // namespace
}  // namespace phongcl
