// BVH build (binned SAH, Wald 2007) over world-space float triangles, its statistics, and a host-side float
// traversal (watertight triangle test, robust slab test) used by the tests as the oracle of the kernels' traversal.
// Not part of docs/FORMAT.md itself: it is how every ray of "Camera" and "Shadows" finds its triangles.
#include "bvh/bvh.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace phongcl {
namespace {

constexpr float inf = std::numeric_limits<float>::infinity();

struct Aabb {
  float lo[3] = {inf, inf, inf};
  float hi[3] = {-inf, -inf, -inf};

  void grow(const float* l, const float* h) {
    for (int a = 0; a < 3; ++a) {
      lo[a] = std::min(lo[a], l[a]);
      hi[a] = std::max(hi[a], h[a]);
    }
  }
  void grow(const Aabb& b) { grow(b.lo, b.hi); }
  // Half the surface area (the factor 2 cancels in every SAH ratio); 0 for an empty box.
  // In double: no overflow for scenes far from the origin.
  double half_area() const {
    if (!(lo[0] <= hi[0])) return 0.0;
    const double x = double(hi[0]) - lo[0], y = double(hi[1]) - lo[1], z = double(hi[2]) - lo[2];
    return x * y + y * z + z * x;
  }
};

// One triangle during the build: its exact float bounds and the centre of those bounds (the binning key).
struct PrimRef {
  float lo[3], hi[3], c[3];
  std::uint32_t index;
};

struct Bin {
  Aabb box;
  std::uint32_t count = 0;
};

struct Task {
  std::uint32_t node, begin, end;
  int depth;
};

// Object-median levels needed below a node of n triangles until leaves hold <= m: ceil(log2(ceil(n / m))).
int median_levels(std::size_t n, std::size_t m) {
  std::size_t leaves = (n + m - 1) / m;
  int levels = 0;
  while ((std::size_t{1} << levels) < leaves) ++levels;
  return levels;
}

// The bin of centroid coordinate c; the same expression for binning and partitioning, so the counts agree.
// In double, so a centroid extent beyond the float range (coordinates near +-FLT_MAX) still bins correctly.
inline int bin_of(float c, double cmin, double scale, int bins) {
  const int b = static_cast<int>((double(c) - cmin) * scale);
  return std::min(b, bins - 1);
}

}  // namespace

