// Bounding volume hierarchy over world-space float triangles, built on the host with binned SAH (Wald 2007, "On
// fast Construction of SAH-based Bounding Volume Hierarchies") and flattened into the node layout the kernels read
// (kernels/shared/types.h: PclBvhNode). Bounds are exact min/max of the float vertices, so they contain what the
// kernels intersect.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "kernels/shared/types.h"

namespace phongcl {

struct Bvh {
  // nodes[0] is the root. Inner node: count == 0, children at first and first + 1. Leaf: count > 0 triangles
  // starting at `first` in triangle_order.
  std::vector<PclBvhNode> nodes;
  std::vector<std::uint32_t> triangle_order;  // leaf order -> original triangle index
};

struct BvhBuildOptions {
  int bins = 16;
  int max_leaf_size = 4;
  float traversal_cost = 1.0f, intersection_cost = 1.0f;
};

// Binned SAH over centroid bounds (options.bins per axis, all three axes, lowest cost wins). A node becomes a leaf
// when it holds <= max_leaf_size triangles, or when no split beats the leaf cost and it holds <= bvh_max_leaf
// triangles; bigger nodes are always split (by the best SAH plane, or by the median of the current order when all
// centroids coincide). Once the depth budget runs low the build switches to object-median splits, so the depth
// never exceeds bvh_max_depth (a kernel traversal stack of bvh_max_depth entries suffices). Deterministic: no
// threads, the same input gives the same tree. No triangles: nodes and triangle_order are empty (callers must not
// traverse). Degenerate (zero-area) triangles are kept; all vertices must be finite.
Bvh build_bvh(const std::vector<std::array<glm::vec3, 3>>& triangles, const BvhBuildOptions& options = {});

inline constexpr int bvh_max_leaf = 16;   // largest leaf the build ever makes (if max_leaf_size <= 16)
inline constexpr int bvh_max_depth = 64;  // edges from the root to the deepest leaf, at most

struct BvhStats {
  std::size_t nodes = 0, leaves = 0, max_leaf_triangles = 0;
  int depth = 0;          // edges from the root to the deepest leaf
  double sah_cost = 0.0;  // traversal_cost * sum(A_inner) / A_root + intersection_cost * sum(n * A_leaf) / A_root
};
BvhStats bvh_stats(const Bvh& bvh, const BvhBuildOptions& options = {});

// Host-side float traversal, for tests and host tools. The ray/triangle test is the watertight one of Woop, Benthin
// and Wald 2013 ("Watertight Ray/Triangle Intersection", JCGT 2(1)), with its double-precision fallback when an edge
// function is exactly 0, and no back-face culling; a hit needs 0 < t <= tmax. Boxes use the robust slab test of Ize
// 2013 ("Robust BVH Ray Traversal", JCGT 2(2)): the far distance is scaled by 1 + 2*gamma(3), and the box is first
// enlarged by gamma(16) * max|corner - o| to cover the rounding of the triangle test (see bvh.cpp). Among hits at
// equal t the lowest original triangle index wins, so the result does not depend on traversal order and equals
// the brute-force loop bit for bit (tests/unit/test_bvh.cpp checks this on rays aimed at interiors, edges and
// vertices). `triangle` is the original index (not the leaf order); b1, b2 are the barycentric weights of
// vertices 1 and 2.
struct BvhHit {
  bool hit = false;
  float t = 0.0f;
  std::uint32_t triangle = 0;
  float b1 = 0.0f, b2 = 0.0f;
};
BvhHit bvh_closest_hit(const Bvh& bvh, const std::vector<std::array<glm::vec3, 3>>& tris, glm::vec3 o, glm::vec3 d,
                       float tmax);
bool bvh_any_hit(const Bvh& bvh, const std::vector<std::array<glm::vec3, 3>>& tris, glm::vec3 o, glm::vec3 d,
                 float tmax);
// Every triangle in index order, with the same triangle test and tie rule.
BvhHit brute_closest_hit(const std::vector<std::array<glm::vec3, 3>>& tris, glm::vec3 o, glm::vec3 d, float tmax);

}  // namespace phongcl
