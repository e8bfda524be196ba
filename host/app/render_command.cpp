// `phongcl render`: a scene to an image, with --stats, --reference and --oracle comparisons, --scale previews and
// --crop windows. Everything that can be checked without rendering is checked first (output paths and formats, the
// reference image, the device and the local size), so a mistake costs no render; outputs are written all or none.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <optional>

#include "app/command_options.h"
#include "app/commands.h"
#include "app/error_target.h"
#include "app/exact_image.h"
#include "app/output_files.h"
#include "app/pilot.h"
#include "cl/cl_renderer.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "image/image_compare.h"
#include "image/image_io.h"
#include "mpi/distributed_render.h"
#include "mpi/mpi_session.h"
#include "mpi/rank_options.h"
#include "reference/reference_renderer.h"
#include "render/adaptive_lights.h"
#include "render/prepared_scene.h"
#include "render/stats_json.h"
#include "scene/scene_reader.h"

namespace phongcl {
namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

struct RenderArgs {
  std::string scene, output, stats, reference, platform, device, kernel_dir, local_size = "8x8", adaptive;
  SceneOptions scene_options;
  bool quiet = false, oracle = false, progress = false, exact = false, adaptive_given = false;
  long long exact_samples = -1;  // -1: ExactOptions' default
  double exact_tolerance = 1e-6;
  double error_target = 0.0;
  bool error_target_given = false;
};

// The pixels of `image` in the window (x, y, w, h).
Image crop_image(const Image& image, const CropWindow& c) {
  Image out(c.width, c.height);
  for (int y = 0; y < c.height; ++y)
    for (int x = 0; x < c.width; ++x)
      for (int k = 0; k < 3; ++k) out.pixel(x, y)[k] = image.pixel(c.x + x, c.y + y)[k];
  return out;
}

bool has_sampled_lights(const Scene& scene) {
  for (const Light& l : scene.lights)
    if (l.type == LightType::area || l.type == LightType::volume) return true;
  return false;
}

int run_render(const RenderArgs& a, const Invocation& inv) {
  const auto t0 = Clock::now();
  const SceneOverrides ov = scene_overrides(a.scene_options);
  std::optional<CropWindow> crop;
  if (!a.scene_options.crop.empty()) crop = parse_crop(a.scene_options.crop);
  if (a.exact) {
    if (crop) throw UsageError("--exact renders the whole image: it cannot be combined with --crop");
    if (mpi_size() > 1) throw UsageError("--exact: not supported over MPI ranks (run it in one process)");
  }
  if (!(a.exact_tolerance >= 1e-12 && a.exact_tolerance <= 0.1))
    throw UsageError("--exact-tolerance " + std::to_string(a.exact_tolerance) + ": expected 1e-12 ... 0.1");
  std::optional<AdaptiveOptions> adaptive;
  if (a.adaptive_given) adaptive = AdaptiveOptions{parse_tolerance(a.adaptive)};
  if (adaptive && a.exact)
    throw UsageError("--adaptive with --exact: the exact image has no samples to stop early (see --reference exact)");

  // Nothing is loaded before every output can be written: its folder exists and is writable, OIIO has a writer
  // for the image's extension.
  OutputFiles outputs;
  outputs.add_image("-o", a.output);
  outputs.add_text("--stats", a.stats);
  // The reference image is read first, so a bad path fails before the render. `exact`: the exact image, made
  // after the scene is loaded (app/exact_image.h).
  std::optional<Image> reference;
  const bool exact_reference = a.reference == "exact";
  if (exact_reference && (crop || mpi_size() > 1))
    throw UsageError("--reference exact: the exact image is made whole, in one process (not with --crop or MPI)");
  if (!a.reference.empty() && !exact_reference) reference = read_image(a.reference);
  if (a.exact_samples != -1) {
    if (!a.exact && !exact_reference)
      throw UsageError("--exact-samples: only with --exact or --reference exact (the samples of its shadows)");
    check_range("--exact-samples", a.exact_samples, 1, 16777216);
  }
  ExactOptions exact_options;
  if (a.exact_samples != -1) exact_options.visibility_samples = static_cast<std::uint32_t>(a.exact_samples);
  exact_options.tolerance.relative = a.exact_tolerance;
  if (a.error_target_given && a.scene_options.samples_given)
    throw UsageError("--error-target chooses the sample counts: it cannot be combined with --samples");
  if (a.error_target_given && !(a.error_target > 0.0 && a.error_target < 1.0))
    throw UsageError("--error-target " + std::to_string(a.error_target) +
                     ": expected an RMSE between 0 and 1 (e.g. 1e-3)");
  // The device too (a wrong --device, or a local size beyond its limit, fails before the scene is loaded).
  std::optional<std::filesystem::path> kdir;
  if (!a.kernel_dir.empty()) kdir = a.kernel_dir;
  ClRenderer renderer(DeviceSelection{a.platform, a.device}, kdir);
  LaunchOptions launch;
  parse_local_size(a.local_size, launch.local_x, launch.local_y, renderer.max_work_group_size());
  launch.progress = !a.quiet;
  launch.progress_always = a.progress;

  const auto t_read = Clock::now();
  Scene scene = read_scene(a.scene);
  apply_overrides(scene, ov);
  apply_scale(scene, a.scene_options.scale);
  const double read_seconds = since(t_read);
  const int width = crop ? crop->width : scene.camera.width, height = crop ? crop->height : scene.camera.height;
  if (crop) check_crop(*crop, scene.camera.width, scene.camera.height);
  if ((a.scene_options.samples_given || !a.scene_options.sampling.empty()) && !has_sampled_lights(scene))
    warn(std::string(a.scene_options.samples_given ? "--samples" : "--sampling") + " does nothing: " + a.scene +
         " has no area or volume light (only those are sampled)");
  if (adaptive && !has_sampled_lights(scene))
    warn("--adaptive does nothing: " + a.scene + " has no area or volume light (only those are sampled)");
  if (reference && (reference->width != width || reference->height != height))
    throw InputError("--reference " + a.reference + ": " + std::to_string(reference->width) + "x" +
                     std::to_string(reference->height) + ", but the render is " + std::to_string(width) + "x" +
                     std::to_string(height));
  if (crop) {
    launch.window_x = crop->x;
    launch.window_y = crop->y;
    launch.window_width = crop->width;
    launch.window_height = crop->height;
  }

  PreparedScene prepared = prepare_scene(std::move(scene));
  prepared.seconds.load += read_seconds;
  for (const std::string& w : prepared.geometry.warnings) warn(w);
  std::optional<ErrorTargetPlan> plan;
  if (a.error_target_given) {
    ErrorTargetOptions eo;
    eo.target = a.error_target;
    plan = plan_error_target(renderer, prepared, eo);
    Scene planned = prepared.scene;
    apply_error_target(planned, *plan);
    prepared = prepare_variant(prepared, std::move(planned));
    if (!a.quiet) {
      std::printf("error target %.3g: predicted RMSE %.3g (pilot %dx%d, %d renders, %.2f s)\n", plan->target,
                  plan->predicted_rmse, plan->pilot_width, plan->pilot_height, plan->pilot_renders,
                  plan->pilot_seconds);
      for (const LightCount& c : plan->lights)
        std::printf("  %s: %s, %u -> %u samples (slope %.2f, predicted %.3g)\n", c.json_path.c_str(),
                    c.sampling.c_str(), c.scene_samples, c.chosen, c.slope, c.predicted_rmse);
    }
  }
  if (adaptive) {
    make_adaptive(prepared.packed, prepared.lights, *adaptive);
    if (has_sampled_lights(scene) && !has_adaptive_lights(prepared.lights))
      warn("--adaptive does nothing: no light of " + a.scene + " is sampled on a k x k grid with k >= " +
           std::to_string(2 * PCL_LATTICE_CELL) + " (grid or stratified rect, disk and triangle lights; "
           "docs/SAMPLING.md \"Adaptive sampling\")");
  }

  StatsReport report;
  report.command = inv.command_line;
  RenderStats& st = report.stats;
  st.seconds = prepared.seconds;
  st.device = renderer.device_name();
  st.platform = renderer.platform_name();
  st.platform_version = renderer.platform_version();
  st.defines = prepared.packed.features.defines();
  st.triangles = prepared.geometry.triangles.size();
  st.point_lights = prepared.lights.samples.size();
  report.samples_used = prepared.lights.samples_used;
  report.width = width;
  report.height = height;
  report.error_target = plan;

  st.seconds.build_kernels = renderer.prepare(prepared.packed.features);
  // A progress line that will be seen is weighted by a pilot's rays per row (about 1/256 of a 1024^2 render).
  const bool progress_seen = a.progress || (!a.quiet && isatty(STDERR_FILENO));
  const double rays_per_pixel = prepared.scene.render.supersampling * prepared.scene.render.supersampling;
  if (!a.exact && progress_seen && double(width) * height * rays_per_pixel >= 512.0 * 512.0) {
    const PilotEstimate pilot = run_pilot(renderer, prepared, launch);
    launch.row_work = pilot.row_work;
    st.seconds.build_kernels += pilot.warm_up_seconds;  // the pilot's first launches compiled for the local size
  }
  Image image;
  if (a.exact) {
    // The exact image instead of the kernels' (app/exact_image.h); its time is the render's.
    const auto te = Clock::now();
    ExactImage exact = render_exact(renderer, prepared, exact_options);
    st.seconds.render = since(te);
    image = std::move(exact.image);
    ExactStats es;
    es.tolerance = exact.quadrature.tolerance.relative;
    es.evaluations = exact.quadrature.evaluations;
    es.unconverged = exact.quadrature.unconverged;
    es.quadrature_rms_error = exact.quadrature.rms_error;
    es.quadrature_max_error = exact.quadrature.max_error;
    es.shadows = exact.shadows;
    es.visibility_samples = exact.visibility_samples;
    es.visibility_rms_error = exact.visibility_rms_error;
    es.visibility_max_error = exact.visibility_max_error;
    es.seconds_integrals = exact.seconds_integrals;
    es.seconds_visibility = exact.seconds_visibility;
    report.exact = es;
    if (!a.quiet) std::printf("%s\n", exact.summary().c_str());
  } else {
    image = render_over_ranks(renderer, prepared.packed, launch, st);
  }
  if (!writes_output()) return exit_ok;  // an MPI rank other than 0: its bands went to rank 0

  if (exact_reference) {
    const ExactImage exact = render_exact(renderer, prepared, exact_options);
    if (!a.quiet) std::printf("%s\n", exact.summary().c_str());
    reference = exact.image;
  }
  if (reference) {
    report.reference_error = compare_images(image, *reference);
    if (!a.quiet)
      std::printf("reference %s: RMSE %.6g, PSNR %.2f dB, max abs error %.6g at (%d, %d)\n", a.reference.c_str(),
                  report.reference_error->rmse, report.reference_error->psnr, report.reference_error->max_abs,
                  report.reference_error->max_x, report.reference_error->max_y);
  }
  if (a.oracle) {
    const auto to = Clock::now();
    Image oracle = render_reference(prepared.scene, prepared.geometry, prepared.lights);
    if (crop) oracle = crop_image(oracle, *crop);
    report.oracle_seconds = since(to);
    report.oracle_error = compare_images(image, oracle);
    report.oracle_fraction_within = count_within(image, oracle, 1e-4, 1e-4).fraction_within();
    if (!a.quiet)
      std::printf(
          "oracle (double CPU reference, %.2f s): %.4f%% of pixels within 1e-4 + 1e-4|ref|, RMSE %.3g, "
          "max abs error %.3g at (%d, %d)\n",
          *report.oracle_seconds, 100.0 * *report.oracle_fraction_within, report.oracle_error->rmse,
          report.oracle_error->max_abs, report.oracle_error->max_x, report.oracle_error->max_y);
  }
  throw_if_interrupted();
  const auto t_write = Clock::now();
  outputs.stage_image(a.output, image);
  st.seconds.write = since(t_write);
  st.seconds.total = since(t0);
  if (!a.stats.empty()) outputs.stage_text(a.stats, stats_json(report));
  outputs.commit();
  if (!a.quiet) {
    const double rays = static_cast<double>(st.primary_rays + st.shadow_rays);
    std::printf("%dx%d, %llu point lights, %.3f s, %.2f Mrays/s, wrote %s\n", report.width, report.height,
                static_cast<unsigned long long>(st.point_lights), st.seconds.render,
                st.seconds.render > 0 ? rays / st.seconds.render * 1e-6 : 0.0, a.output.c_str());
  }
  return exit_ok;
}

}  // namespace

