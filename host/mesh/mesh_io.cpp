// Mesh files into TriMesh (SCENE_FORMAT.md "Objects": OBJ, OFF, PLY, STL; polygons fan-triangulated from their
// first vertex, a triangle keeping its face's vertex order; "Materials and vertex colours": integer colours / 255,
// float colours as they are, alpha ignored; a mesh with no face is an error).
//
// OBJ, PLY, STL and binary OFF are read by OpenMesh 9 (OpenMesh::IO::read_mesh into a PolyMesh with double points,
// so that polygons keep their vertex order). ASCII OFF is read by the validating reader below instead, because
// OpenMesh 9's OFF reader, measured on this machine (DESIGN.md "Platform facts" and the CGAL data set):
//   - returns true with phantom faces for a truncated file and true with zero faces after a bad number, and names
//     no line;
//   - does not know comments: the six CGAL files that open with a "# Output of a CGAL tool" block, and
//     mesh_with_colors.off, fail to load; cube_poly.off and prim.off (a "# facets" line) load with zero faces;
//   - decides "float colour" from a '.' in the first colour component only and counts components by single
//     spaces, so "0 0 0.5" reads as the integer colour (0, 0, 0) and "1  0 0" as four components;
//   - ignores the header's C/N flags when reading from a stream, so it cannot be handed a cleaned-up copy.
// The reader below keeps OpenMesh's semantics otherwise: coordinates are rounded to float exactly as OpenMesh 9
// stores them (it parses into Vec3f), faces with fewer than three or repeated vertices are dropped as OpenMesh's
// importer drops them, and tokens after a face's indices (face colours) are ignored. tests/test_mesh_io.cpp checks
// that it agrees with OpenMesh on every CGAL OFF file OpenMesh reads correctly.
#include "mesh/mesh_io.h"

#include <algorithm>
#include <charconv>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "core/error.h"
#include "mesh/openmesh_reader.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw InputError(file.string() + ": " + what);
}
[[noreturn]] void fail_at(const fs::path& file, std::size_t line, const std::string& what) {
  throw InputError(file.string() + ":" + std::to_string(line) + ": " + what);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A missing file, a folder or an unreadable file: OpenMesh would return false without saying why.
void check_readable(const fs::path& file) {
  std::error_code ec;
  const auto st = fs::status(file, ec);
  if (ec || !fs::exists(st)) fail(file, "cannot open the mesh: no such file");
  if (fs::is_directory(st)) fail(file, "cannot open the mesh: it is a folder");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open the mesh: not readable");
}

std::string read_whole_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open the mesh: not readable");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(file, "read error");
  return std::move(ss).str();
}

// Fan triangulation from the first vertex: (v0, v1, v2), (v0, v2, v3), ... keeps the face's orientation.
void append_fan(TriMesh& mesh, const std::uint32_t* face, std::size_t n) {
  for (std::size_t k = 1; k + 1 < n; ++k) mesh.triangles.push_back({face[0], face[k], face[k + 1]});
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

bool parse_double(std::string_view s, double& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);  // istream accepts a '+', from_chars does not
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size() && std::isfinite(out);
}

bool parse_integer(std::string_view s, long long& out) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [ptr, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
  return ec == std::errc() && ptr == s.data() + s.size();
}

bool is_integer_literal(std::string_view s) {
  long long dummy = 0;
  return parse_integer(s, dummy);
}

std::string quoted(std::string_view s) { return "'" + std::string(s.substr(0, 40)) + "'"; }

class OffReader {
 public:
  OffReader(const fs::path& file, std::string_view text) : file_(file), tokens_(text) {}

  // Returns false when the file is binary OFF (left to OpenMesh).
  bool read(TriMesh& mesh) {
    read_header();
    if (binary_) return false;
    read_counts();
    read_vertices(mesh);
    read_faces(mesh);
    return true;
  }

 private:
  [[noreturn]] void fail_tok(const Token& t, const std::string& what) const { fail_at(file_, t.line, what); }

  Token need(const char* what_is_expected, const std::string& context) {
    Token t = tokens_.next();
    if (t.text.empty())
      fail_at(file_, tokens_.last_line(), "the file ends early: expected " + std::string(what_is_expected) + context);
    return t;
  }

