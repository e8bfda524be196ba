// phongcl's strict Wavefront OBJ reader (docs/FORMAT.md "Objects": polygons fan-triangulated from their first
// vertex; "Materials and vertex colours": OBJ colours "v x y z r g b" are floats, used as they are; "file"
// normals from "vn" through the faces' v//vn references).
//
// Why not a library: measured on this machine (Debian 12), tinyobjloader 2.0.0rc10 rejects "f 0 1 2" with its line
// but only warns about "f 1 2 4" with three vertices (and keeps index 3), turns "f -5 -2 -1" into index -2, and
// reads "v nan 0 0", "v 1x 0 0" (as 1), "v 1e39 0 0" (as inf) and a line of trailing garbage without a word;
// Assimp 5.2 rejects bad indices without naming a line and accepts the same NaN, "1x", overflow and garbage.
// OpenMesh 9 drops faces with bad indices silently. So the reader below checks everything itself:
//   - statements: v (3 or 4 coordinates, or 3 and a colour r g b), vn (3), vt and vp (1 to 3), f; the statements
//     phongcl ignores (o, g, s, l, p, usemtl, mtllib, free-form geometry...) are accepted; anything else is an error;
//   - every number spells a finite float (rounded once, as OpenMesh's `stream >> float` does); colours are >= 0;
//   - face corners v, v/vt, v/vt/vn or v//vn with 1-based indices (negative ones count back from the last element
//     read so far, as OBJ defines), each in range; either every vertex has a colour or none has;
//   - as OpenMesh does: positions, normals and colours stored as floats; a corner repeating an earlier corner's
//     vertex is removed from its face (OpenMesh's remove_duplicated_vertices), and a face left with fewer than three
//     vertices is dropped; a vertex takes the normal of the last corner that names one for it (zero if none does),
//     and the mesh has normals when the file has vn statements.
#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "mesh/mesh_readers.h"
#include "mesh/mesh_text.h"

namespace phongcl {
namespace {

using namespace mesh_text;

// Statements of the OBJ format that carry nothing phongcl renders: accepted and skipped.
bool ignored_statement(std::string_view k) {
  static constexpr std::string_view known[] = {
      "o",      "g",    "s",     "mg",       "l",        "p",          "usemtl",   "mtllib", "maplib",
      "usemap", "lod",  "bevel", "c_interp", "d_interp", "ctech",      "stech",    "cstype", "deg",
      "bmat",   "step", "curv",  "curv2",    "surf",     "parm",       "trim",     "hole",   "scrv",
      "sp",     "end",  "con",   "call",     "csh",      "shadow_obj", "trace_obj"};
  for (const auto& s : known)
    if (k == s) return true;
  return false;
}

struct Corner {
  long long v = 0, vt = 0, vn = 0;  // as written; 0 = absent (vt, vn)
};

class ObjReader {
 public:
  explicit ObjReader(const Source& src) : src_(src) {}

  TriMesh read() {
    // Pass 1: vertex data (a face may name a vertex defined after it, as OpenMesh allows).
    Lines lines(src_.bytes);
    while (lines.next()) {
      const auto& t = lines.tokens('#');
      if (t.empty()) continue;
      const std::string_view k = t[0];
      if (k == "v")
        vertex(t, lines.number());
      else if (k == "vn")
        normals_.push_back(vec3(t, lines.number(), 3, 3, "vn nx ny nz"));
      else if (k == "vt")
        (void)vec3(t, lines.number(), 1, 3, "vt u [v [w]]"), ++n_texcoords_;
      else if (k == "vp")
        (void)vec3(t, lines.number(), 1, 3, "vp u [v [w]]");
      else if (k == "f")
        has_faces_ = true;
      else if (!ignored_statement(k))
        fail_line(src_, lines.number(),
                  "unknown OBJ statement " + mesh_text::quoted(k) + " (trailing garbage or not OBJ)");
      else if ((k == "mtllib" || k == "usemtl") && !material_warned_) {
        // Materials come from the scene's object, never from MTL files: say so once, rather than drop it silently.
        material_warned_ = true;
        mesh_.warnings.push_back(src_.name.string() + ": line " + std::to_string(lines.number()) + ": '" +
                                 std::string(k) + "' ignored: phongcl reads no MTL materials, the object's " +
                                 "\"material\" in the scene decides");
      }
    }
    if (!mesh_.colors.empty() && mesh_.colors.size() != mesh_.positions.size())
      fail_line(src_, first_uncoloured_line_,
                "this vertex has no colour but the vertex of line " + std::to_string(first_coloured_line_) +
                    " has one: either every vertex has a colour 'v x y z r g b' or none has");
    if (!normals_.empty()) mesh_.normals.assign(mesh_.positions.size(), glm::dvec3(0.0));

    // Pass 2: faces, with negative indices relative to the elements read before each face.
    Lines again(src_.bytes);
    std::size_t seen_v = 0, seen_vt = 0, seen_vn = 0;
    std::vector<std::uint32_t> face;
    std::unordered_set<std::uint32_t> in_face;
    while (has_faces_ && again.next()) {
      const auto& t = again.tokens('#');
      if (t.empty()) continue;
      const std::string_view k = t[0];
      if (k == "v")
        ++seen_v;
      else if (k == "vt")
        ++seen_vt;
      else if (k == "vn")
        ++seen_vn;
      if (k != "f") continue;
      const std::size_t line = again.number();
      if (t.size() < 4) fail_line(src_, line, "a face needs at least three vertices");
      face.clear();
      in_face.clear();
      for (std::size_t c = 1; c < t.size(); ++c) {
        const Corner cr = corner(t[c], line);
        const std::uint32_t v = resolve(cr.v, seen_v, mesh_.positions.size(), "vertex", t[c], line);
        if (cr.vt != 0) (void)resolve(cr.vt, seen_vt, n_texcoords_, "texture coordinate", t[c], line);
        std::uint32_t n = UINT32_MAX;
        if (cr.vn != 0) n = resolve(cr.vn, seen_vn, normals_.size(), "normal", t[c], line);
        // OpenMesh removes a repeated vertex from the face (keeping its first corner); normals are set per corner.
        if (n != UINT32_MAX) mesh_.normals[v] = normals_[n];
        if (face.size() < 16) {
          bool repeated = false;
          for (const auto w : face) repeated = repeated || w == v;
          if (!repeated) face.push_back(v);
        } else {  // a long face: a set, not a quadratic scan (a crafted line may hold a million corners)
          if (in_face.empty()) in_face.insert(face.begin(), face.end());
          if (in_face.insert(v).second) face.push_back(v);
        }
      }
      (void)append_face(mesh_, face);
    }
    if (mesh_.triangles.empty()) fail(src_, "the mesh has no face");
    return std::move(mesh_);
  }

