// The scene model: plain structs for everything docs/FORMAT.md version 1 describes. The JSON reader
// (scene/scene_reader.h) fills them; nothing downstream sees JSON. Values are in the format's units (angles in
// degrees) and double precision; paths are resolved against the scene file's folder.
#pragma once
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace phongcl {

using glm::dvec3;

enum class SpecularModel { phong, blinn };
enum class Shading { flat, gouraud, phong };
enum class NormalWeighting { uniform, area, angle, max, file };
enum class Sampling { grid, stratified, random, halton, sobol };

struct Camera {
  dvec3 eye{0.0}, target{0.0, 0.0, -1.0}, up{0.0, 1.0, 0.0};
  double fov_y = 40.0;  // degrees
  int width = 1, height = 1;
};

struct RenderSettings {
  bool shadows = true;
  dvec3 ambient{0.0}, background{0.0};
  SpecularModel specular_model = SpecularModel::phong;
  int supersampling = 1;  // k: k x k camera rays per pixel, box-filtered (docs/FORMAT.md "Camera")
};

// docs/FORMAT.md "Anisotropic highlights": the exponents along and across the object-space axis.
struct Anisotropy {
  dvec3 axis{1.0, 0.0, 0.0};  // object space, non-zero (not normalised)
  double shininess_u = 1.0, shininess_v = 1.0;
};

struct Material {
  std::string name;
  dvec3 ka{0.0}, kd{0.0}, ks{0.0};
  double shininess = 1.0;
  bool vertex_colors = false;
  bool anisotropic = false;  // `anisotropy` given: it replaces the specular factor (and `shininess` is absent)
  Anisotropy anisotropy;
};

// docs/FORMAT.md "Objects": M = T * Rz(c) * Ry(b) * Rx(a) * S for rotate [a, b, c] (degrees).
struct Transform {
  dvec3 scale{1.0}, rotate{0.0}, translate{0.0};
  glm::dmat4 matrix() const;        // M
  glm::dmat3 normal_matrix() const; // inverse transpose of M's 3x3 part (not renormalised)
  bool mirrors() const;             // det(M) < 0
};

enum class ShapeKind { mesh, quad, sphere, box };

struct Object {
  std::string json_path;  // e.g. "/objects/3", for messages
  ShapeKind kind = ShapeKind::mesh;
  std::filesystem::path mesh;          // mesh: resolved path
  dvec3 corner{0.0}, u{0.0}, v{0.0};   // quad
  dvec3 center{0.0};                   // sphere
  double radius = 1.0;
  int subdivisions = 0;
  dvec3 min{0.0}, max{0.0};            // box
  int material = 0;                    // index into Scene::materials
  Shading shading = Shading::phong;
  NormalWeighting normals = NormalWeighting::angle;
  double crease_angle = 180.0;         // degrees
  Transform transform;
};

enum class LightType { point, directional, spot, area, volume };
// rect, disk, triangle, mesh: area emitters; box, sphere: volumes.
enum class LightShape { none, rect, disk, triangle, mesh, box, sphere };

struct Light {
  std::string json_path;  // e.g. "/lights/0"
  LightType type = LightType::point;
  // point, spot
  dvec3 position{0.0};
  // directional, spot
  dvec3 direction{0.0, -1.0, 0.0};
  // point, directional, spot, volume
  dvec3 intensity{0.0};
  bool inverse_square = true;  // point: falloff "inverse_square" (true) or "none" (false)
  double cutoff = 180.0, soft_edge = 0.0;  // spot, degrees
  // area and volume
  LightShape shape = LightShape::none;
  dvec3 corner{0.0}, u{0.0}, v{0.0};     // rect
  dvec3 center{0.0}, normal{0.0};        // disk (center, normal, radius), sphere volume (center, radius)
  double radius = 0.0;
  dvec3 p0{0.0}, p1{0.0}, p2{0.0};       // triangle
  std::filesystem::path file;            // mesh emitter
  Transform transform;                   // mesh emitter
  dvec3 min{0.0}, max{0.0};              // box volume
  dvec3 radiance{0.0};                   // area
  std::uint32_t samples = 1;
  Sampling sampling = Sampling::stratified;
  std::uint64_t seed = 0;
  bool two_sided = false;
};

struct Scene {
  std::filesystem::path file;  // the scene file (for messages); empty when parsed from a string
  Camera camera;
  RenderSettings render;
  std::vector<Material> materials;
  std::vector<Object> objects;
  std::vector<Light> lights;

  bool has_sampled_lights() const;  // any area or volume light
};

// Command-line overrides: --width/--height, --samples/--sampling for every area and volume light.
struct SceneOverrides {
  int width = 0, height = 0;  // 0: keep
  std::uint32_t samples = 0;  // 0: keep
  bool has_sampling = false;
  Sampling sampling = Sampling::stratified;
};
void apply_overrides(Scene& scene, const SceneOverrides& overrides);

const char* to_string(Shading);
const char* to_string(NormalWeighting);
const char* to_string(Sampling);
const char* to_string(LightType);
const char* to_string(SpecularModel);

}  // namespace phongcl
