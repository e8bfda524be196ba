// The pilot render and what it predicts (app/pilot.h).
#include "app/pilot.h"

#include <algorithm>
#include <cmath>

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
  RenderStats st;
  renderer.render(pilot, opt, st);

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
    e.row_work[y] = double(full.width) * subsamples + shadow;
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
