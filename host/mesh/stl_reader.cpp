// phongcl's strict STL reader, ASCII and binary (docs/FORMAT.md "Objects": triangles keep their vertex order; STL
// stores neither vertex colours nor vertex normals, so "file" normals are an error for it).
//
// Why not a library: measured on this machine, Assimp 5.2 reads a binary STL with a NaN coordinate without a word
// (and names no offset for what it rejects); OpenMesh 9 reads whatever follows "outer loop" as three vertices and
// ignores the rest of the file's structure. The reader below:
//   - takes a file as ASCII when it starts with "solid" and its first 512 bytes are text, as binary when its size is
//     exactly 84 + 50 n bytes for the n in its header (OpenMesh's test), and otherwise says why it is neither;
//   - ASCII: solid [name] { facet normal nx ny nz  outer loop  vertex x y z (three times)  endloop  endfacet }
//     endsolid [name], keywords in any case, one or more solids, nothing after the last; every number a finite
//     float (the facet normal must be a number but is not used);
//   - binary: the header's triangle count must match the file's size; coordinates finite (the facet normal and
//     the attribute bytes are not used);
//   - merges vertices as OpenMesh 9 does (a map of float positions whose comparison treats coordinates closer than
//     FLT_MIN as equal), numbers them in order of first appearance, and drops triangles that name a vertex twice.
// Errors name the line (ASCII) or the byte offset (binary).
#include <array>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/mesh_readers.h"
#include "mesh/mesh_text.h"

namespace phongcl {
namespace {

using namespace mesh_text;

using Vec3f = std::array<float, 3>;

// OpenMesh 9's STL vertex map order (STLReader.cc, CmpVec with eps = FLT_MIN).
struct CmpVec {
  bool operator()(const Vec3f& a, const Vec3f& b) const {
    constexpr float eps = FLT_MIN;
    if (std::fabs(a[0] - b[0]) <= eps) {
      if (std::fabs(a[1] - b[1]) <= eps) return a[2] < b[2] - eps;
      return a[1] < b[1] - eps;
    }
    return a[0] < b[0] - eps;
  }
};

class Merger {
 public:
  explicit Merger(TriMesh& mesh) : mesh_(mesh) {}
  void triangle(const Vec3f (&v)[3]) {
    std::uint32_t idx[3];
    for (int k = 0; k < 3; ++k) {
      const auto [it, added] = map_.try_emplace(v[k], static_cast<std::uint32_t>(mesh_.positions.size()));
      if (added) mesh_.positions.push_back({v[k][0], v[k][1], v[k][2]});
      idx[k] = it->second;
    }
    if (idx[0] != idx[1] && idx[0] != idx[2] && idx[1] != idx[2]) mesh_.triangles.push_back({idx[0], idx[1], idx[2]});
  }