Bvh build_bvh(const std::vector<std::array<glm::vec3, 3>>& triangles, const BvhBuildOptions& options) {
  Bvh bvh;
  const std::size_t n = triangles.size();
  if (n == 0) return bvh;
  PHONGCL_CHECK(n < (std::size_t{1} << 31), "too many triangles for 32-bit BVH indices");
  PHONGCL_CHECK(options.bins >= 2 && options.bins <= 256, "BVH bins must be in [2, 256]");
  PHONGCL_CHECK(options.max_leaf_size >= 1, "BVH max_leaf_size must be >= 1");

  const int bins = options.bins;
  const std::size_t min_leaf = static_cast<std::size_t>(options.max_leaf_size);
  // Nodes bigger than this are split even when SAH prefers a leaf, so leaf cost in the kernels stays bounded.
  const std::size_t forced_split = std::max<std::size_t>(min_leaf, bvh_max_leaf);
  const double ct = options.traversal_cost, ci = options.intersection_cost;

  std::vector<PrimRef> refs(n);
  for (std::size_t i = 0; i < n; ++i) {
    PrimRef& r = refs[i];
    for (int a = 0; a < 3; ++a) {
      const float v0 = triangles[i][0][a], v1 = triangles[i][1][a], v2 = triangles[i][2][a];
      r.lo[a] = std::min(v0, std::min(v1, v2));
      r.hi[a] = std::max(v0, std::max(v1, v2));
      r.c[a] = 0.5f * r.lo[a] + 0.5f * r.hi[a];  // halves first: no overflow for huge coordinates
      PHONGCL_CHECK(std::isfinite(r.lo[a]) && std::isfinite(r.hi[a]), "BVH input vertex is not finite");
    }
    r.index = static_cast<std::uint32_t>(i);
  }

  bvh.nodes.reserve(2 * ((n + min_leaf - 1) / min_leaf) + 1);
  bvh.nodes.push_back(PclBvhNode{});
  std::vector<Task> stack;
  stack.push_back({0, 0, static_cast<std::uint32_t>(n), 0});
  std::vector<Bin> bin_store(3 * static_cast<std::size_t>(bins));
  std::vector<double> right_area(bins);
  std::vector<std::uint32_t> right_count(bins);

  while (!stack.empty()) {
    const Task task = stack.back();
    stack.pop_back();
    const std::size_t count = task.end - task.begin;

    // Exact node bounds (min/max of the float vertices) and the bounds of the centroids.
    Aabb box, cbox;
    for (std::uint32_t i = task.begin; i < task.end; ++i) {
      box.grow(refs[i].lo, refs[i].hi);
      cbox.grow(refs[i].c, refs[i].c);
    }
    {
      PclBvhNode& node = bvh.nodes[task.node];
      for (int a = 0; a < 3; ++a) {
        node.bmin[a] = box.lo[a];
        node.bmax[a] = box.hi[a];
      }
    }
    auto make_leaf = [&] {
      bvh.nodes[task.node].first = task.begin;
      bvh.nodes[task.node].count = static_cast<std::uint32_t>(count);
    };
    if (count <= min_leaf) {
      make_leaf();
      continue;
    }

    std::uint32_t mid = task.begin;
    // Depth budget: SAH children may hold up to count - 1 triangles; if object-median splits below them could
    // not stay within bvh_max_depth, split by the median now (halving guarantees log2 depth from here on).
    const bool sah_allowed = task.depth + 1 + median_levels(count, min_leaf) <= bvh_max_depth;
    bool split = false;
    if (sah_allowed) {
      // Binned SAH (Wald 2007, section 3): all three axes in one pass over the node's triangles.
      double cmin[3], scale[3];
      bool axis_ok[3];
      for (int a = 0; a < 3; ++a) {
        const double extent = double(cbox.hi[a]) - cbox.lo[a];
        cmin[a] = cbox.lo[a];
        scale[a] = extent > 0.0 ? bins / extent : 0.0;
        axis_ok[a] = extent > 0.0;
      }
      for (Bin& b : bin_store) b = Bin{};
      for (std::uint32_t i = task.begin; i < task.end; ++i) {
        const PrimRef& r = refs[i];
        for (int a = 0; a < 3; ++a) {
          if (!axis_ok[a]) continue;
          Bin& b = bin_store[a * bins + bin_of(r.c[a], cmin[a], scale[a], bins)];
          b.box.grow(r.lo, r.hi);
          ++b.count;
        }
      }
      // Costs are unnormalised (times A_node): leaf = ci * n * A, split = ct * A + ci * (A_L N_L + A_R N_R).
      const double node_area = box.half_area();
      double best_cost = std::numeric_limits<double>::infinity();
      int best_axis = -1, best_plane = -1;
      for (int a = 0; a < 3; ++a) {
        if (!axis_ok[a]) continue;
        const Bin* ab = &bin_store[a * bins];
        Aabb acc;
        std::uint32_t cnt = 0;
        for (int i = bins - 1; i > 0; --i) {
          acc.grow(ab[i].box);
          cnt += ab[i].count;
          right_area[i] = acc.half_area();
          right_count[i] = cnt;
        }
        acc = Aabb{};
        cnt = 0;
        for (int i = 0; i < bins - 1; ++i) {  // plane between bin i and bin i + 1
          acc.grow(ab[i].box);
          cnt += ab[i].count;
          if (cnt == 0 || right_count[i + 1] == 0) continue;
          const double cost = ct * node_area + ci * (acc.half_area() * double(cnt) +
                                                     right_area[i + 1] * double(right_count[i + 1]));
          if (cost < best_cost) {  // strict: ties keep the lowest axis and plane (determinism)
            best_cost = cost;
            best_axis = a;
            best_plane = i;
          }
        }
      }
      const double leaf_cost = ci * double(count) * node_area;
      if (best_axis >= 0 && !(best_cost < leaf_cost) && count <= forced_split) {
        make_leaf();
        continue;
      }
      if (best_axis >= 0) {
        const int a = best_axis;
        auto* it = std::partition(refs.data() + task.begin, refs.data() + task.end, [&](const PrimRef& r) {
          return bin_of(r.c[a], cmin[a], scale[a], bins) <= best_plane;
        });
        mid = static_cast<std::uint32_t>(it - refs.data());
        split = mid > task.begin && mid < task.end;
      } else if (count <= forced_split) {
        // All centroids coincide: no plane separates them, and the node is small enough to be a leaf.
        make_leaf();
        continue;
      }
    }
    if (!split) {
      // Object median along the widest centroid axis, ties by original index: a total order, so deterministic.
      // When all centroids coincide this is the median of the current order, which keeps big leaves bounded.
      int a = 0;
      for (int k = 1; k < 3; ++k)
        if (cbox.hi[k] - cbox.lo[k] > cbox.hi[a] - cbox.lo[a]) a = k;
      mid = task.begin + static_cast<std::uint32_t>(count / 2);
      std::nth_element(refs.data() + task.begin, refs.data() + mid, refs.data() + task.end,
                       [a](const PrimRef& x, const PrimRef& y) {
                         return x.c[a] < y.c[a] || (x.c[a] == y.c[a] && x.index < y.index);
                       });
    }

    // Children adjacent (first, first + 1) so the kernels fetch both with one index.
    const std::uint32_t first = static_cast<std::uint32_t>(bvh.nodes.size());
    bvh.nodes[task.node].first = first;
    bvh.nodes[task.node].count = 0;
    bvh.nodes.push_back(PclBvhNode{});
    bvh.nodes.push_back(PclBvhNode{});
    stack.push_back({first + 1, mid, task.end, task.depth + 1});
    stack.push_back({first, task.begin, mid, task.depth + 1});  // left first: depth-first node order
  }

  bvh.triangle_order.resize(n);
  for (std::size_t i = 0; i < n; ++i) bvh.triangle_order[i] = refs[i].index;
  return bvh;
}

