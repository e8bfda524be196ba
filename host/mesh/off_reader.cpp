// phongcl's strict reader for OFF (docs/FORMAT.md "Objects": [ST][C][N]OFF with integer or float vertex colours
// and vertex normals; polygons fan-triangulated from their first vertex), ASCII and binary ("OFF BINARY", Geomview's
// big-endian layout, below). Written because OpenMesh 9's OFF reader, measured on this machine (Debian 12,
// the CGAL data set):
//   - returns true with phantom faces for a truncated file and true with zero faces after a bad number, and names
//     no line;
//   - does not know comments: the six CGAL files that open with a "# Output of a CGAL tool" block, and
//     mesh_with_colors.off, fail to load; cube_poly.off and prim.off (a "# facets" line) load with zero faces;
//   - decides "float colour" from a '.' in the first colour component only and counts components by single
//     spaces, so "0 0 0.5" reads as the integer colour (0, 0, 0) and "1  0 0" as four components;
//   - ignores the header's C/N flags when reading from a stream, so it cannot be handed a cleaned-up copy;
//   - reads binary OFF little-endian and without the per-face colour count, so a Geomview (big-endian) file has no
//     face and a little-endian one with the count is misread from its second face on.
// The reader keeps OpenMesh's semantics otherwise: coordinates are rounded to float exactly as OpenMesh 9 stores
// them (it parses into Vec3f), faces with fewer than three or repeated vertices are dropped as OpenMesh's importer
// drops them, and tokens after a face's indices (face colours) are ignored. Anything after the last face the
// header declares is an error (a count that disagrees with the body). tests/unit/test_mesh_io.cpp checks that it
// agrees with OpenMesh on every CGAL OFF file OpenMesh reads correctly.
#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/mesh_readers.h"
#include "mesh/mesh_text.h"

namespace phongcl {
namespace {

using namespace mesh_text;

bool is_integer_literal(std::string_view s) {
  long long dummy = 0;
  return parse_integer(s, dummy);
}

// ----------------------------------------------------------------------------------------------------------------
// ASCII OFF: [ST][C][N]OFF, counts, vertex lines "x y z [nx ny nz] [r g b [a]] [s t]", face lines "n i0 ... [colour]".

struct Token {
  std::string_view text;
  std::size_t line = 0;  // 1-based
};

// Splits the text into lines with '#' comments removed; tokens are read across lines (like OpenMesh's stream
// reads), except that a vertex's optional fields are taken from the rest of its line (like OpenMesh's getline).
class OffTokens {
 public:
  explicit OffTokens(std::string_view text) {
    std::size_t pos = 0;
    while (pos <= text.size()) {
      std::size_t end = text.find('\n', pos);
      if (end == std::string_view::npos) end = text.size();
      std::string_view line = text.substr(pos, end - pos);
      if (const auto hash = line.find('#'); hash != std::string_view::npos) line = line.substr(0, hash);
      lines_.push_back(line);
      pos = end + 1;
    }
  }

  // The next token, or one with empty text at the end of the file.
  Token next() {
    while (line_ < lines_.size()) {
      const std::string_view l = lines_[line_];
      while (col_ < l.size() && is_space(l[col_])) ++col_;
      if (col_ < l.size()) {
        const std::size_t start = col_;
        while (col_ < l.size() && !is_space(l[col_])) ++col_;
        last_line_ = line_ + 1;
        return {l.substr(start, col_ - start), line_ + 1};
      }
      ++line_;
      col_ = 0;
    }
    return {{}, lines_.size()};
  }

  // The tokens left on the current line; moves to the start of the next line.
  std::vector<Token> rest_of_line() {
    std::vector<Token> out;
    if (line_ >= lines_.size()) return out;
    const std::size_t here = line_;
    while (line_ == here) {
      const std::string_view l = lines_[line_];
      while (col_ < l.size() && is_space(l[col_])) ++col_;
      if (col_ >= l.size()) break;
      const std::size_t start = col_;
      while (col_ < l.size() && !is_space(l[col_])) ++col_;
      out.push_back({l.substr(start, col_ - start), line_ + 1});
      last_line_ = line_ + 1;
    }
    ++line_;
    col_ = 0;
    return out;
  }

