// Tests of the scene reader (docs/FORMAT.md "Keys"): every class of bad input names the file and the JSON path;
// valid scenes, defaults, path resolution; plus the Scene helpers (overrides, spellings).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "scene/scene_reader.h"

namespace phongcl {
namespace {

using Json = nlohmann::ordered_json;

// A small valid scene with every object and light kind, edited by the tests below.
Json base_scene() {
  return Json::parse(R"({
    "format": "phongcl-scene/1",
    "camera": {"eye": [0, 0, 3], "target": [0, 0, 0], "up": [0, 1, 0], "fov_y": 40, "width": 64, "height": 48},
    "materials": {"a": {"kd": [0.5, 0.5, 0.5]}, "b": {"ka": [1, 1, 1], "ks": [0.2, 0.2, 0.2], "shininess": 8}},
    "objects": [
      {"mesh": "meshes/thing.off", "material": "a"},
      {"shape": "quad", "corner": [-1, -1, 0], "u": [2, 0, 0], "v": [0, 2, 0], "material": "b", "shading": "flat"},
      {"shape": "sphere", "center": [0, 0, 0], "radius": 0.5, "subdivisions": 2, "material": "a"},
      {"shape": "box", "min": [-1, -1, -1], "max": [1, 0, 1], "material": "b"}
    ],
    "lights": [
      {"type": "point", "position": [0, 2, 0], "intensity": [1, 1, 1]},
      {"type": "directional", "direction": [0, -1, 0], "intensity": [0.5, 0.5, 0.5]},
      {"type": "spot", "position": [0, 2, 0], "direction": [0, -1, 0], "intensity": [1, 1, 1], "cutoff": 30},
      {"type": "area", "shape": "rect", "corner": [0, 2, 0], "u": [1, 0, 0], "v": [0, 0, 1], "radiance": [1, 1, 1],
       "samples": 16},
      {"type": "area", "shape": "disk", "center": [0, 2, 0], "normal": [0, -1, 0], "radius": 0.5,
       "radiance": [1, 1, 1], "samples": 16},
      {"type": "area", "shape": "triangle", "p0": [0, 2, 0], "p1": [1, 2, 0], "p2": [0, 2, 1], "radiance": [1, 1, 1],
       "samples": 16},
      {"type": "area", "shape": "mesh", "file": "meshes/light.off", "radiance": [1, 1, 1], "samples": 16},
      {"type": "volume", "shape": "box", "min": [0, 1, 0], "max": [1, 2, 1], "intensity": [1, 1, 1], "samples": 8},
      {"type": "volume", "shape": "sphere", "center": [0, 1, 0], "radius": 0.2, "intensity": [1, 1, 1], "samples": 8}
    ]
  })");
}

Scene parse(const Json& json) { return parse_scene(json.dump(), "/scenes", "scene.json"); }

// Parses an edited base scene, expects InputError, and checks that the message names the file and the path.
std::string expect_error(const std::function<void(Json&)>& edit, const std::string& path) {
  Json json = base_scene();
  edit(json);
  try {
    parse(json);
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find("scene.json: " + path + ":"), std::string::npos) << "message: " << message;
    return message;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected InputError at " << path << ", got another exception: " << e.what();
    return {};
  }
  ADD_FAILURE() << "expected InputError at " << path << ", but the scene parsed";
  return {};
}

TEST(SceneReader, BaseSceneParses) {
  const Scene scene = parse(base_scene());
  EXPECT_EQ(scene.objects.size(), 4u);
  EXPECT_EQ(scene.lights.size(), 9u);
  EXPECT_FALSE(scene.objects.empty());
}

TEST(SceneReader, ExampleMessageFromTheBrief) {
  const std::string message = expect_error([](Json& j) { j["objects"][1]["shading"] = "smooth"; }, "/objects/1/shading");
  EXPECT_EQ(message, "scene.json: /objects/1/shading: expected one of \"flat\", \"gouraud\", \"phong\", got \"smooth\"");
}

