// Assembles every object of a scene into one world-space triangle set: mesh or shape, vertex normals (weighting,
// creases), transform (points by M, normals by the inverse transpose, renormalised; det(M) < 0 reverses each
// triangle's winding so the geometric normal is negated, docs/FORMAT.md "Objects"), vertex colours.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace phongcl {

struct ObjectInfo {
  int material = 0;
  Shading shading = Shading::phong;
  bool vertex_colors = false;  // the material asks for them AND the mesh has them
  std::uint32_t first_triangle = 0, triangle_count = 0;
};

// Render vertices are (mesh vertex, normal fan) pairs: a vertex split by a crease appears once per fan.
struct SceneGeometry {
  std::vector<glm::dvec3> positions;  // world space
  std::vector<glm::dvec3> normals;    // world space, unit or exactly zero (zero: use the geometric normal)
  std::vector<glm::dvec3> colors;     // linear; kd of the object's material where the mesh has none
  std::vector<std::array<std::uint32_t, 3>> triangles;  // into the vertex arrays above
  std::vector<std::uint32_t> triangle_object;           // object index per triangle
  std::vector<ObjectInfo> objects;                      // one per Scene::objects entry

  // Statistics for --stats and the normals tool.
  std::size_t crease_edges = 0, vertices_split = 0;
  double seconds_load = 0.0, seconds_normals = 0.0;  // mesh reading / shape making; normals and assembly
  // The mesh readers' warnings (what they accepted but ignored), each naming the scene file and JSON path.
  std::vector<std::string> warnings;
};

SceneGeometry build_scene_geometry(const Scene& scene);

}  // namespace phongcl
