// The CPU device's thread count (cl/device_threads.h).
#include "cl/device_threads.h"

#include <cstdlib>
#include <string>

namespace phongcl {

void limit_device_threads(int threads) {
  const std::string n = std::to_string(threads);
  ::setenv("POCL_MAX_PTHREAD_COUNT", n.c_str(), 1);
  ::setenv("POCL_CPU_MAX_CU_COUNT", n.c_str(), 1);
}

}  // namespace phongcl
