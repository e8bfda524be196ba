// The built-in shapes of docs/FORMAT.md "Objects" (quad, icosphere, box) as indexed meshes with shared vertices in
// object space, and their exact normals for normals: "file" (docs/FORMAT.md "Vertex normals", last item).
#include "mesh/shapes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <map>
#include <utility>

#include "core/error.h"

namespace phongcl {

using Triangle = std::array<std::uint32_t, 3>;

TriMesh make_quad(const glm::dvec3& corner, const glm::dvec3& u, const glm::dvec3& v) {
  // Vertices c, c+u, c+u+v, c+v; triangles (c, c+u, c+u+v) and (c, c+u+v, c+v), both with normal direction u x v.
  TriMesh mesh;
  mesh.positions = {corner, corner + u, corner + u + v, corner + v};
  mesh.triangles = {Triangle{0, 1, 2}, Triangle{0, 2, 3}};
  return mesh;
}

TriMesh make_icosphere(const glm::dvec3& center, double radius, int subdivisions) {
  PHONGCL_CHECK(subdivisions >= 0 && subdivisions <= 8, "icosphere subdivisions out of range");
  // The icosahedron with vertices (+-1, +-phi, 0), (0, +-1, +-phi), (+-phi, 0, +-1) on the unit sphere, in the
  // vertex order and face list of A. Kahler, "Creating an icosphere mesh in code" (2009), which is counter-clockwise
  // seen from outside (outward normals; tests/unit/test_shapes.cpp checks every face of every level).
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<glm::dvec3> unit = {
      {-1, phi, 0}, {1, phi, 0}, {-1, -phi, 0}, {1, -phi, 0},   // 0..3:  (+-1, +-phi, 0)
      {0, -1, phi}, {0, 1, phi}, {0, -1, -phi}, {0, 1, -phi},   // 4..7:  (0, +-1, +-phi)
      {phi, 0, -1}, {phi, 0, 1}, {-phi, 0, -1}, {-phi, 0, 1},   // 8..11: (+-phi, 0, +-1)
  };
  for (glm::dvec3& p : unit) p = glm::normalize(p);
  std::vector<Triangle> faces = {
      {0, 11, 5}, {0, 5, 1},  {0, 1, 7},   {0, 7, 10}, {0, 10, 11},  // around vertex 0
      {1, 5, 9},  {5, 11, 4}, {11, 10, 2}, {10, 7, 6}, {7, 1, 8},    // their neighbours
      {3, 9, 4},  {3, 4, 2},  {3, 2, 6},   {3, 6, 8},  {3, 8, 9},    // around vertex 3
      {4, 9, 5},  {2, 4, 11}, {6, 2, 10},  {8, 6, 7},  {9, 8, 1},    // their neighbours
  };

  // Each level splits every triangle (a, b, c) into (a, ab, ca), (b, bc, ab), (c, ca, bc), (ab, bc, ca) with the
  // edge midpoints projected onto the unit sphere. A midpoint is shared by the two triangles of its edge (looked up
  // by the edge's sorted vertex pair), so V = 10 * 4^s + 2 and the mesh stays closed.
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> midpoints;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const std::pair<std::uint32_t, std::uint32_t> key(std::min(a, b), std::max(a, b));
      const auto found = midpoints.find(key);
      if (found != midpoints.end()) return found->second;
      const auto index = static_cast<std::uint32_t>(unit.size());
      unit.push_back(glm::normalize((unit[a] + unit[b]) * 0.5));
      midpoints.emplace(key, index);
      return index;
    };
    std::vector<Triangle> finer;
    finer.reserve(faces.size() * 4);
    for (const Triangle& f : faces) {
      const std::uint32_t ab = midpoint(f[0], f[1]), bc = midpoint(f[1], f[2]), ca = midpoint(f[2], f[0]);
      finer.push_back({f[0], ab, ca});
      finer.push_back({f[1], bc, ab});
      finer.push_back({f[2], ca, bc});
      finer.push_back({ab, bc, ca});
    }
    faces = std::move(finer);
  }

  TriMesh mesh;
  mesh.positions.reserve(unit.size());
  for (const glm::dvec3& p : unit) mesh.positions.push_back(center + radius * p);
  mesh.triangles = std::move(faces);
  return mesh;
}

namespace {

// Box vertex index: bit k set means coordinate k is at max (x bit 0, y bit 1, z bit 2).
std::uint32_t box_vertex(int axis, int side, int i, int a, int j, int b) {
  return static_cast<std::uint32_t>((side << axis) | (a << i) | (b << j));
}

}  // namespace