  std::size_t line() const { return std::min(line_ + 1, lines_.size()); }
  std::size_t last_line() const { return std::max<std::size_t>(last_line_, 1); }  // of the last token read
  bool at_end() const { return line_ >= lines_.size(); }

 private:
  static bool is_space(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\f' || c == '\v'; }
  std::vector<std::string_view> lines_;
  std::size_t line_ = 0, col_ = 0, last_line_ = 0;
};

class OffReader {
 public:
  explicit OffReader(const Source& src) : src_(src), tokens_(src.bytes) {}

  void read(TriMesh& mesh) {
    read_header();
    if (binary_) {
      read_binary(mesh);
      return;
    }
    read_counts();
    read_vertices(mesh);
    read_faces(mesh);
  }

 private:
  [[noreturn]] void fail_tok(const Token& t, const std::string& what) const { fail_line(src_, t.line, what); }

  Token need(const char* what_is_expected, const std::string& context) {
    Token t = tokens_.next();
    if (t.text.empty())
      fail_line(src_, tokens_.last_line(), "the file ends early: expected " + std::string(what_is_expected) + context);
    return t;
  }

  void read_header() {
    const Token t = tokens_.next();
    if (t.text.empty()) fail(src_, "empty OFF file");
    std::string_view k = t.text;
    if (k.size() < 3 || k.substr(k.size() - 3) != "OFF")
      fail_tok(t, "not an OFF file: the first word is " + mesh_text::quoted(k) + ", expected [ST][C][N]OFF");
    std::string_view prefix = k.substr(0, k.size() - 3);
    if (prefix.substr(0, 2) == "ST") texcoords_ = true, prefix.remove_prefix(2);
    if (!prefix.empty() && prefix.front() == 'C') colors_ = true, prefix.remove_prefix(1);
    if (!prefix.empty() && prefix.front() == 'N') normals_ = true, prefix.remove_prefix(1);
    if (!prefix.empty())
      fail_tok(t, "unsupported OFF variant " + mesh_text::quoted(k) + " (only [ST][C][N]OFF in 3 dimensions)");
    header_rest_ = tokens_.rest_of_line();
    if (!header_rest_.empty() && header_rest_.front().text == "BINARY") binary_ = true;
  }

  void read_counts() {
    // The counts may share the keyword's line ("OFF 8 12 0") or follow on the next one.
    std::vector<Token> counts = header_rest_;
    if (counts.empty()) {
      while (counts.empty() && !tokens_.at_end()) counts = tokens_.rest_of_line();
    }
    if (counts.empty()) fail_line(src_, tokens_.last_line(), "the file ends before the vertex and face counts");
    if (counts.size() < 2 || counts.size() > 3)
      fail_tok(counts.front(), "expected the counts 'vertices faces edges' on one line, found " +
                                   std::to_string(counts.size()) + " word(s)");
    long long c[2] = {0, 0};
    for (int i = 0; i < 2; ++i) {
      if (!parse_integer(counts[i].text, c[i]) || c[i] < 0 || c[i] > std::numeric_limits<std::int32_t>::max())
        fail_tok(counts[i],
                 std::string("bad ") + (i == 0 ? "vertex" : "face") + " count " + mesh_text::quoted(counts[i].text));
    }
    long long edges = 0;
    if (counts.size() == 3 && !parse_integer(counts[2].text, edges))
      fail_tok(counts[2], "bad edge count " + mesh_text::quoted(counts[2].text));
    n_vertices_ = static_cast<std::size_t>(c[0]);
    n_faces_ = static_cast<std::size_t>(c[1]);
    // A vertex takes at least 6 bytes ("0 0 0" and a separator), a face at least 2: a header announcing more than
    // the file can hold fails here, before anything is reserved for it.
    const std::uint64_t size = src_.bytes.size() + 1;
    if (!fits(n_vertices_, 6, size) || !fits(n_faces_, 2, size) || n_vertices_ * 6 + n_faces_ * 2 > size)
      fail_tok(counts.front(), "the header announces " + std::to_string(n_vertices_) + " vertices and " +
                                   std::to_string(n_faces_) + " faces, more than the file's " +
                                   std::to_string(src_.bytes.size()) + " bytes can hold");
  }

