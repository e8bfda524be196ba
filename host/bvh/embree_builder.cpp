// Embree's BVH builder into phongcl's node layout (bvh/embree_builder.h).
#include "bvh/embree_builder.h"

#include "core/error.h"

#ifndef PHONGCL_HAVE_EMBREE

namespace phongcl {
bool embree_builder_available() {
  return false;
}
Bvh build_bvh_embree(const std::vector<std::array<glm::vec3, 3>>&, const BvhBuildOptions&, bool) {
  throw UsageError("--builder embree: this phongcl was built without Embree (install libembree-dev, rebuild)");
}
}  // namespace phongcl

#else

#include <embree3/rtcore.h>

#include <algorithm>

namespace phongcl {
namespace {

// Embree's tree while it is built: nodes and leaves allocated from Embree's thread-local allocators.
struct BuildNode {
  bool leaf = false;
  float lo[2][3], hi[2][3];  // inner: the children's bounds
  BuildNode* child[2] = {nullptr, nullptr};
  std::uint32_t first = 0, count = 0;  // leaf: primitives, copied out below
  std::uint32_t prims[RTC_BUILD_MAX_PRIMITIVES_PER_LEAF];
};

void* create_node(RTCThreadLocalAllocator alloc, unsigned int child_count, void*) {
  PHONGCL_CHECK(child_count == 2, "Embree builder: binary nodes expected");
  return new (rtcThreadLocalAlloc(alloc, sizeof(BuildNode), 16)) BuildNode();
}
void set_children(void* node, void** children, unsigned int, void*) {
  auto* n = static_cast<BuildNode*>(node);
  n->child[0] = static_cast<BuildNode*>(children[0]);
  n->child[1] = static_cast<BuildNode*>(children[1]);
}
void set_bounds(void* node, const RTCBounds** bounds, unsigned int, void*) {
  auto* n = static_cast<BuildNode*>(node);
  for (int c = 0; c < 2; ++c) {
    n->lo[c][0] = bounds[c]->lower_x;
    n->lo[c][1] = bounds[c]->lower_y;
    n->lo[c][2] = bounds[c]->lower_z;
    n->hi[c][0] = bounds[c]->upper_x;
    n->hi[c][1] = bounds[c]->upper_y;
    n->hi[c][2] = bounds[c]->upper_z;
  }
}
void* create_leaf(RTCThreadLocalAllocator alloc, const RTCBuildPrimitive* prims, size_t count, void*) {
  auto* n = new (rtcThreadLocalAlloc(alloc, sizeof(BuildNode), 16)) BuildNode();
  n->leaf = true;
  // maxDepth can force bigger leaves; the kernels take at most bvh_max_leaf triangles per leaf.
  PHONGCL_CHECK(count <= static_cast<std::size_t>(bvh_max_leaf), "Embree builder: a leaf of more than 16 triangles");
  n->count = static_cast<std::uint32_t>(count);
  for (std::size_t i = 0; i < count; ++i) n->prims[i] = prims[i].primID;
  return n;
}

// Flattens into bvh/bvh.h's layout: children of an inner node at first and first + 1, leaves' triangles
// contiguous in triangle_order. Bounds come from the triangles' own float vertices (exact min/max), as the
// hand-written builder's, so both trees contain exactly what the kernels intersect.
struct Flattener {
  const std::vector<std::array<glm::vec3, 3>>& tris;
  Bvh out;
  // Returns the bounds of the subtree written at node index `at`.
  std::array<glm::vec3, 2> write(const BuildNode* n, std::uint32_t at) {
    PclBvhNode node{};
    glm::vec3 lo(INFINITY), hi(-INFINITY);
    if (n->leaf) {
      node.first = static_cast<std::uint32_t>(out.triangle_order.size());
      node.count = n->count;
      for (std::uint32_t i = 0; i < n->count; ++i) {
        out.triangle_order.push_back(n->prims[i]);
        for (const auto& v : tris[n->prims[i]]) {
          lo = glm::min(lo, v);
          hi = glm::max(hi, v);
        }
      }
    } else {
      node.first = static_cast<std::uint32_t>(out.nodes.size());
      node.count = 0;
      out.nodes.emplace_back();
      out.nodes.emplace_back();
      for (int c = 0; c < 2; ++c) {
        const auto b = write(n->child[c], node.first + c);
        lo = glm::min(lo, b[0]);
        hi = glm::max(hi, b[1]);
      }
    }
    for (int k = 0; k < 3; ++k) {
      node.bmin[k] = lo[k];
      node.bmax[k] = hi[k];
    }
    out.nodes[at] = node;
    return {lo, hi};
  }
};

}  // namespace

bool embree_builder_available() {
  return true;
}

Bvh build_bvh_embree(const std::vector<std::array<glm::vec3, 3>>& tris, const BvhBuildOptions& options,
                     bool high_quality) {
  Bvh bvh;
  if (tris.empty()) return bvh;
  RTCDevice device = rtcNewDevice(nullptr);
  if (!device) throw DeviceError("Embree: rtcNewDevice failed");
  std::vector<RTCBuildPrimitive> prims(tris.size());
  for (std::size_t i = 0; i < tris.size(); ++i) {
    glm::vec3 lo = glm::min(glm::min(tris[i][0], tris[i][1]), tris[i][2]);
    glm::vec3 hi = glm::max(glm::max(tris[i][0], tris[i][1]), tris[i][2]);
    prims[i] = RTCBuildPrimitive{lo.x, lo.y, lo.z, 0u, hi.x, hi.y, hi.z, static_cast<unsigned>(i)};
  }
  RTCBVH handle = rtcNewBVH(device);
  RTCBuildArguments args = rtcDefaultBuildArguments();
  args.buildQuality = high_quality ? RTC_BUILD_QUALITY_HIGH : RTC_BUILD_QUALITY_MEDIUM;
  args.maxBranchingFactor = 2;
  args.maxDepth = bvh_max_depth;
  args.minLeafSize = 1;
  args.maxLeafSize = static_cast<unsigned>(std::min(options.max_leaf_size, bvh_max_leaf));
  args.traversalCost = options.traversal_cost;
  args.intersectionCost = options.intersection_cost;
  args.bvh = handle;
  args.primitives = prims.data();
  args.primitiveCount = prims.size();
  args.primitiveArrayCapacity = prims.size();  // no spatial splits: the same triangles in exactly one leaf each
  args.createNode = create_node;
  args.setNodeChildren = set_children;
  args.setNodeBounds = set_bounds;
  args.createLeaf = create_leaf;
  auto* root = static_cast<BuildNode*>(rtcBuildBVH(&args));
  const RTCError err = rtcGetDeviceError(device);
  if (!root || err != RTC_ERROR_NONE) {
    rtcReleaseBVH(handle);
    rtcReleaseDevice(device);
    throw DeviceError("Embree: rtcBuildBVH failed (error " + std::to_string(static_cast<int>(err)) + ")");
  }
  Flattener f{tris, {}};
  f.out.nodes.reserve(2 * tris.size());
  f.out.nodes.emplace_back();
  f.write(root, 0);
  rtcReleaseBVH(handle);
  rtcReleaseDevice(device);
  PHONGCL_CHECK(f.out.triangle_order.size() == tris.size(), "Embree builder: every triangle in one leaf");
  return std::move(f.out);
}

}  // namespace phongcl

#endif
