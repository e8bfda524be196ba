// The scene file reader: JSON text -> Scene, checking every key of SCENE_FORMAT.md "Keys" (type, default, range)
// and naming the file and the JSON path (RFC 6901 pointer) of anything wrong. The JSON types stay in this file.
#include "scene/scene_reader.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <set>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace phongcl {
namespace {

// ordered_json keeps the file's key order, so materials get their indices in the order they are written.
using Json = nlohmann::ordered_json;
namespace fs = std::filesystem;

// RFC 6901: "~" and "/" inside a key are escaped in a JSON pointer.
std::string escape_pointer_token(const std::string& key) {
  std::string out;
  for (char ch : key) {
    if (ch == '~') out += "~0";
    else if (ch == '/') out += "~1";
    else out += ch;
  }
  return out;
}

std::string describe(const Json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return std::string(value.type_name()) + " " + text;
}

// The line and column (1-based) of a byte offset, for messages.
std::string line_column(const std::string& text, std::size_t offset) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < offset && i < text.size(); ++i) {
    if (text[i] == '\n') { ++line; column = 1; } else { ++column; }
  }
  return "line " + std::to_string(line) + ", column " + std::to_string(column);
}

// nlohmann's messages start with "[json.exception.parse_error.101] ": drop that tag, keep the explanation.
std::string strip_json_tag(const std::string& what) {
  const std::size_t close = what.find("] ");
  return (what.rfind("[json.exception.", 0) == 0 && close != std::string::npos) ? what.substr(close + 2) : what;
}

// Throws InputError "<label>: <path>: <what>".
class Context {
 public:
  Context(std::string label, fs::path base_dir) : label_(std::move(label)), base_dir_(std::move(base_dir)) {}
  [[noreturn]] void fail(const std::string& path, const std::string& what) const {
    throw InputError(label_ + ": " + (path.empty() ? "/" : path) + ": " + what);
  }
  [[noreturn]] void fail_file(const std::string& what) const { throw InputError(label_ + ": " + what); }
  const fs::path& base_dir() const { return base_dir_; }
  const std::string& label() const { return label_; }

 private:
  std::string label_;
  fs::path base_dir_;
};

class JsonObject;

// One JSON value and its path; the typed readers check type and range and fail with the path.
class JsonValue {
 public:
  JsonValue(const Context& ctx, const Json& json, std::string path) : ctx_(ctx), json_(json), path_(std::move(path)) {}

  const std::string& path() const { return path_; }
  [[noreturn]] void fail(const std::string& what) const { ctx_.fail(path_, what); }
  [[noreturn]] void expected(const std::string& what) const { fail("expected " + what + ", got " + describe(json_)); }

  bool boolean() const {
    if (!json_.is_boolean()) expected("a boolean");
    return json_.get<bool>();
  }

  std::string string() const {
    if (!json_.is_string()) expected("a string");
    return json_.get<std::string>();
  }

  // A finite number (JSON cannot spell NaN or infinity; overflowing literals are rejected by the parser).
  double number() const {
    if (!json_.is_number()) expected("a number");
    const double x = json_.get<double>();
    if (!std::isfinite(x)) expected("a finite number");
    return x;
  }

  // A number with lo <= x <= hi (inclusive flags say which ends are allowed).
  double number_in(double lo, bool lo_inclusive, double hi, bool hi_inclusive) const {
    const double x = number();
    const bool ok = (lo_inclusive ? x >= lo : x > lo) && (hi_inclusive ? x <= hi : x < hi);
    if (!ok) fail("expected a number " + bound(lo, lo_inclusive ? ">=" : ">") + " and " +
                  bound(hi, hi_inclusive ? "<=" : "<") + ", got " + json_.dump());
    return x;
  }

  double positive_number() const {
    const double x = number();
    if (!(x > 0.0)) fail("expected a number > 0, got " + json_.dump());
    return x;
  }

