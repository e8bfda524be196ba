// The scene file reader: JSON text -> Scene, the schema of docs/FORMAT.md "Keys" (which keys, their types, defaults
// and ranges) on the general validation of scene/json_validation.h, naming the file and the JSON path (RFC 6901
// pointer) of anything wrong. The JSON types stay inside scene/.
#include "scene/scene_reader.h"

#include <cmath>
#include <cstdint>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"
#include "scene/json_validation.h"
#include "scene/spellings.h"

namespace phongcl {
namespace {

using namespace json;  // JsonValue, JsonObject, Context, parse_json
namespace fs = std::filesystem;

// The degeneracy test of docs/FORMAT.md "Vertex normals": |a x b| <= 1e-12 |a| |b| is treated as parallel (zero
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
        obj.at("specular_model").choice(specular_model_spellings);
  if (obj.has("supersampling")) render.supersampling = static_cast<int>(obj.at("supersampling").integer(1, 16));
  return render;
}

// docs/FORMAT.md "Anisotropic highlights": axis (object space, non-zero), shininess_u and shininess_v (> 0).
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
    // The two exponents replace shininess, so a material giving both would be ambiguous (docs/FORMAT.md "Keys").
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
    kind = shape.choice(object_shape_spellings);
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
    o.shading = obj.at("shading").choice(shading_spellings);
  if (obj.has("normals"))
    o.normals = obj.at("normals").choice(normal_weighting_spellings);
  if (obj.has("crease_angle")) o.crease_angle = obj.at("crease_angle").number_in(0.0, true, 180.0, true);
  if (obj.has("transform")) o.transform = read_transform(obj.at("transform"));
  return o;
}

// samples, sampling, seed: shared by area and volume lights.
void read_sampling(const JsonObject& obj, Light& light) {
  light.samples = static_cast<std::uint32_t>(obj.at("samples").integer(1, 16777216));
  if (obj.has("sampling"))
    light.sampling = obj.at("sampling").choice(sampling_spellings);
  constexpr std::int64_t two_to_53 = std::int64_t{1} << 53;
  if (obj.has("seed")) light.seed = static_cast<std::uint64_t>(obj.at("seed").integer(0, two_to_53));
}

Light read_light(const JsonValue& value) {
  if (!value.json().is_object()) value.expected("an object");
  if (!value.json().contains("type")) value.context().fail(value.path() + "/type", "required key is missing");
  const JsonValue type_value(value.context(), value.json()["type"], value.path() + "/type");
  Light light;
  light.json_path = value.path();
  light.type = type_value.choice(light_type_spellings);
  switch (light.type) {
    case LightType::point: {
      const JsonObject obj = value.object({"type", "position", "intensity", "falloff"});
      light.position = obj.at("position").vec3();
      light.intensity = obj.at("intensity").colour();
      if (obj.has("falloff"))
        light.inverse_square = obj.at("falloff").choice(falloff_spellings);
      break;
    }
    case LightType::directional: {
      const JsonObject obj = value.object({"type", "direction", "intensity"});
      light.direction = obj.at("direction").direction();
      light.intensity = obj.at("intensity").colour();
      light.inverse_square = false;  // docs/FORMAT.md "Lights": no 1/r^2 for a directional light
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
      light.shape = shape.choice(area_shape_spellings);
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
      light.shape = shape.choice(volume_shape_spellings);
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

}  // namespace

Scene parse_scene(const std::string& json_text, const fs::path& base_dir, const std::string& label) {
  const Context ctx(label, base_dir);
  const Json root = parse_json(json_text, ctx);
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