  void read_header() {
    const Token t = tokens_.next();
    if (t.text.empty()) fail(file_, "empty OFF file");
    std::string_view k = t.text;
    if (k.size() < 3 || k.substr(k.size() - 3) != "OFF")
      fail_tok(t, "not an OFF file: the first word is " + quoted(k) + ", expected [ST][C][N]OFF");
    std::string_view prefix = k.substr(0, k.size() - 3);
    if (prefix.substr(0, 2) == "ST") texcoords_ = true, prefix.remove_prefix(2);
    if (!prefix.empty() && prefix.front() == 'C') colors_ = true, prefix.remove_prefix(1);
    if (!prefix.empty() && prefix.front() == 'N') normals_ = true, prefix.remove_prefix(1);
    if (!prefix.empty())
      fail_tok(t, "unsupported OFF variant " + quoted(k) + " (only [ST][C][N]OFF in 3 dimensions)");
    header_rest_ = tokens_.rest_of_line();
    if (!header_rest_.empty() && header_rest_.front().text == "BINARY") binary_ = true;
  }

  void read_counts() {
    // The counts may share the keyword's line ("OFF 8 12 0") or follow on the next one.
    std::vector<Token> counts = header_rest_;
    if (counts.empty()) {
      while (counts.empty() && !tokens_.at_end()) counts = tokens_.rest_of_line();
    }
    if (counts.empty()) fail_at(file_, tokens_.last_line(), "the file ends before the vertex and face counts");
    if (counts.size() < 2 || counts.size() > 3)
      fail_tok(counts.front(), "expected the counts 'vertices faces edges' on one line, found " +
                                   std::to_string(counts.size()) + " word(s)");
    long long c[2] = {0, 0};
    for (int i = 0; i < 2; ++i) {
      if (!parse_integer(counts[i].text, c[i]) || c[i] < 0 || c[i] > std::numeric_limits<std::int32_t>::max())
        fail_tok(counts[i], std::string("bad ") + (i == 0 ? "vertex" : "face") + " count " + quoted(counts[i].text));
    }
    long long edges = 0;
    if (counts.size() == 3 && !parse_integer(counts[2].text, edges))
      fail_tok(counts[2], "bad edge count " + quoted(counts[2].text));
    n_vertices_ = static_cast<std::size_t>(c[0]);
    n_faces_ = static_cast<std::size_t>(c[1]);
  }

  // A coordinate as OpenMesh 9 stores it: parsed, then rounded to float.
  double coordinate(const Token& t, const char* what) const {
    double v = 0.0;
    if (!parse_double(t.text, v))
      fail_tok(t, std::string("bad ") + what + " " + quoted(t.text) + " (not a finite number)");
    if (std::fabs(v) > FLT_MAX) fail_tok(t, std::string(what) + " " + quoted(t.text) + " out of float range");
    return static_cast<double>(static_cast<float>(v));
  }