 private:
  float number(std::string_view s, std::size_t line, const char* what) const {
    float f = 0.0f;
    if (!parse_float(s, f))
      fail_line(src_, line, std::string("bad ") + what + " " + mesh_text::quoted(s) + " (not a finite float)");
    return f;
  }

  glm::dvec3 vec3(const std::vector<std::string_view>& t, std::size_t line, std::size_t min, std::size_t max,
                  const char* form) const {
    const std::size_t n = t.size() - 1;
    if (n < min || n > max)
      fail_line(src_, line, "expected '" + std::string(form) + "', found " + std::to_string(n) + " value(s)");
    glm::dvec3 v(0.0);
    for (std::size_t i = 0; i < n; ++i) v[static_cast<int>(i)] = number(t[i + 1], line, "number");
    return v;
  }

  void vertex(const std::vector<std::string_view>& t, std::size_t line) {
    const std::size_t n = t.size() - 1;
    if (n != 3 && n != 4 && n != 6)
      fail_line(src_, line, "expected 'v x y z [w]' or 'v x y z r g b', found " + std::to_string(n) + " value(s)");
    glm::dvec3 p;
    for (int a = 0; a < 3; ++a) p[a] = number(t[static_cast<std::size_t>(a) + 1], line, "coordinate");
    if (n == 4) (void)number(t[4], line, "weight");
    if (n == 6) {
      glm::dvec3 c;
      for (int a = 0; a < 3; ++a) {
        c[a] = number(t[static_cast<std::size_t>(a) + 4], line, "colour component");
        if (c[a] < 0.0)
          fail_line(src_, line, "negative colour component " + mesh_text::quoted(t[static_cast<std::size_t>(a) + 4]));
      }
      if (mesh_.colors.size() != mesh_.positions.size())
        fail_line(src_, line,
                  "this vertex has a colour but the vertex of line " + std::to_string(first_uncoloured_line_) +
                      " has none: either every vertex has a colour 'v x y z r g b' or none has");
      if (mesh_.colors.empty()) first_coloured_line_ = line;
      mesh_.colors.push_back(c);
    } else if (first_uncoloured_line_ == 0) {
      first_uncoloured_line_ = line;
    }
    mesh_.positions.push_back(p);
  }

  // "v", "v/vt", "v/vt/vn" or "v//vn".
  Corner corner(std::string_view s, std::size_t line) const {
    std::array<std::string_view, 3> part{};
    std::size_t n = 0, start = 0;
    for (std::size_t i = 0; i <= s.size(); ++i) {
      if (i == s.size() || s[i] == '/') {
        if (n == 3)
          fail_line(src_, line, "bad face corner " + mesh_text::quoted(s) + " (expected v, v/vt, v/vt/vn or v//vn)");
        part[n++] = s.substr(start, i - start);
        start = i + 1;
      }
    }
    Corner c;
    const auto index = [&](std::string_view p, bool optional) {
      long long v = 0;
      if (p.empty() && optional) return 0LL;
      if (!parse_integer(p, v))
        fail_line(src_, line, "bad face corner " + mesh_text::quoted(s) + " (expected v, v/vt, v/vt/vn or v//vn)");
      if (v == 0) fail_line(src_, line, "index 0 in face corner " + mesh_text::quoted(s) + " (OBJ indices start at 1)");
      return v;
    };
    c.v = index(part[0], false);
    if (n >= 2) c.vt = index(part[1], n == 3);
    if (n == 3) c.vn = index(part[2], false);
    return c;
  }

  // A 1-based index (or a negative one counting back from the `seen` elements read so far) as a 0-based index.
  std::uint32_t resolve(long long i, std::size_t seen, std::size_t total, const char* what, std::string_view corner,
                        std::size_t line) const {
    const long long r = i > 0 ? i - 1 : static_cast<long long>(seen) + i;
    if (r < 0 || static_cast<unsigned long long>(r) >= total)
      fail_line(src_, line,
                std::string(what) + " index " + std::to_string(i) + " in face corner " + mesh_text::quoted(corner) +
                    " out of range (the file has " + std::to_string(total) + ", " + std::to_string(seen) +
                    " before this line)");
    return static_cast<std::uint32_t>(r);
  }

  const Source& src_;
  TriMesh mesh_;
  std::vector<glm::dvec3> normals_;
  bool material_warned_ = false;
  std::size_t n_texcoords_ = 0;
  std::size_t first_coloured_line_ = 0, first_uncoloured_line_ = 0;
  bool has_faces_ = false;
};

}  // namespace

TriMesh read_obj(const Source& src) {
  return ObjReader(src).read();
}

}  // namespace phongcl
