// The order in which adaptive light sampling (render/adaptive_lights.h, docs/SAMPLING.md "Adaptive sampling") visits
// a light's chunks of samples: a permutation whose every prefix is spread over the light. A lights/ concept with no
// device dependence, so that the host-only test build has it.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

namespace phongcl {

// The order to visit chunks in, given their centroids and the bounds of the light's samples: chunk n of the order is
// the unused one nearest to point n of the unscrambled Sobol sequence (dimensions 1-3 on the axes of the bounds,
// largest extent first, in coordinates normalised by the bounds), so each prefix of 2^j chunks is spread like a
// Sobol net over the light. Ties go to the lower index. More than 4096 chunks: their own order (O(n^2) otherwise).
std::vector<std::uint32_t> spread_chunk_order(const std::vector<glm::dvec3>& centroids, const glm::dvec3& lo,
                                              const glm::dvec3& hi);

}  // namespace phongcl