  // A coordinate as OpenMesh 9 stores it: parsed, then rounded to float.
  double coordinate(const Token& t, const char* what) const {
    double v = 0.0;
    if (!parse_double(t.text, v))
      fail_tok(t, std::string("bad ") + what + " " + mesh_text::quoted(t.text) + " (not a finite number)");
    if (std::fabs(v) > FLT_MAX)
      fail_tok(t, std::string(what) + " " + mesh_text::quoted(t.text) + " out of float range");
    return static_cast<double>(static_cast<float>(v));
  }

  void read_vertices(TriMesh& mesh) {
    mesh.positions.reserve(n_vertices_);  // bounded by the file's size (read_counts)
    if (colors_) mesh.colors.reserve(mesh.positions.capacity());
    if (normals_) mesh.normals.reserve(mesh.positions.capacity());
    int colour_kind = 0;  // 0 none seen yet, 1 integer, 2 float
    std::size_t colour_kind_line = 0;
    for (std::size_t i = 0; i < n_vertices_; ++i) {
      const std::string ctx = " (vertex " + std::to_string(i) + " of " + std::to_string(n_vertices_) + ")";
      glm::dvec3 p;
      std::size_t line = 0;  // the line of the last coordinate: the vertex's optional fields follow on it
      for (int a = 0; a < 3; ++a) {
        const Token t = need("a coordinate", ctx);
        p[a] = coordinate(t, "coordinate");
        line = t.line;
      }
      mesh.positions.push_back(p);
      const std::vector<Token> rest = tokens_.rest_of_line();
      std::size_t at = 0;
      if (normals_) {
        if (rest.size() < 3) fail_line(src_, line, "expected a normal 'nx ny nz' after the coordinates" + ctx);
        glm::dvec3 n;
        for (int a = 0; a < 3; ++a) n[a] = coordinate(rest[at++], "normal component");
        mesh.normals.push_back(n);
      }
      std::size_t left = rest.size() - at;
      if (texcoords_) {
        if (left < 2) fail_line(src_, line, "expected texture coordinates 's t' at the end of the line" + ctx);
        for (std::size_t k = rest.size() - 2; k < rest.size(); ++k) (void)coordinate(rest[k], "texture coordinate");
        left -= 2;
      }
      if (colors_) {
        if (left != 3 && left != 4)
          fail_line(src_, line,
                    "expected a colour 'r g b' or 'r g b a', found " + std::to_string(left) + " value(s)" + ctx);
        // Integer colours are bytes (0..255, divided by 255); a colour written with any non-integer component is a
        // float colour, used as it is (rounded to float as OpenMesh stores it). Alpha is checked, then ignored.
        bool integer = true;
        for (std::size_t k = 0; k < left; ++k) integer = integer && is_integer_literal(rest[at + k].text);
        const int kind = integer ? 1 : 2;
        if (colour_kind != 0 && kind != colour_kind)
          fail_line(src_, line,
                    std::string("mixes ") + (integer ? "an integer" : "a float") + " colour with the " +
                        (integer ? "float" : "integer") + " colours of line " + std::to_string(colour_kind_line) + ctx);
        if (colour_kind == 0) colour_kind = kind, colour_kind_line = line;
        glm::dvec3 c;
        for (std::size_t k = 0; k < left; ++k) {
          const Token& t = rest[at + k];
          double v = 0.0;
          if (integer) {
            long long b = 0;
            parse_integer(t.text, b);
            if (b < 0 || b > 255)
              fail_tok(t, "integer colour component " + mesh_text::quoted(t.text) + " outside 0..255" + ctx);
            v = static_cast<double>(b) / 255.0;
          } else {
            v = coordinate(t, "colour component");
            if (v < 0.0) fail_tok(t, "negative colour component " + mesh_text::quoted(t.text) + ctx);
          }
          if (k < 3) c[static_cast<int>(k)] = v;
        }
        mesh.colors.push_back(c);
      }
      // Anything else on a plain OFF vertex line is ignored, as OpenMesh does.
    }
  }

