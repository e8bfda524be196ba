// The 4-wide BVH of the packet kernels (kernels/shared/types.h: PclBvh4Node), collapsed from the binary SAH tree
// (bvh/bvh.h) as in Wald, Benthin and Boulos 2008 ("Getting Rid of Packets: Efficient SIMD Single-Ray Traversal
// using Multi-branching BVHs"): a node takes its binary children and repeatedly opens the inner child of largest
// surface area until it has four children or only leaves. Leaves and their triangle ranges are the binary tree's,
// so both trees hold the same triangles in the same leaf order. Node 0 is the root.
#pragma once
#include <vector>

#include "bvh/bvh.h"
#include "kernels/shared/types.h"

namespace phongcl {

std::vector<PclBvh4Node> collapse_bvh4(const Bvh& bvh);

struct Bvh4Stats {
  std::size_t nodes = 0, leaves = 0, child_slots_used = 0;
  int depth = 0;
  double sah_cost = 0.0;  // sum(A_inner) / A_root + sum(n * A_leaf) / A_root (traversal and intersection cost 1)
};
Bvh4Stats bvh4_stats(const std::vector<PclBvh4Node>& nodes);

}  // namespace phongcl
