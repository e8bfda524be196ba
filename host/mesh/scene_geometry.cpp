// All objects of a scene as one world-space triangle set (docs/FORMAT.md "Objects", "transform", "Vertex normals",
// "Materials and vertex colours"): mesh or built-in shape, vertex normals in object space, then points through M,
// normals through the inverse transpose of M's 3x3 part, renormalised; det(M) < 0 reverses each triangle's winding
// so that the geometric normal is negated along with the vertex normals.
#include "mesh/scene_geometry.h"

#include <chrono>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error.h"
#include "mesh/mesh_io.h"
#include "mesh/shapes.h"
#include "mesh/vertex_normals.h"

namespace phongcl {
namespace {

// Zero stays zero (the renderer then uses the geometric normal); rescaled first so tiny normals cannot underflow.
glm::dvec3 renormalize(const glm::dvec3& v) {
  const double m = std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  if (!(m > 0.0) || !std::isfinite(m)) return glm::dvec3(0.0);
  const glm::dvec3 s = v / m;
  return s / std::sqrt(glm::dot(s, s));
}

bool finite(const glm::dvec3& v) { return std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z); }

}  // namespace

SceneGeometry build_scene_geometry(const Scene& scene) {
  SceneGeometry g;
  g.objects.reserve(scene.objects.size());
  for (std::size_t o = 0; o < scene.objects.size(); ++o) {
    const Object& obj = scene.objects[o];
    PHONGCL_CHECK(obj.material >= 0 && static_cast<std::size_t>(obj.material) < scene.materials.size(),
                  "object material index out of range");
    const Material& material = scene.materials[static_cast<std::size_t>(obj.material)];

    TriMesh mesh;
    CornerNormals cn;
    const auto load_start = std::chrono::steady_clock::now();
    if (obj.kind == ShapeKind::mesh) {
      // Errors name the scene file and the object's JSON path before the mesh's own message (file, line or byte).
      const std::string where = (scene.file.empty() ? "" : scene.file.string() + ": ") + obj.json_path + "/mesh";
      try {
        mesh = load_mesh(obj.mesh);
      } catch (const InputError& e) {
        throw InputError(where + ": " + e.what());
      }
      for (const std::string& w : mesh.warnings) g.warnings.push_back(where + ": " + w);
      if (obj.normals == NormalWeighting::file) {
        if (mesh.normals.empty())
          throw InputError(scene.file.string() + ": " + obj.json_path + "/normals: \"file\" but the mesh " +
                           obj.mesh.string() +
                           " stores no vertex normals (OBJ vn, PLY nx ny nz, NOFF; STL stores none)");
        cn = file_normals(mesh);
      }
    } else {
      mesh = make_shape(obj);
      if (obj.normals == NormalWeighting::file) cn = exact_shape_normals(obj, mesh);
    }
    // --stats "load": reading or making the mesh (file normals included); the rest counts as "normals".
    g.seconds_load += std::chrono::duration<double>(std::chrono::steady_clock::now() - load_start).count();
    if (obj.normals != NormalWeighting::file) cn = compute_vertex_normals(mesh, obj.normals, obj.crease_angle);
    PHONGCL_CHECK(cn.corners.size() == mesh.triangles.size(), "one corner triple per triangle");
    PHONGCL_CHECK(cn.fan_vertex.size() == cn.normals.size(), "one vertex per fan");

    const glm::dmat4 M = obj.transform.matrix();
    const glm::dmat3 N = obj.transform.normal_matrix();
    const bool mirrors = obj.transform.mirrors();
    const bool use_colors = material.vertex_colors && !mesh.colors.empty();
    if (use_colors) PHONGCL_CHECK(mesh.colors.size() == mesh.positions.size(), "one colour per vertex");

    // Render vertices are the fans: (mesh vertex, fan) pairs, in fan order.
    const std::size_t base = g.positions.size();
    PHONGCL_CHECK(base + cn.normals.size() < std::size_t(UINT32_MAX), "too many render vertices");
    for (std::size_t f = 0; f < cn.normals.size(); ++f) {
      const std::uint32_t v = cn.fan_vertex[f];
      PHONGCL_CHECK(v < mesh.positions.size(), "fan vertex out of range");
      const glm::dvec3 p = glm::dvec3(M * glm::dvec4(mesh.positions[v], 1.0));
      if (!finite(p))
        throw InputError(scene.file.string() + ": " + obj.json_path +
                         "/transform: a transformed vertex position is not finite");
      g.positions.push_back(p);
      g.normals.push_back(renormalize(N * cn.normals[f]));
      g.colors.push_back(use_colors ? mesh.colors[v] : material.kd);
    }

    ObjectInfo info;
    info.material = obj.material;
    info.shading = obj.shading;
    info.vertex_colors = use_colors;
    info.first_triangle = static_cast<std::uint32_t>(g.triangles.size());
    info.triangle_count = static_cast<std::uint32_t>(mesh.triangles.size());
    for (const auto& c : cn.corners) {
      std::array<std::uint32_t, 3> t;
      for (int k = 0; k < 3; ++k) t[k] = static_cast<std::uint32_t>(base + c[k]);
      if (mirrors) std::swap(t[1], t[2]);  // det(M) < 0: the world geometric normal is negated
      g.triangles.push_back(t);
      g.triangle_object.push_back(static_cast<std::uint32_t>(o));
    }
    g.objects.push_back(info);
    g.crease_edges += cn.crease_edges;
    g.vertices_split += cn.vertices_split;
  }
  return g;
}

}  // namespace phongcl
