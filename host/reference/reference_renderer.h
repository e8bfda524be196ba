// The double-precision CPU reference renderer: docs/FORMAT.md "Camera", "Shading", "Lights" (shadows included)
// evaluated in double over the same SceneGeometry and light samples the kernels get. It shares no code with the
// kernels or with bvh/: its own ray/triangle test and its own acceleration structure. The oracle the kernels are
// tested against.
#pragma once
#include "image/image.h"
#include "lights/light_samples.h"
#include "mesh/scene_geometry.h"
#include "scene/scene.h"

namespace phongcl {

// threads = 0: std::thread::hardware_concurrency(). Deterministic: the same bits for any thread count.
Image render_reference(const Scene& scene, const SceneGeometry& geometry, const ExpandedLights& lights,
                       int threads = 0);

}  // namespace phongcl
