// Comparison of linear RGB images: RMSE, PSNR, mean and max error with OIIO's ImageBufAlgo::compare, the
// contract's per-pixel tolerance count (abs + rel * |ref| per channel), and a heat-map difference image.
#include "image/image_compare.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include "core/error.h"

namespace phongcl {
namespace {

void check_same_size(const Image& a, const Image& b, const char* what) {
  PHONGCL_CHECK(a.rgb.size() == std::size_t(a.width) * std::size_t(a.height) * 3, "image pixel array mismatch");
  PHONGCL_CHECK(b.rgb.size() == std::size_t(b.width) * std::size_t(b.height) * 3, "image pixel array mismatch");
  // OIIO compares images of different sizes as if padded with black (OIIO 2.4): refuse instead.
  if (a.width != b.width || a.height != b.height)
    throw InputError(std::string(what) + ": image is " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                     " but the reference is " + std::to_string(b.width) + "x" + std::to_string(b.height));
}

// A read-only view of an Image as an OIIO buffer (no copy; compare never writes to it).
OIIO::ImageBuf wrap(const Image& image) {
  const OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
  return OIIO::ImageBuf(spec, const_cast<float*>(image.rgb.data()));
}

}  // namespace

ImageError compare_images(const Image& image, const Image& reference) {
  check_same_size(image, reference, "compare_images");
  ImageError e;
  if (image.rgb.empty()) return e;
  const OIIO::ImageBuf a = wrap(image), b = wrap(reference);
  // One thread: the sums are then formed in one fixed order and the result is reproducible. The fail and warn
  // thresholds are unused here (count_within is the tolerance test); set so high that nothing counts as failed.
  const float never = std::numeric_limits<float>::max();
  const OIIO::ImageBufAlgo::CompareResults r =
      OIIO::ImageBufAlgo::compare(a, b, never, never, OIIO::ROI(), /*nthreads=*/1);
  PHONGCL_CHECK(!r.error, "ImageBufAlgo::compare failed");
  e.rmse = r.rms_error;
  e.psnr = r.PSNR;  // 20 log10(1 / rmse): +inf for identical images
  e.max_abs = r.maxerror;
  e.mean_abs = r.meanerror;
  e.max_x = r.maxx;
  e.max_y = r.maxy;
  return e;
}

ToleranceResult count_within(const Image& image, const Image& reference, double abs_tol, double rel_tol) {
  check_same_size(image, reference, "count_within");
  ToleranceResult t;
  t.pixels = std::size_t(image.width) * std::size_t(image.height);
  for (std::size_t p = 0; p < t.pixels; ++p) {
    bool ok = true;
    for (int c = 0; c < 3; ++c) {
      const double a = image.rgb[p * 3 + c], r = reference.rgb[p * 3 + c];
      // Written as "<=" so a NaN on either side counts as outside.
      ok = ok && std::abs(a - r) <= abs_tol + rel_tol * std::abs(r);
    }
    t.within += ok;
  }
  return t;
}

// Heat map of x = scale * max_c |a - b|, clamped to [0, 1]: black -> red (x = 1/3) -> yellow (2/3) -> white (1),
// each primary ramping linearly in its third. Linear values, so a PNG of it looks as it does in an EXR viewer. A
// NaN difference shows white (the most alarming colour).
Image difference_image(const Image& image, const Image& reference, double scale) {
  check_same_size(image, reference, "difference_image");
  Image out(image.width, image.height);
  const std::size_t pixels = std::size_t(image.width) * std::size_t(image.height);
  for (std::size_t p = 0; p < pixels; ++p) {
    double d = 0.0;
    bool nan = false;
    for (int c = 0; c < 3; ++c) {
      const double diff = std::abs(double(image.rgb[p * 3 + c]) - reference.rgb[p * 3 + c]);
      if (std::isnan(diff)) nan = true;
      else d = std::max(d, diff);
    }
    double x = d * scale;
    x = nan ? 1.0 : (x > 0.0 ? std::min(x, 1.0) : 0.0);  // also 0 for 0 * inf and for a negative scale
    out.rgb[p * 3 + 0] = float(std::clamp(3.0 * x, 0.0, 1.0));
    out.rgb[p * 3 + 1] = float(std::clamp(3.0 * x - 1.0, 0.0, 1.0));
    out.rgb[p * 3 + 2] = float(std::clamp(3.0 * x - 2.0, 0.0, 1.0));
  }
  return out;
}

}  // namespace phongcl
