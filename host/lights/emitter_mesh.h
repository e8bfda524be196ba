// Helpers of the area-light expansion (docs/FORMAT.md "Lights" area, "Sampling patterns" disk and mesh maps):
// the mesh emitter in world space, its per-face sample shares, the disk frame and the concentric disk map. Exposed
// so the tests (and the reference renderer) use exactly the maps the expansion uses.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/tri_mesh.h"
#include "scene/scene.h"

namespace phongcl {

// A mesh emitter after its transform: only its non-degenerate faces, in face order, in world space.
struct EmitterMesh {
  std::vector<std::array<glm::dvec3, 3>> triangles;  // world-space corners p0, p1, p2
  std::vector<glm::dvec3> normals;                   // n_L per triangle, unit
  std::vector<double> areas;                         // A_t = |(p1 - p0) x (p2 - p0)| / 2, world space
  std::vector<std::uint32_t> faces;                  // the source face index of each kept triangle
  double total_area = 0.0;                           // A, the sum of areas
};

// Points through `matrix` (docs/FORMAT.md "Objects" M); faces degenerate by the "Vertex normals" test
// (|e1 x e2| <= 1e-12 |e1| |e2|, applied to the world-space corners) are dropped. When det(M) < 0 the face normal
// is negated, as for objects, so that a mirrored emitter still emits to the side its normals face.
// InputError (naming `where`) when no face with positive area is left.
EmitterMesh make_emitter_mesh(const TriMesh& mesh, const glm::dmat4& matrix, const std::string& where);
// load_mesh(light.file), then make_emitter_mesh with light.transform.matrix(); errors name scene_file (when given)
// and the light's JSON path ("scene.json: /lights/2/file: mesh.off: line 7: ...").
EmitterMesh load_emitter_mesh(const Light& light, const std::filesystem::path& scene_file = {});

// n_t = floor(N A_t / A); the N - sum n_t left over go one each to the largest fractional parts, ties to the
// lower index. Always sums to N.
std::vector<std::uint32_t> emitter_shares(const std::vector<double>& areas, double total_area, std::uint32_t n);

// The disk's tangent frame: t = normalize(w x n), b = n x t, w = (1,0,0) if |n.x| < 0.9, else (0,1,0).
struct DiskFrame {
  glm::dvec3 t{0.0}, b{0.0};
};
DiskFrame disk_frame(const glm::dvec3& unit_normal);

// The contract's concentric map from [0,1)^2 to the unit disk: returns rho (cos theta, sin theta).
glm::dvec2 concentric_disk(const glm::dvec2& s);

}  // namespace phongcl
