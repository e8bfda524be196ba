// The exact image: exact unshadowed integrals plus the kernels' estimate of what the shadows remove
// (app/exact_image.h).
#include "app/exact_image.h"

#include <chrono>
#include <cmath>
#include <cstdio>

#include "core/error.h"

namespace phongcl {

namespace {

using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// The shadowed render minus the unshadowed one, with M stratified samples per area and volume light drawn from
// seed variant `variant`: minus the light that the shadows remove, per pixel and channel.
std::vector<double> shadow_difference(ClRenderer& renderer, const PreparedScene& base, std::uint32_t samples,
                                      int variant) {
  Scene s = base.scene;
  for (Light& l : s.lights) {
    if (l.type != LightType::area && l.type != LightType::volume) continue;
    l.samples = samples;
    l.sampling = Sampling::stratified;
    // Another seed within the format's range 0 ... 2^53, the same for every run.
    l.seed = (l.seed + 0x9e3779b97f4a7ull * static_cast<std::uint64_t>(variant + 1)) & ((1ull << 53) - 1);
  }
  std::vector<double> diff;
  for (const bool shadows : {true, false}) {
    s.render.shadows = shadows;
    const PreparedScene p = prepare_variant(base, s);
    RenderStats st;
    const Image img = renderer.render(p.packed, LaunchOptions{}, st);
    if (diff.empty()) diff.assign(img.rgb.size(), 0.0);
    for (std::size_t i = 0; i < img.rgb.size(); ++i) diff[i] += (shadows ? 1.0 : -1.0) * img.rgb[i];
  }
  return diff;
}

}  // namespace

ExactImage render_exact(ClRenderer& renderer, const PreparedScene& prepared, const ExactOptions& options) {
  const Scene& scene = prepared.scene;
  PHONGCL_CHECK(options.visibility_samples >= 1, "render_exact: visibility_samples must be positive");
  ExactImage out;
  const auto t0 = Clock::now();
  Scene unshadowed = scene;
  unshadowed.render.shadows = false;
  ReferenceOptions ro;
  ro.exact_lights = true;
  ro.tolerance = options.tolerance;
  out.image = render_reference(unshadowed, prepared.geometry, prepared.lights, options.threads, ro, &out.quadrature);
  out.seconds_integrals = since(t0);
  if (!scene.render.shadows) return out;

  const auto t1 = Clock::now();
  out.shadows = true;
  out.visibility_samples = options.visibility_samples;
  const std::vector<double> a = shadow_difference(renderer, prepared, options.visibility_samples, 0);
  const std::vector<double> b = shadow_difference(renderer, prepared, options.visibility_samples, 1);
  PHONGCL_CHECK(a.size() == out.image.rgb.size(), "render_exact: kernel and reference images differ in size");
  double sum2 = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) {
    const double v = out.image.rgb[i] + 0.5 * (a[i] + b[i]);
    out.image.rgb[i] = static_cast<float>(v);
    const double e = 0.5 * std::abs(a[i] - b[i]);
    sum2 += e * e;
    out.visibility_max_error = std::max(out.visibility_max_error, e);
  }
  out.visibility_rms_error = std::sqrt(sum2 / static_cast<double>(std::max<std::size_t>(1, a.size())));
  out.seconds_visibility = since(t1);
  return out;
}

std::string ExactImage::summary() const {
  char line[512];
  int n = std::snprintf(line, sizeof line,
                        "exact: integrals to %.0e relative (%.2f s, %ld evaluations%s): estimated error RMS %.2g, "
                        "max %.2g",
                        quadrature.tolerance.relative, seconds_integrals, quadrature.evaluations,
                        quadrature.unconverged ? (", " + std::to_string(quadrature.unconverged) +
                                                  " at the evaluation cap").c_str()
                                               : "",
                        quadrature.rms_error, quadrature.max_error);
  if (shadows && n > 0 && n < static_cast<int>(sizeof line))
    std::snprintf(line + n, sizeof line - n, "; shadows from %u stratified samples x 2 seeds (%.2f s): RMS %.2g, "
                  "max %.2g", visibility_samples, seconds_visibility, visibility_rms_error, visibility_max_error);
  return line;
}

}  // namespace phongcl
