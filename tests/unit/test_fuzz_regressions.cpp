// Replays the fuzz targets' inputs (fuzz/README.md) through the same entry as the libFuzzer targets
// (fuzz/fuzz_entry.h): every seed in fuzz/seeds/TARGET is read without an error, and every input kept in
// fuzz/regressions/TARGET (one that once crashed, hung or tripped a sanitizer) is read or refused with an
// InputError, nothing else. Runs in the ordinary and the sanitizer builds.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include "fuzz/fuzz_entry.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;

std::string read_bytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return std::move(ss).str();
}

const char* const targets[] = {"scene", "obj", "off", "ply", "stl"};

TEST(FuzzInputs, SeedsAreRead) {
  std::size_t n = 0;
  for (const char* t : targets) {
    const fs::path dir = fs::path(PHONGCL_SOURCE_DIR) / "fuzz" / "seeds" / t;
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      SCOPED_TRACE(e.path().string());
      EXPECT_TRUE(fuzz::read_one(t, read_bytes(e.path())));
      ++n;
    }
  }
  EXPECT_GE(n, 10u);
}

TEST(FuzzInputs, RegressionsAreReadOrRefusedAsInput) {
  for (const char* t : targets) {
    const fs::path dir = fs::path(PHONGCL_SOURCE_DIR) / "fuzz" / "regressions" / t;
    if (!fs::exists(dir)) continue;
    for (const auto& e : fs::directory_iterator(dir)) {
      SCOPED_TRACE(e.path().string());
      EXPECT_NO_THROW((void)fuzz::read_one(t, read_bytes(e.path())));  // InputError is caught inside read_one
    }
  }
}

}  // namespace
}  // namespace phongcl