TEST(SceneReader, UnknownKeysAtEveryDepth) {
  expect_error([](Json& j) { j["colour"] = 1; }, "/colour");
  expect_error([](Json& j) { j["camera"]["fovy"] = 40; }, "/camera/fovy");
  expect_error([](Json& j) { j["render"] = {{"shadow", true}}; }, "/render/shadow");
  expect_error([](Json& j) { j["materials"]["a"]["kdd"] = {1, 1, 1}; }, "/materials/a/kdd");
  expect_error([](Json& j) { j["objects"][0]["radius"] = 1; }, "/objects/0/radius");          // shape key on a mesh
  expect_error([](Json& j) { j["objects"][1]["radius"] = 1; }, "/objects/1/radius");          // sphere key on a quad
  expect_error([](Json& j) { j["objects"][3]["center"] = {0, 0, 0}; }, "/objects/3/center");  // sphere key on a box
  expect_error([](Json& j) { j["objects"][0]["transform"] = {{"rotation", {0, 0, 0}}}; },
               "/objects/0/transform/rotation");
  expect_error([](Json& j) { j["lights"][0]["radius"] = 1; }, "/lights/0/radius");        // area key on a point
  expect_error([](Json& j) { j["lights"][2]["falloff"] = "none"; }, "/lights/2/falloff");  // point key on a spot
  expect_error([](Json& j) { j["lights"][1]["position"] = {0, 0, 0}; }, "/lights/1/position");
  expect_error([](Json& j) { j["lights"][3]["radius"] = 1; }, "/lights/3/radius");       // disk key on a rect
  expect_error([](Json& j) { j["lights"][7]["two_sided"] = true; }, "/lights/7/two_sided");  // area-only key
  expect_error([](Json& j) { j["lights"][8]["min"] = {0, 0, 0}; }, "/lights/8/min");      // box key on a sphere
  expect_error([](Json& j) { j["lights"][6]["transform"]["skew"] = 1; }, "/lights/6/transform/skew");
}

TEST(SceneReader, WrongTypes) {
  expect_error([](Json& j) { j["camera"]["eye"] = "origin"; }, "/camera/eye");
  expect_error([](Json& j) { j["camera"]["eye"][1] = "0"; }, "/camera/eye/1");
  expect_error([](Json& j) { j["camera"]["eye"] = {0, 0}; }, "/camera/eye");
  expect_error([](Json& j) { j["camera"]["width"] = 64.5; }, "/camera/width");
  expect_error([](Json& j) { j["camera"]["width"] = "64"; }, "/camera/width");
  expect_error([](Json& j) { j["camera"] = Json::array(); }, "/camera");
  expect_error([](Json& j) { j["render"] = {{"shadows", 1}}; }, "/render/shadows");
  expect_error([](Json& j) { j["render"] = {{"specular_model", "cook-torrance"}}; }, "/render/specular_model");
  expect_error([](Json& j) { j["materials"] = Json::array({1}); }, "/materials");
  expect_error([](Json& j) { j["materials"]["a"] = 3; }, "/materials/a");
  expect_error([](Json& j) { j["materials"]["a"]["vertex_colors"] = "yes"; }, "/materials/a/vertex_colors");
  expect_error([](Json& j) { j["objects"] = Json::object(); }, "/objects");
  expect_error([](Json& j) { j["objects"][0]["material"] = 0; }, "/objects/0/material");
  expect_error([](Json& j) { j["objects"][0]["mesh"] = Json::array(); }, "/objects/0/mesh");
  expect_error([](Json& j) { j["objects"][0]["normals"] = "smooth"; }, "/objects/0/normals");
  expect_error([](Json& j) { j["objects"][1]["shape"] = "cylinder"; }, "/objects/1/shape");
  expect_error([](Json& j) { j["objects"][0]["transform"] = {{"scale", "big"}}; }, "/objects/0/transform/scale");
  expect_error([](Json& j) { j["lights"] = Json::object(); }, "/lights");
  expect_error([](Json& j) { j["lights"][0]["type"] = "laser"; }, "/lights/0/type");
  expect_error([](Json& j) { j["lights"][0]["falloff"] = "linear"; }, "/lights/0/falloff");
  expect_error([](Json& j) { j["lights"][3]["shape"] = "sphere"; }, "/lights/3/shape");  // a volume shape on an area
  expect_error([](Json& j) { j["lights"][7]["shape"] = "rect"; }, "/lights/7/shape");    // an area shape on a volume
  expect_error([](Json& j) { j["lights"][3]["sampling"] = "blue-noise"; }, "/lights/3/sampling");
  expect_error([](Json& j) { j["lights"][3]["two_sided"] = 1; }, "/lights/3/two_sided");
  expect_error([](Json& j) { j["lights"][3]["samples"] = 16.5; }, "/lights/3/samples");
  expect_error([](Json& j) { j["lights"][0] = "point"; }, "/lights/0");
}

