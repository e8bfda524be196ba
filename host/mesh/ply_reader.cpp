// phongcl's strict PLY reader, ASCII and binary (docs/FORMAT.md "Objects"; "Materials and vertex colours": byte
// colours / 255; "Vertex normals" "file": nx ny nz).
//
// Why not a library: measured on this machine, Assimp 5.2 reads a PLY truncated inside its vertex list (with a
// phantom vertex), reads "nan" as 0, and accepts more faces than the header declares; OpenMesh 9 does the same
// and names no line. The reader below checks:
//   - the header: "ply", one "format ascii|binary_little_endian|binary_big_endian 1.0", comment and obj_info
//     lines, elements with a count and at least one property, scalar and list properties of the PLY types; the
//     vertex element has x, y and z, and nx ny nz or red green blue (or diffuse_red ...) all or none; the face
//     element has one integer list vertex_indices (or vertex_index) and follows the vertex element;
//   - each element's count against the bytes left before anything is reserved (a value takes at least two bytes
//     in ASCII, its type's size in binary);
//   - the body: in ASCII one element per line with exactly its properties' values, each a number of its type; in
//     binary each value inside the file; coordinates and normals finite, colours in range, face indices in range;
//     nothing but white space (ASCII) or nothing at all (binary) after the last element.
// Errors name the line (ASCII) or the byte offset (binary). Values are what OpenMesh 9 stored, so that the meshes
// that read before read to the same bits: coordinates and normals as floats (an ASCII number rounded once to
// float, a binary double cast to float); byte colours / 255. Float colours are used as they are (rounded to
// float), as the format says; OpenMesh's reader truncated them to bytes, int(c * 255.0f), a loss of up to 1/255. Alpha
// is read and ignored; faces with fewer than three or repeated vertices are dropped, as OpenMesh's importer does.
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <vector>

#include "mesh/mesh_readers.h"
#include "mesh/mesh_text.h"

namespace phongcl {
namespace {

using namespace mesh_text;

enum class Type { i8, u8, i16, u16, i32, u32, f32, f64, none };

Type type_of(std::string_view s) {
  if (s == "char" || s == "int8") return Type::i8;
  if (s == "uchar" || s == "uint8") return Type::u8;
  if (s == "short" || s == "int16") return Type::i16;
  if (s == "ushort" || s == "uint16") return Type::u16;
  if (s == "int" || s == "int32") return Type::i32;
  if (s == "uint" || s == "uint32") return Type::u32;
  if (s == "float" || s == "float32") return Type::f32;
  if (s == "double" || s == "float64") return Type::f64;
  return Type::none;
}
std::size_t size_of(Type t) {
  switch (t) {
    case Type::i8:
    case Type::u8:
      return 1;
    case Type::i16:
    case Type::u16:
      return 2;
    case Type::i32:
    case Type::u32:
    case Type::f32:
      return 4;
    case Type::f64:
      return 8;
    case Type::none:
      break;
  }
  return 0;
}
bool is_float(Type t) {
  return t == Type::f32 || t == Type::f64;
}
void range_of(Type t, long long& lo, long long& hi) {
  switch (t) {
    case Type::i8:
      lo = INT8_MIN, hi = INT8_MAX;
      return;
    case Type::u8:
      lo = 0, hi = UINT8_MAX;
      return;
    case Type::i16:
      lo = INT16_MIN, hi = INT16_MAX;
      return;
    case Type::u16:
      lo = 0, hi = UINT16_MAX;
      return;
    case Type::i32:
      lo = INT32_MIN, hi = INT32_MAX;
      return;
    default:
      lo = 0, hi = UINT32_MAX;
      return;
  }
}

// What a vertex property is for phongcl.
enum class Role { other, x, y, z, nx, ny, nz, red, green, blue, alpha, indices };

struct Property {
  std::string name;
  Type type = Type::none;
  bool list = false;
  Type count_type = Type::none;
  Role role = Role::other;
};

struct Element {
  std::string name;
  std::uint64_t count = 0;
  std::size_t line = 0;
  std::vector<Property> props;
};

// One value as read: integers exactly, floats as their type holds them.
struct Value {
  double d = 0.0;  // the value (a float type's value widened)
  bool integer = false;
};

class PlyReader {
 public:
  explicit PlyReader(const Source& src) : src_(src) {}

  TriMesh read() {
    read_header();
    if (binary_)
      read_binary_body();
    else
      read_ascii_body();
    if (mesh_.triangles.empty()) fail(src_, "the mesh has no face");
    return std::move(mesh_);
  }

 private:
  // ---- header ----------------------------------------------------------------------------------------------------

