// Sample-count sweep: speed against error (bench/sample_sweep.h).
#include "bench/sample_sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/error_target.h"
#include "core/interrupt.h"
#include "image/image_io.h"
#include "render/adaptive_lights.h"
#include "render/prepared_scene.h"

namespace phongcl {
namespace {
Image render_with(ClRenderer& r, const std::filesystem::path& file, SceneOverrides ov, RenderStats& st,
                  const LaunchOptions& launch = {}) {
  PreparedScene p = prepare_scene(file, ov);
  return r.render(p.packed, launch, st);
}
}  // namespace

SceneOverrides sweep_reference_overrides(const SweepOptions& o) {
  SceneOverrides ov = o.size;
  ov.samples = o.reference_samples;
  ov.has_sampling = true;
  ov.sampling = Sampling::stratified;
  return ov;
}

std::vector<std::pair<Sampling, std::uint32_t>> sweep_rows(const SweepOptions& o) {
  std::vector<std::pair<Sampling, std::uint32_t>> rows;
  for (Sampling pattern : o.patterns)
    for (std::uint32_t n : o.samples) rows.emplace_back(pattern, n);
  return rows;
}

namespace {
// Renders `p` o.repeat times: the median seconds, the rays and the error of the last image; returns its stats.
RenderStats time_point(ClRenderer& renderer, const PreparedScene& p, const SweepOptions& o, const Image& reference,
                       SweepPoint& pt) {
  pt.point_lights = p.lights.samples.size();
  std::vector<double> secs;
  Image img;
  RenderStats st;
  for (int rep = 0; rep < std::max(1, o.repeat); ++rep) {
    st = RenderStats{};
    img = renderer.render(p.packed, LaunchOptions{}, st);
    secs.push_back(st.seconds.render);
    pt.shadow_rays = st.shadow_rays;
  }
  std::sort(secs.begin(), secs.end());
  pt.median_seconds = secs[secs.size() / 2];
  pt.error = compare_images(img, reference);
  return st;
}
}  // namespace

SweepPoint sweep_point(ClRenderer& renderer, const std::filesystem::path& file, const SweepOptions& o,
                       Sampling pattern, std::uint32_t n, const Image& reference) {
  SceneOverrides ov = o.size;
  ov.samples = n;
  ov.has_sampling = true;
  ov.sampling = pattern;
  PreparedScene p = prepare_scene(file, ov);
  SweepPoint pt;
  pt.sampling = to_string(pattern);
  pt.samples_requested = n;
  time_point(renderer, p, o, reference, pt);
  return pt;
}

SweepPoint sweep_adaptive_point(ClRenderer& renderer, const std::filesystem::path& file, const SweepOptions& o,
                                double tolerance, const Image& reference) {
  PreparedScene p = prepare_scene(file, o.size);
  make_adaptive(p.packed, p.lights, AdaptiveOptions{tolerance});
  SweepPoint pt;
  pt.sampling = "adaptive";
  pt.tolerance = tolerance;
  const AdaptiveStats a = time_point(renderer, p, o, reference, pt).adaptive;
  // The samples column: the mean samples whose ray was traced, per lit pixel and light.
  if (a.lit_pixels > 0 && a.lights > 0)
    pt.samples_requested = static_cast<std::uint32_t>(std::lround(
        static_cast<double>(a.samples_visited) / static_cast<double>(a.lit_pixels) / static_cast<double>(a.lights)));
  return pt;
}

SweepPoint sweep_target_point(ClRenderer& renderer, const std::filesystem::path& file, const SweepOptions& o,
                              double target, const Image& reference) {
  const PreparedScene base = prepare_scene(file, o.size);
  ErrorTargetOptions eo;
  eo.target = target;
  const ErrorTargetPlan plan = plan_error_target(renderer, base, eo);
  Scene scene = base.scene;
  apply_error_target(scene, plan);
  const PreparedScene p = prepare_variant(base, std::move(scene));
  SweepPoint pt;
  pt.sampling = "error-target";
  pt.samples_requested = plan.lights.empty() ? 0 : plan.lights.front().chosen;
  pt.error_target = target;
  pt.predicted_rmse = plan.predicted_rmse;
  pt.pilot_seconds = plan.pilot_seconds;
  time_point(renderer, p, o, reference, pt);
  return pt;
}

Image sweep_exact_reference(ClRenderer& renderer, const std::filesystem::path& file, const SweepOptions& o,
                            SweepReference* info) {
  const PreparedScene p = prepare_scene(file, o.size);
  ExactImage exact = render_exact(renderer, p, o.exact);
  if (info) {
    info->description = "the exact image (" + exact.summary() + ")";
    info->rms_error = exact.rms_error();
  }
  return std::move(exact.image);
}

std::vector<SweepPoint> run_sweep(ClRenderer& renderer, const std::filesystem::path& file, const SweepOptions& o,
                                  SweepReference* info) {
  Image reference;
  SweepReference ref;
  if (o.reference_image) {
    reference = read_image(*o.reference_image);
    ref.description = o.reference_image->string();
  } else if (o.exact_reference) {
    reference = sweep_exact_reference(renderer, file, o, &ref);
  } else {
    ref.description = "stratified, " + std::to_string(o.reference_samples) + " samples per light";
    RenderStats st;
    LaunchOptions launch;
    launch.progress = o.progress;
    launch.progress_label = "rendering the reference (" + std::to_string(o.reference_samples) + " samples per light)";
    reference = render_with(renderer, file, sweep_reference_overrides(o), st, launch);
  }
  if (info) *info = ref;
  std::vector<SweepPoint> points;
  for (const auto& [pattern, n] : sweep_rows(o)) {
    throw_if_interrupted();
    points.push_back(sweep_point(renderer, file, o, pattern, n, reference));
  }
  for (const double target : o.error_targets) {
    throw_if_interrupted();
    points.push_back(sweep_target_point(renderer, file, o, target, reference));
  }
  for (double tolerance : o.adaptive) {
    throw_if_interrupted();
    points.push_back(sweep_adaptive_point(renderer, file, o, tolerance, reference));
  }
  return points;
}

namespace {
// The sampling column: the pattern, "adaptive:TOL" for an adaptive row, "target:E" for an error-target row.
std::string sampling_label(const SweepPoint& p) {
  char value[32];
  if (p.error_target > 0) {
    std::snprintf(value, sizeof value, "%g", p.error_target);
    return std::string("target:") + value;
  }
  if (p.tolerance < 0) return p.sampling;
  std::snprintf(value, sizeof value, "%g", p.tolerance);
  return p.sampling + ":" + value;
}
}  // namespace

std::string sweep_table(const std::vector<SweepPoint>& pts) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%-15s %8s %12s %13s %10s %12s %12s %9s\n", "sampling", "samples",
                "point_lights", "shadow_rays", "median_s", "rmse", "max_abs", "psnr_dB");
  o << line;
  for (const auto& p : pts) {
    std::snprintf(line, sizeof line, "%-15s %8u %12llu %13llu %10.4f %12.4g %12.4g %9.2f\n", sampling_label(p).c_str(),
                  p.samples_requested, static_cast<unsigned long long>(p.point_lights),
                  static_cast<unsigned long long>(p.shadow_rays), p.median_seconds,
                  p.error.rmse, p.error.max_abs, p.error.psnr);
    o << line;
  }
  return o.str();
}

