// `phongcl diff`: two images compared pixel by pixel on OIIO's ImageBufAlgo: RMSE, PSNR and max error
// (ImageBufAlgo::compare), the fraction of pixels within a tolerance, and a heat map of the per-pixel error
// (ImageBufAlgo::absdiff, maxchan and color_map "inferno"). The images are compared as linear values, 8-bit ones
// decoded from sRGB (image/image_io.h).
#pragma once
#include "image/image.h"
#include "image/image_compare.h"

namespace phongcl {

struct ImageDiff {
  ImageError error;                    // rmse, psnr, max_abs at (max_x, max_y), mean_abs
  double tolerance = 0;                // per channel, absolute
  std::size_t pixels = 0, within = 0;  // a pixel is within when each channel differs by at most `tolerance`
  double fraction_within() const { return pixels ? double(within) / double(pixels) : 1.0; }
};

// InputError when the sizes differ.
ImageDiff diff_images(const Image& a, const Image& b, double tolerance);

// max over channels of |a - b|, divided by `full_scale` (the error shown at the top of the map; values above it
// are clamped) through the "inferno" colour map: black where equal, yellow-white at full_scale.
Image diff_heatmap(const Image& a, const Image& b, double full_scale);

}  // namespace phongcl