  void read_header() {
    Lines lines(src_.bytes);
    if (!lines.next() || lines.tokens().size() != 1 || lines.tokens()[0] != "ply")
      fail_line(src_, 1, "not a PLY file: the first line is not 'ply'");
    bool format = false, end = false;
    while (!end && lines.next()) {
      const std::size_t ln = lines.number();
      const auto& t = lines.tokens();
      if (t.empty()) continue;
      const std::string_view k = t[0];
      if (k == "comment" || k == "obj_info") continue;
      if (k == "format") {
        if (format) fail_line(src_, ln, "a second format line");
        if (t.size() != 3 || t[2] != "1.0")
          fail_line(src_, ln, "expected 'format ascii|binary_little_endian|binary_big_endian 1.0'");
        if (t[1] == "ascii")
          binary_ = false;
        else if (t[1] == "binary_little_endian")
          binary_ = true, big_endian_ = false;
        else if (t[1] == "binary_big_endian")
          binary_ = true, big_endian_ = true;
        else
          fail_line(src_, ln, "unknown PLY format " + mesh_text::quoted(t[1]));
        format = true;
      } else if (k == "element") {
        if (!format) fail_line(src_, ln, "an element before the format line");
        long long n = 0;
        if (t.size() != 3 || !parse_integer(t[2], n) || n < 0 || n > INT32_MAX)
          fail_line(src_, ln, "expected 'element NAME COUNT' with a count 0 ... 2^31 - 1");
        finish_element();
        Element e;
        e.name = std::string(t[1]);
        e.count = static_cast<std::uint64_t>(n);
        e.line = ln;
        for (const Element& o : elements_)
          if (o.name == e.name) fail_line(src_, ln, "a second element " + mesh_text::quoted(e.name));
        elements_.push_back(std::move(e));
      } else if (k == "property") {
        if (elements_.empty()) fail_line(src_, ln, "a property before any element");
        property(t, ln);
      } else if (k == "end_header") {
        if (t.size() != 1) fail_line(src_, ln, "text after end_header");
        end = true;
      } else {
        fail_line(src_, ln, "unknown PLY header keyword " + mesh_text::quoted(k));
      }
    }
    if (!end) fail_line(src_, lines.number(), "the file ends inside the PLY header (no end_header line)");
    if (!format) fail_line(src_, lines.number(), "the PLY header has no format line");
    finish_element();
    body_ = lines.offset();
    body_line_ = lines.number() + 1;
  }

  void property(const std::vector<std::string_view>& t, std::size_t ln) {
    Element& e = elements_.back();
    Property p;
    if (t.size() == 5 && t[1] == "list") {
      p.list = true;
      p.count_type = type_of(t[2]);
      p.type = type_of(t[3]);
      p.name = std::string(t[4]);
      if (p.count_type == Type::none || is_float(p.count_type) || p.type == Type::none)
        fail_line(src_, ln, "expected 'property list COUNT_TYPE TYPE NAME' with an integer count type");
    } else if (t.size() == 3) {
      p.type = type_of(t[1]);
      p.name = std::string(t[2]);
      if (p.type == Type::none) fail_line(src_, ln, "unknown property type " + mesh_text::quoted(t[1]));
    } else {
      fail_line(src_, ln, "expected 'property TYPE NAME' or 'property list COUNT_TYPE TYPE NAME'");
    }
    for (const Property& o : e.props)
      if (o.name == p.name)
        fail_line(src_, ln, "a second property " + mesh_text::quoted(p.name) + " in element " + e.name);
    if (e.name == "vertex") {
      static const std::pair<const char*, Role> roles[] = {{"x", Role::x},
                                                           {"y", Role::y},
                                                           {"z", Role::z},
                                                           {"nx", Role::nx},
                                                           {"ny", Role::ny},
                                                           {"nz", Role::nz},
                                                           {"red", Role::red},
                                                           {"green", Role::green},
                                                           {"blue", Role::blue},
                                                           {"diffuse_red", Role::red},
                                                           {"diffuse_green", Role::green},
                                                           {"diffuse_blue", Role::blue},
                                                           {"alpha", Role::alpha}};
      for (const auto& [name, role] : roles)
        if (p.name == name) p.role = role;
      if (p.role != Role::other && p.list)
        fail_line(src_, ln, "vertex property " + mesh_text::quoted(p.name) + " is a list");
      for (const Property& o : e.props)
        if (p.role != Role::other && o.role == p.role)
          fail_line(src_, ln, "vertex property " + mesh_text::quoted(p.name) + " repeats " + mesh_text::quoted(o.name));
    } else if (e.name == "face" && (p.name == "vertex_indices" || p.name == "vertex_index")) {
      if (!p.list || is_float(p.type)) fail_line(src_, ln, "face property " + p.name + " must be a list of integers");
      for (const Property& o : e.props)
        if (o.role == Role::indices) fail_line(src_, ln, "a second face index list");
      p.role = Role::indices;
    }
    e.props.push_back(std::move(p));
  }

