// `phongcl info SCENE`: what a render of the scene will do, before doing it: the features and kernel defines, the
// triangles, the point lights after expansion, the rays (primary exact; shadow as an upper bound and as a pilot's
// estimate), the device memory, the kernel build time and the render time a small pilot render predicts.
#include <cstdio>
#include <string>

#include "app/command_options.h"
#include "app/commands.h"
#include "app/pilot.h"
#include "cl/cl_renderer.h"
#include "core/error.h"
#include "render/prepared_scene.h"
#include "scene/scene_reader.h"

namespace phongcl {
namespace {

struct InfoArgs {
  std::string scene, platform, device, local_size = "8x8";
  SceneOptions scene_options;
  bool no_pilot = false;
};

std::string mib(std::size_t bytes) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.2f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}

int run_info(const InfoArgs& a) {
  const SceneOverrides ov = scene_overrides(a.scene_options);
  ClRenderer renderer(DeviceSelection{a.platform, a.device});
  LaunchOptions launch;
  parse_local_size(a.local_size, launch.local_x, launch.local_y, renderer.max_work_group_size());

  Scene scene = read_scene(a.scene);
  apply_overrides(scene, ov);
  apply_scale(scene, a.scene_options.scale);
  const PreparedScene p = prepare_scene(std::move(scene));
  for (const std::string& w : p.geometry.warnings) warn(w);
  const KernelFeatures& f = p.packed.features;
  const Camera& cam = p.scene.camera;
  const int k = p.scene.render.supersampling;

  std::printf("scene: %s\n", a.scene.c_str());
  std::printf("image: %dx%d, %d x %d camera rays per pixel\n", cam.width, cam.height, k, k);
  std::string used;
  const std::pair<bool, const char*> names[] = {{f.shadows, "shadows"},
                                                {f.blinn, "blinn"},
                                                {f.has_point, "point lights"},
                                                {f.has_spot, "spot lights"},
                                                {f.has_directional, "directional lights"},
                                                {f.has_emitter, "area/volume lights"},
                                                {f.vertex_colors, "vertex colours"},
                                                {f.gouraud, "gouraud"},
                                                {f.phong_shading, "phong shading"},
                                                {f.specular, "specular"},
                                                {f.anisotropy, "anisotropy"},
                                                {f.supersampling, "supersampling"}};
  for (const auto& [on, name] : names)
    if (on) used += (used.empty() ? "" : ", ") + std::string(name);
  std::printf("features: %s\n", used.empty() ? "none" : used.c_str());
  std::string defines;
  for (const std::string& d : f.defines()) defines += (defines.empty() ? "" : " ") + d;
  std::printf("kernel defines: %s\n", defines.c_str());
  std::printf("triangles: %zu in %zu objects\n", p.geometry.triangles.size(), p.scene.objects.size());
  std::printf("lights: %zu in the scene, %zu point lights after expansion\n", p.scene.lights.size(),
              p.lights.samples.size());
  const double primary = double(cam.width) * double(cam.height) * k * k;
  const double lights = static_cast<double>(p.lights.samples.size());
  const double gouraud_bound = double(p.packed.gouraud_vertices.size()) * lights;
  std::printf("primary rays: %.0f (exact)\n", primary);
  std::printf("shadow rays: at most %.4g (upper bound: every camera ray hits and traces every point light%s)\n",
              f.shadows ? primary * lights + gouraud_bound : 0.0,
              gouraud_bound > 0 ? ", plus every gouraud vertex" : "");
  const DeviceMemory m = device_memory(p.packed, launch);
  std::printf("device memory: %s (scene buffers %s, one band of %d rows %s)\n",
              mib(m.scene_bytes + m.band_bytes).c_str(), mib(m.scene_bytes).c_str(), launch.band_rows,
              mib(m.band_bytes).c_str());
  const double build = renderer.prepare(f);
  std::printf("kernel build: %.3f s on %s\n", build, renderer.device_name().c_str());
  if (!a.no_pilot) {
    const PilotEstimate e = run_pilot(renderer, p, launch);
    std::printf("pilot: %dx%d in %.3f s, %.2f Mrays/s (first launch at local size %dx%d: %.3f s more)\n", e.width,
                e.height, e.pilot_seconds, e.rays_per_second * 1e-6, launch.local_x, launch.local_y, e.warm_up_seconds);
    std::printf("shadow rays: about %.4g (pilot estimate)\n", e.shadow_rays);
    std::printf("render time: about %.3g s (pilot estimate: its rays per second times the estimated rays)\n",
                e.render_seconds());
  }
  return exit_ok;
}

}  // namespace

CLI::App* add_info_command(CLI::App& app, CommandAction& action) {
  auto a = std::make_shared<InfoArgs>();
  CLI::App* sub = app.add_subcommand(
      "info", "what a render of a scene will do: features, defines, triangles, lights, rays, memory, time estimate");
  sub->add_option("scene", a->scene, "scene file (docs/FORMAT.md)")->required();
  add_size_options(*sub, a->scene_options);
  sub->add_option("--scale", a->scene_options.scale, "as render --scale");
  add_sampling_options(*sub, a->scene_options);
  sub->add_option("--local-size", a->local_size, "work-group size WxH (default 8x8)");
  sub->add_option("--platform", a->platform, "OpenCL platform: index or name substring");
  sub->add_option("--device", a->device, "OpenCL device: index or name substring");
  sub->add_flag("--no-pilot", a->no_pilot, "skip the pilot render (no estimate of the time and shadow rays)");
  sub->callback([sub, a, &action]() {
    note_given(*sub, a->scene_options);
    action = [a](const Invocation&) { return run_info(*a); };
  });
  return sub;
}

}  // namespace phongcl
