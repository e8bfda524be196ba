// The host half of the data flow: scene file -> Scene -> world geometry with vertex normals -> light
// samples -> BVH -> packed kernel buffers, each phase timed for --stats.
#pragma once
#include <filesystem>

#include "bvh/bvh.h"
#include "lights/light_samples.h"
#include "mesh/scene_geometry.h"
#include "render/packed_scene.h"
#include "render/render_stats.h"
#include "scene/scene.h"

namespace phongcl {

struct PreparedScene {
  Scene scene;
  SceneGeometry geometry;
  ExpandedLights lights;
  Bvh bvh;
  PackedScene packed;
  PhaseSeconds seconds;  // load, normals, lights, bvh filled
};

PreparedScene prepare_scene(const std::filesystem::path& file, const SceneOverrides& overrides);

// The BVH build options of renders (leaf size measured for the packet kernels; prepared_scene.cpp).
BvhBuildOptions render_bvh_options();
// The same from an already read scene (tests build scenes in code).
PreparedScene prepare_scene(Scene scene);
// `variant` on base's geometry and BVH: its lights expanded and everything packed again, nothing loaded or built.
// For variants that change only lights, image size and render settings (pilots, seeds, shadows on or off): the
// objects and the eye must be base's (the BVH is of eye-relative triangles).
PreparedScene prepare_variant(const PreparedScene& base, Scene variant);

}  // namespace phongcl