  void read_faces(TriMesh& mesh) {
    mesh.triangles.reserve(n_faces_);
    std::vector<std::uint32_t> face;
    for (std::size_t f = 0; f < n_faces_; ++f) {
      const std::string ctx = " (face " + std::to_string(f) + " of " + std::to_string(n_faces_) + ")";
      const Token nt = need("a face's vertex count", ctx);
      long long n = 0;
      if (!parse_integer(nt.text, n) || n < 0)
        fail_tok(nt, "bad face vertex count " + mesh_text::quoted(nt.text) + ctx);
      face.clear();
      for (long long k = 0; k < n; ++k) {
        const Token it = need("a vertex index", ctx);
        long long idx = 0;
        if (!parse_integer(it.text, idx)) fail_tok(it, "bad vertex index " + mesh_text::quoted(it.text) + ctx);
        if (idx < 0 || static_cast<unsigned long long>(idx) >= n_vertices_)
          fail_tok(it, "vertex index " + std::to_string(idx) + " out of range (the file has " +
                           std::to_string(n_vertices_) + " vertices)" + ctx);
        face.push_back(static_cast<std::uint32_t>(idx));
      }
      (void)tokens_.rest_of_line();  // an optional face colour: ignored
      // OpenMesh's importer drops faces with fewer than three vertices or a repeated vertex; so do we.
      append_face(mesh, face);
    }
    // Anything after the last face the header declares means the counts disagree with the body (CGAL's prim.off
    // has one face more than its header says: OpenMesh and earlier phongcl dropped that face without a word).
    const Token extra = tokens_.next();
    if (!extra.text.empty())
      fail_tok(extra, mesh_text::quoted(extra.text) + " after the last of the " + std::to_string(n_faces_) +
                          " faces the header declares (the counts disagree with the body, or trailing garbage)");
  }

  // ---- binary OFF ------------------------------------------------------------------------------------------------
  // Geomview's binary OFF: after the "[ST][C][N]OFF BINARY" line, big-endian 32-bit values: the counts (vertices,
  // faces, edges), then per vertex x y z [nx ny nz] [r g b a] [s t] as floats, then per face the vertex count n,
  // n indices and a colour of k floats preceded by k (0 ... 4) as integers. Float colours are used as they are.

  std::uint32_t be32(std::size_t& pos, const std::string& what) const {
    if (pos + 4 > src_.bytes.size()) fail_byte(src_, pos, "the file ends early: expected " + what);
    unsigned char b[4];
    std::memcpy(b, src_.bytes.data() + pos, 4);
    pos += 4;
    return std::uint32_t(b[0]) << 24 | std::uint32_t(b[1]) << 16 | std::uint32_t(b[2]) << 8 | std::uint32_t(b[3]);
  }
  std::int32_t be_int(std::size_t& pos, const std::string& what) const {
    const std::uint32_t u = be32(pos, what);
    std::int32_t i;
    std::memcpy(&i, &u, 4);
    return i;
  }
  float be_float(std::size_t& pos, const std::string& what) const {
    const std::size_t at = pos;
    const std::uint32_t u = be32(pos, what);
    float f;
    std::memcpy(&f, &u, 4);
    if (!std::isfinite(f)) fail_byte(src_, at, what + " is not a finite float");
    return f;
  }

