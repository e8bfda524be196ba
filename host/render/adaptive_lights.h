// Adaptive light sampling's packing (docs/SAMPLING.md "Adaptive sampling"): every light with more than one sample
// gets chunks of its own (its last chunk padded), visited in a spread order, and a range the kernel reads
// (PclLightRange); the single-sample lights share one range that is always visited in full. The set of samples is
// the scene's: only their order and grouping change, so a light that is never stopped sums the same samples.
#pragma once
#include <cstdint>
#include <glm/glm.hpp>
#include <vector>

#include "lights/chunk_order.h"
#include "lights/light_samples.h"
#include "render/packed_scene.h"

namespace phongcl {

struct AdaptiveOptions {
  double tolerance = 0.0;         // a light stops where its estimated error (mean of the channels) is below this
  std::uint32_t min_chunks = 16;  // chunks of 16 samples every light visits before its first test (a power of 2)
};

// Turns on features.adaptive and repacks packed.light_soa from packed.lights (which pack_scene built from `lights`).
void make_adaptive(PackedScene& packed, const ExpandedLights& lights, const AdaptiveOptions& options);

}  // namespace phongcl
