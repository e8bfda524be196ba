// The --stats JSON of a render (fields listed in the README, "Commands"), written atomically (temporary name, then rename).
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "image/image_compare.h"
#include "render/error_target_plan.h"
#include "render/render_stats.h"

namespace phongcl {

// render --exact (app/exact_image.h): how the exact image was made and its estimated error.
struct ExactStats {
  double tolerance = 0.0;  // relative, of the integrals
  long evaluations = 0, unconverged = 0;
  double quadrature_rms_error = 0.0, quadrature_max_error = 0.0;
  bool shadows = false;
  std::uint32_t visibility_samples = 0;
  double visibility_rms_error = 0.0, visibility_max_error = 0.0;
  double seconds_integrals = 0.0, seconds_visibility = 0.0;
};

struct StatsReport {
  std::string command;
  int width = 0, height = 0;
  std::vector<std::uint32_t> samples_used;
  RenderStats stats;
  std::optional<ImageError> reference_error;  // --reference
  std::optional<ImageError> oracle_error;     // --oracle: against the double-precision CPU reference
  std::optional<double> oracle_fraction_within, oracle_seconds;
  std::optional<ExactStats> exact;            // --exact
  std::optional<ErrorTargetPlan> error_target;  // --error-target
};

std::string stats_json(const StatsReport& report);
void write_text_file_atomic(const std::filesystem::path& file, const std::string& text);

}  // namespace phongcl
