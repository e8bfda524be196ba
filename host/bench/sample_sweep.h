// `phongcl sweep`: speed against error. The scene is rendered with each light-sample count (and pattern) of a list;
// each image is compared with a reference (an image file, or the same scene rendered with many more samples), so
// the table shows what each sample count costs and what it buys.
#pragma once
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "app/exact_image.h"
#include "cl/cl_renderer.h"
#include "image/image_compare.h"
#include "scene/scene.h"

namespace phongcl {

struct SweepPoint {
  std::string sampling;                 // the pattern, "error-target" (--error-targets) or "adaptive" (--adaptive)
  std::uint32_t samples_requested = 0;  // an error-target row: the count chosen for the first sampled light
  double error_target = 0.0;            // an error-target row: E, its predicted RMSE and its pilot's seconds
  double predicted_rmse = 0.0, pilot_seconds = 0.0;
  std::uint64_t point_lights = 0, shadow_rays = 0;
  double median_seconds = 0;
  ImageError error;
  // An adaptive row (sampling "adaptive", the scene's own samples): its tolerance, and in samples_requested the mean
  // samples per pixel per light it visited (rounded). -1 for the fixed-count rows.
  double tolerance = -1;
};

struct SweepOptions {
  std::vector<std::uint32_t> samples;
  std::vector<Sampling> patterns;
  std::vector<double> error_targets;       // rows rendered with render --error-target E (app/error_target.h)
  std::uint32_t reference_samples = 0;     // used when no reference image is given
  std::optional<std::filesystem::path> reference_image;
  bool exact_reference = false;            // the exact image (app/exact_image.h) instead of a rendered reference
  ExactOptions exact;
  int repeat = 3;
  SceneOverrides size;                     // width/height overrides
  bool progress = false;                   // a progress line while the reference renders (a terminal only)
  std::vector<double> adaptive;            // tolerances of adaptive rows (render --adaptive), after the others
};

// What the errors are measured against, and that reference's own estimated RMS error (< 0: not known).
struct SweepReference {
  std::string description;
  double rms_error = -1.0;
};

std::vector<SweepPoint> run_sweep(ClRenderer& renderer, const std::filesystem::path& scene_file,
                                  const SweepOptions& options, SweepReference* reference = nullptr);
// The exact reference of a sweep: the scene at the sweep's size, its exact image and the description.
Image sweep_exact_reference(ClRenderer& renderer, const std::filesystem::path& scene_file, const SweepOptions& options,
                            SweepReference* reference);
// The parts of run_sweep, for a sweep dealt over MPI ranks (bench/distributed_sweep.h): the overrides of the rendered
// reference (when no reference image is given), the (pattern, count) of each row in table order, and one row.
SceneOverrides sweep_reference_overrides(const SweepOptions& options);
std::vector<std::pair<Sampling, std::uint32_t>> sweep_rows(const SweepOptions& options);
SweepPoint sweep_point(ClRenderer& renderer, const std::filesystem::path& scene_file, const SweepOptions& options,
                       Sampling pattern, std::uint32_t samples, const Image& reference);
// A row of the error targets: the counts planned for E (scene's patterns), then rendered and timed like the others.
SweepPoint sweep_target_point(ClRenderer& renderer, const std::filesystem::path& scene_file,
                              const SweepOptions& options, double target, const Image& reference);
// One adaptive row: the scene with its own samples and patterns, rendered with --adaptive `tolerance`.
SweepPoint sweep_adaptive_point(ClRenderer& renderer, const std::filesystem::path& scene_file,
                                const SweepOptions& options, double tolerance, const Image& reference);
std::string sweep_table(const std::vector<SweepPoint>& points);
std::string sweep_csv(const std::vector<SweepPoint>& points);
std::string sweep_json(const std::vector<SweepPoint>& points, const std::string& scene,
                       const SweepReference& reference = {});

}  // namespace phongcl
