// `phongcl sweep`: speed against error over light-sample counts and patterns (bench/sample_sweep.h). A scene with
// no area or volume light is refused: the overrides would change nothing and every row would be the same render.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>

#include "app/command_options.h"
#include "app/commands.h"
#include "app/output_files.h"
#include "bench/distributed_sweep.h"
#include "bench/sample_sweep.h"
#include "bench/sweep_plot.h"
#include "cl/cl_renderer.h"
#include "core/error.h"
#include "mpi/mpi_session.h"
#include "mpi/rank_options.h"
#include "scene/scene_reader.h"

namespace phongcl {
namespace {

struct SweepArgs {
  std::string scene, samples = "4,16,64,256", sampling = "stratified", error_targets, reference, json, csv, plot,
      platform, device, adaptive;
  SceneOptions scene_options;
  int repeat = 3;
  long long reference_samples = 4096, exact_samples = 16384;
  bool quiet = false, adaptive_given = false;
};

int run_sweep_command(const SweepArgs& a) {
  SweepOptions o;
  for (const std::string& s : split_list(a.samples, "--samples"))
    o.samples.push_back(parse_count(s, "--samples", 1, 16777216));
  for (const std::string& s : split_list(a.sampling, "--sampling")) o.patterns.push_back(parse_sampling(s));
  if (!a.error_targets.empty())
    for (const std::string& s : split_list(a.error_targets, "--error-targets")) {
      char* end = nullptr;
      const double e = std::strtod(s.c_str(), &end);
      if (end == s.c_str() || *end != '\0' || !(e > 0.0 && e < 1.0))
        throw UsageError("--error-targets " + a.error_targets + ": " + s + " is not an RMSE between 0 and 1");
      o.error_targets.push_back(e);
    }
  if (a.adaptive_given)
    for (const std::string& s : split_list(a.adaptive, "--adaptive")) o.adaptive.push_back(parse_tolerance(s));
  check_range("--reference-samples", a.reference_samples, 1, 16777216);
  check_range("--repeat", a.repeat, 1, 1000000);
  o.reference_samples = static_cast<std::uint32_t>(a.reference_samples);
  if (a.reference == "exact") {
    o.exact_reference = true;
    check_range("--exact-samples", a.exact_samples, 1, 16777216);
    o.exact.visibility_samples = static_cast<std::uint32_t>(a.exact_samples);
  } else if (!a.reference.empty()) {
    o.reference_image = a.reference;
  }
  o.repeat = a.repeat;
  o.size = scene_overrides(a.scene_options);
  o.progress = !a.quiet;
  OutputFiles outputs;
  outputs.add_text("--json", a.json);
  outputs.add_text("--csv", a.csv);
  // Only area and volume lights have samples to sweep: without one, every row would be the same image.
  const Scene scene = read_scene(a.scene);
  bool sampled = false;
  for (const Light& l : scene.lights) sampled = sampled || l.type == LightType::area || l.type == LightType::volume;
  if (!sampled)
    throw UsageError("sweep " + a.scene +
                     ": the scene has no area or volume light, so --samples and --sampling "
                     "change nothing (every row would be the same render)");
  if (!a.plot.empty()) {
    // Checked before the sweep renders anything.
    check_plot_tool();
    const std::filesystem::path plot(a.plot);
    if (plot.extension() != ".png") throw UsageError("--plot " + a.plot + ": expected a .png file");
    check_output_path("--plot", plot);  // as every other output: a missing or unwritable folder is bad input (3)
  }
  ClRenderer renderer(DeviceSelection{a.platform, a.device});
  SweepReference ref;
  const auto pts = run_sweep_over_ranks(renderer, a.scene, o, &ref);
  if (!writes_output()) return exit_ok;  // an MPI rank other than 0: rank 0 prints the table
  std::printf("%s: error against %s\n", a.scene.c_str(), ref.description.c_str());
  std::fputs(sweep_table(pts).c_str(), stdout);
  // Each pattern's convergence: the least-squares slope of log RMSE against log samples.
  std::vector<std::string> patterns;
  for (const SweepPoint& p : pts)
    if (p.error_target == 0 && p.tolerance < 0 &&
        std::find(patterns.begin(), patterns.end(), p.sampling) == patterns.end())
      patterns.push_back(p.sampling);
  for (const std::string& p : patterns) {
    const double slope = fitted_slope(pts, p);
    if (std::isfinite(slope)) std::printf("fitted slope of log rmse against log samples, %s: %.3f\n", p.c_str(), slope);
  }
  if (!a.json.empty()) outputs.stage_text(a.json, sweep_json(pts, a.scene, ref));
  if (!a.csv.empty()) outputs.stage_text(a.csv, sweep_csv(pts));
  if (!a.plot.empty()) write_sweep_plot(pts, a.plot, a.scene);
  outputs.commit();
  return exit_ok;
}

}  // namespace

CLI::App* add_sweep_command(CLI::App& app, CommandAction& action) {
  auto a = std::make_shared<SweepArgs>();
  CLI::App* sub = app.add_subcommand("sweep", "speed against error over light-sample counts and patterns");
  sub->add_option("scene", a->scene, "scene file")->required();
  sub->add_option("--samples", a->samples, "comma list of sample counts (default 4,16,64,256)");
  sub->add_option("--sampling", a->sampling, "comma list of patterns (default stratified)");
  sub->add_option("--error-targets", a->error_targets,
                  "comma list of image RMSEs: a row each, rendered with render --error-target E");
  sub->add_option("--reference", a->reference,
                  "reference image, or `exact` for the exact image (docs/SAMPLING.md \"Exact references\"; default: "
                  "a render with --reference-samples)");
  sub->add_option("--exact-samples", a->exact_samples,
                  "with --reference exact and shadows: stratified samples per light of the visibility part (16384)");
  sub->add_option("--reference-samples", a->reference_samples, "samples per light of the reference (4096)");
  sub->add_option("--repeat", a->repeat, "repetitions per point (default 3)");
  sub->add_option("--adaptive", a->adaptive,
                  "comma list of tolerances: rows of render --adaptive TOL with the scene's own samples");
  add_size_options(*sub, a->scene_options);
  sub->add_option("--json", a->json, "write the table as JSON");
  sub->add_option("--csv", a->csv, "write the table as CSV");
  sub->add_option("--plot", a->plot, "draw error against samples and against seconds (log-log, gnuplot) as PNG");
  sub->add_option("--platform", a->platform, "OpenCL platform: index or name substring");
  sub->add_option("--device", a->device, "OpenCL device: index or name substring");
  sub->add_flag("-q,--quiet", a->quiet, "no progress line");
  add_rank_options(*sub);
  sub->callback([sub, a, &action]() {
    note_given(*sub, a->scene_options);
    a->scene_options.samples_given = false;  // sweep's --samples is its list, not the override
    a->adaptive_given = sub->count("--adaptive") > 0;
    action = [a](const Invocation&) { return run_sweep_command(*a); };
  });
  return sub;
}

}  // namespace phongcl
