// Sample-count sweep: speed against error (bench/sample_sweep.h).
#include "bench/sample_sweep.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <sstream>

#include <nlohmann/json.hpp>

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
  pt.point_lights = p.lights.samples.size();
  std::vector<double> secs;
  Image img;
  for (int rep = 0; rep < std::max(1, o.repeat); ++rep) {
    RenderStats st;
    img = renderer.render(p.packed, LaunchOptions{}, st);
    secs.push_back(st.seconds.render);
    pt.shadow_rays = st.shadow_rays;
  }
  std::sort(secs.begin(), secs.end());
  pt.median_seconds = secs[secs.size() / 2];
  pt.error = compare_images(img, reference);
  return pt;
}

SweepPoint sweep_adaptive_point(ClRenderer& renderer, const std::filesystem::path& file, const SweepOptions& o,
                                double tolerance, const Image& reference) {
  PreparedScene p = prepare_scene(file, o.size);
  make_adaptive(p.packed, p.lights, AdaptiveOptions{tolerance});
  SweepPoint pt;
  pt.sampling = "adaptive";
  pt.tolerance = tolerance;
  pt.point_lights = p.lights.samples.size();
  std::vector<double> secs;
  Image img;
  for (int rep = 0; rep < std::max(1, o.repeat); ++rep) {
    RenderStats st;
    img = renderer.render(p.packed, LaunchOptions{}, st);
    secs.push_back(st.seconds.render);
    pt.shadow_rays = st.shadow_rays;
    const AdaptiveStats& a = st.adaptive;
    if (a.lit_pixels > 0 && a.lights > 0)
      pt.samples_requested = static_cast<std::uint32_t>(std::lround(
          static_cast<double>(a.samples_visited) / static_cast<double>(a.lit_pixels) / static_cast<double>(a.lights)));
  }
  std::sort(secs.begin(), secs.end());
  pt.median_seconds = secs[secs.size() / 2];
  pt.error = compare_images(img, reference);
  return pt;
}

std::vector<SweepPoint> run_sweep(ClRenderer& renderer, const std::filesystem::path& file, const SweepOptions& o) {
  Image reference;
  if (o.reference_image) {
    reference = read_image(*o.reference_image);
  } else {
    RenderStats st;
    LaunchOptions launch;
    launch.progress = o.progress;
    launch.progress_label = "rendering the reference (" + std::to_string(o.reference_samples) + " samples per light)";
    reference = render_with(renderer, file, sweep_reference_overrides(o), st, launch);
  }
  std::vector<SweepPoint> points;
  for (const auto& [pattern, n] : sweep_rows(o)) {
    throw_if_interrupted();
    points.push_back(sweep_point(renderer, file, o, pattern, n, reference));
  }
  for (double tolerance : o.adaptive) {
    throw_if_interrupted();
    points.push_back(sweep_adaptive_point(renderer, file, o, tolerance, reference));
  }
  return points;
}

namespace {
// The sampling column: the pattern, or "adaptive:TOL" for an adaptive row.
std::string sampling_label(const SweepPoint& p) {
  if (p.tolerance < 0) return p.sampling;
  char tol[32];
  std::snprintf(tol, sizeof tol, "%g", p.tolerance);
  return p.sampling + ":" + tol;
}
}  // namespace

std::string sweep_table(const std::vector<SweepPoint>& pts) {
  std::ostringstream o;
  char line[256];
  std::snprintf(line, sizeof line, "%-15s %8s %12s %10s %12s %12s %9s\n", "sampling", "samples", "point_lights",
                "median_s", "rmse", "max_abs", "psnr_dB");
  o << line;
  for (const auto& p : pts) {
    std::snprintf(line, sizeof line, "%-15s %8u %12llu %10.4f %12.4g %12.4g %9.2f\n", sampling_label(p).c_str(),
                  p.samples_requested, static_cast<unsigned long long>(p.point_lights), p.median_seconds,
                  p.error.rmse, p.error.max_abs, p.error.psnr);
    o << line;
  }
  return o.str();
}

std::string sweep_csv(const std::vector<SweepPoint>& pts) {
  std::ostringstream o;
  o << "sampling,samples,point_lights,shadow_rays,median_seconds,rmse,max_abs,psnr\n";
  for (const auto& p : pts)
    o << sampling_label(p) << ',' << p.samples_requested << ',' << p.point_lights << ',' << p.shadow_rays << ','
      << p.median_seconds << ',' << p.error.rmse << ',' << p.error.max_abs << ',' << p.error.psnr << '\n';
  return o.str();
}

std::string sweep_json(const std::vector<SweepPoint>& pts, const std::string& scene) {
  nlohmann::json j;
  j["scene"] = scene;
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
    if (pts[i].tolerance >= 0) j["points"][i]["tolerance"] = pts[i].tolerance;
  return j.dump(2) + "\n";
}

}  // namespace phongcl
