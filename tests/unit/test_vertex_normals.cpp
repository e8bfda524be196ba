// Tests of vertex normals (docs/FORMAT.md "Vertex normals"): the four weightings against closed forms, Max's
// exactness on a sphere, degenerate faces, crease splitting, non-manifold choices, file normals, and every CGAL mesh
// under every scheme without a NaN.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <random>

#include "core/error.h"
#include "mesh/mesh_io.h"
#include "mesh/shapes.h"
#include "mesh/vertex_normals.h"

namespace phongcl {
namespace {

using glm::dvec3;
constexpr NormalWeighting all_schemes[] = {NormalWeighting::uniform, NormalWeighting::area, NormalWeighting::angle,
                                           NormalWeighting::max};

double angle_deg(const dvec3& a, const dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * 180.0 / M_PI;
}

// The normal of the (single) fan at vertex v.
dvec3 fan_normal_at(const CornerNormals& cn, std::uint32_t v) {
  for (std::size_t f = 0; f < cn.fan_vertex.size(); ++f)
    if (cn.fan_vertex[f] == v) return cn.normals[f];
  ADD_FAILURE() << "no fan at vertex " << v;
  return dvec3(0.0);
}

std::size_t fans_at(const CornerNormals& cn, std::uint32_t v) {
  return static_cast<std::size_t>(std::count(cn.fan_vertex.begin(), cn.fan_vertex.end(), v));
}

// Box [0,sx]x[0,1]x[0,1], vertex i = x + 2y + 4z, 12 outward triangles, each face split along the diagonal through
// its corner with the smallest coordinates (as the built-in "box"; written out here so the test stands alone).
TriMesh box(double sx) {
  TriMesh m;
  for (int i = 0; i < 8; ++i) m.positions.push_back({(i & 1) * sx, (i >> 1) & 1, (i >> 2) & 1});
  m.triangles = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 3, 1}, {0, 2, 3}, {4, 5, 7}, {4, 7, 6}};
  return m;
}

TEST(VertexNormals, BoxCornerClosedForms) {
  // Vertex 1 = (2, 0, 0) of the 2x1x1 box lies on two triangles of the face x = 2 (its diagonal runs from (2,0,0)),
  // and on one triangle each of the faces y = 0 and z = 0 (their diagonals start at the origin). Per triangle:
  //   x = 2 face, two triangles: corner angle 45°, legs 1 and √2, |e1 x e2| = 1, |cross| = 1 (a 1x1 face);
  //   y = 0 and z = 0, one triangle each: right angle, legs 2 and 1, |e1 x e2| = 2, |cross| = 2 (a 2x1 face).
  // uniform: 2(+x) + 1(-y) + 1(-z)                      -> (2, -1, -1)/√6
  // area:    (1 + 1)(+x) + 2(-y) + 2(-z)                 -> (1, -1, -1)/√3
  // angle:   (π/4 + π/4)(+x) + π/2(-y) + π/2(-z)          -> (1, -1, -1)/√3
  // max:     2 · 1/(1·2) (+x) + 2/(4·1)(-y) + 2/(4·1)(-z) -> (2, -1, -1)/√6
  // Tolerance 1e-15: a few ulps of sums of O(1) terms.
  const TriMesh m = box(2.0);
  const dvec3 a = dvec3(2, -1, -1) / std::sqrt(6.0), b = dvec3(1, -1, -1) / std::sqrt(3.0);
  const std::pair<NormalWeighting, dvec3> expected[] = {
      {NormalWeighting::uniform, a},
      {NormalWeighting::area, b},
      {NormalWeighting::angle, b},
      {NormalWeighting::max, a}};
  for (const auto& [w, n] : expected) {
    SCOPED_TRACE(to_string(w));
    const CornerNormals cn = compute_vertex_normals(m, w, 180.0);
    ASSERT_EQ(cn.normals.size(), 8u);  // 180: one fan per vertex
    const dvec3 got = fan_normal_at(cn, 1);
    for (int k = 0; k < 3; ++k) EXPECT_NEAR(got[k], n[k], 1e-15);
    EXPECT_EQ(cn.crease_edges, 0u);
    EXPECT_EQ(cn.vertices_split, 0u);
  }
}