  // An integer in [lo, hi]. A JSON number written with a fraction or exponent (512.0, 5e2) is accepted when its
  // value is integral: JSON has one number type, and generators often print integers as floats.
  std::int64_t integer(std::int64_t lo, std::int64_t hi) const {
    const std::string range = "an integer " + std::to_string(lo) + " .. " + std::to_string(hi);
    if (json_.is_number_unsigned()) {
      const std::uint64_t u = json_.get<std::uint64_t>();
      if (u > static_cast<std::uint64_t>(hi) || static_cast<std::int64_t>(u) < lo) expected(range);
      return static_cast<std::int64_t>(u);
    }
    if (json_.is_number_integer()) {
      const std::int64_t i = json_.get<std::int64_t>();
      if (i < lo || i > hi) expected(range);
      return i;
    }
    if (json_.is_number_float()) {
      const double x = json_.get<double>();
      // Bounds up to 2^53 are exact doubles, so comparing in double is exact.
      if (!std::isfinite(x) || x != std::floor(x) || x < static_cast<double>(lo) || x > static_cast<double>(hi))
        expected(range);
      return static_cast<std::int64_t>(x);
    }
    expected(range);
  }

  dvec3 vec3() const {
    if (!json_.is_array() || json_.size() != 3) expected("an array of 3 numbers");
    dvec3 v;
    for (int i = 0; i < 3; ++i) v[i] = element(i).number();
    return v;
  }

  dvec3 colour() const {
    if (!json_.is_array() || json_.size() != 3) expected("a colour (an array of 3 non-negative numbers)");
    dvec3 v;
    for (int i = 0; i < 3; ++i) {
      const JsonValue e = element(i);
      v[i] = e.number();
      if (!(v[i] >= 0.0)) e.expected("a non-negative number");
    }
    return v;
  }

  // A vec3 whose length is positive and finite, so that normalising it gives a unit vector (no NaN later).
  dvec3 direction() const {
    const dvec3 v = vec3();
    const double len = glm::length(v);
    if (!(len > 0.0) || !std::isfinite(len)) fail("expected a non-zero vector, got " + json_.dump());
    return v;
  }

  // One of the given spellings.
  template <typename E>
  E choice(std::initializer_list<std::pair<const char*, E>> options) const {
    std::string list;
    for (const auto& option : options) list += std::string(list.empty() ? "" : ", ") + "\"" + option.first + "\"";
    if (!json_.is_string()) expected("one of " + list);
    const std::string s = json_.get<std::string>();
    for (const auto& option : options)
      if (s == option.first) return option.second;
    fail("expected one of " + list + ", got " + json_.dump());
  }

  // A path inside the scene, resolved against the scene file's folder. Existence is the mesh loader's business.
  fs::path file_path() const {
    const std::string s = string();
    if (s.empty()) fail("expected a non-empty path");
    return ctx_.base_dir() / fs::path(s);
  }

  // An object whose keys must all be in `allowed` (a key of another type or shape is unknown too).
  JsonObject object(std::initializer_list<const char*> allowed) const;

  std::vector<JsonValue> array() const {
    if (!json_.is_array()) expected("an array");
    std::vector<JsonValue> out;
    for (std::size_t i = 0; i < json_.size(); ++i) out.push_back(element(i));
    return out;
  }

  const Json& json() const { return json_; }
  const Context& context() const { return ctx_; }

 private:
  JsonValue element(std::size_t i) const { return JsonValue(ctx_, json_[i], path_ + "/" + std::to_string(i)); }
  static std::string bound(double x, const char* op) {
    std::ostringstream os;
    os << op << " " << x;
    return os.str();
  }

  const Context& ctx_;
  const Json& json_;
  std::string path_;
};

class JsonObject {
 public:
  JsonObject(const JsonValue& value, std::initializer_list<const char*> allowed) : value_(value) {
    if (!value.json().is_object()) value.expected("an object");
    for (const auto& item : value.json().items()) {
      bool known = false;
      for (const char* key : allowed) known = known || item.key() == key;
      if (!known) {
        std::string list;
        for (const char* key : allowed) list += std::string(list.empty() ? "" : ", ") + key;
        value.context().fail(child_path(item.key()), "unknown key (allowed here: " + list + ")");
      }
    }
  }

  bool has(const char* key) const { return value_.json().contains(key); }
  std::size_t size() const { return value_.json().size(); }
  const std::string& path() const { return value_.path(); }
  [[noreturn]] void fail(const std::string& what) const { value_.fail(what); }

