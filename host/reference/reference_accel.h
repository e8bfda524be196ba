// The reference renderer's own double-precision ray casting (docs/FORMAT.md "Shading" and "Lights": closest hits
// for camera rays, any hits for shadow rays): a watertight ray/triangle test and a median-split BVH. Shares no code
// with host/bvh/ or the kernels on purpose, so that the kernels are checked against an independent implementation.
#pragma once
#include <array>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace phongcl::ref {

using glm::dvec3;

// A ray prepared for the watertight test of Woop, Benthin and Wald 2013 ("Watertight Ray/Triangle
// Intersection", JCGT 2(1)): the axis permutation and shear that map the direction onto +z. dir need not be unit;
// t is measured in units of dir.
struct Ray {
  dvec3 origin{0.0}, dir{0.0, 0.0, 1.0};
  dvec3 inv_dir{0.0};  // 1 / dir per component (+-inf for a zero component)
  int kx = 0, ky = 1, kz = 2;
  double sx = 0.0, sy = 0.0, sz = 1.0;

  Ray() = default;
  Ray(const dvec3& origin, const dvec3& dir);
};

struct Hit {
  bool hit = false;
  double t = 0.0;
  std::uint32_t triangle = 0;       // original triangle index
  double b0 = 0.0, b1 = 0.0, b2 = 0.0;  // barycentric weights of the triangle's vertices 0, 1, 2 (sum 1)
};

// Watertight test, no back-face culling. A hit needs tmin < t < tmax (strict on both sides). A ray exactly through
// an edge or a vertex hits at least one of the triangles sharing it: the edge functions of a shared edge are the
// same products subtracted in the opposite order, so their signs agree exactly (the paper's argument).
bool intersect_triangle(const Ray& ray, const dvec3& p0, const dvec3& p1, const dvec3& p2, double tmin, double tmax,
                        Hit& hit);

// Median-split BVH (split the centroid bounds' longest axis at the median triangle, nth_element: O(n log n)),
// leaves of at most 4 triangles; boxes are padded and the slab test's far distance is widened (Ize 2013, "Robust
// BVH Ray Traversal", JCGT 2(2)) so culling is conservative. Results do not depend on the tree's shape: among hits
// at equal t the lowest triangle index wins, exactly like brute_force_closest_hit.
class Accel {
 public:
  Accel(const std::vector<dvec3>& positions, const std::vector<std::array<std::uint32_t, 3>>& triangles);

  // Closest hit with tmin < t < tmax.
  Hit closest_hit(const Ray& ray, double tmin, double tmax) const;
  // Whether any triangle is hit with tmin < t < tmax; stops at the first one found.
  bool any_hit(const Ray& ray, double tmin, double tmax) const;
  // The same answers from a loop over all triangles (for tests).
  Hit brute_force_closest_hit(const Ray& ray, double tmin, double tmax) const;
  bool brute_force_any_hit(const Ray& ray, double tmin, double tmax) const;

  std::size_t node_count() const { return nodes_.size(); }
  int depth() const { return depth_; }

 private:
  struct Node {
    dvec3 lo{0.0}, hi{0.0};
    std::uint32_t index = 0;  // leaf: first triangle slot; inner: right child (the left child is this node + 1)
    std::uint32_t count = 0;  // > 0: leaf
    int axis = 0;             // inner: split axis, for front-to-back order
  };
  struct Tri {
    dvec3 p0, p1, p2;
    std::uint32_t id;
  };

  std::uint32_t build(std::vector<std::uint32_t>& order, const std::vector<dvec3>& centroids,
                      const std::vector<std::array<dvec3, 2>>& bounds, std::uint32_t begin, std::uint32_t end,
                      int depth);
  bool box_entry(const Node& node, const Ray& ray, double tmin, double tmax, double& t_entry) const;

  std::vector<Node> nodes_;
  std::vector<Tri> tris_;  // in leaf order
  int depth_ = 0;
};

}  // namespace phongcl::ref
