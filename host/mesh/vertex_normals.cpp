// Vertex normals: uniform, area, angle and Max weights, crease splitting into fans, "file" normals
// (docs/FORMAT.md "Vertex normals"). Object space, double precision.
//
// Weights multiply the unit face normal n_f = normalize((p1 - p0) x (p2 - p0)); e1, e2 are the face's two edges
// leaving the vertex:
//   uniform  1                                   (Gouraud 1971)
//   area     |(p1 - p0) x (p2 - p0)|
//   angle    atan2(|e1 x e2|, e1 . e2)            (Thürmer and Wüthrich 1998, "Computing vertex normals from
//                                                   polygonal facets"; atan2 instead of acos stays accurate near
//                                                   0 and 180 degrees)
//   max      |e1 x e2| / (|e1|^2 |e2|^2)           (Max 1999, "Weights for computing vertex normals from facet
//                                                   normals": exact for vertices whose neighbours lie on a sphere)
// A face with |(p1 - p0) x (p2 - p0)| <= 1e-12 |p1 - p0| |p2 - p0| is degenerate: weight 0, never a crease.
// The per-face work (normal, degeneracy, weights; the angle through a Cephes atan instead of libm's atan2) is the
// scalar kernel of mesh/face_weights.h, one face at a time, computed from the face's edges in double (a local origin
// at p0). The comparison tool runs the same kernel vectorised (normals/face_block.cpp); nothing here depends on it.
//
// Fans: the corners of a vertex joined across non-crease interior edges (union-find over corners, edges found by
// sorting 64-bit edge keys, so no adjacency structure and no OpenMesh circulators). Choices where the contract is
// silent:
//   - an edge used by three or more triangles (non-manifold) joins nothing, like a boundary edge, and is not
//     counted as a crease; two triangles sharing an edge with opposite or equal orientation are both "interior";
//   - crease_angle >= 180 puts all corners of a vertex into one fan, even at a non-manifold vertex whose corners
//     are not edge-connected (two cones touching at their tips), so that "with 180 nothing is ever split" holds;
//   - fans are numbered by vertex, then by their lowest corner (corner = 3 * triangle + k); sums run in corner order,
//     so the result is deterministic.
#include "mesh/vertex_normals.h"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <string>

#include "core/error.h"
#include "mesh/face_weights.h"

