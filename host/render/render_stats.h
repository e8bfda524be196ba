// What a render measured: counts and phase times, reported by --stats (README "Commands").
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace phongcl {

struct PhaseSeconds {
  double load = 0, normals = 0, lights = 0, bvh = 0, build_kernels = 0, render = 0, write = 0, total = 0;
};

// One MPI rank's part of a distributed render (mpi/distributed_render.h).
struct RankStats {
  double busy_seconds = 0;  // from each band's enqueue to its finish, summed over the rank's bands
  std::uint64_t bands = 0, primary_rays = 0, shadow_rays = 0;  // shadow rays of its bands
};

// What adaptive light sampling did (docs/SAMPLING.md "Adaptive sampling"), counted over the pixels of the shade
// stage that ran the light loop (lit_pixels; the gouraud vertex stage is not counted).
struct AdaptiveStats {
  bool on = false;
  double tolerance = 0;
  std::uint64_t lights = 0;                  // the scene's lights (each single-sample light one)
  std::uint64_t adapted_lights = 0;          // those whose rays adapt (sampled on a grid)
  std::uint64_t full_samples_per_pixel = 0;  // the samples of every light: what a pixel visits without stopping
  std::uint64_t samples_visited = 0, lit_pixels = 0;
};

struct RenderStats {
  std::string device, platform, platform_version;
  std::vector<std::string> defines;  // the kernel specialisation, "PHONGCL_X=v"
  std::uint64_t triangles = 0, point_lights = 0;
  std::uint64_t primary_rays = 0, shadow_rays = 0;
  std::uint64_t nonfinite_pixels = 0;
  PhaseSeconds seconds;
  std::vector<double> stage_seconds_primary, stage_seconds_shade;  // OpenCL profiling, per launch
  // Under MPI: one entry per rank (index = rank), the max over the mean of their busy seconds, and rank 0's seconds
  // receiving bands and placing them into the image. Empty and 0 in one process.
  std::vector<RankStats> ranks;
  double imbalance = 0, gather_seconds = 0;
  std::vector<std::uint64_t> row_shadow_rays;  // shadow rays of each rendered row (the pilot's work estimate)
  AdaptiveStats adaptive;
};

}  // namespace phongcl