  // A required key.
  JsonValue at(const char* key) const {
    if (!has(key)) value_.context().fail(child_path(key), "required key is missing");
    return JsonValue(value_.context(), value_.json()[key], child_path(key));
  }

  std::vector<std::pair<std::string, JsonValue>> items() const {
    std::vector<std::pair<std::string, JsonValue>> out;
    for (const auto& item : value_.json().items())
      out.emplace_back(item.key(), JsonValue(value_.context(), item.value(), child_path(item.key())));
    return out;
  }

  // Optional keys with their defaults (SCENE_FORMAT.md "Keys", column "default").
  bool boolean_or(const char* key, bool fallback) const { return has(key) ? at(key).boolean() : fallback; }
  dvec3 colour_or(const char* key, dvec3 fallback) const { return has(key) ? at(key).colour() : fallback; }
  dvec3 vec3_or(const char* key, dvec3 fallback) const { return has(key) ? at(key).vec3() : fallback; }

 private:
  std::string child_path(const std::string& key) const { return value_.path() + "/" + escape_pointer_token(key); }
  JsonValue value_;
};

JsonObject JsonValue::object(std::initializer_list<const char*> allowed) const { return JsonObject(*this, allowed); }

// The degeneracy test of SCENE_FORMAT.md "Vertex normals": |a x b| <= 1e-12 |a| |b| is treated as parallel (zero
// area), so that no frame or normal is built from a cross product that is pure rounding noise.
bool parallel(const dvec3& a, const dvec3& b) {
  const double cross = glm::length(glm::cross(a, b));
  return !(cross > 1e-12 * glm::length(a) * glm::length(b));
}

// A vec3 with a strictly positive extent along every axis (box objects and box volumes).
void check_min_max(const JsonObject& obj, const dvec3& lo, const dvec3& hi) {
  for (int i = 0; i < 3; ++i)
    if (!(lo[i] < hi[i]))
      obj.at("max").fail("expected max > min in every coordinate, got min " + obj.at("min").json().dump() +
                         ", max " + obj.at("max").json().dump());
}

Camera read_camera(const JsonValue& value) {
  const JsonObject obj = value.object({"eye", "target", "up", "fov_y", "width", "height"});
  Camera camera;
  camera.eye = obj.at("eye").vec3();
  camera.target = obj.at("target").vec3();
  camera.up = obj.at("up").vec3();
  camera.fov_y = obj.at("fov_y").number_in(0.0, false, 180.0, false);
  camera.width = static_cast<int>(obj.at("width").integer(1, 16384));
  camera.height = static_cast<int>(obj.at("height").integer(1, 16384));
  const dvec3 forward = camera.target - camera.eye;
  const double distance = glm::length(forward);
  if (!(distance > 0.0) || !std::isfinite(distance))
    obj.at("target").fail("the camera target must differ from the eye");
  if (parallel(forward, camera.up)) obj.at("up").fail("up must not be parallel to target - eye (or zero)");
  return camera;
}

RenderSettings read_render(const JsonValue& value) {
  const JsonObject obj = value.object({"shadows", "ambient", "background", "specular_model", "supersampling"});
  RenderSettings render;
  render.shadows = obj.boolean_or("shadows", true);
  render.ambient = obj.colour_or("ambient", dvec3(0.0));
  render.background = obj.colour_or("background", dvec3(0.0));
  if (obj.has("specular_model"))
    render.specular_model =
        obj.at("specular_model").choice<SpecularModel>({{"phong", SpecularModel::phong}, {"blinn", SpecularModel::blinn}});
  if (obj.has("supersampling")) render.supersampling = static_cast<int>(obj.at("supersampling").integer(1, 16));
  return render;
}

// SCENE_FORMAT.md "Anisotropic highlights": axis (object space, non-zero), shininess_u and shininess_v (> 0).
Anisotropy read_anisotropy(const JsonValue& value) {
  const JsonObject obj = value.object({"axis", "shininess_u", "shininess_v"});
  Anisotropy a;
  a.axis = obj.at("axis").direction();
  a.shininess_u = obj.at("shininess_u").positive_number();
  a.shininess_v = obj.at("shininess_v").positive_number();
  return a;
}

