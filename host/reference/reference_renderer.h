// The double-precision CPU reference renderer: docs/FORMAT.md "Camera", "Shading", "Lights" (shadows included)
// evaluated in double over the same SceneGeometry and light samples the kernels get. It shares no code with the
// kernels or with bvh/: its own ray/triangle test and its own acceleration structure. The oracle the kernels are
// tested against.
#pragma once
#include "image/image.h"
#include "lights/light_samples.h"
#include "mesh/scene_geometry.h"
#include "reference/exact_lights.h"
#include "scene/scene.h"

namespace phongcl {

struct ReferenceOptions {
  // Area and volume lights as their exact integrals (reference/exact_lights.h) instead of the sums over their
  // samples; point, spot and directional lights as before. Only for scenes without shadows.
  bool exact_lights = false;
  ref::ExactTolerance tolerance;
};

// What the exact integrals of an image cost and how far they may be off: per pixel, the sum over lights of the
// integrals' estimated errors (times the light's and the material's largest channels).
struct ExactReport {
  double max_error = 0.0, rms_error = 0.0;
  long evaluations = 0, unconverged = 0;  // integrand evaluations; integrals stopped by the evaluation cap
  ref::ExactTolerance tolerance;
};

// threads = 0: std::thread::hardware_concurrency(). Deterministic: the same bits for any thread count.
Image render_reference(const Scene& scene, const SceneGeometry& geometry, const ExpandedLights& lights,
                       int threads = 0);
Image render_reference(const Scene& scene, const SceneGeometry& geometry, const ExpandedLights& lights, int threads,
                       const ReferenceOptions& options, ExactReport* report = nullptr);

}  // namespace phongcl
