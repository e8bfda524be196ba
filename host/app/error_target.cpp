// Sample counts from an error target (app/error_target.h).
#include "app/error_target.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "core/error.h"
#include "image/image_compare.h"

namespace phongcl {

namespace {

using Clock = std::chrono::steady_clock;

constexpr std::uint32_t max_samples = 16777216;  // docs/FORMAT.md "Lights": samples 1 ... 16,777,216

bool seeded(Sampling p) { return p == Sampling::stratified || p == Sampling::random || p == Sampling::sobol; }

// The nearest count the pattern achieves exactly: k^2 for grid and stratified emitters, k^3 for a box volume's grid.
std::uint32_t achievable(const Light& l, double n) {
  n = std::clamp(n, 1.0, static_cast<double>(max_samples));
  if (l.sampling == Sampling::grid || l.sampling == Sampling::stratified) {
    if (l.type == LightType::area && l.shape != LightShape::mesh) {
      const double k = std::max(1.0, std::round(std::sqrt(n)));
      return static_cast<std::uint32_t>(std::min(k * k, 4096.0 * 4096.0));
    }
    if (l.shape == LightShape::box) {
      const double k = std::max(1.0, std::round(std::cbrt(n)));
      return static_cast<std::uint32_t>(std::min(k * k * k, 256.0 * 256.0 * 256.0));
    }
  }
  return static_cast<std::uint32_t>(std::lround(n));
}

class Pilot {
 public:
  Pilot(ClRenderer& r, const PreparedScene& prepared, int pixels)
      : renderer_(r), prepared_(prepared), base_(prepared.scene) {
    const double w = base_.camera.width, h = base_.camera.height;
    const double f = std::min(1.0, std::sqrt(pixels / (w * h)));
    base_.camera.width = std::max(1, static_cast<int>(std::lround(w * f)));
    base_.camera.height = std::max(1, static_cast<int>(std::lround(h * f)));
    base_.render.ambient = dvec3(0.0);
  }
  int width() const { return base_.camera.width; }
  int height() const { return base_.camera.height; }
  int renders() const { return renders_; }

  // Light `index` of the scene alone, with n samples of `pattern` and seed `seed`.
  Image render(const Light& light, Sampling pattern, std::uint32_t n, std::uint64_t seed) {
    Scene s = base_;
    s.lights = {light};
    s.lights[0].samples = n;
    s.lights[0].sampling = pattern;
    s.lights[0].seed = seed & ((1ull << 53) - 1);
    const PreparedScene p = prepare_variant(prepared_, std::move(s));
    RenderStats st;
    ++renders_;
    return renderer_.render(p.packed, LaunchOptions{}, st);
  }

  // The light's image RMSE at n samples of its own pattern (the class comment of error_target.h). All pixels share
  // one point set, so one image's error is a field with few degrees of freedom and one pair's difference is a noisy
  // measure of it: up to 256 samples, where renders are cheap, four pairs are averaged (in squares), then two, and
  // one from 4096 samples on.
  double error(const Light& light, std::uint32_t n) {
    if (seeded(light.sampling)) {
      const int pairs = n <= 256 ? 4 : n < 4096 ? 2 : 1;
      double sum2 = 0.0;
      for (int k = 0; k < pairs; ++k) {
        const std::uint64_t seed = light.seed + 0x9e3779b97f4a7ull * static_cast<std::uint64_t>(2 * k);
        const Image a = render(light, light.sampling, n, seed);
        const Image b = render(light, light.sampling, n, seed + 0x9e3779b97f4a7ull);
        const double e = compare_images(a, b).rmse;
        sum2 += e * e / 2.0;
      }
      return std::sqrt(sum2 / pairs);
    }
    const Image a = render(light, light.sampling, n, light.seed);
    const Image ref = render(light, Sampling::stratified, std::min<std::uint32_t>(max_samples, 16 * n), light.seed);
    return compare_images(a, ref).rmse;
  }

  // The error of the scene's own draw (the light's own seed) at each of the counts, against 16 times the largest
  // count in stratified samples of another seed (whose own error is about 16^-0.75 = 1/8 of theirs).
  std::vector<double> own_draw_errors(const Light& light, const std::vector<std::uint32_t>& counts) {
    const std::uint32_t most = *std::max_element(counts.begin(), counts.end());
    const Image ref = render(light, Sampling::stratified, std::min<std::uint32_t>(max_samples, 16 * most),
                             light.seed + 0x51ed2701u);
    std::vector<double> out;
    for (std::uint32_t n : counts) out.push_back(compare_images(render(light, light.sampling, n, light.seed), ref).rmse);
    return out;
  }