// The regular icosahedron: 12 vertices (0, ±1, ±φ) and cyclic permutations; faces are the vertex triples with all
// three edges of length 2, oriented outward.
TriMesh icosahedron() {
  TriMesh m = make_icosphere({0, 0, 0}, 1.0, 0);  // the regular icosahedron of docs/FORMAT.md
  return m;
}

TEST(VertexNormals, RegularIcosahedronIsRadialForEveryScheme) {
  // By symmetry (a 5-fold axis through each vertex), every weighting gives the radial direction; 1e-14 rad
  // allows for rounding in the sums of five unit vectors.
  const TriMesh m = icosahedron();
  ASSERT_EQ(m.triangles.size(), 20u);
  for (const NormalWeighting w : all_schemes) {
    const CornerNormals cn = compute_vertex_normals(m, w, 180.0);
    ASSERT_EQ(cn.normals.size(), 12u);
    for (std::size_t f = 0; f < cn.normals.size(); ++f) {
      const dvec3 radial = glm::normalize(m.positions[cn.fan_vertex[f]]);
      EXPECT_LT(angle_deg(cn.normals[f], radial), 1e-12) << to_string(w) << " vertex " << cn.fan_vertex[f];
    }
  }
}

// An icosphere subdivided `levels` times, every vertex then moved randomly along the sphere (up to ~30% of an edge)
// and re-projected: irregular triangles whose vertices all lie on the unit sphere.
TriMesh jittered_sphere(int levels, unsigned seed) {
  TriMesh m = icosahedron();
  for (auto& p : m.positions) p = glm::normalize(p);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    const auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      const auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.positions.push_back(glm::normalize(m.positions[a] + m.positions[b]));
      return mid[key] = static_cast<std::uint32_t>(m.positions.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> next;
    for (const auto t : m.triangles) {
      const std::uint32_t a = midpoint(t[0], t[1]), b = midpoint(t[1], t[2]), c = midpoint(t[2], t[0]);
      next.push_back({t[0], a, c});
      next.push_back({t[1], b, a});
      next.push_back({t[2], c, b});
      next.push_back({a, b, c});
    }
    m.triangles = next;
  }
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const double step = 0.3 * 1.1 / std::pow(2.0, levels);  // icosahedron edge on the unit sphere ≈ 1.05
  for (auto& p : m.positions) p = glm::normalize(p + step * dvec3(u(rng), u(rng), u(rng)));
  return m;
}

TEST(VertexNormals, MaxIsExactOnASphere) {
  // Max 1999: the weights |e1 x e2| / (|e1|² |e2|²) give the exact normal when a vertex and its neighbours lie on a
  // sphere, whatever the triangle shapes. Bound 1e-9 degrees: rounding only. The angle weighting on the same mesh
  // is off by far more (checked, so that the bound is not vacuous).
  const TriMesh m = jittered_sphere(3, 7);
  const CornerNormals mx = compute_vertex_normals(m, NormalWeighting::max, 180.0);
  const CornerNormals an = compute_vertex_normals(m, NormalWeighting::angle, 180.0);
  ASSERT_EQ(mx.normals.size(), m.positions.size());
  double worst_max = 0.0, worst_angle = 0.0;
  for (std::size_t f = 0; f < mx.normals.size(); ++f) {
    worst_max = std::max(worst_max, angle_deg(mx.normals[f], m.positions[mx.fan_vertex[f]]));
    worst_angle = std::max(worst_angle, angle_deg(an.normals[f], m.positions[an.fan_vertex[f]]));
  }
  EXPECT_LT(worst_max, 1e-9);
  EXPECT_GT(worst_angle, 1e-3);
}

