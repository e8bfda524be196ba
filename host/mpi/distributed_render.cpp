// Bands of a render dealt over the MPI ranks (mpi/distributed_render.h).
#include "mpi/distributed_render.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>

#include "core/error.h"
#include "mpi/mpi_session.h"
#include "mpi/task_dealer.h"
#include "mpi/wire.h"

namespace phongcl {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// What a band's result carries before its pixels.
struct BandHeader {
  double busy_seconds;
  std::uint64_t primary_rays, shadow_rays, nonfinite_pixels;
};

// About this many bands per rank: the imbalance is at most about the last band over a rank's share, and a band of
// a 2048-pixel-wide image costs well above the dealing's latency (docs/CLUSTER.md has the measurements).
constexpr std::size_t bands_per_rank = 16;

std::size_t dealt_band_rows(std::size_t height, int ranks, const LaunchOptions& o) {
  const std::size_t ly = static_cast<std::size_t>(o.local_y);
  const std::size_t want = (height + bands_per_rank * ranks - 1) / (bands_per_rank * ranks);
  const std::size_t rows = (want + ly - 1) / ly * ly;
  const std::size_t most = std::max(ly, static_cast<std::size_t>(o.band_rows) / ly * ly);
  return std::clamp(rows, ly, most);
}

}  // namespace

Image render_over_ranks(ClRenderer& r, const PackedScene& s, const LaunchOptions& options, RenderStats& stats) {
  if (!mpi_distributed()) return r.render(s, options, stats);
  if (options.window_width > 0)
    throw UsageError("--crop: not supported over MPI ranks (render the window in one process)");
  if (s.features.adaptive)
    throw UsageError("--adaptive: not supported over MPI ranks (render in one process)");
  settle_setup();
  const auto t_render = Clock::now();
  const std::size_t W = s.camera.width, H = s.camera.height;
  LaunchOptions o = options;
  o.band_rows = static_cast<int>(dealt_band_rows(H, mpi_size(), options));
  const std::size_t rows_per_band = static_cast<std::size_t>(o.band_rows);
  const std::uint32_t k = std::max<std::uint32_t>(1, s.camera.samples);
  const std::uint64_t subsamples = s.features.supersampling ? k * k : 1;

  Image out;
  if (writes_output()) out = Image(static_cast<int>(W), static_cast<int>(H));
  std::uint64_t gouraud_rays = 0, nonfinite = 0, shadow_rays = 0;
  std::vector<RankStats> ranks(mpi_size());
  RenderStats local;  // the stage seconds of this rank's launches
  double gather = 0;
  std::size_t rows_done = 0;
  const bool tty = options.progress && writes_output() && isatty(STDERR_FILENO);
  bool progress_shown = false;

  DealtTasks tasks;
  tasks.count = (H + rows_per_band - 1) / rows_per_band;
  // Every rank lights the gouraud vertices itself (the same floats everywhere); their rays count once, rank 0's.
  tasks.begin = [&] { gouraud_rays = r.begin_bands(s, o); };
  tasks.run = [&](std::size_t band, std::vector<char>& result) {
    const std::size_t row0 = band * rows_per_band, rows = std::min(rows_per_band, H - row0);
    const std::size_t at = result.size() + sizeof(BandHeader);
    result.resize(at + W * rows * 3 * sizeof(float));
    const auto t0 = Clock::now();
    std::vector<float> rgb(W * rows * 3);
    const BandCounts c = r.render_band(row0, rows, rgb.data(), local);
    const BandHeader h{seconds_since(t0), W * rows * subsamples, c.shadow_rays, c.nonfinite_pixels};
    std::memcpy(result.data() + at - sizeof h, &h, sizeof h);
    std::memcpy(result.data() + at, rgb.data(), rgb.size() * sizeof(float));
  };
  tasks.on_result = [&](std::size_t band, int rank, const char* data, std::size_t bytes) {
    const auto t0 = Clock::now();
    const std::size_t row0 = band * rows_per_band, rows = std::min(rows_per_band, H - row0);
    WireReader in(data, bytes);
    const auto h = in.get<BandHeader>();
    PHONGCL_CHECK(in.left() == W * rows * 3 * sizeof(float), "render_over_ranks: a band of the wrong size");
    std::memcpy(&out.rgb[row0 * W * 3], in.here(), in.left());
    RankStats& rs = ranks[rank];
    rs.busy_seconds += h.busy_seconds;
    ++rs.bands;
    rs.primary_rays += h.primary_rays;
    rs.shadow_rays += h.shadow_rays;
    shadow_rays += h.shadow_rays;
    nonfinite += h.nonfinite_pixels;
    rows_done += rows;
    gather += seconds_since(t0);
    if (tty && seconds_since(t_render) > 1.0) {
      std::fprintf(stderr, "\rrendering: %3d%% (%d ranks)", static_cast<int>(100.0 * rows_done / H), mpi_size());
      std::fflush(stderr);
      progress_shown = true;
    }
  };
  struct End {
    ClRenderer& r;
    ~End() { r.end_bands(); }
  } end{r};
  deal_tasks(tasks);
  if (progress_shown) std::fprintf(stderr, "\r                           \r");
  if (!writes_output()) return out;

  stats.seconds.render = seconds_since(t_render);
  stats.shadow_rays = gouraud_rays + shadow_rays;
  stats.primary_rays = static_cast<std::uint64_t>(W * H) * subsamples;
  stats.nonfinite_pixels = nonfinite;
  stats.stage_seconds_primary = local.stage_seconds_primary;
  stats.stage_seconds_shade = local.stage_seconds_shade;
  double most = 0, sum = 0;
  for (const RankStats& rs : ranks) {
    most = std::max(most, rs.busy_seconds);
    sum += rs.busy_seconds;
  }
  stats.ranks = ranks;
  stats.imbalance = sum > 0 ? most / (sum / ranks.size()) : 0;
  stats.gather_seconds = gather;
  return out;
}

}  // namespace phongcl