TEST(SceneReader, ColoursAreNonNegative) {
  expect_error([](Json& j) { j["lights"][0]["intensity"][2] = -0.1; }, "/lights/0/intensity/2");
  expect_error([](Json& j) { j["render"] = {{"ambient", {0, -1, 0}}}; }, "/render/ambient/1");
  expect_error([](Json& j) { j["materials"]["b"]["ks"][0] = -1e-9; }, "/materials/b/ks/0");
  expect_error([](Json& j) { j["lights"][3]["radiance"][0] = -2; }, "/lights/3/radiance/0");
  expect_error([](Json& j) { j["lights"][8]["intensity"] = {1, 1}; }, "/lights/8/intensity");
}

TEST(SceneReader, OutOfRange) {
  expect_error([](Json& j) { j["format"] = "phongcl-scene/2"; }, "/format");
  expect_error([](Json& j) { j["camera"]["target"] = j["camera"]["eye"]; }, "/camera/target");
  expect_error([](Json& j) { j["camera"]["up"] = {0, 0, -2}; }, "/camera/up");  // parallel to target - eye
  expect_error([](Json& j) { j["camera"]["up"] = {0, 0, 0}; }, "/camera/up");
  for (double fov : {0.0, -5.0, 180.0, 200.0}) expect_error([&](Json& j) { j["camera"]["fov_y"] = fov; }, "/camera/fov_y");
  for (int w : {0, -1, 16385}) expect_error([&](Json& j) { j["camera"]["width"] = w; }, "/camera/width");
  for (int h : {0, 16385}) expect_error([&](Json& j) { j["camera"]["height"] = h; }, "/camera/height");
  for (double s : {0.0, -1.0}) expect_error([&](Json& j) { j["materials"]["b"]["shininess"] = s; }, "/materials/b/shininess");
  for (double c : {-1.0, 180.5})
    expect_error([&](Json& j) { j["objects"][0]["crease_angle"] = c; }, "/objects/0/crease_angle");
  expect_error([](Json& j) { j["objects"][1]["v"] = {4, 0, 0}; }, "/objects/1/v");  // u x v = 0
  for (double r : {0.0, -0.5}) expect_error([&](Json& j) { j["objects"][2]["radius"] = r; }, "/objects/2/radius");
  for (int s : {-1, 9})
    expect_error([&](Json& j) { j["objects"][2]["subdivisions"] = s; }, "/objects/2/subdivisions");
  expect_error([](Json& j) { j["objects"][3]["max"][1] = -1; }, "/objects/3/max");  // min.y == max.y
  expect_error([](Json& j) { j["objects"][3]["max"][2] = -2; }, "/objects/3/max");  // min.z > max.z
  expect_error([](Json& j) { j["objects"][0]["transform"] = {{"scale", 0}}; }, "/objects/0/transform/scale");
  expect_error([](Json& j) { j["objects"][0]["transform"] = {{"scale", {1, 0, 1}}}; }, "/objects/0/transform/scale");
  expect_error([](Json& j) { j["lights"][1]["direction"] = {0, 0, 0}; }, "/lights/1/direction");
  expect_error([](Json& j) { j["lights"][2]["direction"] = {0, 0, 0}; }, "/lights/2/direction");
  for (double c : {0.0, -10.0, 180.1}) expect_error([&](Json& j) { j["lights"][2]["cutoff"] = c; }, "/lights/2/cutoff");
  for (double s : {-1.0, 30.5}) expect_error([&](Json& j) { j["lights"][2]["soft_edge"] = s; }, "/lights/2/soft_edge");
  expect_error([](Json& j) { j["lights"][3]["v"] = {-2, 0, 0}; }, "/lights/3/v");          // rect with zero area
  expect_error([](Json& j) { j["lights"][4]["normal"] = {0, 0, 0}; }, "/lights/4/normal");
  expect_error([](Json& j) { j["lights"][4]["radius"] = 0; }, "/lights/4/radius");
  expect_error([](Json& j) { j["lights"][5]["p2"] = {2, 2, 0}; }, "/lights/5/p2");         // collinear triangle
  expect_error([](Json& j) { j["lights"][5]["p1"] = {0, 2, 0}; }, "/lights/5/p2");         // p1 == p0
  for (std::int64_t s : {std::int64_t{0}, std::int64_t{-3}, std::int64_t{16777217}})
    expect_error([&](Json& j) { j["lights"][3]["samples"] = s; }, "/lights/3/samples");
  expect_error([](Json& j) { j["lights"][7]["samples"] = 0; }, "/lights/7/samples");
  expect_error([](Json& j) { j["lights"][3]["seed"] = -1; }, "/lights/3/seed");
  expect_error([](Json& j) { j["lights"][3]["seed"] = (std::uint64_t{1} << 53) + 1; }, "/lights/3/seed");
  expect_error([](Json& j) { j["lights"][3]["seed"] = 1.5; }, "/lights/3/seed");
  expect_error([](Json& j) { j["lights"][7]["min"] = {1, 1, 0}; }, "/lights/7/max");       // min.x == max.x
  expect_error([](Json& j) { j["lights"][8]["radius"] = -1; }, "/lights/8/radius");
  expect_error([](Json& j) { j["lights"][6]["file"] = ""; }, "/lights/6/file");
}

