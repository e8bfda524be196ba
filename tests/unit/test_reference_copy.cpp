// tests/data/reference/ is a copy of the conformance references that the independent implementation of the format
// publishes beside the repository, in ../shared/reference/ (scenes, EXR, PNG, pixel tables, README, meshes). The
// copy lets a clone without that folder run the conformance tests; this test keeps it from drifting: where the
// folder exists, both hold the same files, byte for byte. Its meshes/bunny00.off and fandisk.off are links into
// data/cgal/ (CGAL's meshes, data/fetch_meshes.sh), so they are compared as fetched.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <set>
#include <string>

namespace phongcl {
namespace {

namespace fs = std::filesystem;

std::string bytes_of(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

// Every regular file below root (links followed), as paths relative to root.
std::set<fs::path> files_below(const fs::path& root) {
  std::set<fs::path> out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (fs::is_regular_file(e.path()) || fs::is_symlink(e.path())) out.insert(e.path().lexically_relative(root));
  return out;
}

}  // namespace

TEST(ReferenceCopy, EqualsTheSharedReferencesByteForByte) {
  const fs::path shared = PHONGCL_SHARED_DIR "/reference";
  const fs::path copy = PHONGCL_REFERENCE_DIR;
  if (!fs::is_directory(shared))
    GTEST_SKIP() << shared << " is absent (a clone on its own has no ../shared): nothing to compare. Where it exists "
                 << "this test checks that the copy in tests/data/reference/ still equals it byte for byte, so "
                    "the conformance tests keep testing against the published references.";
  const std::set<fs::path> want = files_below(shared), have = files_below(copy);
  ASSERT_GT(want.size(), 20u) << shared;
  for (const fs::path& f : want) EXPECT_TRUE(have.count(f)) << f << " is in " << shared << " but not in the copy";
  for (const fs::path& f : have) EXPECT_TRUE(want.count(f)) << f << " is in the copy but not in " << shared;
  for (const fs::path& f : want) {
    if (!have.count(f)) continue;
    ASSERT_TRUE(fs::exists(copy / f)) << copy / f << " links to a missing file: run data/fetch_meshes.sh";
    EXPECT_TRUE(bytes_of(shared / f) == bytes_of(copy / f)) << f << " differs between " << shared << " and " << copy;
  }
}

}  // namespace phongcl
