// The pilot render and what it predicts (app/pilot.h).
#include "app/pilot.h"

#include <algorithm>
#include <cmath>
#include <vector>

namespace phongcl {

PilotEstimate run_pilot(ClRenderer& renderer, const PreparedScene& p, const LaunchOptions& launch, std::size_t pixels) {
  const Camera& full = p.scene.camera;
  const double f = std::min(1.0, std::sqrt(static_cast<double>(pixels) / (double(full.width) * double(full.height))));
  Camera small = full;
  small.width = std::max(1, static_cast<int>(std::lround(full.width * f)));
  small.height = std::max(1, static_cast<int>(std::lround(full.height * f)));
  PackedScene pilot = p.packed;
  pilot.camera = pack_camera(small, pilot.origin);
  pilot.camera.samples = p.packed.camera.samples;

  LaunchOptions opt;
  opt.local_x = launch.local_x;
  opt.local_y = launch.local_y;
  opt.band_rows = launch.local_y;  // one launch per group of rows, each timed by its profiling events
  RenderStats st;
  renderer.render(pilot, opt, st);
  // The kernels' seconds of each pilot row: its band's primary and shade stages (every sub-sample), shared by rows.
  const std::size_t bands = (static_cast<std::size_t>(small.height) + opt.band_rows - 1) / opt.band_rows;
  const std::size_t per_band = bands ? st.stage_seconds_shade.size() / bands : 0;
  std::vector<double> row_seconds(small.height, 0.0);
  for (std::size_t b = 0; b < bands && per_band > 0; ++b) {
    double t = 0;
    for (std::size_t i = b * per_band; i < (b + 1) * per_band; ++i)
      t += st.stage_seconds_primary[i] + st.stage_seconds_shade[i];
    const std::size_t y0 = b * opt.band_rows, y1 = std::min<std::size_t>(small.height, y0 + opt.band_rows);
    for (std::size_t y = y0; y < y1; ++y) row_seconds[y] = t / double(y1 - y0);
  }

  PilotEstimate e;
  e.width = small.width;
  e.height = small.height;
  const double subsamples = st.primary_rays / (double(small.width) * double(small.height));
  // Each full row y takes the pilot row that covers it, scaled from the pilot's width to the full width.
  const double x_scale = double(full.width) / double(small.width);
  e.row_work.resize(full.height);
  for (int y = 0; y < full.height; ++y) {
    const int py = std::min(small.height - 1, static_cast<int>(double(y) * small.height / full.height));
    const double shadow = static_cast<double>(st.row_shadow_rays[py]) * x_scale;
    // Weighted by the pilot's measured time, not its rays: a shadowed pixel's rays cost several times a lit one's
    // (docs/KERNELS.md), so rays alone ran ahead on lit rows (default.json at 1024^2: 57 % of the rays at 79 % of the
    // time). Rays serve where the pilot timed nothing (a zero profile).
    e.row_work[y] = row_seconds[py] > 0 ? row_seconds[py] : double(full.width) * subsamples + shadow;
    e.shadow_rays += shadow;
  }
  e.primary_rays = double(full.width) * double(full.height) * subsamples;
  e.pilot_seconds = st.seconds.render;
  e.warm_up_seconds = st.seconds.build_kernels;
  const double pilot_rays = static_cast<double>(st.primary_rays + st.shadow_rays);
  e.rays_per_second = st.seconds.render > 0 ? pilot_rays / st.seconds.render : 0;
  return e;
}

}  // namespace phongcl