  void read_binary(TriMesh& mesh) {
    if (header_rest_.size() != 1) fail_tok(header_rest_.front(), "expected the binary data on the line after 'BINARY'");
    const std::string_view b = src_.bytes;
    const std::size_t newline = b.find('\n', static_cast<std::size_t>(header_rest_.front().text.data() - b.data()));
    if (newline == std::string_view::npos) fail(src_, "binary OFF: the file ends after 'BINARY'");
    std::size_t pos = newline + 1;
    const std::size_t counts_at = pos;
    const std::int32_t nv = be_int(pos, "the vertex count"), nf = be_int(pos, "the face count");
    (void)be_int(pos, "the edge count");
    const std::uint64_t vertex_bytes = 4 * (3 + (normals_ ? 3 : 0) + (colors_ ? 4 : 0) + (texcoords_ ? 2 : 0));
    if (nv < 0 || nf < 0 || !fits(std::uint64_t(nv) * vertex_bytes + std::uint64_t(nf) * 8, 1, b.size() - pos))
      fail_byte(src_, counts_at,
                "the header announces " + std::to_string(nv) + " vertices and " + std::to_string(nf) +
                    " faces, more than the " + std::to_string(b.size() - pos) + " bytes after it can hold");
    mesh.positions.reserve(static_cast<std::size_t>(nv));
    for (std::int32_t i = 0; i < nv; ++i) {
      const std::string ctx = " of vertex " + std::to_string(i) + " of " + std::to_string(nv);
      glm::dvec3 p, n, c;
      for (int a = 0; a < 3; ++a) p[a] = be_float(pos, "a coordinate" + ctx);
      mesh.positions.push_back(p);
      if (normals_) {
        for (int a = 0; a < 3; ++a) n[a] = be_float(pos, "a normal component" + ctx);
        mesh.normals.push_back(n);
      }
      if (colors_) {
        for (int a = 0; a < 4; ++a) {
          const std::size_t at = pos;
          const float v = be_float(pos, "a colour component" + ctx);
          if (v < 0.0f) fail_byte(src_, at, "negative colour component" + ctx);
          if (a < 3) c[a] = v;  // alpha is ignored
        }
        mesh.colors.push_back(c);
      }
      if (texcoords_) {
        for (int a = 0; a < 2; ++a) (void)be_float(pos, "a texture coordinate" + ctx);
      }
    }
    mesh.triangles.reserve(static_cast<std::size_t>(nf));
    std::vector<std::uint32_t> face;
    for (std::int32_t f = 0; f < nf; ++f) {
      const std::string ctx = " (face " + std::to_string(f) + " of " + std::to_string(nf) + ")";
      const std::size_t n_at = pos;
      const std::int32_t n = be_int(pos, "a face's vertex count" + ctx);
      if (n < 0) fail_byte(src_, n_at, "bad face vertex count " + std::to_string(n) + ctx);
      if (!fits(std::uint64_t(n) + 1, 4, b.size() - pos))
        fail_byte(src_, n_at,
                  "the file ends early: a face of " + std::to_string(n) + " vertices runs past its end" + ctx);
      face.clear();
      for (std::int32_t k = 0; k < n; ++k) {
        const std::size_t at = pos;
        const std::int32_t idx = be_int(pos, "a vertex index" + ctx);
        if (idx < 0 || idx >= nv)
          fail_byte(src_, at,
                    "vertex index " + std::to_string(idx) + " out of range (the file has " + std::to_string(nv) +
                        " vertices)" + ctx);
        face.push_back(static_cast<std::uint32_t>(idx));
      }
      const std::size_t k_at = pos;
      const std::int32_t k = be_int(pos, "a face's colour count" + ctx);
      if (k < 0 || k > 4) fail_byte(src_, k_at, "face colour count " + std::to_string(k) + " outside 0 ... 4" + ctx);
      for (std::int32_t j = 0; j < k; ++j) (void)be_float(pos, "a face colour component" + ctx);
      append_face(mesh, face);
    }
    if (pos != b.size())
      fail_byte(src_, pos,
                std::to_string(b.size() - pos) + " byte(s) after the last of the " + std::to_string(nf) +
                    " faces the header declares (the counts disagree with the body, or trailing garbage)");
  }

  const Source& src_;
  OffTokens tokens_;
  std::vector<Token> header_rest_;
  bool texcoords_ = false, colors_ = false, normals_ = false, binary_ = false;
  std::size_t n_vertices_ = 0, n_faces_ = 0;
};

}  // namespace

TriMesh read_off(const Source& src) {
  TriMesh mesh;
  OffReader(src).read(mesh);
  if (mesh.triangles.empty()) fail(src, "the mesh has no face");
  return mesh;
}

}  // namespace phongcl