std::string sweep_csv(const std::vector<SweepPoint>& pts) {
  std::ostringstream o;
  o << "sampling,samples,point_lights,shadow_rays,median_seconds,rmse,max_abs,psnr,error_target,predicted_rmse,"
       "pilot_seconds\n";
  for (const auto& p : pts)
    o << sampling_label(p) << ',' << p.samples_requested << ',' << p.point_lights << ',' << p.shadow_rays << ','
      << p.median_seconds << ',' << p.error.rmse << ',' << p.error.max_abs << ',' << p.error.psnr << ','
      << p.error_target << ',' << p.predicted_rmse << ',' << p.pilot_seconds << '\n';
  return o.str();
}

std::string sweep_json(const std::vector<SweepPoint>& pts, const std::string& scene, const SweepReference& ref) {
  nlohmann::json j;
  j["scene"] = scene;
  j["reference"] = {{"description", ref.description}};
  if (ref.rms_error >= 0.0) j["reference"]["rms_error"] = ref.rms_error;
  for (const auto& p : pts)
    j["points"].push_back({{"sampling", p.sampling},
                           {"samples", p.samples_requested},
                           {"point_lights", p.point_lights},
                           {"shadow_rays", p.shadow_rays},
                           {"median_seconds", p.median_seconds},
                           {"rmse", p.error.rmse},
                           {"max_abs", p.error.max_abs},
                           {"psnr", p.error.psnr}});
  for (std::size_t i = 0; i < pts.size(); ++i)
    if (pts[i].error_target > 0) {
      j["points"][i]["error_target"] = pts[i].error_target;
      j["points"][i]["predicted_rmse"] = pts[i].predicted_rmse;
      j["points"][i]["pilot_seconds"] = pts[i].pilot_seconds;
    } else if (pts[i].tolerance >= 0) {
      j["points"][i]["tolerance"] = pts[i].tolerance;
    }
  return j.dump(2) + "\n";
}

}  // namespace phongcl