  // Checks the element just completed: properties present, roles complete, order of vertex and face.
  void finish_element() {
    if (elements_.empty()) return;
    const Element& e = elements_.back();
    if (e.props.empty()) fail_line(src_, e.line, "element " + mesh_text::quoted(e.name) + " has no property");
    const auto has = [&](Role r) {
      for (const Property& p : e.props)
        if (p.role == r) return true;
      return false;
    };
    if (e.name == "vertex") {
      if (!has(Role::x) || !has(Role::y) || !has(Role::z))
        fail_line(src_, e.line, "the vertex element needs properties x, y and z");
      const int n = int(has(Role::nx)) + int(has(Role::ny)) + int(has(Role::nz));
      if (n != 0 && n != 3) fail_line(src_, e.line, "the vertex element has some of nx, ny, nz but not all three");
      const int c = int(has(Role::red)) + int(has(Role::green)) + int(has(Role::blue));
      if (c != 0 && c != 3)
        fail_line(src_, e.line, "the vertex element has some of red, green, blue but not all three");
      has_normals_ = n == 3;
      has_colors_ = c == 3;
      vertex_element_ = elements_.size() - 1;
    } else if (e.name == "face") {
      if (!has(Role::indices)) fail_line(src_, e.line, "the face element has no vertex_indices list");
      if (vertex_element_ == SIZE_MAX) fail_line(src_, e.line, "the face element comes before the vertex element");
    }
  }

  // ---- values ----------------------------------------------------------------------------------------------------

  // What a value means for phongcl, checked where it is read (line or byte `where`, binary: byte offsets).
  [[noreturn]] void fail_at(std::size_t where, const std::string& what) const {
    if (binary_) fail_byte(src_, where, what);
    fail_line(src_, where, what);
  }

  std::string context(const Element& e, std::uint64_t i) const {
    return " (" + e.name + " " + std::to_string(i) + " of " + std::to_string(e.count) + ")";
  }

  // Stores value v of property p of element e's instance i: position, normal, colour, or a face index.
  void store(const Element& /*e*/, const Property& p, const Value& v, std::size_t where, const std::string& ctx) {
    switch (p.role) {
      case Role::x:
      case Role::y:
      case Role::z:
      case Role::nx:
      case Role::ny:
      case Role::nz: {
        // OpenMesh 9 stores coordinates and normals as floats: a binary double is cast, an ASCII number was parsed
        // straight to float (parse_ascii); a value beyond float range is an error, not an infinity.
        if (!std::isfinite(v.d) || std::fabs(v.d) > FLT_MAX) fail_at(where, p.name + " is not a finite float" + ctx);
        const double f = static_cast<double>(static_cast<float>(v.d));
        const int axis = (p.role == Role::x || p.role == Role::nx)   ? 0
                         : (p.role == Role::y || p.role == Role::ny) ? 1
                                                                     : 2;
        if (p.role <= Role::z)
          vertex_p_[axis] = f;
        else
          vertex_n_[axis] = f;
        return;
      }
      case Role::red:
      case Role::green:
      case Role::blue: {
        double colour = 0.0;
        if (is_float(p.type)) {
          // docs/FORMAT.md "Materials and vertex colours": float colours are used as they are (stored as float).
          const float c = static_cast<float>(v.d);
          if (!std::isfinite(c) || c < 0.0f)
            fail_at(where, "float colour " + p.name + " is not a finite value >= 0" + ctx);
          colour = c;
        } else {
          if (v.d < 0 || v.d > 255) fail_at(where, "integer colour " + p.name + " outside 0 ... 255" + ctx);
          colour = static_cast<double>(static_cast<int>(v.d)) / 255.0;
        }
        vertex_c_[p.role == Role::red ? 0 : p.role == Role::green ? 1 : 2] = colour;
        return;
      }
      default:
        return;  // alpha and other properties: read (checked as numbers) and ignored
    }
  }

  void face_index(const Value& v, std::size_t where, const std::string& ctx) {
    if (v.d < 0 || v.d >= static_cast<double>(mesh_.positions.size()))
      fail_at(where, "vertex index " + std::to_string(static_cast<long long>(v.d)) + " out of range (the file has " +
                         std::to_string(mesh_.positions.size()) + " vertices)" + ctx);
    face_.push_back(static_cast<std::uint32_t>(v.d));
  }