  void read_vertices(TriMesh& mesh) {
    // Never reserve from the header alone: a tiny file may claim a billion vertices.
    mesh.positions.reserve(std::min<std::size_t>(n_vertices_, 1u << 20));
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
        if (rest.size() < 3) fail_at(file_, line, "expected a normal 'nx ny nz' after the coordinates" + ctx);
        glm::dvec3 n;
        for (int a = 0; a < 3; ++a) n[a] = coordinate(rest[at++], "normal component");
        mesh.normals.push_back(n);
      }
      std::size_t left = rest.size() - at;
      if (texcoords_) {
        if (left < 2) fail_at(file_, line, "expected texture coordinates 's t' at the end of the line" + ctx);
        for (std::size_t k = rest.size() - 2; k < rest.size(); ++k) (void)coordinate(rest[k], "texture coordinate");
        left -= 2;
      }
      if (colors_) {
        if (left != 3 && left != 4)
          fail_at(file_, line,
                  "expected a colour 'r g b' or 'r g b a', found " + std::to_string(left) + " value(s)" + ctx);
        // Integer colours are bytes (0..255, divided by 255); a colour written with any non-integer component is a
        // float colour, used as it is (rounded to float as OpenMesh stores it). Alpha is checked, then ignored.
        bool integer = true;
        for (std::size_t k = 0; k < left; ++k) integer = integer && is_integer_literal(rest[at + k].text);
        const int kind = integer ? 1 : 2;
        if (colour_kind != 0 && kind != colour_kind)
          fail_at(file_, line, std::string("mixes ") + (integer ? "an integer" : "a float") + " colour with the " +
                                   (integer ? "float" : "integer") + " colours of line " +
                                   std::to_string(colour_kind_line) + ctx);
        if (colour_kind == 0) colour_kind = kind, colour_kind_line = line;
        glm::dvec3 c;
        for (std::size_t k = 0; k < left; ++k) {
          const Token& t = rest[at + k];
          double v = 0.0;
          if (integer) {
            long long b = 0;
            parse_integer(t.text, b);
            if (b < 0 || b > 255) fail_tok(t, "integer colour component " + quoted(t.text) + " outside 0..255" + ctx);
            v = static_cast<double>(b) / 255.0;
          } else {
            v = coordinate(t, "colour component");
            if (v < 0.0) fail_tok(t, "negative colour component " + quoted(t.text) + ctx);
          }
          if (k < 3) c[static_cast<int>(k)] = v;
        }
        mesh.colors.push_back(c);
      }
      // Anything else on a plain OFF vertex line is ignored, as OpenMesh does.
    }
  }

  void read_faces(TriMesh& mesh) {
    mesh.triangles.reserve(std::min<std::size_t>(n_faces_, 1u << 20));
    std::vector<std::uint32_t> face;
    for (std::size_t f = 0; f < n_faces_; ++f) {
      const std::string ctx = " (face " + std::to_string(f) + " of " + std::to_string(n_faces_) + ")";
      const Token nt = need("a face's vertex count", ctx);
      long long n = 0;
      if (!parse_integer(nt.text, n) || n < 0)
        fail_tok(nt, "bad face vertex count " + quoted(nt.text) + ctx);
      face.clear();
      for (long long k = 0; k < n; ++k) {
        const Token it = need("a vertex index", ctx);
        long long idx = 0;
        if (!parse_integer(it.text, idx)) fail_tok(it, "bad vertex index " + quoted(it.text) + ctx);
        if (idx < 0 || static_cast<unsigned long long>(idx) >= n_vertices_)
          fail_tok(it, "vertex index " + std::to_string(idx) + " out of range (the file has " +
                           std::to_string(n_vertices_) + " vertices)" + ctx);
        face.push_back(static_cast<std::uint32_t>(idx));
      }
      (void)tokens_.rest_of_line();  // an optional face colour: ignored
      // OpenMesh's importer drops faces with fewer than three vertices or a repeated vertex; so do we.
      bool keep = face.size() >= 3;
      for (std::size_t a = 0; keep && a < face.size(); ++a)
        for (std::size_t b = a + 1; keep && b < face.size(); ++b) keep = face[a] != face[b];
      if (keep) append_fan(mesh, face.data(), face.size());
    }
    // Whatever follows the last face is ignored (CGAL's prim.off has one face more than its header says).
  }

  const fs::path& file_;
  OffTokens tokens_;
  std::vector<Token> header_rest_;
  bool texcoords_ = false, colors_ = false, normals_ = false, binary_ = false;
  std::size_t n_vertices_ = 0, n_faces_ = 0;
};

// ----------------------------------------------------------------------------------------------------------------
// OpenMesh path.

struct OmTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  using Color = OpenMesh::Vec3d;  // colours arrive unscaled: bytes as 0..255, floats as they are
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
};
using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<OmTraits>;

