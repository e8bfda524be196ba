// The plain OpenMesh 9 read path (docs/FORMAT.md "Objects") that phongcl's strict readers replaced, kept so that
// tests can check the strict readers against it: OpenMesh::IO::read_mesh into a PolyMesh with double points (so
// that polygons keep their vertex order), then the same TriMesh the strict readers give. OpenMesh types stay here.
#include "mesh/openmesh_reader.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "core/error.h"
#include "mesh/mesh_text.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw InputError(file.string() + ": " + what);
}

// Fan triangulation from the first vertex: (v0, v1, v2), (v0, v2, v3), ... keeps the face's orientation.
void append_fan(TriMesh& mesh, const std::uint32_t* face, std::size_t n) {
  for (std::size_t k = 1; k + 1 < n; ++k) mesh.triangles.push_back({face[0], face[k], face[k + 1]});
}

struct OmTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  using Color = OpenMesh::Vec3d;  // colours arrive unscaled: bytes as 0..255, floats as they are
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
};
using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<OmTraits>;

bool finite(const OpenMesh::Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

TriMesh read_mesh_openmesh(const fs::path& file) {
  mesh_text::check_readable(file);
  const std::string ext = mesh_text::lower_extension(file);
  OmMesh om;
  om.request_vertex_colors();
  om.request_vertex_normals();
  // Both the request above and these flags are needed for OpenMesh to read colours and normals (measured with
  // OpenMesh 9).
  OpenMesh::IO::Options opts = OpenMesh::IO::Options::VertexColor | OpenMesh::IO::Options::VertexNormal;
  if (!OpenMesh::IO::read_mesh(om, file.string(), opts))
    fail(file, "OpenMesh cannot read it as a " + ext.substr(ext.empty() ? 0 : 1) + " mesh (wrong format or corrupt)");

  TriMesh mesh;
  const std::size_t nv = om.n_vertices();
  mesh.positions.resize(nv);
  for (const auto v : om.vertices()) {
    const auto& p = om.point(v);
    if (!finite(p)) fail(file, "vertex " + std::to_string(v.idx()) + " has a non-finite coordinate");
    mesh.positions[static_cast<std::size_t>(v.idx())] = {p[0], p[1], p[2]};
  }

  // A face that would make a complex (non-manifold) edge is added by OpenMesh's importer on fresh copies of its
  // vertices, marked fixed_nonmanifold, which carry the position but neither colour nor normal. Map each copy back
  // to the first unmarked vertex at exactly the same position: the file's own vertex (STL identifies vertices by
  // position anyway). Where two file vertices share a position the first is taken.
  std::vector<std::uint32_t> original(nv);
  bool any_copy = false;
  for (std::size_t i = 0; i < nv; ++i) {
    original[i] = static_cast<std::uint32_t>(i);
    any_copy = any_copy || om.status(OmMesh::VertexHandle(static_cast<int>(i))).fixed_nonmanifold();
  }
  if (any_copy) {
    std::map<std::array<double, 3>, std::uint32_t> first_at;
    for (std::size_t i = 0; i < nv; ++i) {
      if (om.status(OmMesh::VertexHandle(static_cast<int>(i))).fixed_nonmanifold()) continue;
      const auto& p = mesh.positions[i];
      first_at.emplace(std::array<double, 3>{p.x, p.y, p.z}, static_cast<std::uint32_t>(i));
    }
    for (std::size_t i = 0; i < nv; ++i) {
      if (!om.status(OmMesh::VertexHandle(static_cast<int>(i))).fixed_nonmanifold()) continue;
      const auto& p = mesh.positions[i];
      if (const auto it = first_at.find({p.x, p.y, p.z}); it != first_at.end()) original[i] = it->second;
    }
  }

  std::vector<std::uint32_t> face, mapped;
  for (const auto f : om.faces()) {
    // The face's halfedge points to the face's first vertex as listed in the file (PolyConnectivity::add_face sets
    // it to the halfedge v[n-1] -> v[0]) and the face-vertex circulator starts there: checked in the tests.
    face.clear();
    for (const auto v : om.fv_range(f)) face.push_back(static_cast<std::uint32_t>(v.idx()));
    mapped.clear();
    for (const auto v : face) mapped.push_back(original[v]);
    bool distinct = true;
    for (std::size_t a = 0; distinct && a < mapped.size(); ++a)
      for (std::size_t b = a + 1; distinct && b < mapped.size(); ++b) distinct = mapped[a] != mapped[b];
    append_fan(mesh, distinct ? mapped.data() : face.data(), face.size());
  }

  // STL leaves the colour and normal flags set with garbage (measured with OpenMesh 9): it stores neither per vertex.
  const bool stl = ext == ".stl" || ext == ".stla" || ext == ".stlb";
  if (!stl && opts.vertex_has_color()) {
    // OpenMesh hands colours over unscaled. OBJ colours are floats ("v x y z r g b") and OpenMesh passes them as
    // they are without setting ColorFloat; PLY colours always arrive as bytes (OpenMesh 9's PLY reader converts
    // float colours to bytes by truncating 255·c: a loss of up to 1/255 we cannot undo); OFF sets ColorFloat.
    const bool as_is = ext == ".obj" || (ext == ".off" && opts.color_is_float());
    const double divisor = as_is ? 1.0 : 255.0;  // a division, as the OFF reader does: the same doubles
    mesh.colors.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const auto& c = om.color(OmMesh::VertexHandle(static_cast<int>(original[i])));
      if (!finite(c) || c[0] < 0 || c[1] < 0 || c[2] < 0)
        fail(file, "vertex " + std::to_string(i) + " has a colour that is not a non-negative finite number");
      mesh.colors[i] = glm::dvec3(c[0], c[1], c[2]) / divisor;
    }
  }
  if (!stl && opts.vertex_has_normal()) {
    mesh.normals.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const auto& n = om.normal(OmMesh::VertexHandle(static_cast<int>(original[i])));
      if (!finite(n)) fail(file, "vertex " + std::to_string(i) + " has a non-finite normal");
      mesh.normals[i] = {n[0], n[1], n[2]};
    }
  }
  if (mesh.triangles.empty()) fail(file, "the mesh has no face");
  return mesh;
}

}  // namespace phongcl
