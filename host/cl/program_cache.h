// phongcl's own cache of OpenCL program binaries (clGetProgramInfo CL_PROGRAM_BINARIES), keyed by the kernel
// source, the build options and the device and driver. PoCL caches compiled programs too, but to find its entry it
// runs Clang's preprocessor over the source on every start (measured: most of a warm tiny render's build_kernels);
// a binary found here is built with clCreateProgramWithBinary, which skips that. The folder is
// $PHONGCL_CACHE_DIR, else $POCL_CACHE_DIR/phongcl (so that emptying PoCL's cache gives a cold start), else
// $XDG_CACHE_HOME/phongcl or ~/.cache/phongcl; PHONGCL_CACHE_DIR=off disables it. Failures to read or write
// are silent: the cache only ever saves time, a bad entry is rebuilt from source.
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace phongcl {

std::optional<std::filesystem::path> program_cache_dir();

// A file name for the entry of these inputs (a 64-bit FNV-1a hash of them, in hex).
std::string program_cache_key(const std::string& source, const std::string& options, const std::string& device,
                              const std::string& driver_version);

std::optional<std::vector<unsigned char>> load_program_binary(const std::string& key);
void store_program_binary(const std::string& key, const std::vector<unsigned char>& binary);

}  // namespace phongcl
