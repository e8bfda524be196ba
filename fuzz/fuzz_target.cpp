// One libFuzzer target per reader: compiled once for each with PHONGCL_FUZZ_TARGET set to "scene", "obj", "off",
// "ply" or "stl" (fuzz/CMakeLists.txt).
#include <cstddef>
#include <cstdint>

#include "fuzz/fuzz_entry.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  (void)phongcl::fuzz::read_one(PHONGCL_FUZZ_TARGET, {reinterpret_cast<const char*>(data), size});
  return 0;
}
