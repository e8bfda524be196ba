// `phongcl bench`: kernel variants of one prepared scene timed in one run (interleaved repetitions, medians, ratios
// to the first variant), with each variant's image checked against the first, so a faster variant that changes
// the picture shows up in the same table. Writes the table as JSON and CSV.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include "cl/cl_renderer.h"
#include "render/prepared_scene.h"

namespace phongcl {

struct BenchVariant {
  std::string name;
  bool packets = true;
  bool bvh4 = true;  // packets: the 4-wide BVH (packets) or the binary one (packets-bvh2)
  bool shadows = true;  // false: packets-noshadow, the shading alone (no shadow rays; the image differs)
  int local_x = 8, local_y = 8;
  bool embree_render = false;  // the Embree CPU renderer (bench/embree_peer.h), not a kernel variant
};

struct BenchRow {
  BenchVariant variant;
  std::vector<double> render_seconds;  // one per repetition
  double median_seconds = 0, mrays_per_second = 0, ratio_to_first = 1, build_seconds = 0;
  std::uint64_t primary_rays = 0, shadow_rays = 0;
  double max_abs_vs_first = 0;  // largest channel difference from the first variant's image
};

// Parses "packets,scalar,packets@16x16" style lists: NAME[@WxH], NAME one of packets, packets-bvh2,
// packets-noshadow, scalar.
std::vector<BenchVariant> parse_variants(const std::string& list);

// The peers of --peer: embree-render (a row of the render table) and embree (shadow rays alone, a second table).
struct BenchPeers {
  bool embree_render = false, embree_rays = false;
  int threads = 0;  // 0: every hardware thread (PoCL's CPU device uses them all)
};
BenchPeers parse_peers(const std::string& list, int threads);

// The shadow rays of the image (bench/embree_peer.h): "kernel in render" (the first variant's render seconds less
// the same render's without shadow rays), "kernel probe" (the same packets Embree gets, traced by the shipping
// packet kernel from host buffers), and Embree's rtcOccluded16 and rtcOccluded1M on those packets.
struct RayRow {
  std::string name;
  std::vector<double> seconds;
  double median_seconds = 0, mrays_per_second = 0, ratio_to_kernel = 1;
  std::uint64_t rays = 0, disagree = 0;
};

// The BVH the bench ran on (`--builder`): who built it, how long it took, its SAH costs (binary, and the 4-wide
// tree collapsed from it).
struct BvhReport {
  std::string builder = "sah";
  double build_seconds = 0, sah_cost = 0, sah_cost4 = 0;
  std::size_t nodes = 0, leaves = 0;
};
BvhReport describe_bvh(const std::string& builder, double build_seconds, const Bvh& bvh);

struct BenchReport {
  BvhReport bvh;
  std::vector<BenchRow> rows;
  std::vector<RayRow> ray_rows;  // empty without --peer embree
  std::uint64_t ray_packets = 0, rays_blocked = 0;
  int peer_threads = 0;
};

BenchReport run_kernel_bench(ClRenderer& renderer, const PreparedScene& scene,
                             const std::vector<BenchVariant>& variants, int repeat, const BenchPeers& peers = {});

std::string bench_table(const BenchReport& report);
std::string bench_json(const BenchReport& report, const std::string& scene, const std::string& device);
std::string bench_csv(const BenchReport& report);

}  // namespace phongcl
