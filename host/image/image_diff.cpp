// Image difference statistics and heat map on ImageBufAlgo (image/image_diff.h).
#include "image/image_diff.h"

#include <OpenImageIO/imagebuf.h>
#include <OpenImageIO/imagebufalgo.h>

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace phongcl {
namespace {

OIIO::ImageBuf wrap(const Image& image) {
  OIIO::ImageSpec spec(image.width, image.height, 3, OIIO::TypeDesc::FLOAT);
  return OIIO::ImageBuf(spec, const_cast<float*>(image.rgb.data()));
}

void check_sizes(const Image& a, const Image& b) {
  // OIIO compares images of different sizes as if padded with black: refuse instead.
  if (a.width != b.width || a.height != b.height)
    throw InputError("the images differ in size: " + std::to_string(a.width) + "x" + std::to_string(a.height) +
                     " and " + std::to_string(b.width) + "x" + std::to_string(b.height));
}

// |a - b|, max over the channels: one channel per pixel.
OIIO::ImageBuf max_abs_diff(const Image& a, const Image& b) {
  const OIIO::ImageBuf ba = wrap(a), bb = wrap(b);
  OIIO::ImageBuf d = OIIO::ImageBufAlgo::absdiff(ba, bb);
  PHONGCL_CHECK(!d.has_error(), "ImageBufAlgo::absdiff: " + d.geterror());
  OIIO::ImageBuf m = OIIO::ImageBufAlgo::maxchan(d);
  PHONGCL_CHECK(!m.has_error(), "ImageBufAlgo::maxchan: " + m.geterror());
  return m;
}

}  // namespace

ImageDiff diff_images(const Image& a, const Image& b, double tolerance) {
  check_sizes(a, b);
  ImageDiff r;
  r.error = compare_images(a, b);
  r.tolerance = tolerance;
  const OIIO::ImageBuf m = max_abs_diff(a, b);
  r.pixels = std::size_t(a.width) * std::size_t(a.height);
  for (OIIO::ImageBuf::ConstIterator<float> it(m); !it.done(); ++it)
    if (it[0] <= tolerance) ++r.within;
  return r;
}

Image diff_heatmap(const Image& a, const Image& b, double full_scale) {
  check_sizes(a, b);
  PHONGCL_CHECK(full_scale > 0, "heat map scale must be positive");
  const OIIO::ImageBuf m = max_abs_diff(a, b);
  OIIO::ImageBuf scaled = OIIO::ImageBufAlgo::mul(m, static_cast<float>(1.0 / full_scale));
  OIIO::ImageBuf clamped = OIIO::ImageBufAlgo::clamp(scaled, 0.0f, 1.0f);
  OIIO::ImageBuf map = OIIO::ImageBufAlgo::color_map(clamped, 0, "inferno");
  PHONGCL_CHECK(!map.has_error(), "ImageBufAlgo::color_map: " + map.geterror());
  Image out(a.width, a.height);
  // color_map gives display values (its maps are perceptual, for viewing): store them linear so that the sRGB
  // writer of a PNG shows the map's own colours.
  map.get_pixels(OIIO::ROI(0, a.width, 0, a.height, 0, 1, 0, 3), OIIO::TypeDesc::FLOAT, out.rgb.data());
  for (float& v : out.rgb) {
    const double s = std::clamp(static_cast<double>(v), 0.0, 1.0);
    v = static_cast<float>(s <= 0.04045 ? s / 12.92 : std::pow((s + 0.055) / 1.055, 2.4));
  }
  return out;
}

}  // namespace phongcl
