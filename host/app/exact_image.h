// The exact image of a scene (docs/SAMPLING.md "Exact references"): what its area and volume lights converge to
// with infinitely many samples. Without shadows it is the double-precision reference renderer with every area and
// volume light as its exact integral (reference/exact_lights.h). With shadows the visibility has no closed form: the
// image is the exact unshadowed one plus the light the shadows remove, estimated by the kernels as the difference
// of a shadowed and an unshadowed render with the same M stratified samples per light (a control variate: the
// unshadowed part's sampling error cancels, only the visibility integral's remains), averaged over two seeds,
// whose difference gives that estimate's own error.
#pragma once
#include <cstdint>
#include <string>

#include "cl/cl_renderer.h"
#include "image/image.h"
#include "reference/reference_renderer.h"
#include "render/prepared_scene.h"

namespace phongcl {

struct ExactOptions {
  std::uint32_t visibility_samples = 16384;  // M per area and volume light, for the shadows' part
  ref::ExactTolerance tolerance;
  int threads = 0;  // of the CPU integrals (0: every hardware thread)
};

struct ExactImage {
  Image image;
  ExactReport quadrature;  // the integrals' estimated error per pixel (max and RMS over the image)
  bool shadows = false;    // the visibility part was estimated
  std::uint32_t visibility_samples = 0;
  // The estimated error of the visibility part per pixel and channel, |D_a - D_b| / 2 for the two seeds' shadow
  // differences D: its RMS over the image and its largest value. 0 without shadows.
  double visibility_rms_error = 0.0, visibility_max_error = 0.0;
  double seconds_integrals = 0.0, seconds_visibility = 0.0;
  // The whole estimate's RMS error bound: quadrature RMS + visibility RMS.
  double rms_error() const { return quadrature.rms_error + visibility_rms_error; }
  std::string summary() const;  // one line for the terminal
};

// `prepared` is the scene as it would be rendered (overrides applied); the kernels run on `renderer`, whole images.
ExactImage render_exact(ClRenderer& renderer, const PreparedScene& prepared, const ExactOptions& options);

}  // namespace phongcl