Material read_material(const std::string& name, const JsonValue& value) {
  const JsonObject obj = value.object({"ka", "kd", "ks", "shininess", "vertex_colors", "anisotropy"});
  Material m;
  m.name = name;
  m.ka = obj.colour_or("ka", dvec3(0.0));
  m.kd = obj.colour_or("kd", dvec3(0.0));
  m.ks = obj.colour_or("ks", dvec3(0.0));
  m.shininess = obj.has("shininess") ? obj.at("shininess").positive_number() : 1.0;
  m.vertex_colors = obj.boolean_or("vertex_colors", false);
  if (obj.has("anisotropy")) {
    // The two exponents replace shininess, so a material giving both would be ambiguous (SCENE_FORMAT.md "Keys").
    if (obj.has("shininess"))
      obj.at("shininess").fail("a material with \"anisotropy\" must not give \"shininess\" (its exponents are "
                               "anisotropy.shininess_u and anisotropy.shininess_v)");
    m.anisotropic = true;
    m.anisotropy = read_anisotropy(obj.at("anisotropy"));
  }
  return m;
}

Transform read_transform(const JsonValue& value) {
  const JsonObject obj = value.object({"scale", "rotate", "translate"});
  Transform t;
  if (obj.has("scale")) {
    const JsonValue scale = obj.at("scale");
    if (scale.json().is_number()) {
      t.scale = dvec3(scale.number());
    } else if (scale.json().is_array()) {
      t.scale = scale.vec3();
    } else {
      scale.expected("a number or an array of 3 numbers");
    }
    for (int i = 0; i < 3; ++i)
      if (t.scale[i] == 0.0) scale.fail("expected no zero scale component, got " + scale.json().dump());
  }
  t.rotate = obj.vec3_or("rotate", dvec3(0.0));
  t.translate = obj.vec3_or("translate", dvec3(0.0));
  return t;
}

int material_index(const JsonValue& value, const std::vector<Material>& materials) {
  const std::string name = value.string();
  std::string list;
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return static_cast<int>(i);
    list += std::string(list.empty() ? "" : ", ") + "\"" + materials[i].name + "\"";
  }
  value.fail("unknown material \"" + name + "\" (the materials are " + list + ")");
}

phongcl::Object read_object(const JsonValue& value, const std::vector<Material>& materials) {
  if (!value.json().is_object()) value.expected("an object");
  const bool has_mesh = value.json().contains("mesh"), has_shape = value.json().contains("shape");
  if (has_mesh && has_shape) value.fail("expected exactly one of \"mesh\" and \"shape\", got both");
  if (!has_mesh && !has_shape) value.fail("expected exactly one of \"mesh\" and \"shape\", got neither");

  phongcl::Object o;
  o.json_path = value.path();
  ShapeKind kind = ShapeKind::mesh;
  if (has_shape) {
    // Read "shape" before the key check, so that the allowed keys can depend on it.
    const JsonValue shape(value.context(), value.json()["shape"], value.path() + "/shape");
    kind = shape.choice<ShapeKind>({{"quad", ShapeKind::quad}, {"sphere", ShapeKind::sphere}, {"box", ShapeKind::box}});
  }
  o.kind = kind;

#define PHONGCL_OBJECT_COMMON "material", "shading", "normals", "crease_angle", "transform"
  const JsonObject obj = kind == ShapeKind::mesh   ? value.object({"mesh", PHONGCL_OBJECT_COMMON})
                     : kind == ShapeKind::quad ? value.object({"shape", "corner", "u", "v", PHONGCL_OBJECT_COMMON})
                     : kind == ShapeKind::sphere
                         ? value.object({"shape", "center", "radius", "subdivisions", PHONGCL_OBJECT_COMMON})
                         : value.object({"shape", "min", "max", PHONGCL_OBJECT_COMMON});
#undef PHONGCL_OBJECT_COMMON

  switch (kind) {
    case ShapeKind::mesh:
      o.mesh = obj.at("mesh").file_path();
      break;
    case ShapeKind::quad:
      o.corner = obj.at("corner").vec3();
      o.u = obj.at("u").vec3();
      o.v = obj.at("v").vec3();
      if (parallel(o.u, o.v)) obj.at("v").fail("expected u x v != 0 (u and v must not be parallel or zero)");
      break;
    case ShapeKind::sphere:
      o.center = obj.at("center").vec3();
      o.radius = obj.at("radius").positive_number();
      o.subdivisions = static_cast<int>(obj.at("subdivisions").integer(0, 8));
      break;
    case ShapeKind::box:
      o.min = obj.at("min").vec3();
      o.max = obj.at("max").vec3();
      check_min_max(obj, o.min, o.max);
      break;
  }
  o.material = material_index(obj.at("material"), materials);
  if (obj.has("shading"))
    o.shading = obj.at("shading").choice<Shading>(
        {{"flat", Shading::flat}, {"gouraud", Shading::gouraud}, {"phong", Shading::phong}});
  if (obj.has("normals"))
    o.normals = obj.at("normals").choice<NormalWeighting>({{"uniform", NormalWeighting::uniform},
                                                          {"area", NormalWeighting::area},
                                                          {"angle", NormalWeighting::angle},
                                                          {"max", NormalWeighting::max},
                                                          {"file", NormalWeighting::file}});
  if (obj.has("crease_angle")) o.crease_angle = obj.at("crease_angle").number_in(0.0, true, 180.0, true);
  if (obj.has("transform")) o.transform = read_transform(obj.at("transform"));
  return o;
}

