// The reference renderer's double-precision watertight ray/triangle test and median-split BVH (docs/FORMAT.md
// "Shading" closest hits, "Lights" shadow rays). Independent of host/bvh/ and the kernels by design.
#include "reference/reference_accel.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace phongcl::ref {

namespace {

constexpr int max_leaf = 4;
constexpr int stack_size = 128;  // median splits halve the count: depth <= log2(n) + 1 < 40 for 2^32 triangles

// max/min that ignore a NaN in `a` (0 * inf in the slab test when the origin lies on a slab plane and the
// direction is parallel to it): the slab then does not restrict the interval, which is conservative.
inline double max_nan(double a, double b) { return a > b ? a : b; }
inline double min_nan(double a, double b) { return a < b ? a : b; }

}  // namespace

Ray::Ray(const dvec3& o, const dvec3& d) : origin(o), dir(d) {
  for (int i = 0; i < 3; ++i) inv_dir[i] = 1.0 / d[i];  // IEEE: +-inf for a zero component
  // Woop et al. 2013, section 3: kz is the dimension of the largest |dir| component; swap kx and ky when dir[kz]
  // is negative so the winding (and with it the sign convention of U, V, W) is preserved.
  const dvec3 a = glm::abs(d);
  kz = (a.x > a.y) ? (a.x > a.z ? 0 : 2) : (a.y > a.z ? 1 : 2);
  kx = (kz + 1) % 3;
  ky = (kx + 1) % 3;
  if (d[kz] < 0.0) std::swap(kx, ky);
  sx = d[kx] / d[kz];
  sy = d[ky] / d[kz];
  sz = 1.0 / d[kz];
}

bool intersect_triangle(const Ray& ray, const dvec3& p0, const dvec3& p1, const dvec3& p2, double tmin, double tmax,
                        Hit& hit) {
  // Vertices relative to the ray origin, then sheared so that the ray is the +z axis (Woop et al. 2013, Fig. 1).
  const dvec3 a = p0 - ray.origin, b = p1 - ray.origin, c = p2 - ray.origin;
  const double ax = a[ray.kx] - ray.sx * a[ray.kz], ay = a[ray.ky] - ray.sy * a[ray.kz];
  const double bx = b[ray.kx] - ray.sx * b[ray.kz], by = b[ray.ky] - ray.sy * b[ray.kz];
  const double cx = c[ray.kx] - ray.sx * c[ray.kz], cy = c[ray.ky] - ray.sy * c[ray.kz];
  // 2D edge functions (scaled barycentrics). For an edge shared by two triangles the same two products are formed
  // and subtracted in the opposite order, so the two results are exact negatives: no ray slips between them.
  // An exact 0 counts as inside for both, so an edge or vertex hit is reported by every triangle touching it.
  const double u = cx * by - cy * bx;
  const double v = ax * cy - ay * cx;
  const double w = bx * ay - by * ax;
  if ((u < 0.0 || v < 0.0 || w < 0.0) && (u > 0.0 || v > 0.0 || w > 0.0)) return false;
  const double det = u + v + w;
  if (det == 0.0 || !std::isfinite(det)) return false;  // the ray lies in the triangle's plane, or degenerate
  const double az = ray.sz * a[ray.kz], bz = ray.sz * b[ray.kz], cz = ray.sz * c[ray.kz];
  const double t = (u * az + v * bz + w * cz) / det;
  if (!(t > tmin && t < tmax)) return false;  // also rejects NaN
  hit.hit = true;
  hit.t = t;
  hit.b0 = u / det;
  hit.b1 = v / det;
  hit.b2 = w / det;
  return true;
}