bool finite(const OpenMesh::Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

TriMesh read_mesh_openmesh(const fs::path& file) {
  check_readable(file);
  const std::string ext = lower(file.extension().string());
  OmMesh om;
  om.request_vertex_colors();
  om.request_vertex_normals();
  // Both the request above and these flags are needed for OpenMesh to read colours and normals (DESIGN.md).
  OpenMesh::IO::Options opts = OpenMesh::IO::Options::VertexColor | OpenMesh::IO::Options::VertexNormal;
  if (!OpenMesh::IO::read_mesh(om, file.string(), opts))
    fail(file, "OpenMesh cannot read it as a " + ext.substr(ext.empty() ? 0 : 1) + " mesh (wrong format or corrupt)");

  TriMesh mesh;
  const std::size_t nv = om.n_vertices();
  mesh.positions.resize(nv);
  for (const auto v : om.vertices()) {
    const auto& p = om.point(v);
    if (!finite(p)) fail(file, "vertex " + std::to_string(v.idx()) + " has a non-finite coordinate");
    mesh.positions[static_cast<std::size_t>(v.idx())] = {p[0], p[1], p[2]};
  }

  // A face that would make a complex (non-manifold) edge is added by OpenMesh's importer on fresh copies of its
  // vertices, marked fixed_nonmanifold, which carry the position but neither colour nor normal. Map each copy back
  // to the first unmarked vertex at exactly the same position: the file's own vertex (STL identifies vertices by
  // position anyway). Where two file vertices share a position the first is taken.
  std::vector<std::uint32_t> original(nv);
  bool any_copy = false;
  for (std::size_t i = 0; i < nv; ++i) {
    original[i] = static_cast<std::uint32_t>(i);
    any_copy = any_copy || om.status(OmMesh::VertexHandle(static_cast<int>(i))).fixed_nonmanifold();
  }
  if (any_copy) {
    std::map<std::array<double, 3>, std::uint32_t> first_at;
    for (std::size_t i = 0; i < nv; ++i) {
      if (om.status(OmMesh::VertexHandle(static_cast<int>(i))).fixed_nonmanifold()) continue;
      const auto& p = mesh.positions[i];
      first_at.emplace(std::array<double, 3>{p.x, p.y, p.z}, static_cast<std::uint32_t>(i));
    }
    for (std::size_t i = 0; i < nv; ++i) {
      if (!om.status(OmMesh::VertexHandle(static_cast<int>(i))).fixed_nonmanifold()) continue;
      const auto& p = mesh.positions[i];
      if (const auto it = first_at.find({p.x, p.y, p.z}); it != first_at.end()) original[i] = it->second;
    }
  }

  std::vector<std::uint32_t> face, mapped;
  for (const auto f : om.faces()) {
    // The face's halfedge points to the face's first vertex as listed in the file (PolyConnectivity::add_face sets
    // it to the halfedge v[n-1] -> v[0]) and the face-vertex circulator starts there: checked in the tests.
    face.clear();
    for (const auto v : om.fv_range(f)) face.push_back(static_cast<std::uint32_t>(v.idx()));
    mapped.clear();
    for (const auto v : face) mapped.push_back(original[v]);
    bool distinct = true;
    for (std::size_t a = 0; distinct && a < mapped.size(); ++a)
      for (std::size_t b = a + 1; distinct && b < mapped.size(); ++b) distinct = mapped[a] != mapped[b];
    append_fan(mesh, distinct ? mapped.data() : face.data(), face.size());
  }

  // STL leaves the colour and normal flags set with garbage (DESIGN.md): it stores neither per vertex.
  const bool stl = ext == ".stl" || ext == ".stla" || ext == ".stlb";
  if (!stl && opts.vertex_has_color()) {
    // OpenMesh hands colours over unscaled. OBJ colours are floats ("v x y z r g b") and OpenMesh passes them as
    // they are without setting ColorFloat; PLY colours always arrive as bytes (OpenMesh 9's PLY reader converts
    // float colours to bytes by truncating 255·c: a loss of up to 1/255 we cannot undo); OFF sets ColorFloat.
    const bool as_is = ext == ".obj" || (ext == ".off" && opts.color_is_float());
    const double divisor = as_is ? 1.0 : 255.0;  // a division, as the OFF reader does: the same doubles
    mesh.colors.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const auto& c = om.color(OmMesh::VertexHandle(static_cast<int>(original[i])));
      if (!finite(c) || c[0] < 0 || c[1] < 0 || c[2] < 0)
        fail(file, "vertex " + std::to_string(i) + " has a colour that is not a non-negative finite number");
      mesh.colors[i] = glm::dvec3(c[0], c[1], c[2]) / divisor;
    }
  }
  if (!stl && opts.vertex_has_normal()) {
    mesh.normals.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const auto& n = om.normal(OmMesh::VertexHandle(static_cast<int>(original[i])));
      if (!finite(n)) fail(file, "vertex " + std::to_string(i) + " has a non-finite normal");
      mesh.normals[i] = {n[0], n[1], n[2]};
    }
  }
  if (mesh.triangles.empty()) fail(file, "the mesh has no face");
  return mesh;
}

TriMesh load_mesh(const fs::path& file) {
  check_readable(file);
  const std::string ext = lower(file.extension().string());
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl")
    fail(file, "unsupported mesh format '" + file.extension().string() + "' (OBJ, OFF, PLY or STL)");
  if (ext == ".off") {
    const std::string text = read_whole_file(file);
    TriMesh mesh;
    OffReader reader(file, text);
    if (reader.read(mesh)) {
      if (mesh.triangles.empty()) fail(file, "the mesh has no face");
      return mesh;
    }
    // Binary OFF: OpenMesh reads it (its counts are binary; nothing to cross-check here).
  }
  return read_mesh_openmesh(file);
}

}  // namespace phongcl
