// The program's version and the git commit it was built from (for --stats and bench JSON). Defined in a file that
// CMake generates (cmake/version.cpp.in), so a new commit recompiles that one file, not the whole library.
#pragma once

namespace phongcl {

const char* version_string();
const char* git_commit();

}  // namespace phongcl
