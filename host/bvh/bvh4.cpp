// 4-wide BVH collapse (bvh/bvh4.h).
#include "bvh/bvh4.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/error.h"

namespace phongcl {
namespace {

double half_area(const PclBvhNode& n) {
  const double dx = n.bmax[0] - n.bmin[0], dy = n.bmax[1] - n.bmin[1], dz = n.bmax[2] - n.bmin[2];
  return dx * dy + dy * dz + dz * dx;
}

struct Collapser {
  const Bvh& bvh;
  std::vector<PclBvh4Node> out;

  // Builds the 4-wide node for binary inner node b; returns its index.
  std::uint32_t build(std::uint32_t b) {
    const PclBvhNode& n = bvh.nodes[b];
    std::vector<std::uint32_t> kids;
    if (n.count > 0)
      kids.push_back(b);  // a leaf root: one leaf child
    else
      kids = {n.first, n.first + 1};
    while (kids.size() < 4) {
      int open = -1;
      double best = -1.0;
      for (std::size_t k = 0; k < kids.size(); ++k) {
        const PclBvhNode& c = bvh.nodes[kids[k]];
        if (c.count == 0 && half_area(c) > best) {
          best = half_area(c);
          open = static_cast<int>(k);
        }
      }
      if (open < 0) break;
      const std::uint32_t first = bvh.nodes[kids[open]].first;
      kids[open] = first;
      kids.insert(kids.begin() + open + 1, first + 1);
    }
    const std::uint32_t index = static_cast<std::uint32_t>(out.size());
    out.emplace_back();
    PclBvh4Node node{};
    for (int k = 0; k < 4; ++k) {
      if (k >= static_cast<int>(kids.size())) {
        node.bmin_x[k] = node.bmin_y[k] = node.bmin_z[k] = 0.0f;
        node.bmax_x[k] = node.bmax_y[k] = node.bmax_z[k] = 0.0f;
        node.child[k] = 0;
        node.count[k] = PCL_BVH4_EMPTY;
        continue;
      }
      const PclBvhNode& c = bvh.nodes[kids[k]];
      node.bmin_x[k] = c.bmin[0];
      node.bmin_y[k] = c.bmin[1];
      node.bmin_z[k] = c.bmin[2];
      node.bmax_x[k] = c.bmax[0];
      node.bmax_y[k] = c.bmax[1];
      node.bmax_z[k] = c.bmax[2];
      node.count[k] = c.count;
      node.child[k] = c.count > 0 ? c.first : build(kids[k]);
    }
    out[index] = node;
    return index;
  }
};

}  // namespace

std::vector<PclBvh4Node> collapse_bvh4(const Bvh& bvh) {
  if (bvh.nodes.empty()) return {};
  Collapser c{bvh, {}};
  c.out.reserve(bvh.nodes.size() / 2 + 1);
  c.build(0);
  return std::move(c.out);
}

Bvh4Stats bvh4_stats(const std::vector<PclBvh4Node>& nodes) {
  Bvh4Stats s;
  s.nodes = nodes.size();
  if (nodes.empty()) return s;
  double root = 0.0, inner = 0.0, leaf = 0.0;
  {
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    for (int k = 0; k < 4; ++k) {
      if (nodes[0].count[k] == PCL_BVH4_EMPTY) continue;
      lo[0] = std::min(lo[0], nodes[0].bmin_x[k]);
      lo[1] = std::min(lo[1], nodes[0].bmin_y[k]);
      lo[2] = std::min(lo[2], nodes[0].bmin_z[k]);
      hi[0] = std::max(hi[0], nodes[0].bmax_x[k]);
      hi[1] = std::max(hi[1], nodes[0].bmax_y[k]);
      hi[2] = std::max(hi[2], nodes[0].bmax_z[k]);
    }
    const double dx = hi[0] - lo[0], dy = hi[1] - lo[1], dz = hi[2] - lo[2];
    root = dx * dy + dy * dz + dz * dx;
    inner += root;
  }
  std::vector<std::pair<std::uint32_t, int>> todo = {{0, 0}};
  while (!todo.empty()) {
    const auto [i, depth] = todo.back();
    todo.pop_back();
    s.depth = std::max(s.depth, depth);
    const PclBvh4Node& n = nodes[i];
    for (int k = 0; k < 4; ++k) {
      if (n.count[k] == PCL_BVH4_EMPTY) continue;
      ++s.child_slots_used;
      const double dx = n.bmax_x[k] - n.bmin_x[k], dy = n.bmax_y[k] - n.bmin_y[k], dz = n.bmax_z[k] - n.bmin_z[k];
      const double a = dx * dy + dy * dz + dz * dx;
      if (n.count[k] > 0) {
        ++s.leaves;
        leaf += a * n.count[k];
      } else {
        inner += a;
        todo.push_back({n.child[k], depth + 1});
      }
    }
  }
  s.sah_cost = root > 0.0 ? (inner + leaf) / root : 0.0;
  return s;
}

}  // namespace phongcl