TEST(SceneReader, MissingRequiredKeys) {
  expect_error([](Json& j) { j.erase("format"); }, "/format");
  expect_error([](Json& j) { j.erase("camera"); }, "/camera");
  expect_error([](Json& j) { j["camera"].erase("fov_y"); }, "/camera/fov_y");
  expect_error([](Json& j) { j.erase("materials"); }, "/materials");
  expect_error([](Json& j) { j.erase("objects"); }, "/objects");
  expect_error([](Json& j) { j.erase("lights"); }, "/lights");
  expect_error([](Json& j) { j["objects"][0].erase("material"); }, "/objects/0/material");
  expect_error([](Json& j) { j["objects"][1].erase("u"); }, "/objects/1/u");
  expect_error([](Json& j) { j["objects"][2].erase("subdivisions"); }, "/objects/2/subdivisions");
  expect_error([](Json& j) { j["objects"][3].erase("min"); }, "/objects/3/min");
  expect_error([](Json& j) { j["lights"][0].erase("type"); }, "/lights/0/type");
  expect_error([](Json& j) { j["lights"][0].erase("position"); }, "/lights/0/position");
  expect_error([](Json& j) { j["lights"][2].erase("cutoff"); }, "/lights/2/cutoff");
  expect_error([](Json& j) { j["lights"][3].erase("shape"); }, "/lights/3/shape");
  expect_error([](Json& j) { j["lights"][3].erase("samples"); }, "/lights/3/samples");
  expect_error([](Json& j) { j["lights"][4].erase("normal"); }, "/lights/4/normal");
  expect_error([](Json& j) { j["lights"][6].erase("file"); }, "/lights/6/file");
  expect_error([](Json& j) { j["lights"][8].erase("intensity"); }, "/lights/8/intensity");
}

TEST(SceneReader, EmptyCollections) {
  expect_error([](Json& j) { j["materials"] = Json::object(); }, "/materials");
  expect_error([](Json& j) { j["objects"] = Json::array(); }, "/objects");
  Json json = base_scene();
  json["lights"] = Json::array();  // "may be empty"
  EXPECT_TRUE(parse(json).lights.empty());
}

TEST(SceneReader, MaterialNamesAndMeshOrShape) {
  const std::string message = expect_error([](Json& j) { j["objects"][1]["material"] = "c"; }, "/objects/1/material");
  EXPECT_NE(message.find("unknown material \"c\""), std::string::npos) << message;
  expect_error([](Json& j) { j["objects"][0]["shape"] = "quad"; }, "/objects/0");  // both mesh and shape
  expect_error([](Json& j) { j["objects"][1].erase("shape"); }, "/objects/1");     // neither
  // A material name with "/" and "~" is escaped in the JSON pointer (RFC 6901).
  expect_error([](Json& j) { j["materials"]["x/y~z"] = {{"ka", 1}}; }, "/materials/x~1y~0z/ka");
}

