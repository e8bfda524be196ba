// The scene packed into the flat arrays the kernels read (kernels/shared/types.h): triangles in BVH leaf order,
// render vertices, per-object materials, light samples, the camera. Only what the scene uses gets a buffer
// (normals only with phong or gouraud objects, colours only with vertex colours, gouraud lists only with gouraud,
// the per-object anisotropy only with anisotropic materials).
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "bvh/bvh.h"
#include "kernels/shared/types.h"
#include "lights/light_samples.h"
#include "mesh/scene_geometry.h"
#include "render/kernel_features.h"
#include "scene/scene.h"

namespace phongcl {

// Every position is camera-relative (docs/ROBUSTNESS.md): world position - origin, subtracted in double and only
// then rounded to float, so precision follows the distance from the eye, not from the world's origin.
struct PackedScene {
  glm::dvec3 origin{0.0};  // the world position of the kernels' (0, 0, 0): the eye
  PclCamera camera{};
  KernelFeatures features;
  std::vector<PclBvhNode> nodes;       // binary BVH: primary rays, the scalar light loop, packets-bvh2
  std::vector<PclBvh4Node> nodes4;     // 4-wide BVH of the packet shadow rays (empty without shadows)
  std::vector<glm::vec4> tri_verts;    // 3 per triangle, BVH order
  std::vector<PclTriangle> triangles;  // BVH order
  std::vector<PclObject> objects;
  std::vector<PclAnisotropy> anisotropy;  // one per object when features.anisotropy, else empty
  std::vector<glm::vec4> positions;    // render vertices; w: the offset magnitude of the vertex's fan (offset.cl)
  std::vector<glm::vec4> normals;      // empty unless phong or gouraud shading is used
  std::vector<glm::vec4> colors;       // empty unless vertex colours are used
  std::vector<PclLight> lights;
  std::vector<float> light_soa;  // the same, PCL_LF_* chunks of 16 (packet kernels)
  std::uint32_t light_chunks = 0;
  // With features.adaptive (render/adaptive_lights.h): light_soa repacked, each light's chunks in a spread order,
  // their ranges, the tolerance and the chunks before a light's first test. Empty and unused otherwise.
  std::vector<PclLightRange> light_ranges;
  float adaptive_tolerance = 0.0f;
  std::uint32_t adaptive_scene_lights = 0;  // the scene's lights (each single-sample light one)
  std::vector<std::uint32_t> gouraud_vertices;      // render vertices of gouraud objects
  std::vector<std::uint32_t> gouraud_vertex_object; // their object
  std::vector<std::uint32_t> gouraud_slot;          // per render vertex: index into gouraud_vertices (or ~0u)
  glm::vec4 ambient{0.0f}, background{0.0f};
};

// The camera of docs/FORMAT.md "Camera", computed in double and stored as float, its eye relative to origin.
PclCamera pack_camera(const Camera& camera, const glm::dvec3& origin);

PackedScene pack_scene(const Scene& scene, const SceneGeometry& geometry, const ExpandedLights& lights,
                       const Bvh& bvh);

// The order the kernels get light samples in: each light's samples grouped, in Morton order of position.
std::vector<std::uint32_t> packet_order(const ExpandedLights& lights);

// Writes light sample l into lane `slot` % 16 of chunk `slot` / 16 of a PCL_LF_* structure-of-arrays buffer (the
// chunk must exist; its other lanes are left as they are).
void store_light_lane(std::vector<float>& soa, std::size_t slot, const PclLight& l);

// The camera-relative float triangles the kernels trace, in original order (the BVH builder's input).
std::vector<std::array<glm::vec3, 3>> float_triangles(const SceneGeometry& geometry, const glm::dvec3& origin);

// The origin of a scene's camera-relative coordinates.
inline glm::dvec3 kernel_origin(const Scene& scene) { return scene.camera.eye; }

}  // namespace phongcl
