// The --stats JSON of a render (fields listed in the README, "Commands"), written atomically (temporary name, then rename).
#pragma once
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "image/image_compare.h"
#include "render/render_stats.h"

namespace phongcl {

struct StatsReport {
  std::string command;
  int width = 0, height = 0;
  std::vector<std::uint32_t> samples_used;
  RenderStats stats;
  std::optional<ImageError> reference_error;  // --reference
  std::optional<ImageError> oracle_error;     // --oracle: against the double-precision CPU reference
  std::optional<double> oracle_fraction_within, oracle_seconds;
};

std::string stats_json(const StatsReport& report);
void write_text_file_atomic(const std::filesystem::path& file, const std::string& text);

}  // namespace phongcl