namespace phongcl {
namespace {

using glm::dvec3;

constexpr double rad_to_deg = 180.0 / 3.14159265358979323846;

// |v| without overflow or underflow in the squared length (coordinates up to ~1e300 and down to subnormals).
double robust_length(const dvec3& v) {
  const double m = std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  if (!(m > 0.0) || !std::isfinite(m)) return m > 0.0 ? m : 0.0;
  const dvec3 s = v / m;
  return m * std::sqrt(glm::dot(s, s));
}

// Union-find over corners; the root is always the lowest corner of its set (deterministic, no ranks needed).
struct DisjointSets {
  std::vector<std::uint32_t> parent;
  explicit DisjointSets(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  std::uint32_t find(std::uint32_t x) {
    while (parent[x] != x) {
      parent[x] = parent[parent[x]];  // path halving
      x = parent[x];
    }
    return x;
  }
  void unite(std::uint32_t a, std::uint32_t b) {
    a = find(a);
    b = find(b);
    if (a == b) return;
    if (a < b) parent[b] = a; else parent[a] = b;
  }
};

}  // namespace

CornerNormals compute_vertex_normals(const TriMesh& mesh, NormalWeighting weighting, double crease_angle) {
  PHONGCL_CHECK(weighting != NormalWeighting::file, "file normals go through file_normals()");
  PHONGCL_CHECK(crease_angle >= 0.0 && crease_angle <= 180.0, "crease_angle outside 0..180");
  const std::size_t nt = mesh.triangles.size();
  const std::size_t nv = mesh.positions.size();
  PHONGCL_CHECK(nt * 3 < std::size_t(UINT32_MAX), "too many triangles for 32-bit corner indices");
  const auto& P = mesh.positions;
  const auto& T = mesh.triangles;
  for (const auto& t : T)
    PHONGCL_CHECK(t[0] < nv && t[1] < nv && t[2] < nv, "triangle index out of range");

  // Unit face normals (zero for degenerate faces) and the corner weights, face by face (mesh/face_weights.h).
  std::vector<dvec3> face_normal(nt);
  std::vector<double> weight(3 * nt);
  for (std::size_t f = 0; f < nt; ++f) {
    const face_weights::FaceResult r = face_weights::face_kernel(weighting, P[T[f][0]], P[T[f][1]], P[T[f][2]]);
    face_normal[f] = r.normal;
    weight[3 * f] = r.w[0];
    weight[3 * f + 1] = r.w[1];
    weight[3 * f + 2] = r.w[2];
  }

  CornerNormals out;
  const bool never_split = crease_angle >= 180.0;
  DisjointSets sets(never_split ? 0 : 3 * nt);
  if (!never_split) {
    // Edge (a, b) of triangle f starts at corner 3f + k. Key: the sorted vertex pair; value: the corner. Ordered by
    // (key, corner): bucketed by the smaller vertex (a counting sort), then each bucket (about 3 edges) sorted on its
    // own, which is much cheaper than sorting the 3T pairs at once (that was half of a crease run).
    std::vector<std::pair<std::uint64_t, std::uint32_t>> edges(3 * nt);
    {
      std::vector<std::uint32_t> bucket(nv + 1, 0);
      for (std::size_t c = 0; c < 3 * nt; ++c)
        ++bucket[std::min(T[c / 3][c % 3], T[c / 3][(c % 3 + 1) % 3]) + 1];
      for (std::size_t v = 0; v < nv; ++v) bucket[v + 1] += bucket[v];
      std::vector<std::uint32_t> fill(bucket.begin(), bucket.end() - 1);
      for (std::size_t c = 0; c < 3 * nt; ++c) {
        const std::uint64_t a = T[c / 3][c % 3], b = T[c / 3][(c % 3 + 1) % 3];
        edges[fill[std::min(a, b)]++] = {a < b ? (a << 32 | b) : (b << 32 | a), static_cast<std::uint32_t>(c)};
      }
      for (std::size_t v = 0; v < nv; ++v) std::sort(edges.begin() + bucket[v], edges.begin() + bucket[v + 1]);
    }
    for (std::size_t i = 0; i < edges.size();) {
      std::size_t j = i + 1;
      while (j < edges.size() && edges[j].first == edges[i].first) ++j;
      if (j - i == 2) {  // interior edge; 1 is a boundary edge, 3 or more a non-manifold one: both join nothing
        const std::uint32_t c1 = edges[i].second, c2 = edges[i + 1].second;
        const std::uint32_t f1 = c1 / 3, f2 = c2 / 3;
        const dvec3 n1 = face_normal[f1], n2 = face_normal[f2];
        bool crease = false;
        if (n1 != dvec3(0.0) && n2 != dvec3(0.0)) {
          // Dihedral angle between the face normals, robust near 0 and 180 degrees.
          const double angle = std::atan2(robust_length(glm::cross(n1, n2)), glm::dot(n1, n2)) * rad_to_deg;
          crease = angle > crease_angle;
        }
        if (crease) {
          ++out.crease_edges;
        } else {
          // Join the corners at each end of the edge: corner c is at the edge's start, the next corner of the
          // same triangle at its end.
          const auto next = [](std::uint32_t c) { return c - c % 3 + (c % 3 + 1) % 3; };
          const std::uint32_t a1 = c1, b1 = next(c1);
          std::uint32_t a2 = c2, b2 = next(c2);
          if (T[f2][c2 % 3] != T[f1][c1 % 3]) std::swap(a2, b2);  // consistently oriented: the edge runs b -> a
          sets.unite(a1, a2);
          sets.unite(b1, b2);
        }
      }
      i = j;
    }
  }

  // Corners grouped by vertex (counting sort), each group in corner order.
  std::vector<std::uint32_t> start(nv + 1, 0);
  for (const auto& t : T)
    for (const auto v : t) ++start[v + 1];
  for (std::size_t v = 0; v < nv; ++v) start[v + 1] += start[v];
  std::vector<std::uint32_t> by_vertex(3 * nt);
  {
    std::vector<std::uint32_t> fill(start.begin(), start.end() - 1);
    for (std::size_t c = 0; c < 3 * nt; ++c) by_vertex[fill[T[c / 3][c % 3]]++] = static_cast<std::uint32_t>(c);
  }

  // Fan numbers: by vertex, then by the fan's lowest corner.
  constexpr std::uint32_t none = UINT32_MAX;
  std::vector<std::uint32_t> fan_of_corner(3 * nt, none);
  for (std::size_t v = 0; v < nv; ++v) {
    const std::uint32_t first_fan = static_cast<std::uint32_t>(out.fan_vertex.size());
    for (std::uint32_t i = start[v]; i < start[v + 1]; ++i) {
      const std::uint32_t c = by_vertex[i];
      const std::uint32_t root = never_split ? by_vertex[start[v]] : sets.find(c);
      // The root is the lowest corner of the set, so it is met first and already numbered for later corners.
      if (fan_of_corner[root] == none) {
        fan_of_corner[root] = static_cast<std::uint32_t>(out.fan_vertex.size());
        out.fan_vertex.push_back(static_cast<std::uint32_t>(v));
      }
      fan_of_corner[c] = fan_of_corner[root];
    }
    if (out.fan_vertex.size() - first_fan > 1) ++out.vertices_split;
  }

  // Weighted sums in corner order, then normalised (zero stays exactly zero).
  out.normals.assign(out.fan_vertex.size(), dvec3(0.0));
  for (std::size_t c = 0; c < 3 * nt; ++c) out.normals[fan_of_corner[c]] += weight[c] * face_normal[c / 3];
  for (auto& n : out.normals) n = face_weights::unit_or_zero(n);

  out.corners.resize(nt);
  for (std::size_t f = 0; f < nt; ++f)
    out.corners[f] = {fan_of_corner[3 * f], fan_of_corner[3 * f + 1], fan_of_corner[3 * f + 2]};
  return out;
}

CornerNormals file_normals(const TriMesh& mesh) {
  if (mesh.normals.empty()) throw InputError("normals \"file\": the mesh stores no vertex normals");
  PHONGCL_CHECK(mesh.normals.size() == mesh.positions.size(), "one file normal per vertex");
  // One fan per referenced vertex, numbered in vertex order; file normals are renormalised (phong interpolation
  // assumes unit vertex normals), a zero one stays zero.
  const std::size_t nv = mesh.positions.size();
  constexpr std::uint32_t none = UINT32_MAX;
  std::vector<std::uint32_t> fan(nv, none);
  for (const auto& t : mesh.triangles)
    for (const auto v : t) {
      PHONGCL_CHECK(v < nv, "triangle index out of range");
      fan[v] = 0;
    }
  CornerNormals out;
  for (std::size_t v = 0; v < nv; ++v) {
    if (fan[v] == none) continue;
    fan[v] = static_cast<std::uint32_t>(out.fan_vertex.size());
    out.fan_vertex.push_back(static_cast<std::uint32_t>(v));
    out.normals.push_back(face_weights::unit_or_zero(mesh.normals[v]));
  }
  out.corners.reserve(mesh.triangles.size());
  for (const auto& t : mesh.triangles) out.corners.push_back({fan[t[0]], fan[t[1]], fan[t[2]]});
  return out;
}

}  // namespace phongcl