TriMesh make_box(const glm::dvec3& min, const glm::dvec3& max) {
  TriMesh mesh;
  for (std::uint32_t index = 0; index < 8; ++index)
    mesh.positions.emplace_back((index & 1) ? max.x : min.x, (index & 2) ? max.y : min.y, (index & 4) ? max.z : min.z);
  // Faces in the order -x, +x, -y, +y, -z, +z, two triangles each. For the face normal to axis k, i = k+1 and
  // j = k+2 (mod 3) are its in-plane axes with e_i x e_j = e_k; c00 is the face corner with the smallest
  // coordinates and c11 the opposite one, so every face is split along the diagonal c00-c11 as the format asks.
  // On the + side (c00, c10, c11), (c00, c11, c01) turn counter-clockwise seen from outside; the - side reverses.
  for (int axis = 0; axis < 3; ++axis) {
    const int i = (axis + 1) % 3, j = (axis + 2) % 3;
    for (int side = 0; side < 2; ++side) {
      const std::uint32_t c00 = box_vertex(axis, side, i, 0, j, 0), c10 = box_vertex(axis, side, i, 1, j, 0),
                          c11 = box_vertex(axis, side, i, 1, j, 1), c01 = box_vertex(axis, side, i, 0, j, 1);
      if (side == 1) {
        mesh.triangles.push_back({c00, c10, c11});
        mesh.triangles.push_back({c00, c11, c01});
      } else {
        mesh.triangles.push_back({c00, c11, c10});
        mesh.triangles.push_back({c00, c01, c11});
      }
    }
  }
  return mesh;
}

TriMesh make_shape(const Object& object) {
  switch (object.kind) {
    case ShapeKind::quad: return make_quad(object.corner, object.u, object.v);
    case ShapeKind::sphere: return make_icosphere(object.center, object.radius, object.subdivisions);
    case ShapeKind::box: return make_box(object.min, object.max);
    case ShapeKind::mesh: break;
  }
  PHONGCL_CHECK(false, "make_shape called for a mesh object " + object.json_path);
  return {};
}

CornerNormals exact_shape_normals(const Object& object, const TriMesh& mesh) {
  CornerNormals out;
  switch (object.kind) {
    case ShapeKind::quad:
    case ShapeKind::sphere: {
      // One fan per vertex: the quad's plane normal everywhere, the sphere's radial direction at each vertex.
      PHONGCL_CHECK(object.kind != ShapeKind::quad || mesh.positions.size() == 4, "quad mesh must have 4 vertices");
      const glm::dvec3 plane = glm::normalize(glm::cross(object.u, object.v));
      for (std::uint32_t v = 0; v < mesh.positions.size(); ++v) {
        out.normals.push_back(object.kind == ShapeKind::quad ? plane
                                                             : glm::normalize(mesh.positions[v] - object.center));
        out.fan_vertex.push_back(v);
      }
      out.corners = mesh.triangles;
      return out;
    }
    case ShapeKind::box: {
      // One fan per (face, vertex) pair: 24 fans, each carrying its face's axis normal, so the box is sharp.
      PHONGCL_CHECK(mesh.triangles.size() == 12 && mesh.positions.size() == 8, "box mesh must be make_box's");
      out.corners.resize(12);
      for (std::size_t face = 0; face < 6; ++face) {
        const int axis = static_cast<int>(face / 2), side = static_cast<int>(face % 2);
        glm::dvec3 normal(0.0);
        normal[axis] = side == 1 ? 1.0 : -1.0;
        std::map<std::uint32_t, std::uint32_t> fan_of_vertex;  // this face's fan at each of its 4 vertices
        for (std::size_t t = 2 * face; t < 2 * face + 2; ++t) {
          for (int c = 0; c < 3; ++c) {
            const std::uint32_t v = mesh.triangles[t][c];
            auto [it, inserted] = fan_of_vertex.emplace(v, static_cast<std::uint32_t>(out.normals.size()));
            if (inserted) {
              out.normals.push_back(normal);
              out.fan_vertex.push_back(v);
            }
            out.corners[t][c] = it->second;
          }
        }
      }
      out.vertices_split = 8;  // every box vertex has three fans (one per face); no crease test is run for "file"
      return out;
    }
    case ShapeKind::mesh: break;
  }
  PHONGCL_CHECK(false, "exact_shape_normals called for a mesh object " + object.json_path);
  return out;
}

}  // namespace phongcl