 private:
  TriMesh& mesh_;
  std::map<Vec3f, std::uint32_t, CmpVec> map_;
};

bool iequal(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

// Tokens across lines, each with its line number.
class Words {
 public:
  explicit Words(std::string_view text) : lines_(text) {}
  // The next word, or "" at the end of the text.
  std::string_view next() {
    while (!started_ || at_ >= lines_.tokens().size()) {
      if (!lines_.next()) {
        done_ = true;
        return {};
      }
      started_ = true;
      at_ = 0;
    }
    line_ = lines_.number();
    return lines_.tokens()[at_++];
  }
  // Skips the rest of the current line (a solid's name).
  void skip_line() { at_ = lines_.tokens().size(); }
  std::size_t line() const { return done_ ? lines_.number() : line_; }

 private:
  Lines lines_;
  std::size_t at_ = 0, line_ = 1;
  bool started_ = false, done_ = false;
};

class AsciiStl {
 public:
  AsciiStl(const Source& src, TriMesh& mesh) : src_(src), words_(src.bytes), merge_(mesh) {}

  void read() {
    std::size_t solids = 0;
    for (;;) {
      const std::string_view w = words_.next();
      if (w.empty()) break;
      if (!iequal(w, "solid"))
        fail_line(src_, words_.line(), "expected 'solid' (or the end of the file), found " + mesh_text::quoted(w));
      ++solids;
      words_.skip_line();  // the solid's name
      for (;;) {
        const std::string_view k = need("'facet' or 'endsolid'");
        if (iequal(k, "endsolid")) {
          words_.skip_line();
          break;
        }
        if (!iequal(k, "facet"))
          fail_line(src_, words_.line(), "expected 'facet' or 'endsolid', found " + mesh_text::quoted(k));
        keyword("normal");
        for (int a = 0; a < 3; ++a) (void)number("a facet normal component");
        keyword("outer");
        keyword("loop");
        Vec3f v[3];
        for (auto& p : v) {
          keyword("vertex");
          for (int a = 0; a < 3; ++a) p[static_cast<std::size_t>(a)] = number("a vertex coordinate");
        }
        keyword("endloop");
        keyword("endfacet");
        merge_.triangle(v);
      }
    }
    if (solids == 0) fail(src_, "empty STL file");
  }

 private:
  std::string_view need(const std::string& what) {
    const std::string_view w = words_.next();
    if (w.empty()) fail_line(src_, words_.line(), "the file ends early: expected " + what);
    return w;
  }
  void keyword(const char* k) {
    const std::string_view w = need(std::string("'") + k + "'");
    if (!iequal(w, k))
      fail_line(src_, words_.line(), std::string("expected '") + k + "', found " + mesh_text::quoted(w));
  }
  float number(const char* what) {
    const std::string_view w = need(what);
    float f = 0.0f;
    if (!parse_float(w, f))
      fail_line(src_, words_.line(), std::string("bad ") + what + " " + mesh_text::quoted(w) + " (not a finite float)");
    return f;
  }

  const Source& src_;
  Words words_;
  Merger merge_;
};

std::uint32_t le32(const char* p) {
  unsigned char b[4];
  std::memcpy(b, p, 4);
  return std::uint32_t(b[0]) | std::uint32_t(b[1]) << 8 | std::uint32_t(b[2]) << 16 | std::uint32_t(b[3]) << 24;
}
float lefloat(const char* p) {
  const std::uint32_t u = le32(p);
  float f;
  std::memcpy(&f, &u, 4);
  return f;
}

void read_binary(const Source& src, TriMesh& mesh) {
  const std::string_view b = src.bytes;
  const std::uint64_t n = le32(b.data() + 80);
  mesh.positions.reserve(n);  // n * 50 + 84 == the file's size (checked by the caller)
  mesh.triangles.reserve(n);
  Merger merge(mesh);
  for (std::uint64_t t = 0; t < n; ++t) {
    const std::size_t at = 84 + 50 * t;
    Vec3f v[3];
    for (std::size_t k = 0; k < 3; ++k)
      for (std::size_t a = 0; a < 3; ++a) {
        const std::size_t off = at + 12 + 12 * k + 4 * a;
        v[k][a] = lefloat(b.data() + off);
        if (!std::isfinite(v[k][a]))
          fail_byte(src, off,
                    "triangle " + std::to_string(t) + " of " + std::to_string(n) +
                        ": a vertex coordinate is not a finite float");
      }
    merge.triangle(v);
  }
}

// Text: starts with "solid" after white space, and its first 512 bytes hold no control byte but white space.
bool looks_ascii(std::string_view b) {
  std::size_t i = 0;
  while (i < b.size() && (is_blank(b[i]) || b[i] == '\n')) ++i;
  if (b.size() - i < 5 || !iequal(b.substr(i, 5), "solid")) return false;
  for (std::size_t k = 0; k < b.size() && k < 512; ++k) {
    const unsigned char c = static_cast<unsigned char>(b[k]);
    if (c < 0x20 && c != '\n' && c != '\r' && c != '\t' && c != '\f' && c != '\v') return false;
  }
  return true;
}

}  // namespace

TriMesh read_stl(const Source& src) {
  TriMesh mesh;
  const std::string_view b = src.bytes;
  const bool sized_binary = b.size() >= 84 && 84 + 50 * std::uint64_t(le32(b.data() + 80)) == b.size();
  // Text first: a binary file's first 512 bytes hold control bytes (its triangle count, zero normals, attribute
  // bytes), while an ASCII file's size may happen to equal 84 + 50 n.
  if (looks_ascii(b)) {
    AsciiStl(src, mesh).read();
  } else if (sized_binary) {
    read_binary(src, mesh);
  } else if (b.size() >= 84) {
    const std::uint64_t n = le32(b.data() + 80);
    fail_byte(src, 80,
              "binary STL: the header announces " + std::to_string(n) + " triangles (" + std::to_string(84 + 50 * n) +
                  " bytes) but the file has " + std::to_string(b.size()) +
                  " bytes (truncated, trailing garbage, or not an STL file)");
  } else {
    fail(src, "not an STL file: shorter than a binary STL header (84 bytes) and not ASCII 'solid ...'");
  }
  if (mesh.triangles.empty()) fail(src, "the mesh has no face");
  return mesh;
}

}  // namespace phongcl