Accel::Accel(const std::vector<dvec3>& positions, const std::vector<std::array<std::uint32_t, 3>>& triangles) {
  const std::size_t n = triangles.size();
  PHONGCL_CHECK(n < std::numeric_limits<std::uint32_t>::max(), "too many triangles for the reference BVH");
  std::vector<dvec3> centroids(n);
  std::vector<std::array<dvec3, 2>> bounds(n);
  tris_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    for (int k = 0; k < 3; ++k)
      PHONGCL_CHECK(triangles[i][k] < positions.size(), "reference BVH: vertex index out of range");
    const dvec3 &p0 = positions[triangles[i][0]], &p1 = positions[triangles[i][1]], &p2 = positions[triangles[i][2]];
    bounds[i] = {glm::min(p0, glm::min(p1, p2)), glm::max(p0, glm::max(p1, p2))};
    centroids[i] = 0.5 * (bounds[i][0] + bounds[i][1]);
  }
  if (n == 0) return;
  std::vector<std::uint32_t> order(n);
  for (std::size_t i = 0; i < n; ++i) order[i] = static_cast<std::uint32_t>(i);
  nodes_.reserve(2 * n / max_leaf + 16);
  build(order, centroids, bounds, 0, static_cast<std::uint32_t>(n), 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& tri = triangles[order[i]];
    tris_[i] = {positions[tri[0]], positions[tri[1]], positions[tri[2]], order[i]};
  }
}

std::uint32_t Accel::build(std::vector<std::uint32_t>& order, const std::vector<dvec3>& centroids,
                           const std::vector<std::array<dvec3, 2>>& bounds, std::uint32_t begin, std::uint32_t end,
                           int depth) {
  depth_ = std::max(depth_, depth);
  PHONGCL_CHECK(depth < stack_size - 2, "reference BVH too deep");
  const std::uint32_t index = static_cast<std::uint32_t>(nodes_.size());
  nodes_.emplace_back();
  dvec3 lo(std::numeric_limits<double>::infinity()), hi(-std::numeric_limits<double>::infinity());
  dvec3 clo = lo, chi = hi;
  for (std::uint32_t i = begin; i < end; ++i) {
    lo = glm::min(lo, bounds[order[i]][0]);
    hi = glm::max(hi, bounds[order[i]][1]);
    clo = glm::min(clo, centroids[order[i]]);
    chi = glm::max(chi, centroids[order[i]]);
  }
  // Pad by a few ulps of the coordinates' magnitude (plus the smallest normal double), so that the slab test's
  // rounding can never cull a box that a triangle on its boundary is hit in.
  const dvec3 pad = (glm::max(glm::abs(lo), glm::abs(hi)) + glm::max(hi - lo, dvec3(0.0))) * 1e-14 +
                    dvec3(std::numeric_limits<double>::min());
  nodes_[index].lo = lo - pad;
  nodes_[index].hi = hi + pad;
  const std::uint32_t count = end - begin;
  if (count <= static_cast<std::uint32_t>(max_leaf)) {
    nodes_[index].index = begin;
    nodes_[index].count = count;
    return index;
  }
  const dvec3 extent = chi - clo;
  const int axis = (extent.x >= extent.y && extent.x >= extent.z) ? 0 : (extent.y >= extent.z ? 1 : 2);
  const std::uint32_t mid = begin + count / 2;
  // Median by centroid, ties by triangle index (deterministic tree; equal centroids just split the index range).
  std::nth_element(order.begin() + begin, order.begin() + mid, order.begin() + end,
                   [&](std::uint32_t a, std::uint32_t b) {
                     const double ca = centroids[a][axis], cb = centroids[b][axis];
                     return ca < cb || (ca == cb && a < b);
                   });
  build(order, centroids, bounds, begin, mid, depth + 1);
  const std::uint32_t right = build(order, centroids, bounds, mid, end, depth + 1);
  nodes_[index].index = right;
  nodes_[index].count = 0;
  nodes_[index].axis = axis;
  return index;
}

bool Accel::box_entry(const Node& node, const Ray& ray, double tmin, double tmax, double& t_entry) const {
  double t0 = tmin, t1 = tmax;
  for (int i = 0; i < 3; ++i) {
    double ta = (node.lo[i] - ray.origin[i]) * ray.inv_dir[i];
    double tb = (node.hi[i] - ray.origin[i]) * ray.inv_dir[i];
    if (ta > tb) std::swap(ta, tb);  // no swap when one is NaN; both uses below ignore NaN
    // Ize 2013: widen the far distance by 1 + 2 gamma(3) so a rounded slab never misses a grazing hit.
    tb *= 1.0 + 2.0 * (3.0 * 0x1.0p-53) / (1.0 - 3.0 * 0x1.0p-53);
    t0 = max_nan(ta, t0);
    t1 = min_nan(tb, t1);
  }
  t_entry = t0;
  return t0 <= t1;
}