// samples, sampling, seed: shared by area and volume lights.
void read_sampling(const JsonObject& obj, Light& light) {
  light.samples = static_cast<std::uint32_t>(obj.at("samples").integer(1, 16777216));
  if (obj.has("sampling"))
    light.sampling = obj.at("sampling").choice<Sampling>({{"grid", Sampling::grid},
                                                          {"stratified", Sampling::stratified},
                                                          {"random", Sampling::random},
                                                          {"halton", Sampling::halton},
                                                          {"sobol", Sampling::sobol}});
  constexpr std::int64_t two_to_53 = std::int64_t{1} << 53;
  if (obj.has("seed")) light.seed = static_cast<std::uint64_t>(obj.at("seed").integer(0, two_to_53));
}

Light read_light(const JsonValue& value) {
  if (!value.json().is_object()) value.expected("an object");
  if (!value.json().contains("type")) value.context().fail(value.path() + "/type", "required key is missing");
  const JsonValue type_value(value.context(), value.json()["type"], value.path() + "/type");
  Light light;
  light.json_path = value.path();
  light.type = type_value.choice<LightType>({{"point", LightType::point},
                                             {"directional", LightType::directional},
                                             {"spot", LightType::spot},
                                             {"area", LightType::area},
                                             {"volume", LightType::volume}});
  switch (light.type) {
    case LightType::point: {
      const JsonObject obj = value.object({"type", "position", "intensity", "falloff"});
      light.position = obj.at("position").vec3();
      light.intensity = obj.at("intensity").colour();
      if (obj.has("falloff"))
        light.inverse_square = obj.at("falloff").choice<bool>({{"inverse_square", true}, {"none", false}});
      break;
    }
    case LightType::directional: {
      const JsonObject obj = value.object({"type", "direction", "intensity"});
      light.direction = obj.at("direction").direction();
      light.intensity = obj.at("intensity").colour();
      light.inverse_square = false;  // SCENE_FORMAT.md "Lights": no 1/r^2 for a directional light
      break;
    }
    case LightType::spot: {
      const JsonObject obj = value.object({"type", "position", "direction", "intensity", "cutoff", "soft_edge"});
      light.position = obj.at("position").vec3();
      light.direction = obj.at("direction").direction();
      light.intensity = obj.at("intensity").colour();
      light.cutoff = obj.at("cutoff").number_in(0.0, false, 180.0, true);
      if (obj.has("soft_edge")) light.soft_edge = obj.at("soft_edge").number_in(0.0, true, light.cutoff, true);
      break;
    }
    case LightType::area: {
      if (!value.json().contains("shape")) value.context().fail(value.path() + "/shape", "required key is missing");
      const JsonValue shape(value.context(), value.json()["shape"], value.path() + "/shape");
      light.shape = shape.choice<LightShape>({{"rect", LightShape::rect},
                                              {"disk", LightShape::disk},
                                              {"triangle", LightShape::triangle},
                                              {"mesh", LightShape::mesh}});
#define PHONGCL_AREA_COMMON "type", "shape", "radiance", "samples", "sampling", "seed", "two_sided"
      const JsonObject obj = light.shape == LightShape::rect ? value.object({"corner", "u", "v", PHONGCL_AREA_COMMON})
                         : light.shape == LightShape::disk
                             ? value.object({"center", "normal", "radius", PHONGCL_AREA_COMMON})
                         : light.shape == LightShape::triangle ? value.object({"p0", "p1", "p2", PHONGCL_AREA_COMMON})
                                                               : value.object({"file", "transform", PHONGCL_AREA_COMMON});
#undef PHONGCL_AREA_COMMON
      switch (light.shape) {
        case LightShape::rect:
          light.corner = obj.at("corner").vec3();
          light.u = obj.at("u").vec3();
          light.v = obj.at("v").vec3();
          if (parallel(light.u, light.v)) obj.at("v").fail("expected non-zero area (|u x v| > 0)");
          break;
        case LightShape::disk:
          light.center = obj.at("center").vec3();
          light.normal = obj.at("normal").direction();
          light.radius = obj.at("radius").positive_number();
          break;
        case LightShape::triangle:
          light.p0 = obj.at("p0").vec3();
          light.p1 = obj.at("p1").vec3();
          light.p2 = obj.at("p2").vec3();
          if (parallel(light.p1 - light.p0, light.p2 - light.p0))
            obj.at("p2").fail("expected a non-degenerate triangle (non-zero area)");
          break;
        default:  // mesh: its area is known only once the mesh is loaded (lights module)
          light.file = obj.at("file").file_path();
          if (obj.has("transform")) light.transform = read_transform(obj.at("transform"));
          break;
      }
      light.radiance = obj.at("radiance").colour();
      read_sampling(obj, light);
      light.two_sided = obj.boolean_or("two_sided", false);
      break;
    }
    case LightType::volume: {
      if (!value.json().contains("shape")) value.context().fail(value.path() + "/shape", "required key is missing");
      const JsonValue shape(value.context(), value.json()["shape"], value.path() + "/shape");
      light.shape = shape.choice<LightShape>({{"box", LightShape::box}, {"sphere", LightShape::sphere}});
#define PHONGCL_VOLUME_COMMON "type", "shape", "intensity", "samples", "sampling", "seed"
      const JsonObject obj = light.shape == LightShape::box ? value.object({"min", "max", PHONGCL_VOLUME_COMMON})
                                                        : value.object({"center", "radius", PHONGCL_VOLUME_COMMON});
#undef PHONGCL_VOLUME_COMMON
      if (light.shape == LightShape::box) {
        light.min = obj.at("min").vec3();
        light.max = obj.at("max").vec3();
        check_min_max(obj, light.min, light.max);
      } else {
        light.center = obj.at("center").vec3();
        light.radius = obj.at("radius").positive_number();
      }
      light.intensity = obj.at("intensity").colour();
      read_sampling(obj, light);
      break;
    }
  }
  return light;
}

