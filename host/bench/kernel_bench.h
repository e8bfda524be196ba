// `phongcl bench`: kernel variants of one prepared scene timed in one run (interleaved repetitions, medians, ratios
// to the first variant), with each variant's image checked against the first, so a faster variant that changes
// the picture shows up in the same table. Writes the table as JSON and CSV.
#pragma once
#include <string>
#include <vector>

#include "cl/cl_renderer.h"
#include "render/prepared_scene.h"

namespace phongcl {

struct BenchVariant {
  std::string name;
  bool packets = true;
  int local_x = 8, local_y = 8;
};

struct BenchRow {
  BenchVariant variant;
  std::vector<double> render_seconds;  // one per repetition
  double median_seconds = 0, mrays_per_second = 0, ratio_to_first = 1, build_seconds = 0;
  std::uint64_t primary_rays = 0, shadow_rays = 0;
  double max_abs_vs_first = 0;  // largest channel difference from the first variant's image
};

// Parses "packets,scalar,packets@16x16" style lists: NAME[@WxH], NAME one of packets, scalar.
std::vector<BenchVariant> parse_variants(const std::string& list);

std::vector<BenchRow> run_kernel_bench(ClRenderer& renderer, const PreparedScene& scene,
                                       const std::vector<BenchVariant>& variants, int repeat);

std::string bench_table(const std::vector<BenchRow>& rows);
std::string bench_json(const std::vector<BenchRow>& rows, const std::string& scene, const std::string& device);
std::string bench_csv(const std::vector<BenchRow>& rows);

}  // namespace phongcl