TEST(SceneReader, JsonSyntaxErrorsNameFileAndLine) {
  try {
    parse_scene("{\n  \"format\": \"phongcl-scene/1\",\n  \"camera\": [1, 2,]\n}", "", "broken.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    const std::string message = e.what();
    EXPECT_EQ(message.rfind("broken.json: ", 0), 0u) << message;
    EXPECT_NE(message.find("line 3"), std::string::npos) << message;
    EXPECT_NE(message.find("byte"), std::string::npos) << message;
  }
  EXPECT_THROW(parse_scene("", "", "empty.json"), InputError);
  EXPECT_THROW(parse_scene("{\"format\": 1e400}", "", "huge.json"), InputError);  // overflows a double
  EXPECT_THROW(parse_scene("[1, 2, 3]", "", "array.json"), InputError);           // root must be an object
  EXPECT_THROW(parse_scene(base_scene().dump() + " // comment", "", "c.json"), InputError);
}

TEST(SceneReader, DuplicateKeysAreRejected) {
  std::string text = base_scene().dump();
  // Repeat the camera's width inside the camera object: nlohmann would silently keep the last one.
  const std::string needle = "\"width\":64";
  const std::size_t at = text.find(needle);
  ASSERT_NE(at, std::string::npos);
  text.insert(at, "\"width\":32,");
  try {
    parse_scene(text, "", "dup.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dup.json: /camera/width: duplicate key"), std::string::npos) << e.what();
  }
  // In an array element: the path carries the index.
  std::string text2 = base_scene().dump();
  const std::size_t at2 = text2.find("\"cutoff\":30");
  ASSERT_NE(at2, std::string::npos);
  text2.insert(at2, "\"cutoff\":20,");
  try {
    parse_scene(text2, "", "dup.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("dup.json: /lights/2/cutoff: duplicate key"), std::string::npos) << e.what();
  }
}

TEST(SceneReader, IntegralFloatsAreIntegers) {
  Json json = base_scene();
  json["camera"]["width"] = 64.0;
  json["lights"][3]["samples"] = 1.6e1;
  json["lights"][3]["seed"] = 9007199254740992.0;  // 2^53, the largest allowed seed
  const Scene scene = parse(json);
  EXPECT_EQ(scene.camera.width, 64);
  EXPECT_EQ(scene.lights[3].samples, 16u);
  EXPECT_EQ(scene.lights[3].seed, std::uint64_t{1} << 53);
}

TEST(SceneReader, DefaultsAreApplied) {
  const Scene scene = parse(base_scene());
  EXPECT_TRUE(scene.render.shadows);
  EXPECT_EQ(scene.render.ambient, dvec3(0.0));
  EXPECT_EQ(scene.render.background, dvec3(0.0));
  EXPECT_EQ(scene.render.specular_model, SpecularModel::phong);
  const Material& a = scene.materials[0];
  EXPECT_EQ(a.name, "a");
  EXPECT_EQ(a.ka, dvec3(0.0));
  EXPECT_EQ(a.ks, dvec3(0.0));
  EXPECT_EQ(a.shininess, 1.0);
  EXPECT_FALSE(a.vertex_colors);
  const Object& mesh = scene.objects[0];
  EXPECT_EQ(mesh.kind, ShapeKind::mesh);
  EXPECT_EQ(mesh.shading, Shading::phong);
  EXPECT_EQ(mesh.normals, NormalWeighting::angle);
  EXPECT_EQ(mesh.crease_angle, 180.0);
  EXPECT_EQ(mesh.transform.scale, dvec3(1.0));
  EXPECT_EQ(mesh.transform.rotate, dvec3(0.0));
  EXPECT_EQ(mesh.transform.translate, dvec3(0.0));
  EXPECT_EQ(mesh.json_path, "/objects/0");
  EXPECT_TRUE(scene.lights[0].inverse_square);
  EXPECT_EQ(scene.lights[2].soft_edge, 0.0);
  for (int i = 3; i <= 8; ++i) {
    EXPECT_EQ(scene.lights[i].sampling, Sampling::stratified) << i;
    EXPECT_EQ(scene.lights[i].seed, 0u) << i;
    EXPECT_FALSE(scene.lights[i].two_sided) << i;
  }
  EXPECT_EQ(scene.lights[6].transform.scale, dvec3(1.0));
  EXPECT_EQ(scene.lights[8].json_path, "/lights/8");
}

// docs/FORMAT.md "Anisotropic highlights" and render.supersampling: values, defaults, and every bad input named by
// its JSON path.
TEST(SceneReader, AnisotropyAndSupersampling) {
  const Scene plain = parse(base_scene());
  EXPECT_EQ(plain.render.supersampling, 1);
  EXPECT_FALSE(plain.materials[0].anisotropic);
  EXPECT_FALSE(plain.materials[1].anisotropic);

  Json json = base_scene();
  json["render"] = {{"supersampling", 4}};
  json["materials"]["a"]["anisotropy"] = {{"axis", {0, 2, 0.5}}, {"shininess_u", 8}, {"shininess_v", 256.5}};
  const Scene scene = parse(json);
  EXPECT_EQ(scene.render.supersampling, 4);
  const Material& a = scene.materials[0];
  EXPECT_TRUE(a.anisotropic);
  EXPECT_EQ(a.anisotropy.axis, dvec3(0, 2, 0.5));  // object space, not normalised by the reader
  EXPECT_EQ(a.anisotropy.shininess_u, 8.0);
  EXPECT_EQ(a.anisotropy.shininess_v, 256.5);
  EXPECT_FALSE(scene.materials[1].anisotropic);

  auto with_anisotropy = [](Json& j) {
    j["materials"]["a"]["anisotropy"] = {{"axis", {1, 0, 0}}, {"shininess_u", 8}, {"shininess_v", 64}};
  };
  // A material with both is ambiguous: the format forbids it, and the message says why.
  const std::string both = expect_error(
      [&](Json& j) {
        with_anisotropy(j);
        j["materials"]["a"]["shininess"] = 32;
      },
      "/materials/a/shininess");
  EXPECT_NE(both.find("must not give \"shininess\""), std::string::npos) << both;
  expect_error([&](Json& j) { with_anisotropy(j); j["materials"]["a"]["anisotropy"]["axis"] = {0, 0, 0}; },
               "/materials/a/anisotropy/axis");
  expect_error([&](Json& j) { with_anisotropy(j); j["materials"]["a"]["anisotropy"]["axis"] = {1, 0}; },
               "/materials/a/anisotropy/axis");
  for (double s : {0.0, -2.0}) {
    expect_error([&](Json& j) { with_anisotropy(j); j["materials"]["a"]["anisotropy"]["shininess_u"] = s; },
                 "/materials/a/anisotropy/shininess_u");
    expect_error([&](Json& j) { with_anisotropy(j); j["materials"]["a"]["anisotropy"]["shininess_v"] = s; },
                 "/materials/a/anisotropy/shininess_v");
  }
  expect_error([&](Json& j) { with_anisotropy(j); j["materials"]["a"]["anisotropy"].erase("shininess_v"); },
               "/materials/a/anisotropy/shininess_v");
  expect_error([&](Json& j) { with_anisotropy(j); j["materials"]["a"]["anisotropy"].erase("axis"); },
               "/materials/a/anisotropy/axis");
  expect_error([&](Json& j) { with_anisotropy(j); j["materials"]["a"]["anisotropy"]["shininess"] = 3; },
               "/materials/a/anisotropy/shininess");
  expect_error([](Json& j) { j["materials"]["a"]["anisotropy"] = 1; }, "/materials/a/anisotropy");
  for (int k : {0, -1, 17}) expect_error([&](Json& j) { j["render"] = {{"supersampling", k}}; }, "/render/supersampling");
  expect_error([](Json& j) { j["render"] = {{"supersampling", 2.5}}; }, "/render/supersampling");
  expect_error([](Json& j) { j["render"] = {{"supersampling", true}}; }, "/render/supersampling");
}

TEST(SceneReader, PathsAreResolvedAgainstTheSceneFolder) {
  const Scene scene = parse(base_scene());
  EXPECT_EQ(scene.objects[0].mesh, std::filesystem::path("/scenes/meshes/thing.off"));
  EXPECT_EQ(scene.lights[6].file, std::filesystem::path("/scenes/meshes/light.off"));
  Json json = base_scene();
  json["objects"][0]["mesh"] = "/abs/m.obj";  // an absolute path stays as it is
  EXPECT_EQ(parse(json).objects[0].mesh, std::filesystem::path("/abs/m.obj"));
}

TEST(SceneReader, ConformanceSceneParsesWithTheRightValues) {
  const std::filesystem::path file = std::filesystem::path(PHONGCL_REFERENCE_DIR) / "conformance.json";
  const Scene scene = read_scene(file);
  EXPECT_EQ(scene.file, file);
  EXPECT_EQ(scene.camera.eye, dvec3(2.2, 1.6, 3.4));
  EXPECT_EQ(scene.camera.target, dvec3(0, 0.1, 0));
  EXPECT_EQ(scene.camera.fov_y, 42.0);
  EXPECT_EQ(scene.camera.width, 320);
  EXPECT_EQ(scene.camera.height, 240);
  EXPECT_EQ(scene.render.ambient, dvec3(0.02, 0.02, 0.025));
  EXPECT_EQ(scene.render.background, dvec3(0.05, 0.06, 0.08));
  ASSERT_EQ(scene.materials.size(), 5u);
  // File order is kept: clay, metal, paint, colours, floor.
  EXPECT_EQ(scene.materials[0].name, "clay");
  EXPECT_EQ(scene.materials[3].name, "colours");
  EXPECT_TRUE(scene.materials[3].vertex_colors);
  EXPECT_EQ(scene.materials[2].shininess, 12.5);
  ASSERT_EQ(scene.objects.size(), 6u);
  const Object& bunny = scene.objects[0];
  EXPECT_EQ(bunny.mesh, file.parent_path() / "meshes/bunny00.off");
  EXPECT_EQ(bunny.material, 0);
  EXPECT_EQ(bunny.normals, NormalWeighting::max);
  EXPECT_EQ(bunny.transform.scale, dvec3(0.9));
  EXPECT_EQ(bunny.transform.rotate, dvec3(0, 30, 0));
  const Object& fandisk = scene.objects[1];
  EXPECT_EQ(fandisk.material, 1);
  EXPECT_EQ(fandisk.normals, NormalWeighting::area);
  EXPECT_EQ(fandisk.crease_angle, 40.0);
  EXPECT_EQ(fandisk.transform.scale, dvec3(0.9, 0.75, 0.9));
  EXPECT_EQ(fandisk.transform.rotate, dvec3(-20, 50, 10));
  const Object& sphere = scene.objects[2];
  EXPECT_EQ(sphere.kind, ShapeKind::sphere);
  EXPECT_EQ(sphere.subdivisions, 3);
  EXPECT_EQ(sphere.radius, 0.32);
  EXPECT_EQ(sphere.shading, Shading::gouraud);
  EXPECT_EQ(sphere.normals, NormalWeighting::uniform);
  const Object& box = scene.objects[3];
  EXPECT_EQ(box.kind, ShapeKind::box);
  EXPECT_EQ(box.min, dvec3(-0.25, -0.45, -0.25));
  EXPECT_EQ(box.crease_angle, 60.0);
  EXPECT_EQ(scene.objects[4].material, 3);
  EXPECT_EQ(scene.objects[5].kind, ShapeKind::quad);
  EXPECT_EQ(scene.objects[5].material, 4);
  EXPECT_EQ(scene.objects[5].shading, Shading::flat);

  ASSERT_EQ(scene.lights.size(), 10u);
  EXPECT_EQ(scene.lights[0].shape, LightShape::rect);
  EXPECT_EQ(scene.lights[0].sampling, Sampling::grid);
  EXPECT_EQ(scene.lights[0].samples, 64u);
  EXPECT_EQ(scene.lights[1].shape, LightShape::disk);
  EXPECT_EQ(scene.lights[1].seed, 5u);
  EXPECT_EQ(scene.lights[1].normal, dvec3(-1, -0.9, -0.6));
  EXPECT_EQ(scene.lights[2].shape, LightShape::triangle);
  EXPECT_TRUE(scene.lights[2].two_sided);
  EXPECT_EQ(scene.lights[2].sampling, Sampling::halton);
  EXPECT_EQ(scene.lights[3].shape, LightShape::mesh);
  EXPECT_EQ(scene.lights[3].file, file.parent_path() / "meshes/octa.off");
  EXPECT_EQ(scene.lights[3].transform.scale, dvec3(0.12));
  EXPECT_EQ(scene.lights[3].sampling, Sampling::sobol);
  EXPECT_EQ(scene.lights[4].type, LightType::volume);
  EXPECT_EQ(scene.lights[4].shape, LightShape::box);
  EXPECT_EQ(scene.lights[4].sampling, Sampling::random);
  EXPECT_EQ(scene.lights[5].shape, LightShape::sphere);
  EXPECT_EQ(scene.lights[5].radius, 0.2);
  EXPECT_EQ(scene.lights[6].type, LightType::spot);
  EXPECT_EQ(scene.lights[6].cutoff, 18.0);
  EXPECT_EQ(scene.lights[6].soft_edge, 5.0);
  EXPECT_EQ(scene.lights[7].type, LightType::directional);
  EXPECT_EQ(scene.lights[7].direction, dvec3(0.4, -1, -0.3));
  EXPECT_EQ(scene.lights[8].type, LightType::point);
  EXPECT_FALSE(scene.lights[8].inverse_square);
  EXPECT_TRUE(scene.lights[9].inverse_square);
  EXPECT_TRUE(scene.has_sampled_lights());

  const Scene blinn = read_scene(file.parent_path() / "conformance-blinn.json");
  EXPECT_EQ(blinn.render.specular_model, SpecularModel::blinn);
  EXPECT_NO_THROW(read_scene(file.parent_path() / "example.json"));
}

TEST(SceneReader, MissingFileNamesIt) {
  try {
    read_scene("/nonexistent/dir/scene.json");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/dir/scene.json"), std::string::npos) << e.what();
  }
}

TEST(SceneOverrides, ReplaceSizeAndSamplingOfSampledLightsOnly) {
  Scene scene = parse(base_scene());
  SceneOverrides none;
  apply_overrides(scene, none);
  EXPECT_EQ(scene.camera.width, 64);
  EXPECT_EQ(scene.lights[3].samples, 16u);

  SceneOverrides o;
  o.width = 100;
  o.samples = 5;
  o.has_sampling = true;
  o.sampling = Sampling::sobol;
  apply_overrides(scene, o);
  EXPECT_EQ(scene.camera.width, 100);
  EXPECT_EQ(scene.camera.height, 48);  // 0: kept
  for (const Light& light : scene.lights) {
    const bool sampled = light.type == LightType::area || light.type == LightType::volume;
    EXPECT_EQ(light.samples, sampled ? 5u : 1u) << light.json_path;
    EXPECT_EQ(light.sampling, sampled ? Sampling::sobol : Sampling::stratified) << light.json_path;
  }
  SceneOverrides bad;
  bad.width = 16385;
  EXPECT_THROW(apply_overrides(scene, bad), UsageError);
  SceneOverrides bad_samples;
  bad_samples.samples = 16777217;
  EXPECT_THROW(apply_overrides(scene, bad_samples), UsageError);
}

TEST(SceneOverrides, HasSampledLights) {
  Json json = base_scene();
  json["lights"] = Json::array({json["lights"][0], json["lights"][2]});
  EXPECT_FALSE(parse(json).has_sampled_lights());
  EXPECT_TRUE(parse(base_scene()).has_sampled_lights());
}

TEST(SceneOverrides, SpellingsMatchTheFormat) {
  EXPECT_STREQ(to_string(Shading::gouraud), "gouraud");
  EXPECT_STREQ(to_string(NormalWeighting::max), "max");
  EXPECT_STREQ(to_string(NormalWeighting::file), "file");
  EXPECT_STREQ(to_string(Sampling::stratified), "stratified");
  EXPECT_STREQ(to_string(Sampling::sobol), "sobol");
  EXPECT_STREQ(to_string(LightType::directional), "directional");
  EXPECT_STREQ(to_string(SpecularModel::blinn), "blinn");
  // Every spelling read back: the reader accepts exactly what to_string writes.
  for (Shading s : {Shading::flat, Shading::gouraud, Shading::phong}) {
    Json json = base_scene();
    json["objects"][0]["shading"] = to_string(s);
    EXPECT_EQ(parse(json).objects[0].shading, s);
  }
  for (Sampling s : {Sampling::grid, Sampling::stratified, Sampling::random, Sampling::halton, Sampling::sobol}) {
    Json json = base_scene();
    json["lights"][3]["sampling"] = to_string(s);
    EXPECT_EQ(parse(json).lights[3].sampling, s);
  }
  for (NormalWeighting w : {NormalWeighting::uniform, NormalWeighting::area, NormalWeighting::angle,
                            NormalWeighting::max, NormalWeighting::file}) {
    Json json = base_scene();
    json["objects"][0]["normals"] = to_string(w);
    EXPECT_EQ(parse(json).objects[0].normals, w);
  }
}

}  // namespace
}  // namespace phongcl
