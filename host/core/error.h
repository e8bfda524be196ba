// Error kinds and their exit codes (README "Commands": 1 internal, 2 usage, 3 bad input, 4 kernel build, 5 OpenCL
// runtime or no device). Only main() catches; everything else throws one of these.
#pragma once
#include <stdexcept>
#include <string>

namespace phongcl {

enum ExitCode : int {
  exit_ok = 0,
  exit_internal = 1,
  exit_usage = 2,
  exit_input = 3,
  exit_kernel_build = 4,
  exit_device = 5,
};

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
  virtual int exit_code() const = 0;
};

// The user's input: a scene, mesh or image file. The message names the file and the JSON path or line.
class InputError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return exit_input; }
};

// Command-line usage that CLI11 itself cannot reject (e.g. --width 0).
class UsageError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return exit_usage; }
};

// The OpenCL program failed to build: the message holds the options and the full build log.
class KernelBuildError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return exit_kernel_build; }
};

// The OpenCL runtime failed or no platform/device exists: the message names the call and the error code's name.
class DeviceError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return exit_device; }
};

// A broken invariant: a bug in phongcl, never the user's fault.
class InvariantError : public Error {
 public:
  using Error::Error;
  int exit_code() const override { return exit_internal; }
};

[[noreturn]] void fail_invariant(const char* expr, const char* file, int line, const std::string& message);

}  // namespace phongcl

// Always on, also in Release builds.
#define PHONGCL_CHECK(cond, message)                                                  \
  do {                                                                                \
    if (!(cond)) ::phongcl::fail_invariant(#cond, __FILE__, __LINE__, (message));     \
  } while (0)