TEST(VertexNormals, DegenerateFacesGetWeightZero) {
  // A unit square in z = 0 (triangles 0-1-2, 0-2-3) and, at vertex 0, three degenerate triangles that share an edge
  // with it (so they are in the same fan): one with a zero-length edge (vertex 4 sits on vertex 0, shares edge 0-3),
  // and a needle below the 1e-12 threshold (height 1e-14 over length 1, out of the plane, shares edge 0-1:
  // |cross| = 1e-14 <= 1e-12 · 1 · 0.5); plus a collinear triangle 0-5-6 on its own. If any of them had a weight,
  // the fan of the square's corner would tilt off +z (the needle's normal would be -y); it must be exactly +z for
  // every scheme. Degenerate faces never make a crease, even with crease 0, so crease_edges stays 0.
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0}, {0, 0, 0}, {-1, 0, 0}, {-2, 0, 0}, {0.5, 0, 1e-14}};
  m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 4, 3}, {1, 0, 7}, {0, 5, 6}};
  for (const NormalWeighting w : all_schemes)
    for (const double crease : {0.0, 30.0, 180.0}) {
      SCOPED_TRACE(std::string(to_string(w)) + " crease " + std::to_string(crease));
      const CornerNormals cn = compute_vertex_normals(m, w, crease);
      for (const auto& n : cn.normals) {
        ASSERT_TRUE(std::isfinite(n.x) && std::isfinite(n.y) && std::isfinite(n.z));
        const double len = glm::length(n);
        EXPECT_TRUE(len == 0.0 || std::fabs(len - 1.0) < 1e-15) << len;
      }
      const std::uint32_t fan = cn.corners[0][0];
      EXPECT_EQ(cn.normals[fan], dvec3(0, 0, 1));
      EXPECT_EQ(cn.corners[2][0], fan);  // joined across 0-3 with the zero-length-edge triangle
      EXPECT_EQ(cn.corners[3][1], fan);  // joined across 0-1 with the needle
      EXPECT_EQ(cn.crease_edges, 0u);
      // The collinear triangle's fans are all-degenerate: exactly zero.
      EXPECT_EQ(cn.normals[cn.corners[4][1]], dvec3(0.0));
      // Only at crease 180 does the isolated collinear corner share vertex 0's fan.
      EXPECT_EQ(cn.corners[4][0] == fan, crease == 180.0);
    }
}

TEST(VertexNormals, AllDegenerateFanIsExactlyZero) {
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 1, 1}, {2, 2, 2}, {5, 0, 0}, {5, 0, 0}, {6, 1, 0}};
  m.triangles = {{0, 1, 2}, {3, 4, 5}};  // collinear; two coincident vertices
  for (const NormalWeighting w : all_schemes) {
    const CornerNormals cn = compute_vertex_normals(m, w, 40.0);
    ASSERT_EQ(cn.normals.size(), 6u);
    for (const auto& n : cn.normals) EXPECT_EQ(n, dvec3(0.0)) << to_string(w);
  }
}

TEST(VertexNormals, ZeroWeightsNeverNaN) {
  // Tiny and huge coordinates: Max's weight 1/(|e1|²|e2|²) overflows for 1e-160 edges; the sum must still be a
  // unit normal or zero, never NaN.
  for (const double s : {1e-160, 1e-100, 1.0, 1e100, 1e150}) {
    TriMesh m;
    m.positions = {{0, 0, 0}, {s, 0, 0}, {0, s, 0}, {0, 0, s}};
    m.triangles = {{0, 1, 2}, {0, 2, 3}, {0, 3, 1}};
    for (const NormalWeighting w : all_schemes) {
      const CornerNormals cn = compute_vertex_normals(m, w, 180.0);
      for (const auto& n : cn.normals) {
        const double len = glm::length(n);
        EXPECT_TRUE(len == 0.0 || std::fabs(len - 1.0) < 1e-14) << to_string(w) << " s " << s << " len " << len;
      }
    }
  }
}

TEST(VertexNormals, BoxCreasesSplitEveryCorner) {
  // Crease 60 on a box: its 12 edges are 90° creases; the 6 face diagonals are flat (0°) and join. Each of the 8
  // vertices has 3 fans (one per face), each exactly its face's normal.
  const TriMesh m = box(1.0);
  for (const NormalWeighting w : all_schemes) {
    SCOPED_TRACE(to_string(w));
    const CornerNormals cn = compute_vertex_normals(m, w, 60.0);
    EXPECT_EQ(cn.normals.size(), 24u);
    EXPECT_EQ(cn.crease_edges, 12u);
    EXPECT_EQ(cn.vertices_split, 8u);
    for (std::uint32_t v = 0; v < 8; ++v) EXPECT_EQ(fans_at(cn, v), 3u);
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& tri = m.triangles[t];
      const dvec3 ng = glm::normalize(
          glm::cross(m.positions[tri[1]] - m.positions[tri[0]], m.positions[tri[2]] - m.positions[tri[0]]));
      for (int k = 0; k < 3; ++k) {
        EXPECT_EQ(cn.fan_vertex[cn.corners[t][k]], tri[k]);
        EXPECT_EQ(cn.normals[cn.corners[t][k]], ng);
      }
    }
    // Crease 180 (and 120 > 90): nothing is split.
    for (const double c : {120.0, 180.0}) {
      const CornerNormals one = compute_vertex_normals(m, w, c);
      EXPECT_EQ(one.normals.size(), 8u);
      EXPECT_EQ(one.crease_edges, 0u);
      EXPECT_EQ(one.vertices_split, 0u);
    }
  }
}