  void begin_instance() {
    vertex_p_ = vertex_n_ = vertex_c_ = glm::dvec3(0.0);
    face_.clear();
  }
  void end_instance(std::size_t e) {
    if (e == vertex_element_) {
      mesh_.positions.push_back(vertex_p_);
      if (has_normals_) mesh_.normals.push_back(vertex_n_);
      if (has_colors_) mesh_.colors.push_back(vertex_c_);
    } else if (elements_[e].name == "face") {
      (void)append_face(mesh_, face_);
    }
  }

  void reserve(std::size_t e) {
    const Element& el = elements_[e];
    if (e == vertex_element_) {
      mesh_.positions.reserve(el.count);
      if (has_normals_) mesh_.normals.reserve(el.count);
      if (has_colors_) mesh_.colors.reserve(el.count);
    } else if (el.name == "face") {
      mesh_.triangles.reserve(el.count);
    }
  }

  // ---- ASCII -------------------------------------------------------------------------------------------------------

  Value parse_ascii(std::string_view tok, Type t, const Property& p, std::size_t line, const std::string& ctx) const {
    Value v;
    if (is_float(t)) {
      float f = 0.0f;
      double d = 0.0;
      // Coordinates and normals are parsed straight to float, as OpenMesh's `stream >> float` does (a double
      // first would round twice); other float values keep their own type's precision.
      const bool as_float = t == Type::f32 || (p.role >= Role::x && p.role <= Role::blue);
      if (as_float ? !parse_float(tok, f) : !parse_double(tok, d))
        fail_line(src_, line, "bad " + p.name + " " + mesh_text::quoted(tok) + " (not a finite number)" + ctx);
      v.d = as_float ? static_cast<double>(f) : d;
    } else {
      long long i = 0, lo = 0, hi = 0;
      range_of(t, lo, hi);
      if (!parse_integer(tok, i) || i < lo || i > hi)
        fail_line(src_, line, "bad " + p.name + " " + mesh_text::quoted(tok) + " (not an integer of its type)" + ctx);
      v.d = static_cast<double>(i);
      v.integer = true;
    }
    return v;
  }

  void read_ascii_body() {
    Lines lines(src_.bytes.substr(body_), body_line_);
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      const Element& el = elements_[e];
      const std::size_t left = src_.bytes.size() - body_ - lines.offset() + 1;
      if (!fits(el.count, 2 * el.props.size(), left))
        fail_line(src_, el.line,
                  "the header announces " + std::to_string(el.count) + " " + el.name + " elements, more than the " +
                      std::to_string(left - 1) + " bytes after the header can hold");
      reserve(e);
      for (std::uint64_t i = 0; i < el.count; ++i) {
        const std::string ctx = context(el, i);
        const std::vector<std::string_view>* t = nullptr;
        while (lines.next()) {
          t = &lines.tokens();
          if (!t->empty()) break;
        }
        if (t == nullptr || t->empty())
          fail_line(src_, lines.number(),
                    "the file ends early: expected " + el.name + " " + std::to_string(i) + " of the " +
                        std::to_string(el.count) + " the header declares");
        const std::size_t ln = lines.number();
        std::size_t k = 0;
        const auto take = [&](const Property& p) {
          if (k >= t->size())
            fail_line(src_, ln,
                      "too few values: expected " + p.name + " after " + std::to_string(k) + " value(s)" + ctx);
          return (*t)[k++];
        };
        begin_instance();
        for (const Property& p : el.props) {
          if (!p.list) {
            store(el, p, parse_ascii(take(p), p.type, p, ln, ctx), ln, ctx);
            continue;
          }
          const Value n = parse_ascii(take(p), p.count_type, p, ln, ctx);
          if (n.d < 0) fail_line(src_, ln, "negative list length for " + p.name + ctx);
          if (n.d > static_cast<double>(t->size()))
            fail_line(src_, ln, "list " + p.name + " longer than its line" + ctx);
          for (long long j = 0; j < static_cast<long long>(n.d); ++j) {
            const Value v = parse_ascii(take(p), p.type, p, ln, ctx);
            if (p.role == Role::indices) face_index(v, ln, ctx);
          }
        }
        if (k != t->size())
          fail_line(src_, ln,
                    "expected " + std::to_string(k) + " value(s), found " + std::to_string(t->size()) + ": " +
                        mesh_text::quoted((*t)[k]) + " is one too many" + ctx);
        end_instance(e);
      }
    }
    while (lines.next())
      if (!lines.tokens().empty())
        fail_line(src_, lines.number(),
                  mesh_text::quoted(lines.tokens()[0]) +
                      " after the last element the header declares (trailing garbage, or "
                      "counts that disagree with the body)");
  }

