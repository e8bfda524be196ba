// Runs the host phases of a render (render/prepared_scene.h).
#include "render/prepared_scene.h"

#include <chrono>

#include "core/error.h"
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
  p.bvh = build_bvh(float_triangles(p.geometry, kernel_origin(p.scene)), render_bvh_options());
  p.seconds.bvh = since(t0);
  p.packed = pack_scene(p.scene, p.geometry, p.lights, p.bvh);
  return p;
}
}  // namespace

BvhBuildOptions render_bvh_options() {
  // Leaves of at most 2 triangles (SAH may still make them up to bvh_max_leaf): with the 4-wide packet traversal
  // this measured 4-7 % faster than 4 (default.json at 256^2: 1.53 against 1.60 s; mesh_and_volume_lights.json:
  // 0.66 against 0.71 s; medians of 5 alternated runs), and 1 or 8 no better. The answers do not depend on it.
  BvhBuildOptions options;
  options.max_leaf_size = 2;
  return options;
}

PreparedScene prepare_scene(const std::filesystem::path& file, const SceneOverrides& overrides) {
  auto t0 = Clock::now();
  Scene scene = read_scene(file);
  apply_overrides(scene, overrides);
  return prepare_from(std::move(scene), since(t0));
}

PreparedScene prepare_scene(Scene scene) { return prepare_from(std::move(scene), 0.0); }

PreparedScene prepare_variant(const PreparedScene& base, Scene variant) {
  PHONGCL_CHECK(variant.objects.size() == base.scene.objects.size() &&
                    kernel_origin(variant) == kernel_origin(base.scene),
                "prepare_variant: the variant must keep the base's objects and eye");
  PreparedScene p;
  p.scene = std::move(variant);
  p.geometry = base.geometry;
  p.bvh = base.bvh;
  p.seconds = base.seconds;
  const auto t0 = Clock::now();
  p.lights = expand_lights(p.scene);
  p.seconds.lights = since(t0);
  p.packed = pack_scene(p.scene, p.geometry, p.lights, p.bvh);
  return p;
}

}  // namespace phongcl
