// Adaptive light sampling's packing (docs/SAMPLING.md "Adaptive sampling"). A light sampled on a k x k grid
// (ExpandedLights::grid_k, 4 <= k <= 2 PCL_LATTICE_MAX) gets a range of chunks of its own (PclLightRange): first
// its probes, the sample of stratum (2c + r mod 2, 2r + c mod 2) of each cell (c, r) of 2 x 2 strata (clamped to
// the grid), in Morton order of the cells, then
// the other samples in Morton order of their strata; every lane's VALID field is 1 + 64 r + c. The samples of every
// other light share one range whose rays are always traced. The set of samples is the scene's: only their order
// and grouping change, so a light whose every ray is traced sums the same samples.
#pragma once
#include <cstdint>

#include "lights/light_samples.h"
#include "render/packed_scene.h"

namespace phongcl {

struct AdaptiveOptions {
  double tolerance = 0.0;  // a light's cells next to a visibility change are traced unless its estimate is below
};

// Turns on features.adaptive and repacks packed.light_soa from packed.lights (which pack_scene built from `lights`).
void make_adaptive(PackedScene& packed, const ExpandedLights& lights, const AdaptiveOptions& options);

// Whether any light's rays adapt (a k x k grid with 2 PCL_LATTICE_CELL <= k <= PCL_LATTICE_CELL PCL_LATTICE_MAX).
bool has_adaptive_lights(const ExpandedLights& lights);

// The VALID field of a lane of cell (c, r) of a lattice range whose stratum in the cell is (u, v).
inline float lattice_cell_tag(std::uint32_t c, std::uint32_t r, std::uint32_t u, std::uint32_t v) {
  return 1.0f + static_cast<float>(64u * r + c + 4096u * (u + PCL_LATTICE_CELL * v));
}

}  // namespace phongcl
