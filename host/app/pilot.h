// A pilot render: the scene at a small fraction of its size (same framing), in launches of a few rows each. The
// kernel time of each launch predicts the work of the rows of the full render it covers (the progress line's
// weights); its rays per row and rays per second predict the shadow rays and the render time (`phongcl info`).
// These are estimates, not bounds: a small pilot misses thin features and runs a small launch less efficiently.
#pragma once
#include <cstdint>
#include <vector>

#include "cl/cl_renderer.h"
#include "render/prepared_scene.h"

namespace phongcl {

struct PilotEstimate {
  int width = 0, height = 0;                 // the pilot's image size
  std::vector<double> row_work;              // expected primary + shadow rays of each row of the full image
  double primary_rays = 0, shadow_rays = 0;  // expected for the full image
  double pilot_seconds = 0;                  // the pilot's render seconds (kernels only)
  double warm_up_seconds = 0;                // its first launches (PoCL's compile for the local size, if not cached)
  double rays_per_second = 0;                // measured by the pilot
  double render_seconds() const { return rays_per_second > 0 ? (primary_rays + shadow_rays) / rays_per_second : 0; }
};

// Renders `prepared` at about `pixels` pixels (never larger than the image), with the launch options' local size.
PilotEstimate run_pilot(ClRenderer& renderer, const PreparedScene& prepared, const LaunchOptions& launch,
                        std::size_t pixels = 64 * 64);

}  // namespace phongcl