// Rejects duplicate keys while parsing (nlohmann would silently keep the last one, and a typo must never silently
// render something else). Tracks the JSON pointer of the value being parsed for the message.
class DuplicateKeyCheck {
 public:
  explicit DuplicateKeyCheck(const Context& ctx) : ctx_(ctx) {}

  bool operator()(int /*depth*/, Json::parse_event_t event, Json& parsed) {
    using E = Json::parse_event_t;
    switch (event) {
      case E::object_start: frames_.push_back(Frame{true, {}, {}, 0}); break;
      case E::array_start: frames_.push_back(Frame{false, {}, {}, 0}); break;
      case E::key: {
        Frame& top = frames_.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second) ctx_.fail(path(), "duplicate key");
        break;
      }
      case E::object_end:
      case E::array_end:
        frames_.pop_back();
        finished_value();
        break;
      case E::value: finished_value(); break;
    }
    return true;
  }

 private:
  struct Frame {
    bool object;
    std::set<std::string> keys;
    std::string key;    // object: the key of the value being parsed
    std::size_t index;  // array: the index of the value being parsed
  };
  void finished_value() {
    if (!frames_.empty() && !frames_.back().object) ++frames_.back().index;
  }
  std::string path() const {
    std::string p;
    for (const Frame& f : frames_) {
      p += '/';
      p += f.object ? escape_pointer_token(f.key) : std::to_string(f.index);
    }
    return p;
  }

  const Context& ctx_;
  std::vector<Frame> frames_;
};

}  // namespace

