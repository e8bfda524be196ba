// The normal-weighting comparison runner (docs/NORMALS.md): for one mesh (an analytic surface with true
// normals, or a mesh file compared against the mean of the schemes), every requested scheme's error statistics and
// time, OpenMesh's default as the "openmesh" row, the CSV and the printed table, and the convergence ladder.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/tri_mesh.h"
#include "normals/fast_normals.h"
#include "normals/metrics.h"
#include "normals/surfaces.h"

namespace phongcl {

// "uniform", "area", "angle", "max" (phongcl's, robust variant) and "openmesh" (update_vertex_normals()).
std::vector<std::string> parse_scheme_list(const std::string& comma_separated);  // UsageError on unknown names
// The weighting of one of phongcl's schemes (any name parse_scheme_list accepts except "openmesh").
NormalWeighting scheme_weighting(const std::string& scheme);

struct ComparisonInput {
  std::string surface, tessellation;   // the CSV's first two columns
  TriMesh mesh;
  std::vector<glm::dvec3> truth;       // one per vertex; empty: compare against the mean of the schemes
  double cell = 0.0;                   // parameter cell size (surfaces)
};

// Renumbers the vertices and reorders the faces by seeded random permutations (Fisher-Yates on SplitMix64; each face
// keeps its corner order, so its orientation; true normals, colours and file normals follow their vertices) and
// appends " shuffled" to the tessellation: the same mesh in the memory order of one with no locality. The speed of
// every row depends on that order, OpenMesh's circulators far more than the face loops (docs/NORMALS.md "Speed").
void shuffle_order(ComparisonInput& input, std::uint64_t seed);

struct ComparisonOptions {
  std::vector<std::string> schemes{"uniform", "area", "angle", "max", "openmesh"};
  double crease_angle = 180.0;
  int threads = 1;
  int repeat = 3;            // timed runs per scheme; the median is reported
  int verify_threads = 0;    // > 0: also compute with this many threads and compare bits
};

struct SchemeRow {
  std::string scheme;
  ErrorStats stats;
  double median_seconds = 0.0, ms_per_mvert = 0.0;
  FallbackCounts fallbacks;          // phongcl schemes
  std::size_t faces_rejected = 0;    // openmesh
  bool repeats_identical = true;     // every timed run gave the same bits
  int verified_threads = 0;          // 0: not checked
  bool threads_identical = true;     // the verify_threads result had the same bits
  std::vector<glm::dvec3> normals;   // per slot (vertex at crease 180, else fan)
};

struct ComparisonResult {
  std::string surface, tessellation;
  std::size_t vertices = 0, triangles = 0, isolated = 0, slots = 0;
  bool against_mean = false;          // no ground truth: errors against the normalised mean of the schemes
  std::size_t crease_edges = 0, vertices_split = 0;
  double crease_angle = 180.0;
  int threads = 1;
  std::vector<SchemeRow> rows;
};

ComparisonResult run_comparison(const ComparisonInput& input, const ComparisonOptions& options);

// The CSV: header "surface,tessellation,vertices,scheme,mean_deg,rms_deg,p95_deg,max_deg,nan_count,
// ms_per_mvert" and one line per row. nan_count counts NaN and zero-length normals (neither is a usable normal).
std::string csv_header();
std::string csv_rows(const ComparisonResult& result);
std::string format_table(const ComparisonResult& result);

struct ConvergenceFit {
  std::string scheme;
  std::vector<double> cell, mean_deg, max_deg;
  double order = 0.0;    // least-squares slope of log(mean error) over log(cell size)
  bool exact = false;    // every level's max error below 1e-6 degrees: rounding only, the slope means nothing
};

// Resolutions base, 2 base, ... (levels of them, so levels - 1 halvings of the cell size).
struct ConvergenceResult {
  std::vector<ComparisonResult> levels;
  std::vector<ConvergenceFit> fits;
};
ConvergenceResult run_convergence(SurfaceSpec spec, int levels, const ComparisonOptions& options);
std::string format_convergence(const ConvergenceResult& result);

}  // namespace phongcl
