// --stats JSON (render/stats_json.h).
#include "render/stats_json.h"

#include <fstream>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/version.h"

namespace phongcl {
namespace {
nlohmann::json error_json(const ImageError& e) {
  return {{"rmse", e.rmse}, {"psnr", e.psnr}, {"max_abs", e.max_abs}, {"mean_abs", e.mean_abs},
          {"max_at", {e.max_x, e.max_y}}};
}
}  // namespace

std::string stats_json(const StatsReport& r) {
  const RenderStats& s = r.stats;
  nlohmann::json j;
  j["version"] = {{"phongcl", version_string()}, {"commit", git_commit()}};
  j["command"] = r.command;
  j["device"] = s.device;
  j["platform"] = s.platform;
  j["platform_version"] = s.platform_version;
  j["width"] = r.width;
  j["height"] = r.height;
  j["triangles"] = s.triangles;
  j["point_lights"] = s.point_lights;
  j["samples_used"] = r.samples_used;
  j["primary_rays"] = s.primary_rays;
  j["shadow_rays"] = s.shadow_rays;
  j["nonfinite_pixels"] = s.nonfinite_pixels;
  j["defines"] = s.defines;
  j["seconds"] = {{"load", s.seconds.load},     {"normals", s.seconds.normals},
                  {"lights", s.seconds.lights}, {"bvh", s.seconds.bvh},
                  {"build_kernels", s.seconds.build_kernels}, {"render", s.seconds.render},
                  {"write", s.seconds.write},
                  {"total", s.seconds.total}};
  const double rays = static_cast<double>(s.primary_rays + s.shadow_rays);
  j["mrays_per_second"] = s.seconds.render > 0 ? rays / s.seconds.render * 1e-6 : 0.0;
  j["stage_seconds"] = {{"primary", s.stage_seconds_primary}, {"shade", s.stage_seconds_shade}};
  if (!s.ranks.empty()) {
    // A render over MPI ranks (mpi/distributed_render.h); stage_seconds then lists rank 0's own launches.
    for (std::size_t i = 0; i < s.ranks.size(); ++i)
      j["ranks"].push_back({{"rank", i},
                            {"busy_seconds", s.ranks[i].busy_seconds},
                            {"bands", s.ranks[i].bands},
                            {"primary_rays", s.ranks[i].primary_rays},
                            {"shadow_rays", s.ranks[i].shadow_rays}});
    j["imbalance"] = s.imbalance;
    j["seconds"]["gather"] = s.gather_seconds;
  }
  if (s.adaptive.on) {
    // Adaptive shadow rays (docs/SAMPLING.md "Adaptive sampling"): the samples whose ray the shade stage's lit pixels
    // traced ("samples_visited").
    const AdaptiveStats& a = s.adaptive;
    const double pixels = static_cast<double>(a.lit_pixels);
    const double per_pixel = pixels > 0 ? static_cast<double>(a.samples_visited) / pixels : 0.0;
    const double per_light = a.lights > 0 ? per_pixel / static_cast<double>(a.lights) : 0.0;
    const double fraction =
        a.full_samples_per_pixel > 0 ? per_pixel / static_cast<double>(a.full_samples_per_pixel) : 0.0;
    j["adaptive"] = {{"tolerance", a.tolerance},
                     {"lights", a.lights},
                     {"adapted_lights", a.adapted_lights},
                     {"lit_pixels", a.lit_pixels},
                     {"samples_visited", a.samples_visited},
                     {"full_samples_per_pixel", a.full_samples_per_pixel},
                     {"mean_samples_per_pixel", per_pixel},
                     {"mean_samples_per_pixel_per_light", per_light},
                     {"fraction_of_full", fraction}};
  }
  if (r.reference_error) j["reference"] = error_json(*r.reference_error);
  if (r.oracle_error) {
    j["oracle"] = error_json(*r.oracle_error);
    if (r.oracle_fraction_within) j["oracle"]["fraction_within_1e-4"] = *r.oracle_fraction_within;
    if (r.oracle_seconds) j["oracle"]["seconds"] = *r.oracle_seconds;
  }
  if (r.error_target) {
    const ErrorTargetPlan& e = *r.error_target;
    nlohmann::json lights = nlohmann::json::array();
    for (const LightCount& c : e.lights)
      lights.push_back({{"light", c.light},
                        {"json_path", c.json_path},
                        {"sampling", c.sampling},
                        {"scene_samples", c.scene_samples},
                        {"chosen", c.chosen},
                        {"slope", c.slope},
                        {"predicted_rmse", c.predicted_rmse}});
    j["error_target"] = {{"target", e.target},
                         {"predicted_rmse", e.predicted_rmse},
                         {"lights", lights},
                         {"pilot",
                          {{"width", e.pilot_width},
                           {"height", e.pilot_height},
                           {"renders", e.pilot_renders},
                           {"seconds", e.pilot_seconds}}}};
    // Against the --reference image (or the exact one): what the counts achieved.
    if (r.reference_error) j["error_target"]["achieved_rmse"] = r.reference_error->rmse;
  }
  if (r.exact) {
    const ExactStats& e = *r.exact;
    j["exact"] = {{"tolerance", e.tolerance},
                  {"evaluations", e.evaluations},
                  {"unconverged", e.unconverged},
                  {"quadrature_error", {{"rms", e.quadrature_rms_error}, {"max", e.quadrature_max_error}}},
                  {"seconds", {{"integrals", e.seconds_integrals}, {"visibility", e.seconds_visibility}}}};
    if (e.shadows)
      j["exact"]["visibility"] = {{"samples", e.visibility_samples},
                                  {"rms_error", e.visibility_rms_error},
                                  {"max_error", e.visibility_max_error}};
  }
  return j.dump(2) + "\n";
}

void write_text_file_atomic(const std::filesystem::path& file, const std::string& text) {
  const std::filesystem::path tmp = file.string() + ".tmp-" + std::to_string(getpid());
  {
    std::ofstream out(tmp, std::ios::binary);
    if (!out || !(out << text) || !out.flush()) {
      std::error_code ec;
      std::filesystem::remove(tmp, ec);
      throw InputError(file.string() + ": cannot write");
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, file, ec);
  if (ec) {
    std::filesystem::remove(tmp, ec);
    throw InputError(file.string() + ": cannot write: " + ec.message());
  }
}

}  // namespace phongcl