BvhStats bvh_stats(const Bvh& bvh, const BvhBuildOptions& options) {
  BvhStats s;
  if (bvh.nodes.empty()) return s;
  s.nodes = bvh.nodes.size();
  auto half_area = [](const PclBvhNode& n) {
    const double x = double(n.bmax[0]) - n.bmin[0], y = double(n.bmax[1]) - n.bmin[1],
                 z = double(n.bmax[2]) - n.bmin[2];
    return x * y + y * z + z * x;
  };
  const double root_area = half_area(bvh.nodes[0]);
  double inner_area = 0.0, leaf_area = 0.0;
  std::vector<std::pair<std::uint32_t, int>> stack{{0u, 0}};
  while (!stack.empty()) {
    const auto [i, depth] = stack.back();
    stack.pop_back();
    const PclBvhNode& node = bvh.nodes[i];
    s.depth = std::max(s.depth, depth);
    if (node.count > 0) {
      ++s.leaves;
      s.max_leaf_triangles = std::max<std::size_t>(s.max_leaf_triangles, node.count);
      leaf_area += half_area(node) * node.count;
    } else {
      inner_area += half_area(node);
      stack.push_back({node.first, depth + 1});
      stack.push_back({node.first + 1, depth + 1});
    }
  }
  s.sah_cost = root_area > 0.0
                   ? (options.traversal_cost * inner_area + options.intersection_cost * leaf_area) / root_area
                   : 0.0;
  return s;
}