Hit Accel::closest_hit(const Ray& ray, double tmin, double tmax) const {
  Hit best;
  if (nodes_.empty()) return best;
  struct Entry {
    std::uint32_t node;
    double t;
  };
  Entry stack[stack_size];
  int top = 0;
  double t_root;
  if (!box_entry(nodes_[0], ray, tmin, tmax, t_root)) return best;
  stack[top++] = {0, t_root};
  double best_t = tmax;
  while (top > 0) {
    const Entry e = stack[--top];
    // Strict: a node whose entry equals the best t may still hold an equal-t hit of a lower triangle index.
    if (best.hit && e.t > best_t) continue;
    const Node& node = nodes_[e.node];
    if (node.count > 0) {
      for (std::uint32_t i = node.index; i < node.index + node.count; ++i) {
        const Tri& tri = tris_[i];
        Hit h;
        // Inclusive upper bound for ties: search (tmin, best_t] by testing against the next double above best_t.
        const double limit = best.hit ? std::nextafter(best_t, std::numeric_limits<double>::infinity()) : tmax;
        if (!intersect_triangle(ray, tri.p0, tri.p1, tri.p2, tmin, limit, h)) continue;
        if (!best.hit || h.t < best_t || (h.t == best_t && tri.id < best.triangle)) {
          h.triangle = tri.id;
          best = h;
          best_t = h.t;
        }
      }
      continue;
    }
    const std::uint32_t left = e.node + 1, right = node.index;
    double tl, tr;
    const double limit = best.hit ? best_t : tmax;
    const bool hl = box_entry(nodes_[left], ray, tmin, limit, tl);
    const bool hr = box_entry(nodes_[right], ray, tmin, limit, tr);
    // Push the farther child first so the nearer one is popped first.
    if (hl && hr) {
      if (tl <= tr) {
        stack[top++] = {right, tr};
        stack[top++] = {left, tl};
      } else {
        stack[top++] = {left, tl};
        stack[top++] = {right, tr};
      }
    } else if (hl) {
      stack[top++] = {left, tl};
    } else if (hr) {
      stack[top++] = {right, tr};
    }
  }
  return best;
}

bool Accel::any_hit(const Ray& ray, double tmin, double tmax) const {
  if (nodes_.empty()) return false;
  std::uint32_t stack[stack_size];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    double t;
    if (!box_entry(node, ray, tmin, tmax, t)) continue;
    if (node.count > 0) {
      Hit h;
      for (std::uint32_t i = node.index; i < node.index + node.count; ++i)
        if (intersect_triangle(ray, tris_[i].p0, tris_[i].p1, tris_[i].p2, tmin, tmax, h)) return true;
      continue;
    }
    const std::uint32_t self = static_cast<std::uint32_t>(&node - nodes_.data());
    // Near child (by the direction's sign on the split axis) last, so it is visited first.
    if (ray.dir[node.axis] >= 0.0) {
      stack[top++] = node.index;
      stack[top++] = self + 1;
    } else {
      stack[top++] = self + 1;
      stack[top++] = node.index;
    }
  }
  return false;
}

Hit Accel::brute_force_closest_hit(const Ray& ray, double tmin, double tmax) const {
  Hit best;
  for (const Tri& tri : tris_) {
    Hit h;
    if (!intersect_triangle(ray, tri.p0, tri.p1, tri.p2, tmin, tmax, h)) continue;
    if (!best.hit || h.t < best.t || (h.t == best.t && tri.id < best.triangle)) {
      h.triangle = tri.id;
      best = h;
    }
  }
  return best;
}

bool Accel::brute_force_any_hit(const Ray& ray, double tmin, double tmax) const {
  Hit h;
  for (const Tri& tri : tris_)
    if (intersect_triangle(ray, tri.p0, tri.p1, tri.p2, tmin, tmax, h)) return true;
  return false;
}

}  // namespace phongcl::ref
