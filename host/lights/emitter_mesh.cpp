// Mesh area emitters in world space (docs/FORMAT.md "Lights" area mesh: A is the sum over the non-degenerate faces
// after the transform; n_L the face normal).
#include "lights/emitter_mesh.h"

#include <cmath>

#include "core/error.h"
#include "mesh/mesh_io.h"

namespace phongcl {

EmitterMesh make_emitter_mesh(const TriMesh& mesh, const glm::dmat4& matrix, const std::string& where) {
  // det(M) < 0 flips (p1 - p0) x (p2 - p0) against the inverse-transposed normal: negate it back (see header).
  const double orientation = glm::determinant(glm::dmat3(matrix)) < 0.0 ? -1.0 : 1.0;
  EmitterMesh out;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    std::array<glm::dvec3, 3> p;
    for (int c = 0; c < 3; ++c) {
      const std::uint32_t vi = mesh.triangles[f][c];
      PHONGCL_CHECK(vi < mesh.positions.size(), "mesh triangle refers to a missing vertex");
      p[c] = glm::dvec3(matrix * glm::dvec4(mesh.positions[vi], 1.0));
    }
    const glm::dvec3 e1 = p[1] - p[0], e2 = p[2] - p[0];
    const glm::dvec3 c = glm::cross(e1, e2);
    const double twice_area = glm::length(c);
    // The "Vertex normals" degenerate test; the explicit > 0 also rejects zero-length edges and non-finite input.
    if (!(twice_area > 1e-12 * glm::length(e1) * glm::length(e2)) || !(twice_area > 0.0) ||
        !std::isfinite(twice_area))
      continue;
    out.triangles.push_back(p);
    out.normals.push_back(orientation * (c / twice_area));
    out.areas.push_back(0.5 * twice_area);
    out.faces.push_back(static_cast<std::uint32_t>(f));
    out.total_area += 0.5 * twice_area;
  }
  if (out.triangles.empty() || !(out.total_area > 0.0))
    throw InputError(where + ": the mesh emitter has no face with non-zero area");
  return out;
}

EmitterMesh load_emitter_mesh(const Light& light, const std::filesystem::path& scene_file) {
  // Errors name the scene file and the light's JSON path before the mesh's own message (file and line or byte).
  const std::string where = (scene_file.empty() ? "" : scene_file.string() + ": ") + light.json_path + "/file";
  TriMesh mesh;
  try {
    mesh = load_mesh(light.file);
  } catch (const InputError& e) {
    throw InputError(where + ": " + e.what());
  }
  return make_emitter_mesh(mesh, light.transform.matrix(), where + " (" + light.file.string() + ")");
}

}  // namespace phongcl
