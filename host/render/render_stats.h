// What a render measured: counts and phase times, reported by --stats (issue 2).
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace phongcl {

struct PhaseSeconds {
  double load = 0, normals = 0, lights = 0, bvh = 0, build_kernels = 0, render = 0, total = 0;
};

struct RenderStats {
  std::string device, platform, platform_version;
  std::vector<std::string> defines;  // the kernel specialisation, "PHONGCL_X=v"
  std::uint64_t triangles = 0, point_lights = 0;
  std::uint64_t primary_rays = 0, shadow_rays = 0;
  std::uint64_t nonfinite_pixels = 0;
  PhaseSeconds seconds;
  std::vector<double> stage_seconds_primary, stage_seconds_shade;  // OpenCL profiling, per launch
  std::vector<std::uint64_t> row_shadow_rays;  // shadow rays of each rendered row (the pilot's work estimate)
};

}  // namespace phongcl