Scene parse_scene(const std::string& json_text, const fs::path& base_dir, const std::string& label) {
  const Context ctx(label, base_dir);
  Json root;
  try {
    DuplicateKeyCheck check(ctx);
    root = Json::parse(json_text, std::ref(check), /*allow_exceptions=*/true, /*ignore_comments=*/false);
  } catch (const Json::parse_error& e) {
    // nlohmann's own message already gives the line and column.
    ctx.fail_file("invalid JSON at byte " + std::to_string(e.byte) + ": " + strip_json_tag(e.what()));
  } catch (const Json::exception& e) {
    // e.g. a number literal too large for a double ("1e400"): name where that literal first occurs.
    std::string where;
    const std::string what = strip_json_tag(e.what());
    const std::size_t q0 = what.find('\''), q1 = what.rfind('\'');
    if (q0 != std::string::npos && q1 > q0 + 1) {
      const std::size_t at = json_text.find(what.substr(q0 + 1, q1 - q0 - 1));
      if (at != std::string::npos) where = " at byte " + std::to_string(at + 1) + " (" + line_column(json_text, at) + ")";
    }
    ctx.fail_file("invalid JSON" + where + ": " + what);
  }

  const JsonValue root_value(ctx, root, "");
  if (!root.is_object()) root_value.expected("an object");
  // The format first: a file of another format or version should say so, not complain about its keys.
  if (!root.contains("format")) ctx.fail("/format", "required key is missing (expected \"phongcl-scene/1\")");
  const JsonValue format(ctx, root["format"], "/format");
  if (format.string() != "phongcl-scene/1") format.expected("\"phongcl-scene/1\"");

  const JsonObject obj = root_value.object({"format", "camera", "render", "materials", "objects", "lights"});
  Scene scene;
  scene.camera = read_camera(obj.at("camera"));
  if (obj.has("render")) scene.render = read_render(obj.at("render"));

  const JsonValue materials = obj.at("materials");
  if (!materials.json().is_object()) materials.expected("an object (material name -> material)");
  if (materials.json().empty()) materials.fail("expected at least one material");
  for (const auto& item : materials.json().items())
    scene.materials.push_back(
        read_material(item.key(), JsonValue(ctx, item.value(), "/materials/" + escape_pointer_token(item.key()))));

  const JsonValue objects = obj.at("objects");
  const std::vector<JsonValue> object_values = objects.array();
  if (object_values.empty()) objects.fail("expected at least one object");
  for (const JsonValue& v : object_values) scene.objects.push_back(read_object(v, scene.materials));

  for (const JsonValue& v : obj.at("lights").array()) scene.lights.push_back(read_light(v));
  return scene;
}

Scene read_scene(const fs::path& file) {
  // A folder opens as a stream on Linux and then reads as "invalid JSON at byte 1": say what it is instead.
  std::error_code ec;
  if (fs::is_directory(file, ec)) throw InputError(file.string() + ": is a directory, not a scene file");
  if (!fs::exists(file, ec)) throw InputError(file.string() + ": cannot open the scene file: no such file");
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open the scene file");
  std::ostringstream text;
  text << in.rdbuf();
  if (in.bad()) throw InputError(file.string() + ": cannot read the scene file");
  Scene scene = parse_scene(text.str(), file.parent_path(), file.string());
  scene.file = file;
  return scene;
}

}  // namespace phongcl
