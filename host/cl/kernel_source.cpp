// Inlines kernel #includes with #line markers (cl/kernel_source.h).
#include "cl/kernel_source.h"

#include <fstream>
#include <set>
#include <sstream>

#include "cl/embedded_kernels.h"
#include "core/error.h"

namespace phongcl {
namespace {

struct Loader {
  const std::optional<std::filesystem::path>& dir;
  std::set<std::string> included;  // each file once (headers are include-guarded anyway)

  std::string read(const std::string& path) const {
    if (dir) {
      std::ifstream in(*dir / path, std::ios::binary);
      if (!in) throw InputError((*dir / path).string() + ": cannot read kernel file");
      std::ostringstream s;
      s << in.rdbuf();
      return s.str();
    }
    for (const auto& f : embedded_kernels())
      if (path == f.path) return f.text;
    throw InvariantError("kernel file not embedded: " + path);
  }

  // Paths in #include are relative to the including file's folder.
  void expand(const std::string& path, std::string& out) {
    if (!included.insert(path).second) return;
    const std::string text = read(path);
    const std::string folder = std::filesystem::path(path).parent_path().string();
    std::istringstream in(text);
    std::string line;
    int number = 0;
    out += "#line 1 \"" + path + "\"\n";
    while (std::getline(in, line)) {
      ++number;
      const auto first = line.find_first_not_of(" \t");
      if (first != std::string::npos && line.compare(first, 8, "#include") == 0) {
        const auto a = line.find('"'), b = line.rfind('"');
        if (a != std::string::npos && b > a) {
          const std::string name = line.substr(a + 1, b - a - 1);
          expand(folder.empty() ? name : folder + "/" + name, out);
          out += "#line " + std::to_string(number + 1) + " \"" + path + "\"\n";
          continue;
        }
      }
      out += line;
      out += '\n';
    }
  }
};

}  // namespace

std::string assemble_kernel_source(const std::string& entry, const std::optional<std::filesystem::path>& kernel_dir) {
  Loader loader{kernel_dir, {}};
  std::string out;
  loader.expand(entry, out);
  return out;
}

}  // namespace phongcl
