// `render --error-target E` (docs/SAMPLING.md "Error targets"): the sample count of each area and volume light chosen
// so that the image's RMSE against the exact image is about E. Each light's error is measured alone on a small pilot
// of the same framing (the light alone, no ambient): for the seeded patterns (stratified, random, sobol) as the RMS
// difference of two renders with different seeds over sqrt 2, for grid and halton against a stratified render with
// 16 times the samples. Two counts give the light's convergence slope; the lights share E^2 equally (the errors of
// independent lights add in squares), each count follows from its own power law, is measured once more at the
// chosen count and corrected, and grid and stratified round to the nearest achievable k^2.
#pragma once
#include <cstdint>

#include "cl/cl_renderer.h"
#include "render/error_target_plan.h"
#include "render/prepared_scene.h"

namespace phongcl {

struct ErrorTargetOptions {
  double target = 1e-3;     // the image RMSE wanted, in linear pixel units
  int pilot_pixels = 16384;  // the pilot's size: at most about this many pixels, the scene's aspect
};

// The plan for `prepared` (overrides applied; the pilots reuse its geometry and BVH through prepare_variant), which
// is not changed. InputError when it has no area or volume light.
ErrorTargetPlan plan_error_target(ClRenderer& renderer, const PreparedScene& prepared,
                                  const ErrorTargetOptions& options);
// Sets each planned light's samples to the chosen count.
void apply_error_target(Scene& scene, const ErrorTargetPlan& plan);

}  // namespace phongcl