TEST(VertexNormals, FansAreNumberedByVertex) {
  const CornerNormals cn = compute_vertex_normals(box(1.0), NormalWeighting::angle, 60.0);
  EXPECT_TRUE(std::is_sorted(cn.fan_vertex.begin(), cn.fan_vertex.end()));
  const CornerNormals again = compute_vertex_normals(box(1.0), NormalWeighting::angle, 60.0);
  EXPECT_EQ(again.normals, cn.normals);
  EXPECT_EQ(again.corners, cn.corners);
}

TEST(VertexNormals, NonManifoldEdgeJoinsNothingBelow180) {
  // Three triangles on the edge 0-1 (a "book" with three pages at 0°, 90°, 180° + ...): with crease 170 (larger than
  // any dihedral angle here) the edge still joins nothing, so vertices 0 and 1 have 3 fans each; 180 gives one.
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, 0, 1}, {0.5, -1, 0.2}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}, {0, 1, 4}};
  const CornerNormals split = compute_vertex_normals(m, NormalWeighting::angle, 170.0);
  EXPECT_EQ(fans_at(split, 0), 3u);
  EXPECT_EQ(fans_at(split, 1), 3u);
  EXPECT_EQ(split.crease_edges, 0u);  // not an interior edge, so not a crease either
  EXPECT_EQ(split.vertices_split, 2u);
  const CornerNormals one = compute_vertex_normals(m, NormalWeighting::angle, 180.0);
  EXPECT_EQ(one.normals.size(), 5u);
  EXPECT_EQ(one.vertices_split, 0u);
}

TEST(VertexNormals, BowtieVertexSplitsOnlyBelow180) {
  // Two triangles touching only at vertex 0: not edge-connected. Crease 179: two fans there; 180: one fan, the
  // normalised sum of both ("with 180 nothing is ever split").
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {-1, 0, 0}, {-1, 0, 1}};
  m.triangles = {{0, 1, 2}, {0, 3, 4}};  // normals +z and +y
  EXPECT_EQ(fans_at(compute_vertex_normals(m, NormalWeighting::uniform, 179.0), 0), 2u);
  const CornerNormals one = compute_vertex_normals(m, NormalWeighting::uniform, 180.0);
  EXPECT_EQ(fans_at(one, 0), 1u);
  const dvec3 n = fan_normal_at(one, 0);
  EXPECT_NEAR(n.x, 0.0, 1e-15);
  EXPECT_NEAR(n.y, std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(n.z, std::sqrt(0.5), 1e-15);
}

TEST(VertexNormals, CreaseAngleIsAStrictThreshold) {
  // Two triangles folded by exactly 60° along edge 0-1 (normals +z and (0, -sin 60°, cos 60°)): crease 59 splits,
  // crease 61 does not. (At exactly 60 the outcome depends on rounding, so it is not tested.)
  const double a = 60.0 * M_PI / 180.0;
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0.5, 1, 0}, {0.5, -std::cos(a), -std::sin(a)}};
  m.triangles = {{0, 1, 2}, {1, 0, 3}};
  const CornerNormals c59 = compute_vertex_normals(m, NormalWeighting::area, 59.0);
  EXPECT_EQ(c59.crease_edges, 1u);
  EXPECT_EQ(c59.normals.size(), 6u);
  const CornerNormals c61 = compute_vertex_normals(m, NormalWeighting::area, 61.0);
  EXPECT_EQ(c61.crease_edges, 0u);
  EXPECT_EQ(c61.normals.size(), 4u);
}

