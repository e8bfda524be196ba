// Out-of-line part of the invariant check macro (core/error.h).
#include "core/error.h"

namespace phongcl {
void fail_invariant(const char* expr, const char* file, int line, const std::string& message) {
  throw InvariantError(std::string("internal error: check failed: ") + expr + " at " + file + ":" +
                       std::to_string(line) + (message.empty() ? "" : ": " + message));
}
}  // namespace phongcl
