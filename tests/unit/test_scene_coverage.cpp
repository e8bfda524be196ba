// The example scenes of data/scenes/ together use every key of docs/FORMAT.md's key table and every value of each
// enumerated key (at least eight scenes, together covering every key of the format). Reads the JSON directly, so a
// key the reader silently ignored would still be seen here.
#include <gtest/gtest.h>

#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

namespace phongcl {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

void add_transform(std::set<std::string>& out, const std::string& prefix, const json& t) {
  for (const auto& [k, v] : t.items()) out.insert(prefix + ".transform." + k);
  if (t.contains("scale")) {
    out.insert(prefix + ".transform.scale:" + (t["scale"].is_number() ? "number" : "vec3"));
    const json& s = t["scale"];
    int negative = 0;
    if (s.is_array())
      for (const auto& c : s) negative += c.get<double>() < 0;
    if (s.is_number() && s.get<double>() < 0) negative = 3;
    if (negative % 2 == 1) out.insert(prefix + ".transform:mirrored");
  }
}

std::set<std::string> features(const json& j) {
  std::set<std::string> out;
  for (const auto& [k, v] : j.items()) out.insert(k);
  for (const auto& [k, v] : j["camera"].items()) out.insert("camera." + k);
  if (j.contains("render"))
    for (const auto& [k, v] : j["render"].items()) {
      out.insert("render." + k);
      if (k == "specular_model") out.insert("render.specular_model=" + v.get<std::string>());
      if (k == "shadows") out.insert(std::string("render.shadows=") + (v.get<bool>() ? "true" : "false"));
    }
  for (const auto& [name, m] : j["materials"].items())
    for (const auto& [k, v] : m.items()) {
      out.insert("material." + k);
      if (k == "anisotropy")
        for (const auto& [ak, av] : v.items()) out.insert("material.anisotropy." + ak);
    }
  for (const auto& o : j["objects"]) {
    const std::string kind = o.contains("mesh") ? "mesh" : o["shape"].get<std::string>();
    for (const auto& [k, v] : o.items()) out.insert("object." + kind + "." + k);
    if (o.contains("mesh")) out.insert("object.mesh:" + fs::path(o["mesh"].get<std::string>()).extension().string());
    for (const char* e : {"shading", "normals"})
      if (o.contains(e)) out.insert(std::string("object.") + e + "=" + o[e].get<std::string>());
    if (o.contains("transform")) add_transform(out, "object", o["transform"]);
  }
  for (const auto& l : j["lights"]) {
    const std::string type = l["type"].get<std::string>();
    std::string prefix = "light." + type;
    if (l.contains("shape")) prefix += "." + l["shape"].get<std::string>();
    for (const auto& [k, v] : l.items()) out.insert(prefix + "." + k);
    for (const char* e : {"sampling", "falloff"})
      if (l.contains(e)) out.insert(std::string("light.") + e + "=" + l[e].get<std::string>());
    if (l.contains("two_sided")) out.insert(std::string("light.two_sided=") + (l["two_sided"].get<bool>() ? "true" : "false"));
    if (l.contains("transform")) add_transform(out, prefix, l["transform"]);
  }
  return out;
}

// Every key of docs/FORMAT.md's table, per context, and every value of the enumerated ones.
const std::vector<std::string> required = {
    "format", "camera", "render", "materials", "objects", "lights",
    "camera.eye", "camera.target", "camera.up", "camera.fov_y", "camera.width", "camera.height",
    "render.shadows", "render.ambient", "render.background", "render.specular_model",
    "render.specular_model=phong", "render.specular_model=blinn", "render.shadows=true", "render.shadows=false",
    "render.supersampling",
    "material.ka", "material.kd", "material.ks", "material.shininess", "material.vertex_colors",
    "material.anisotropy", "material.anisotropy.axis", "material.anisotropy.shininess_u",
    "material.anisotropy.shininess_v",
    "object.mesh.mesh", "object.mesh.material", "object.mesh.shading", "object.mesh.normals",
    "object.mesh.crease_angle", "object.mesh.transform",
    "object.mesh:.off", "object.mesh:.obj", "object.mesh:.ply", "object.mesh:.stl",
    "object.quad.corner", "object.quad.u", "object.quad.v", "object.quad.transform",
    "object.sphere.center", "object.sphere.radius", "object.sphere.subdivisions",
    "object.box.min", "object.box.max", "object.box.crease_angle", "object.box.transform",
    "object.shading=flat", "object.shading=gouraud", "object.shading=phong",
    "object.normals=uniform", "object.normals=area", "object.normals=angle", "object.normals=max",
    "object.normals=file",
    "object.transform.scale", "object.transform.rotate", "object.transform.translate",
    "object.transform.scale:number", "object.transform.scale:vec3", "object.transform:mirrored",
    "light.point.position", "light.point.intensity", "light.point.falloff",
    "light.falloff=inverse_square", "light.falloff=none",
    "light.directional.direction", "light.directional.intensity",
    "light.spot.position", "light.spot.direction", "light.spot.intensity", "light.spot.cutoff",
    "light.spot.soft_edge",
    "light.area.rect.corner", "light.area.rect.u", "light.area.rect.v", "light.area.rect.radiance",
    "light.area.rect.samples", "light.area.rect.sampling", "light.area.rect.seed", "light.area.rect.two_sided",
    "light.area.disk.center", "light.area.disk.normal", "light.area.disk.radius",
    "light.area.triangle.p0", "light.area.triangle.p1", "light.area.triangle.p2",
    "light.area.mesh.file", "light.area.mesh.transform", "light.area.mesh.transform.scale",
    "light.area.mesh.transform.rotate", "light.area.mesh.transform.translate",
    "light.volume.box.min", "light.volume.box.max", "light.volume.box.intensity", "light.volume.box.samples",
    "light.volume.sphere.center", "light.volume.sphere.radius", "light.volume.sphere.intensity",
    "light.volume.sphere.sampling", "light.volume.sphere.seed",
    "light.sampling=grid", "light.sampling=stratified", "light.sampling=random", "light.sampling=halton",
    "light.sampling=sobol", "light.two_sided=true", "light.two_sided=false",
};

}  // namespace

TEST(SceneCoverage, ExampleScenesUseEveryKeyOfTheFormat) {
  std::set<std::string> seen;
  int scenes = 0;
  for (const auto& e : fs::directory_iterator(fs::path(PHONGCL_DATA_DIR) / "scenes")) {
    if (e.path().extension() != ".json") continue;
    std::ifstream in(e.path());
    const auto f = features(json::parse(in));
    seen.insert(f.begin(), f.end());
    ++scenes;
  }
  EXPECT_GE(scenes, 8);
  for (const auto& r : required) EXPECT_TRUE(seen.count(r)) << "no example scene uses " << r;
}

}  // namespace phongcl
