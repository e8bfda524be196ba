// OpenMesh peer of the normal-weighting comparison (docs/NORMALS.md): the library's default vertex normals, timed, and
// phongcl's weightings on its halfedge structure (cross-check). OpenMesh types stay in this file.
#include "normals/openmesh_peer.h"

#include <chrono>
#include <cstring>

#include <OpenMesh/Core/Mesh/TriMesh_ArrayKernelT.hh>

#include "core/error.h"
#include "normals/face_kernel.h"

namespace phongcl {
namespace {

struct DoubleTraits : public OpenMesh::DefaultTraits {
  typedef OpenMesh::Vec3d Point;
  typedef OpenMesh::Vec3d Normal;
  VertexAttributes(OpenMesh::Attributes::Normal);
  FaceAttributes(OpenMesh::Attributes::Normal);
};
using OmMesh = OpenMesh::TriMesh_ArrayKernelT<DoubleTraits>;

std::size_t build(const TriMesh& mesh, OmMesh& om) {
  om.reserve(mesh.positions.size(), 3 * mesh.triangles.size(), mesh.triangles.size());
  for (const auto& p : mesh.positions) om.add_vertex(OmMesh::Point(p.x, p.y, p.z));
  std::size_t rejected = 0;
  for (const auto& t : mesh.triangles) {
    const OmMesh::VertexHandle a(static_cast<int>(t[0])), b(static_cast<int>(t[1])), c(static_cast<int>(t[2]));
    if (!om.add_face(a, b, c).is_valid()) ++rejected;
  }
  return rejected;
}

}  // namespace

PeerRun openmesh_vertex_normals(const TriMesh& mesh, int repeat) {
  PHONGCL_CHECK(repeat >= 1, "repeat < 1");
  // OpenMesh prints "complex edge" warnings for every refused face; silence its log for the build.
  OmMesh om;
  PeerRun run;
  {
    std::streambuf* old = std::cerr.rdbuf(nullptr);
    omlog().disable();
    run.faces_rejected = build(mesh, om);
    omlog().enable();
    std::cerr.rdbuf(old);
  }
  std::vector<glm::dvec3> first;
  for (int r = 0; r < repeat; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    om.update_face_normals();
    om.update_vertex_normals();
    run.seconds.push_back(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    std::vector<glm::dvec3> normals(mesh.positions.size());
    for (std::size_t v = 0; v < normals.size(); ++v) {
      const auto& n = om.normal(OmMesh::VertexHandle(static_cast<int>(v)));
      normals[v] = {n[0], n[1], n[2]};
    }
    if (r == 0)
      first = std::move(normals);
    else if (std::memcmp(first.data(), normals.data(), first.size() * sizeof(glm::dvec3)) != 0)
      run.bit_identical = false;
  }
  run.normals = std::move(first);
  return run;
}

std::vector<glm::dvec3> openmesh_weighted_normals(const TriMesh& mesh, NormalWeighting weighting) {
  OmMesh om;
  {
    std::streambuf* old = std::cerr.rdbuf(nullptr);
    omlog().disable();
    build(mesh, om);
    omlog().enable();
    std::cerr.rdbuf(old);
  }
  std::vector<glm::dvec3> out(mesh.positions.size(), glm::dvec3(0.0));
  const auto pos = [&](OmMesh::VertexHandle v) {
    const auto& p = om.point(v);
    return glm::dvec3(p[0], p[1], p[2]);
  };
  for (const auto v : om.vertices()) {
    glm::dvec3 sum(0.0);
    // Each outgoing halfedge h of v that has a face: the face runs v -> to(h) -> to(next(h)), so v is its corner 0.
    for (const auto h : om.voh_range(v)) {
      if (om.is_boundary(h)) continue;
      const auto r = normals_detail::face_kernel(weighting, pos(v), pos(om.to_vertex_handle(h)),
                                                 pos(om.to_vertex_handle(om.next_halfedge_handle(h))));
      sum += r.w[0] * r.normal;
    }
    out[static_cast<std::size_t>(v.idx())] = normals_detail::unit_or_zero(sum);
  }
  return out;
}

}  // namespace phongcl
