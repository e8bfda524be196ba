// The binary BVH built by Embree 3's rtcBuildBVH (binned SAH, the builder behind Embree's own scenes) into the
// node layout of bvh/bvh.h, so that it can be compared with the hand-written binned SAH builder on SAH cost and
// traversal time (`phongcl bench --builder embree`). Optional at build time (PHONGCL_HAVE_EMBREE).
#pragma once
#include <array>
#include <glm/glm.hpp>
#include <vector>

#include "bvh/bvh.h"

namespace phongcl {

bool embree_builder_available();

// Leaves of at most options.max_leaf_size triangles, depth at most bvh_max_depth, SAH costs from options;
// quality MEDIUM (binned SAH) or, with high_quality, HIGH. Throws UsageError when built without Embree.
Bvh build_bvh_embree(const std::vector<std::array<glm::vec3, 3>>& triangles, const BvhBuildOptions& options,
                     bool high_quality = false);

}  // namespace phongcl
