// What each fuzz target does with one input (fuzz/README.md): the bytes go to the reader as a file's contents
// would. A reader may accept the input or reject it with InputError (the user's input, exit code 3); anything else
// escaping it (another exception, a crash, a sanitizer report, a hang) is a bug. Shared by the libFuzzer targets
// and by tests/unit/test_fuzz_regressions.cpp, which replays every input kept under fuzz/regressions/.
#pragma once
#include <string>
#include <string_view>

#include "core/error.h"
#include "mesh/mesh_readers.h"
#include "scene/scene_reader.h"

namespace phongcl::fuzz {

// target: "scene", "obj", "off", "ply" or "stl". Returns whether the reader accepted the input.
inline bool read_one(std::string_view target, std::string_view bytes) {
  try {
    if (target == "scene") {
      // Relative mesh paths resolve against a folder that does not exist; the reader never opens them.
      (void)parse_scene(std::string(bytes), "/nonexistent-fuzz-dir", "fuzz.json");
      return true;
    }
    const mesh_text::Source src{bytes, "fuzz." + std::string(target)};
    if (target == "obj")
      (void)read_obj(src);
    else if (target == "ply")
      (void)read_ply(src);
    else if (target == "stl")
      (void)read_stl(src);
    else if (target == "off")
      (void)read_off(src);
    return true;
  } catch (const InputError&) {
    return false;
  }
}

}  // namespace phongcl::fuzz
