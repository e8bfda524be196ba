// Runs the host phases of a render (render/prepared_scene.h).
#include "render/prepared_scene.h"

#include <chrono>

#include "scene/scene_reader.h"

namespace phongcl {
namespace {
using Clock = std::chrono::steady_clock;
double since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

PreparedScene prepare_from(Scene scene, double read_seconds) {
  PreparedScene p;
  p.scene = std::move(scene);
  auto t0 = Clock::now();
  p.geometry = build_scene_geometry(p.scene);
  const double geometry_seconds = since(t0);
  // The geometry module splits its time into reading and normals; the rest is assembly, counted with normals.
  p.seconds.load = read_seconds + p.geometry.seconds_load;
  p.seconds.normals = geometry_seconds - p.geometry.seconds_load;
  t0 = Clock::now();
  p.lights = expand_lights(p.scene);
  p.seconds.lights = since(t0);
  t0 = Clock::now();
  p.bvh = build_bvh(float_triangles(p.geometry));
  p.seconds.bvh = since(t0);
  p.packed = pack_scene(p.scene, p.geometry, p.lights, p.bvh);
  return p;
}
}  // namespace

PreparedScene prepare_scene(const std::filesystem::path& file, const SceneOverrides& overrides) {
  auto t0 = Clock::now();
  Scene scene = read_scene(file);
  apply_overrides(scene, overrides);
  return prepare_from(std::move(scene), since(t0));
}

PreparedScene prepare_scene(Scene scene) { return prepare_from(std::move(scene), 0.0); }

}  // namespace phongcl
