// Tests of the built-in shapes (docs/FORMAT.md "Objects"): counts, outward orientation, closedness, the box's
// diagonal rule and the exact "file" normals.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <iterator>
#include <string>
#include <vector>
#include <cmath>
#include <map>
#include <set>
#include <utility>

#include "core/error.h"
#include "mesh/shapes.h"

namespace phongcl {
namespace {

using glm::dvec3;

dvec3 face_cross(const TriMesh& m, std::size_t t) {
  const auto& f = m.triangles[t];
  return glm::cross(m.positions[f[1]] - m.positions[f[0]], m.positions[f[2]] - m.positions[f[0]]);
}

dvec3 centroid(const TriMesh& m, std::size_t t) {
  const auto& f = m.triangles[t];
  return (m.positions[f[0]] + m.positions[f[1]] + m.positions[f[2]]) / 3.0;
}

// Closed and consistently oriented: every directed edge occurs exactly once and its reverse exactly once, so every
// undirected edge is shared by exactly two triangles that traverse it in opposite directions.
void expect_closed_and_consistent(const TriMesh& m) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
  for (const auto& f : m.triangles)
    for (int i = 0; i < 3; ++i) ++directed[{f[i], f[(i + 1) % 3]}];
  for (const auto& [edge, count] : directed) {
    EXPECT_EQ(count, 1) << "edge " << edge.first << "-" << edge.second << " used twice in the same direction";
    EXPECT_EQ(directed.count({edge.second, edge.first}), 1u) << "edge " << edge.first << "-" << edge.second
                                                             << " is a boundary edge";
  }
  // Euler characteristic of a sphere: V - E + F = 2.
  const long v = static_cast<long>(m.positions.size()), e = static_cast<long>(directed.size() / 2),
             f = static_cast<long>(m.triangles.size());
  EXPECT_EQ(v - e + f, 2);
}

TEST(Shapes, QuadVerticesTrianglesAndNormal) {
  const dvec3 c(-2, -0.5, -2), u(0, 0, 4), v(4, 0, 0);
  const TriMesh q = make_quad(c, u, v);
  ASSERT_EQ(q.positions.size(), 4u);
  EXPECT_EQ(q.positions[0], c);
  EXPECT_EQ(q.positions[1], c + u);
  EXPECT_EQ(q.positions[2], c + u + v);
  EXPECT_EQ(q.positions[3], c + v);
  ASSERT_EQ(q.triangles.size(), 2u);
  EXPECT_EQ(q.triangles[0], (std::array<std::uint32_t, 3>{0, 1, 2}));
  EXPECT_EQ(q.triangles[1], (std::array<std::uint32_t, 3>{0, 2, 3}));
  // Both triangles face along u x v = (0, 16, 0): the example scene's floor faces up.
  for (std::size_t t = 0; t < 2; ++t) EXPECT_GT(glm::dot(face_cross(q, t), glm::cross(u, v)), 0.0);
}

TEST(Shapes, IcosphereCountsRadiusOrientationAndClosedness) {
  const dvec3 center(0.15, -0.12, 0.9);
  const double radius = 0.32;
  for (int s = 0; s <= 3; ++s) {
    SCOPED_TRACE("subdivisions " + std::to_string(s));
    const TriMesh m = make_icosphere(center, radius, s);
    const std::size_t four_s = std::size_t{1} << (2 * s);
    EXPECT_EQ(m.positions.size(), 10 * four_s + 2);  // shared midpoints, no duplicates
    EXPECT_EQ(m.triangles.size(), 20 * four_s);
    // On the sphere: centre + radius * unit vector, exact up to a few ulps (1e-14 relative is ~50 ulps).
    for (const dvec3& p : m.positions) EXPECT_NEAR(glm::length(p - center), radius, 1e-14);
    // Outward: each face's normal points away from the centre (the face's centroid is off the centre by ~radius,
    // so the dot product is clearly positive, never a rounding question).
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      EXPECT_GT(glm::dot(face_cross(m, t), centroid(m, t) - center), 0.0) << "face " << t;
    expect_closed_and_consistent(m);
  }
}

TEST(Shapes, IcosphereStartsFromTheContractsIcosahedron) {
  const double phi = (1.0 + std::sqrt(5.0)) / 2.0;
  const TriMesh m = make_icosphere(dvec3(0.0), 1.0, 0);
  // Every one of the 12 vertices is a normalised (+-1, +-phi, 0), (0, +-1, +-phi) or (+-phi, 0, +-1).
  std::set<std::array<int, 3>> seen;
  const double a = 1.0 / std::sqrt(1.0 + phi * phi), b = phi * a;
  for (const dvec3& p : m.positions) {
    std::array<int, 3> pattern{};
    for (int i = 0; i < 3; ++i) {
      if (std::abs(p[i]) < 1e-15) pattern[i] = 0;
      else if (std::abs(std::abs(p[i]) - a) < 1e-15) pattern[i] = p[i] > 0 ? 1 : -1;
      else if (std::abs(std::abs(p[i]) - b) < 1e-15) pattern[i] = p[i] > 0 ? 2 : -2;
      else ADD_FAILURE() << "unexpected coordinate " << p[i];
    }
    seen.insert(pattern);
  }
  EXPECT_EQ(seen.size(), 12u);
  // All 30 edges of the icosahedron have the same length: a regular icosahedron, not some other triangulation.
  for (const auto& f : m.triangles)
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(glm::length(m.positions[f[i]] - m.positions[f[(i + 1) % 3]]), 2.0 * a, 1e-14);
}

TEST(Shapes, BoxCountsOrientationClosednessAndDiagonals) {
  const dvec3 lo(-0.25, -0.45, -0.25), hi(0.25, 0.05, 0.4);
  const TriMesh m = make_box(lo, hi);
  ASSERT_EQ(m.positions.size(), 8u);
  ASSERT_EQ(m.triangles.size(), 12u);
  const dvec3 center = (lo + hi) * 0.5;
  std::set<std::array<double, 3>> corners;
  for (const dvec3& p : m.positions) {
    for (int i = 0; i < 3; ++i) EXPECT_TRUE(p[i] == lo[i] || p[i] == hi[i]);
    corners.insert({p.x, p.y, p.z});
  }
  EXPECT_EQ(corners.size(), 8u);
  for (std::size_t t = 0; t < 12; ++t) EXPECT_GT(glm::dot(face_cross(m, t), centroid(m, t) - center), 0.0) << t;
  expect_closed_and_consistent(m);

  // Triangles 2k and 2k+1 make up one face (both with the same axis normal); their shared edge is the diagonal,
  // which must run through the face corner with the smallest coordinates.
  for (std::size_t face = 0; face < 6; ++face) {
    SCOPED_TRACE("face " + std::to_string(face));
    const dvec3 n0 = glm::normalize(face_cross(m, 2 * face)), n1 = glm::normalize(face_cross(m, 2 * face + 1));
    EXPECT_NEAR(glm::dot(n0, n1), 1.0, 1e-15);
    std::set<std::uint32_t> a(m.triangles[2 * face].begin(), m.triangles[2 * face].end());
    std::set<std::uint32_t> b(m.triangles[2 * face + 1].begin(), m.triangles[2 * face + 1].end());
    std::vector<std::uint32_t> shared, all;
    std::set_intersection(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(shared));
    std::set_union(a.begin(), a.end(), b.begin(), b.end(), std::back_inserter(all));
    ASSERT_EQ(shared.size(), 2u);
    ASSERT_EQ(all.size(), 4u);
    // The smallest corner is <= every other face corner in every coordinate.
    std::uint32_t smallest = all[0];
    for (std::uint32_t v : all) {
      bool below = true;
      for (std::uint32_t w : all)
        for (int i = 0; i < 3; ++i) below = below && m.positions[v][i] <= m.positions[w][i];
      if (below) smallest = v;
    }
    EXPECT_TRUE(smallest == shared[0] || smallest == shared[1]) << "diagonal misses the smallest corner";
  }
}

TEST(Shapes, MakeShapeDispatchesOnKind) {
  Object o;
  o.kind = ShapeKind::sphere;
  o.radius = 2.0;
  o.subdivisions = 1;
  EXPECT_EQ(make_shape(o).positions.size(), 42u);
  o.kind = ShapeKind::box;
  o.min = dvec3(0.0);
  o.max = dvec3(1.0);
  EXPECT_EQ(make_shape(o).triangles.size(), 12u);
  o.kind = ShapeKind::quad;
  o.u = {1, 0, 0};
  o.v = {0, 1, 0};
  EXPECT_EQ(make_shape(o).triangles.size(), 2u);
  o.kind = ShapeKind::mesh;
  EXPECT_THROW(make_shape(o), InvariantError);
}

// The corner normals are consistent: one index per triangle corner, each fan belongs to that corner's vertex.
void expect_well_formed(const CornerNormals& n, const TriMesh& m) {
  ASSERT_EQ(n.corners.size(), m.triangles.size());
  ASSERT_EQ(n.fan_vertex.size(), n.normals.size());
  for (std::size_t t = 0; t < m.triangles.size(); ++t)
    for (int c = 0; c < 3; ++c) {
      ASSERT_LT(n.corners[t][c], n.normals.size());
      EXPECT_EQ(n.fan_vertex[n.corners[t][c]], m.triangles[t][c]);
      EXPECT_NEAR(glm::length(n.normals[n.corners[t][c]]), 1.0, 1e-15);
    }
}

TEST(Shapes, ExactNormals) {
  Object quad;
  quad.kind = ShapeKind::quad;
  quad.u = {0, 0, 3};
  quad.v = {2, 0, 0};
  const TriMesh qm = make_shape(quad);
  const CornerNormals qn = exact_shape_normals(quad, qm);
  expect_well_formed(qn, qm);
  for (const dvec3& n : qn.normals) EXPECT_EQ(n, dvec3(0, 1, 0));  // normalize((0,0,3) x (2,0,0)) = +y

  Object sphere;
  sphere.kind = ShapeKind::sphere;
  sphere.center = {1, 2, 3};
  sphere.radius = 0.5;
  sphere.subdivisions = 2;
  const TriMesh sm = make_shape(sphere);
  const CornerNormals sn = exact_shape_normals(sphere, sm);
  expect_well_formed(sn, sm);
  ASSERT_EQ(sn.normals.size(), sm.positions.size());
  for (std::size_t v = 0; v < sm.positions.size(); ++v) {
    const dvec3 radial = (sm.positions[v] - sphere.center) / sphere.radius;
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(sn.normals[v][i], radial[i], 1e-14);
  }

  Object box;
  box.kind = ShapeKind::box;
  box.min = {-1, -2, -3};
  box.max = {1, 0, 5};
  const TriMesh bm = make_shape(box);
  const CornerNormals bn = exact_shape_normals(box, bm);
  expect_well_formed(bn, bm);
  EXPECT_EQ(bn.normals.size(), 24u);  // 6 faces x 4 corners
  for (std::size_t t = 0; t < 12; ++t) {
    const dvec3 face = glm::normalize(face_cross(bm, t));
    for (int c = 0; c < 3; ++c) {
      const dvec3 n = bn.normals[bn.corners[t][c]];
      EXPECT_EQ(std::abs(n.x) + std::abs(n.y) + std::abs(n.z), 1.0);  // an axis vector
      EXPECT_NEAR(glm::dot(n, face), 1.0, 1e-15);
    }
  }
}

}  // namespace
}  // namespace phongcl