namespace {

// Per-ray constants of the watertight test (Woop et al. 2013, section 3): kz the dominant axis of d, kx and ky
// the others (swapped when d[kz] < 0 to keep the winding), and the shear that maps d onto (0, 0, 1).
struct RayPrep {
  glm::vec3 o, d, inv_d;
  int kx, ky, kz;
  float sx, sy, sz;
};

RayPrep prepare_ray(glm::vec3 o, glm::vec3 d) {
  RayPrep r;
  r.o = o;
  r.d = d;
  r.inv_d = glm::vec3(1.0f / d.x, 1.0f / d.y, 1.0f / d.z);
  const glm::vec3 ad = glm::abs(d);
  r.kz = ad.x >= ad.y ? (ad.x >= ad.z ? 0 : 2) : (ad.y >= ad.z ? 1 : 2);
  r.kx = (r.kz + 1) % 3;
  r.ky = (r.kx + 1) % 3;
  if (d[r.kz] < 0.0f) std::swap(r.kx, r.ky);
  r.sx = d[r.kx] / d[r.kz];
  r.sy = d[r.ky] / d[r.kz];
  r.sz = 1.0f / d[r.kz];
  return r;
}

// Watertight ray/triangle test (Woop, Benthin, Wald 2013, figure 2), no culling. Kept out of line so the closest
// hit of the BVH and of the brute-force loop come from one compiled body and agree bit for bit.
[[gnu::noinline]] bool intersect_triangle(const RayPrep& r, const std::array<glm::vec3, 3>& tri, float tmax,
                                          float& t_out, float& b1_out, float& b2_out) {
  const glm::vec3 A = tri[0] - r.o, B = tri[1] - r.o, C = tri[2] - r.o;
  const float ax = A[r.kx] - r.sx * A[r.kz], ay = A[r.ky] - r.sy * A[r.kz];
  const float bx = B[r.kx] - r.sx * B[r.kz], by = B[r.ky] - r.sy * B[r.kz];
  const float cx = C[r.kx] - r.sx * C[r.kz], cy = C[r.ky] - r.sy * C[r.kz];
  float u = cx * by - cy * bx, v = ax * cy - ay * cx, w = bx * ay - by * ax;
  if (u == 0.0f || v == 0.0f || w == 0.0f) {
    // An edge function is exactly 0 in float: recompute all three in double, where products of floats are exact
    // and the sign is right, so an edge shared by two triangles is hit by at least one of them (section 3.3).
    const double ud = double(cx) * by - double(cy) * bx, vd = double(ax) * cy - double(ay) * cx,
                 wd = double(bx) * ay - double(by) * ax;
    if ((ud < 0.0 || vd < 0.0 || wd < 0.0) && (ud > 0.0 || vd > 0.0 || wd > 0.0)) return false;
    u = float(ud);
    v = float(vd);
    w = float(wd);
  } else if ((u < 0.0f || v < 0.0f || w < 0.0f) && (u > 0.0f || v > 0.0f || w > 0.0f)) {
    return false;
  }
  const float det = u + v + w;
  if (det == 0.0f) return false;  // the ray lies in the triangle's plane, or the triangle is degenerate
  const float az = r.sz * A[r.kz], bz = r.sz * B[r.kz], cz = r.sz * C[r.kz];
  const float T = u * az + v * bz + w * cz;
  if (det < 0.0f ? !(T < 0.0f) : !(T > 0.0f)) return false;  // behind the origin (or NaN)
  const float rcp = 1.0f / det;
  const float t = T * rcp;
  if (!(t > 0.0f && t <= tmax)) return false;
  t_out = t;
  b1_out = v * rcp;
  b2_out = w * rcp;
  return true;
}

// Robust slab test (Ize 2013, section 3; as in pbrt-v3/v4 Bounds3::IntersectP): the far distance of each slab is
// scaled by 1 + 2 gamma(3) so rounding in the slab arithmetic never culls a box the ray touches. NaN slabs
// (0 * inf) leave t0, t1 as is. The triangle test rounds too: its sheared vertices (and so the hit it reports, and
// its t) may lie up to about gamma(8) * max|v - o| away from the exact ones, so a ray passing a box corner within
// rounding could hit a triangle there that the exact box misses. The box is therefore enlarged by
// gamma(16) * max|corner - o| (inf-norm) on every side first, so the traversal never culls a triangle that the
// brute-force loop reports, and the closest hit equals brute force bit for bit.
constexpr float gamma(int n) { return float(n) * 0x1p-24f / (1.0f - float(n) * 0x1p-24f); }

inline bool intersect_box(const RayPrep& r, const PclBvhNode& n, float tmax, float& t_near) {
  float lo[3], hi[3], m = 0.0f;
  for (int a = 0; a < 3; ++a) {
    lo[a] = n.bmin[a] - r.o[a];
    hi[a] = n.bmax[a] - r.o[a];
    m = std::max(m, std::max(std::abs(lo[a]), std::abs(hi[a])));
  }
  m *= gamma(16);
  float t0 = 0.0f, t1 = tmax;
  for (int a = 0; a < 3; ++a) {
    float tn = (lo[a] - m) * r.inv_d[a];
    float tf = (hi[a] + m) * r.inv_d[a];
    if (tn > tf) std::swap(tn, tf);
    tf *= 1.0f + 2.0f * gamma(3);
    t0 = tn > t0 ? tn : t0;
    t1 = tf < t1 ? tf : t1;
    if (t0 > t1) return false;
  }
  t_near = t0;
  return true;
}

// Closest-hit order: smaller t, then the lower original index.
inline bool better(float t, std::uint32_t tri, const BvhHit& best) {
  return !best.hit || t < best.t || (t == best.t && tri < best.triangle);
}

template <bool any_hit>
BvhHit traverse(const Bvh& bvh, const std::vector<std::array<glm::vec3, 3>>& tris, glm::vec3 o, glm::vec3 d,
                float tmax) {
  PHONGCL_CHECK(tris.size() == bvh.triangle_order.size(), "BVH built over a different triangle set");
  BvhHit best;
  if (bvh.nodes.empty()) return best;
  const RayPrep r = prepare_ray(o, d);
  float t_near;
  if (!intersect_box(r, bvh.nodes[0], tmax, t_near)) return best;
  // Push-the-far-child traversal: the stack never holds more entries than the tree is deep.
  std::uint32_t stack[bvh_max_depth + 1];
  int sp = 0;
  std::uint32_t index = 0;
  for (;;) {
    const PclBvhNode& node = bvh.nodes[index];
    const float limit = best.hit ? best.t : tmax;  // inclusive: equal-t hits may still win by index
    if (node.count > 0) {
      for (std::uint32_t k = node.first; k < node.first + node.count; ++k) {
        const std::uint32_t tri = bvh.triangle_order[k];
        float t, b1, b2;
        if (intersect_triangle(r, tris[tri], best.hit ? best.t : tmax, t, b1, b2) && better(t, tri, best)) {
          best = {true, t, tri, b1, b2};
          if constexpr (any_hit) return best;
        }
      }
    } else {
      float tl, tr;
      const bool hl = intersect_box(r, bvh.nodes[node.first], limit, tl);
      const bool hr = intersect_box(r, bvh.nodes[node.first + 1], limit, tr);
      if (hl && hr) {
        const bool left_first = tl <= tr;
        PHONGCL_CHECK(sp < bvh_max_depth + 1, "BVH deeper than bvh_max_depth");
        stack[sp++] = left_first ? node.first + 1 : node.first;
        index = left_first ? node.first : node.first + 1;
        continue;
      }
      if (hl || hr) {
        index = hl ? node.first : node.first + 1;
        continue;
      }
    }
    if (sp == 0) break;
    index = stack[--sp];
  }
  return best;
}

}  // namespace

BvhHit bvh_closest_hit(const Bvh& bvh, const std::vector<std::array<glm::vec3, 3>>& tris, glm::vec3 o, glm::vec3 d,
                       float tmax) {
  return traverse<false>(bvh, tris, o, d, tmax);
}

bool bvh_any_hit(const Bvh& bvh, const std::vector<std::array<glm::vec3, 3>>& tris, glm::vec3 o, glm::vec3 d,
                 float tmax) {
  return traverse<true>(bvh, tris, o, d, tmax).hit;
}

BvhHit brute_closest_hit(const std::vector<std::array<glm::vec3, 3>>& tris, glm::vec3 o, glm::vec3 d, float tmax) {
  const RayPrep r = prepare_ray(o, d);
  BvhHit best;
  for (std::size_t i = 0; i < tris.size(); ++i) {
    float t, b1, b2;
    const auto tri = static_cast<std::uint32_t>(i);
    if (intersect_triangle(r, tris[i], best.hit ? best.t : tmax, t, b1, b2) && better(t, tri, best))
      best = {true, t, tri, b1, b2};
  }
  return best;
}

}  // namespace phongcl