CLI::App* add_render_command(CLI::App& app, CommandAction& action) {
  auto a = std::make_shared<RenderArgs>();
  CLI::App* sub = app.add_subcommand("render", "render a scene file to an image");
  sub->add_option("scene", a->scene, "scene file (docs/FORMAT.md)")->required();
  sub->add_option("-o,--output", a->output, "output image (.png, .jpg: sRGB; .exr, .tif, .hdr: linear)")->required();
  add_size_options(*sub, a->scene_options);
  sub->add_option("--scale", a->scene_options.scale,
                  "a preview at this fraction of the size (0 < F <= 1, after --width/--height; same framing)");
  sub->add_option("--crop", a->scene_options.crop,
                  "render only the window X,Y,W,H of the full image (output W x H, the same pixels)");
  add_sampling_options(*sub, a->scene_options);
  sub->add_option("--adaptive", a->adaptive,
                  "adaptive shadow rays: trace probes and the cells near a visibility change; TOL > 0 also skips "
                  "the cells near a change where the estimated error is below TOL (>= 0; docs/SAMPLING.md)")
      ->type_name("TOL");
  sub->add_option("--stats", a->stats, "write render statistics as JSON");
  sub->add_option("--reference", a->reference,
                  "compare the linear image with this image, or with `exact`, the exact image (RMSE, PSNR, max)");
  sub->add_flag("--oracle", a->oracle, "also render with the double-precision CPU reference and compare");
  CLI::Option* exact = sub->add_flag(
      "--exact", a->exact, "render the exact image: area and volume lights as exact integrals (docs/SAMPLING.md)");
  sub->add_option("--exact-samples", a->exact_samples,
                  "with --exact or --reference exact, and shadows: stratified samples per light of the visibility "
                  "estimate (16384)");
  sub->add_option("--error-target", a->error_target,
                  "choose each area and volume light's sample count for about this image RMSE against the exact "
                  "image (docs/SAMPLING.md \"Error targets\"; replaces the scene's counts)")
      ->excludes(exact);
  sub->add_option("--exact-tolerance", a->exact_tolerance,
                  "with --exact or --reference exact: relative tolerance of the integrals (default 1e-6)");
  sub->add_option("--platform", a->platform, "OpenCL platform: index or name substring");
  sub->add_option("--device", a->device, "OpenCL device: index or name substring");
  sub->add_option("--local-size", a->local_size, "work-group size WxH (default 8x8)");
  sub->add_option("--kernel-dir", a->kernel_dir, "read kernels from this folder instead of the embedded copies");
  sub->add_flag("--progress", a->progress, "print the progress line even when stderr is not a terminal");
  sub->add_flag("-q,--quiet", a->quiet, "print nothing on success");
  add_rank_options(*sub);
  sub->callback([sub, a, &action]() {
    note_given(*sub, a->scene_options);
    a->error_target_given = sub->count("--error-target") > 0;
    a->adaptive_given = sub->count("--adaptive") > 0;
    action = [a](const Invocation& inv) { return run_render(*a, inv); };
  });
  return sub;
}

}  // namespace phongcl