 private:
  ClRenderer& renderer_;
  const PreparedScene& prepared_;  // its geometry and BVH serve every pilot render
  Scene base_;
  int renders_ = 0;
};

}  // namespace

ErrorTargetPlan plan_error_target(ClRenderer& renderer, const PreparedScene& prepared, const ErrorTargetOptions& o) {
  const Scene& scene = prepared.scene;
  PHONGCL_CHECK(o.target > 0.0, "plan_error_target: the target must be positive");
  const auto t0 = Clock::now();
  ErrorTargetPlan plan;
  plan.target = o.target;
  Pilot pilot(renderer, prepared, o.pilot_pixels);
  plan.pilot_width = pilot.width();
  plan.pilot_height = pilot.height();
  std::vector<std::uint32_t> sampled;
  for (std::uint32_t i = 0; i < scene.lights.size(); ++i)
    if (scene.lights[i].type == LightType::area || scene.lights[i].type == LightType::volume) sampled.push_back(i);
  if (sampled.empty())
    throw InputError("--error-target: " + scene.file.string() +
                     " has no area or volume light (only those are sampled; the others are exact)");

  // Each light's error at 64 and 256 samples: its constant and slope.
  struct Fit {
    double n1, e1, n2, e2;
  };
  std::vector<Fit> fits;
  for (std::uint32_t i : sampled) {
    const Light& l = scene.lights[i];
    Fit f;
    f.n1 = achievable(l, 64);
    f.e1 = pilot.error(l, static_cast<std::uint32_t>(f.n1));
    f.n2 = achievable(l, 256);
    f.e2 = pilot.error(l, static_cast<std::uint32_t>(f.n2));
    fits.push_back(f);
  }
  int lit = 0;
  for (const Fit& f : fits) lit += f.e2 > 0.0 ? 1 : 0;
  const double share = o.target / std::sqrt(std::max(1, lit));  // errors of independent lights add in squares

  double sum2 = 0.0;
  for (std::size_t j = 0; j < sampled.size(); ++j) {
    const Light& l = scene.lights[sampled[j]];
    const Fit& f = fits[j];
    LightCount c;
    c.light = sampled[j];
    c.json_path = l.json_path;
    c.sampling = to_string(l.sampling);
    c.scene_samples = l.samples;
    if (!(f.e2 > 0.0)) {
      // No error at 256 samples (the light reaches no pixel): the fewest samples.
      c.chosen = achievable(l, 1);
      plan.lights.push_back(c);
      continue;
    }
    // The power law e = e2 (n / n2)^s through the two points, its slope kept within what the patterns give
    // (-1.5 ... -0.25) so that noise in the pilot cannot send the count far off.
    double s = f.e1 > 0.0 ? std::log(f.e2 / f.e1) / std::log(f.n2 / f.n1) : -0.5;
    s = std::clamp(s, -1.5, -0.25);
    std::uint32_t chosen = achievable(l, f.n2 * std::pow(share / f.e2, 1.0 / s));
    // Measured once at that count, and corrected with the slope between it and the 256-sample point.
    const double e = pilot.error(l, chosen);
    c.predicted_rmse = e;
    if (e > 0.0 && chosen != static_cast<std::uint32_t>(f.n2)) {
      s = std::clamp(std::log(e / f.e2) / std::log(chosen / f.n2), -1.5, -0.25);
      const std::uint32_t corrected = achievable(l, chosen * std::pow(share / e, 1.0 / s));
      c.predicted_rmse = e * std::pow(static_cast<double>(corrected) / chosen, s);
      chosen = corrected;
    }
    // Up to 1024 samples the count's steps are coarse (9, 16, 25, ... for a k x k grid) and one draw's error
    // scatters around the mean over seeds by 10-30 % (every pixel shares the light's few points): the scene's own
    // draw is measured at the chosen count and its achievable neighbours, and the one nearest the share kept.
    if (seeded(l.sampling) && chosen <= 1024) {
      std::vector<std::uint32_t> counts{achievable(l, chosen / 1.5), chosen, achievable(l, chosen * 1.5)};
      counts.erase(std::unique(counts.begin(), counts.end()), counts.end());
      const std::vector<double> errors = pilot.own_draw_errors(l, counts);
      std::size_t best = 0;
      for (std::size_t k = 1; k < counts.size(); ++k)
        if (errors[k] > 0.0 && std::fabs(std::log(errors[k] / share)) < std::fabs(std::log(errors[best] / share)))
          best = k;
      if (errors[best] > 0.0) {
        chosen = counts[best];
        c.predicted_rmse = errors[best];
      }
    }
    c.chosen = chosen;
    c.slope = s;
    sum2 += c.predicted_rmse * c.predicted_rmse;
    plan.lights.push_back(c);
  }
  plan.predicted_rmse = std::sqrt(sum2);
  plan.pilot_renders = pilot.renders();
  plan.pilot_seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return plan;
}

void apply_error_target(Scene& scene, const ErrorTargetPlan& plan) {
  for (const LightCount& c : plan.lights) scene.lights.at(c.light).samples = c.chosen;
}

}  // namespace phongcl
