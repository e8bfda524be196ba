// Comparison of linear images (OIIO's ImageBufAlgo::compare for RMSE/PSNR/max) plus the contract's per-pixel
// tolerance test (abs + rel * |ref| per channel) used by the conformance and oracle checks.
#pragma once
#include <cstddef>

#include "image/image.h"

namespace phongcl {

struct ImageError {
  double rmse = 0.0, psnr = 0.0, max_abs = 0.0, mean_abs = 0.0;
  int max_x = 0, max_y = 0;
};

// InputError when sizes differ.
ImageError compare_images(const Image& image, const Image& reference);

struct ToleranceResult {
  std::size_t pixels = 0, within = 0;  // a pixel is within when all three channels are
  double fraction_within() const { return pixels ? double(within) / double(pixels) : 1.0; }
};
ToleranceResult count_within(const Image& image, const Image& reference, double abs_tol, double rel_tol);

// |a - b| per pixel (max over channels), scaled for viewing, as an RGB heat map.
Image difference_image(const Image& image, const Image& reference, double scale);

}  // namespace phongcl
