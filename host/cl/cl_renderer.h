// The OpenCL side of phongcl: device choice, program build (specialised by -D, cached per option set), buffers and
// the wavefront launches (primary_hits, gouraud_vertices, shade; per sub-sample with supersampling). No OpenCL type
// leaves this module.
#pragma once
#include <array>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "image/image.h"
#include "render/packed_scene.h"
#include "render/render_stats.h"

namespace phongcl {

struct DeviceSelection {
  std::string platform;  // index or name substring; empty: the first platform with a device
  std::string device;    // index or name substring; empty: the first device
};

struct LaunchOptions {
  int local_x = 8, local_y = 8;  // explicit local size: a NULL one gives PoCL a few huge work-groups and no load balance
  int band_rows = 64;            // rows per shade launch (progress and interrupt granularity)
  bool progress = false;         // progress line on stderr when it is a terminal (renders longer than a second)
  bool progress_always = false;  // ... from the first band on, also when stderr is not a terminal (a line per band)
  std::string progress_label = "rendering";
  // The window of the image to render, in pixels of the full camera image (x0, y0, width, height); width 0: all of
  // it. The output is the window's size, its pixels the same bits as the same pixels of the full render.
  int window_x = 0, window_y = 0, window_width = 0, window_height = 0;
  // The expected work of each row of the full image (a pilot's kernel time, app/pilot.h), which weights the
  // progress line; empty: the rows still to come are estimated from the rays per row measured so far.
  std::vector<double> row_work;
};

// Bytes of the device buffers a render of `scene` allocates (the scene's buffers and one band's).
struct DeviceMemory {
  std::size_t scene_bytes = 0, band_bytes = 0;
};
DeviceMemory device_memory(const PackedScene& scene, const LaunchOptions& options);

// "phongcl devices": every platform and device, one line each.
std::string list_devices();

struct TraceResult {
  std::vector<float> t;              // -1 for a miss
  std::vector<std::uint32_t> triangle;  // BVH-order index; ~0u for a miss
  std::vector<std::uint8_t> any;
};

// Blocked lanes of host-given shadow packets, one mask (bit i: lane i) per packet, and the kernel's seconds.
struct PacketTrace {
  std::vector<std::uint32_t> blocked;
  double seconds = 0;
};

// What one band of render_band added to the render's counts.
struct BandCounts {
  std::uint64_t shadow_rays = 0, nonfinite_pixels = 0;
  std::uint64_t samples_visited = 0, lit_pixels = 0;  // adaptive sampling only (RenderStats::adaptive)
};

class ClRenderer {
 public:
  explicit ClRenderer(const DeviceSelection& selection = {},
                      std::optional<std::filesystem::path> kernel_dir = std::nullopt);
  ~ClRenderer();
  ClRenderer(const ClRenderer&) = delete;
  ClRenderer& operator=(const ClRenderer&) = delete;

  std::string device_name() const;
  std::string platform_name() const;
  std::string platform_version() const;
  std::size_t max_work_group_size() const;  // CL_DEVICE_MAX_WORK_GROUP_SIZE (the limit of --local-size)

  // Builds (or fetches from the cache) the program for these features; returns the seconds it took.
  double prepare(const KernelFeatures& features);
  // Renders the image (or its window). PoCL compiles each kernel again for every new local size at its first
  // launch, so the stages are first launched once on a range with nothing to do; that time is added to
  // stats.seconds.build_kernels and seconds.render is the kernels' own time.
  Image render(const PackedScene& scene, const LaunchOptions& options, RenderStats& stats);

  // The same render dealt out band by band by its caller (mpi/distributed_render.h), with render()'s launches and
  // bits: begin_bands uploads the scene, launches each stage once on an empty range (PoCL's compile for the local
  // size; its seconds to *warm_up_seconds) and runs the gouraud vertex stage (its seconds to *gouraud_seconds),
  // returning that stage's shadow rays; render_band writes the linear RGB of rows [row0, row0 + rows),
  // rows <= options.band_rows, to rgb (3 floats a pixel, row-major, the window's columns where options give one)
  // and appends its launches' seconds to stats; end_bands frees the scene's buffers.
  std::uint64_t begin_bands(const PackedScene& scene, const LaunchOptions& options, double* warm_up_seconds = nullptr,
                            double* gouraud_seconds = nullptr);
  BandCounts render_band(std::size_t row0, std::size_t rows, float* rgb, RenderStats& stats);
  void end_bands();

  // The primary-hit stage alone, for every pixel (the CPU peers of `bench` shade from the kernel's own hits); with
  // supersampling, the hits of the first sub-sample only.
  std::vector<PclHit> primary_hits(const PackedScene& scene, const LaunchOptions& options);
  // Shadow packets traced with the shipping packet any-hit kernel (or its loop over every triangle): origins[p] is
  // xyz and, in w, the bits of the live-lane mask; lanes[16 p + i] is (d, tmax) of lane i (bench/cpu_lighting.h).
  PacketTrace occluded_packets(const PackedScene& scene, const std::vector<glm::vec4>& origins,
                               const std::vector<glm::vec4>& lanes, bool brute_force = false);

  // Device test hooks.
  std::vector<unsigned> layout_probe();
  TraceResult trace_rays(const std::vector<PclBvhNode>& nodes, const std::vector<glm::vec4>& tri_verts,
                         const std::vector<glm::vec4>& origins_tmax, const std::vector<glm::vec4>& dirs);
  // The same by a loop over every triangle (no BVH).
  TraceResult trace_rays_brute(const std::vector<glm::vec4>& tri_verts, const std::vector<glm::vec4>& origins_tmax,
                               const std::vector<glm::vec4>& dirs);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace phongcl
