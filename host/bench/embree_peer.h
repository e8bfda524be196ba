// The Embree 3 peers of `phongcl bench` (optional at build time; PHONGCL_HAVE_EMBREE): the same work done by the
// state of the art in CPU ray tracing, on the same threads, so the kernels' speed is read against it.
//  - embree_render: the whole image on the CPU (primary rays with rtcIntersect1, shadow packets with
//    rtcOccluded16, bench/cpu_lighting.h's float shading), the brute-force renderer a user would otherwise write;
//    timed from the scene commit (Embree's BVH build) to the last pixel.
//  - embree_shadow_rays: exactly the shadow rays the kernel traces for the image (from the kernel's own primary
//    hits; same origins, directions, t ranges and triangles), generated in chunks of rows and traced by Embree's
//    rtcOccluded16 (one packet per call) and rtcOccluded1M (the chunk as one stream per thread), and by the
//    shipping packet kernel on the same packets; only the tracing calls are timed, and every answer is compared.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "cl/cl_renderer.h"
#include "image/image.h"
#include "render/packed_scene.h"

namespace phongcl {

bool embree_available();  // false when built without Embree: the peers then throw UsageError

struct EmbreeRender {
  Image image;
  double seconds = 0;  // scene commit to the last pixel
  double commit_seconds = 0;
  std::uint64_t primary_rays = 0, shadow_rays = 0;
};
EmbreeRender embree_render(const PackedScene& scene, int threads);

struct ShadowRayTiming {
  std::uint64_t rays = 0, packets = 0;
  double kernel_seconds = 0, embree16_seconds = 0, embree1m_seconds = 0;
  std::uint64_t blocked = 0;                     // by the kernel
  std::uint64_t disagree16 = 0, disagree1m = 0;  // rays whose answer differs from the kernel's
};
// hits: the kernel's primary hits of every pixel (ClRenderer::primary_hits).
ShadowRayTiming embree_shadow_rays(ClRenderer& renderer, const PackedScene& scene, const std::vector<PclHit>& hits,
                                   int threads);

}  // namespace phongcl
