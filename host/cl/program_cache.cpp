// The program-binary cache (cl/program_cache.h).
#include "cl/program_cache.h"

#include <unistd.h>

#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <system_error>

namespace phongcl {
namespace fs = std::filesystem;

std::optional<fs::path> program_cache_dir() {
  const auto env = [](const char* name) -> std::string {
    const char* v = std::getenv(name);
    return v ? v : "";
  };
  const std::string own = env("PHONGCL_CACHE_DIR");
  if (own == "off") return std::nullopt;
  if (!own.empty()) return fs::path(own);
  if (!env("POCL_CACHE_DIR").empty()) return fs::path(env("POCL_CACHE_DIR")) / "phongcl";
  if (!env("XDG_CACHE_HOME").empty()) return fs::path(env("XDG_CACHE_HOME")) / "phongcl";
  if (!env("HOME").empty()) return fs::path(env("HOME")) / ".cache" / "phongcl";
  return std::nullopt;
}

std::string program_cache_key(const std::string& source, const std::string& options, const std::string& device,
                              const std::string& driver_version) {
  std::uint64_t h = 14695981039346656037ull;  // FNV-1a, 64 bits
  const auto mix = [&](const std::string& s) {
    for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
    h = (h ^ 0xffu) * 1099511628211ull;  // a separator, so that ("ab", "c") and ("a", "bc") differ
  };
  mix(source);
  mix(options);
  mix(device);
  mix(driver_version);
  char buf[32];
  std::snprintf(buf, sizeof buf, "%016llx.bin", static_cast<unsigned long long>(h));
  return buf;
}

std::optional<std::vector<unsigned char>> load_program_binary(const std::string& key) {
  const auto dir = program_cache_dir();
  if (!dir) return std::nullopt;
  std::ifstream in(*dir / key, std::ios::binary);
  if (!in) return std::nullopt;
  std::vector<unsigned char> bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (in.bad() || bytes.empty()) return std::nullopt;
  return bytes;
}

void store_program_binary(const std::string& key, const std::vector<unsigned char>& binary) {
  const auto dir = program_cache_dir();
  if (!dir || binary.empty()) return;
  std::error_code ec;
  fs::create_directories(*dir, ec);
  // Written under a temporary name and renamed: a concurrent reader sees the whole entry or none.
  const fs::path tmp = *dir / (key + ".tmp-" + std::to_string(::getpid()));
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out) return;
    out.write(reinterpret_cast<const char*>(binary.data()), static_cast<std::streamsize>(binary.size()));
    if (!out.flush()) {
      out.close();
      fs::remove(tmp, ec);
      return;
    }
  }
  fs::rename(tmp, *dir / key, ec);
  if (ec) fs::remove(tmp, ec);
}

}  // namespace phongcl