  // ---- binary ------------------------------------------------------------------------------------------------------

  Value read_binary(Type t, std::size_t& pos, const Element& el, const Property& p, const std::string& ctx) const {
    const std::size_t n = size_of(t);
    if (pos + n > src_.bytes.size()) fail_byte(src_, pos, "the file ends early: inside " + p.name + ctx);
    unsigned char b[8];
    std::memcpy(b, src_.bytes.data() + pos, n);
    if (big_endian_) {
      for (std::size_t i = 0; i < n / 2; ++i) std::swap(b[i], b[n - 1 - i]);
    }
    pos += n;
    (void)el;
    Value v;
    v.integer = !is_float(t);
    switch (t) {
      case Type::i8: {
        std::int8_t x;
        std::memcpy(&x, b, 1);
        v.d = x;
        break;
      }
      case Type::u8: {
        std::uint8_t x;
        std::memcpy(&x, b, 1);
        v.d = x;
        break;
      }
      case Type::i16: {
        std::int16_t x;
        std::memcpy(&x, b, 2);
        v.d = x;
        break;
      }
      case Type::u16: {
        std::uint16_t x;
        std::memcpy(&x, b, 2);
        v.d = x;
        break;
      }
      case Type::i32: {
        std::int32_t x;
        std::memcpy(&x, b, 4);
        v.d = x;
        break;
      }
      case Type::u32: {
        std::uint32_t x;
        std::memcpy(&x, b, 4);
        v.d = x;
        break;
      }
      case Type::f32: {
        float x;
        std::memcpy(&x, b, 4);
        v.d = x;
        break;
      }
      case Type::f64: {
        double x;
        std::memcpy(&x, b, 8);
        v.d = x;
        break;
      }
      case Type::none:
        break;
    }
    return v;
  }

  void read_binary_body() {
    std::size_t pos = body_;
    for (std::size_t e = 0; e < elements_.size(); ++e) {
      const Element& el = elements_[e];
      std::uint64_t min_bytes = 0;
      for (const Property& p : el.props) min_bytes += p.list ? size_of(p.count_type) : size_of(p.type);
      if (!fits(el.count, min_bytes, src_.bytes.size() - pos))
        fail_byte(src_, pos,
                  "the header (line " + std::to_string(el.line) + ") announces " + std::to_string(el.count) + " " +
                      el.name + " elements of at least " + std::to_string(min_bytes) + " bytes, more than the " +
                      std::to_string(src_.bytes.size() - pos) + " bytes left");
      reserve(e);
      for (std::uint64_t i = 0; i < el.count; ++i) {
        const std::string ctx = context(el, i);
        begin_instance();
        for (const Property& p : el.props) {
          const std::size_t at = pos;
          if (!p.list) {
            store(el, p, read_binary(p.type, pos, el, p, ctx), at, ctx);
            continue;
          }
          const Value n = read_binary(p.count_type, pos, el, p, ctx);
          if (n.d < 0) fail_byte(src_, at, "negative list length for " + p.name + ctx);
          if (!fits(static_cast<std::uint64_t>(n.d), size_of(p.type), src_.bytes.size() - pos))
            fail_byte(src_, at,
                      "list " + p.name + " of " + std::to_string(static_cast<long long>(n.d)) +
                          " values runs past the end of the file" + ctx);
          for (long long j = 0; j < static_cast<long long>(n.d); ++j) {
            const std::size_t vat = pos;
            const Value v = read_binary(p.type, pos, el, p, ctx);
            if (p.role == Role::indices) face_index(v, vat, ctx);
          }
        }
        end_instance(e);
      }
    }
    if (pos != src_.bytes.size())
      fail_byte(src_, pos,
                std::to_string(src_.bytes.size() - pos) +
                    " byte(s) after the last element the header declares (trailing garbage, or counts "
                    "that disagree with the body)");
  }

  const Source& src_;
  std::vector<Element> elements_;
  bool binary_ = false, big_endian_ = false, has_normals_ = false, has_colors_ = false;
  std::size_t vertex_element_ = SIZE_MAX;
  std::size_t body_ = 0, body_line_ = 0;
  TriMesh mesh_;
  glm::dvec3 vertex_p_{0.0}, vertex_n_{0.0}, vertex_c_{0.0};
  std::vector<std::uint32_t> face_;
};

}  // namespace

TriMesh read_ply(const Source& src) {
  return PlyReader(src).read();
}

}  // namespace phongcl