TEST(VertexNormals, FandiskCreases) {
  // fandisk is a CAD part: flat and cylindrical patches meeting at sharp feature lines. Its triangulation gives
  // 6475 vertices, 12946 triangles, 19419 edges. At crease 40 the feature lines (a few hundred edges) are creases
  // and smooth patches are not; the count can only fall as the crease angle grows, and is 0 at 180.
  const TriMesh m = load_mesh(PHONGCL_DATA_DIR "/cgal/fandisk.off");
  ASSERT_EQ(m.triangles.size(), 12946u);
  std::size_t previous = SIZE_MAX;
  for (const double c : {10.0, 20.0, 40.0, 60.0, 90.0, 180.0}) {
    const CornerNormals cn = compute_vertex_normals(m, NormalWeighting::area, c);
    EXPECT_LE(cn.crease_edges, previous) << c;
    previous = cn.crease_edges;
    if (c == 40.0) {
      // 710 today; the bounds allow a different but sane reading of the threshold, not a broken edge map.
      EXPECT_GT(cn.crease_edges, 400u);
      EXPECT_LT(cn.crease_edges, 1100u);
      EXPECT_GT(cn.vertices_split, 300u);
      EXPECT_LT(cn.vertices_split, cn.crease_edges + 50);  // a feature line of k edges splits about k vertices
    }
    if (c == 180.0) {
      EXPECT_EQ(cn.crease_edges, 0u);
    }
  }
}

TEST(VertexNormals, FileNormalsOneFanPerReferencedVertex) {
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {9, 9, 9}};  // vertex 3 unused
  m.triangles = {{0, 1, 2}};
  m.normals = {{0, 0, 2}, {0, 0, 0}, {3, 4, 0}, {1, 0, 0}};
  const CornerNormals cn = file_normals(m);
  // Normalised as v * (1 / |v|): within 1.5 ulps per component; a power-of-two length is exact, zero stays zero.
  ASSERT_EQ(cn.normals.size(), 3u);
  EXPECT_EQ(cn.normals[0], dvec3(0, 0, 1));
  EXPECT_EQ(cn.normals[1], dvec3(0, 0, 0));
  EXPECT_NEAR(cn.normals[2].x, 0.6, 2e-16);
  EXPECT_NEAR(cn.normals[2].y, 0.8, 2e-16);
  EXPECT_EQ(cn.normals[2].z, 0.0);
  EXPECT_EQ(cn.fan_vertex, (std::vector<std::uint32_t>{0, 1, 2}));
  EXPECT_EQ(cn.corners, (std::vector<std::array<std::uint32_t, 3>>{{0, 1, 2}}));
  m.normals.clear();
  EXPECT_THROW(file_normals(m), InputError);
}

TEST(VertexNormals, CgalMeshesEverySchemeNoNaN) {
  // Every CGAL OFF mesh, every scheme, crease 180 and 40: each fan normal is unit (to 1e-14) or exactly zero, and
  // every corner points at a fan of its own vertex. Zero fans may only come from all-degenerate fans.
  namespace fs = std::filesystem;
  const auto t0 = std::chrono::steady_clock::now();
  std::size_t meshes = 0;
  for (const auto& entry : fs::directory_iterator(PHONGCL_DATA_DIR "/cgal")) {
    if (entry.path().extension() != ".off") continue;
    SCOPED_TRACE(entry.path().string());
    TriMesh m;
    try {
      m = load_mesh(entry.path());
    } catch (const InputError& e) {
      // The one file the strict reader refuses: prim.off holds more faces than its header declares.
      EXPECT_EQ(entry.path().filename(), "prim.off") << e.what();
      continue;
    }
    ++meshes;
    for (const NormalWeighting w : all_schemes)
      for (const double crease : {180.0, 40.0}) {
        const CornerNormals cn = compute_vertex_normals(m, w, crease);
        std::size_t bad = 0;
        for (const auto& n : cn.normals) {
          const double len = glm::length(n);
          if (!(len == 0.0 || std::fabs(len - 1.0) < 1e-14)) ++bad;
        }
        EXPECT_EQ(bad, 0u) << to_string(w) << " crease " << crease;
        std::size_t wrong_vertex = 0;
        for (std::size_t t = 0; t < m.triangles.size(); ++t)
          for (int k = 0; k < 3; ++k) wrong_vertex += cn.fan_vertex[cn.corners[t][k]] != m.triangles[t][k];
        EXPECT_EQ(wrong_vertex, 0u);
      }
  }
  EXPECT_GE(meshes, 130u);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  RecordProperty("seconds", std::to_string(seconds));
}

}  // namespace
}  // namespace phongcl
