// Vertex normals with uniform, area, angle and Max weights and crease splitting (docs/FORMAT.md "Vertex normals").
// Computed in object space in double precision. Each triangle corner gets an index into a list of fan normals:
// corners joined across non-crease edges around a vertex share one fan. A fan whose weighted sum is zero (all its
// faces degenerate) stores the zero vector (the renderer then uses the geometric normal).
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include "mesh/tri_mesh.h"
#include "scene/scene.h"

namespace phongcl {

struct CornerNormals {
  std::vector<glm::dvec3> normals;                      // one per fan: unit length or exactly zero
  std::vector<std::uint32_t> fan_vertex;                // the mesh vertex each fan belongs to
  std::vector<std::array<std::uint32_t, 3>> corners;    // per triangle corner: index into normals
  std::size_t crease_edges = 0;                         // interior edges found to be creases
  std::size_t vertices_split = 0;                       // vertices with more than one fan
};

// weighting must not be NormalWeighting::file (use file_normals below). crease_angle in degrees, 0..180.
CornerNormals compute_vertex_normals(const TriMesh& mesh, NormalWeighting weighting, double crease_angle);

// "file": the mesh's own per-vertex normals (one fan per vertex); InputError when the mesh stores none.
CornerNormals file_normals(const TriMesh& mesh);

}  // namespace phongcl
