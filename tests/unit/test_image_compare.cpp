// Tests of image comparison (image/image_compare.h): OIIO-based error metrics, the per-pixel tolerance count and
// the difference heat map.
#include <gtest/gtest.h>

#include <cmath>

#include "core/error.h"
#include "image/image_compare.h"

namespace phongcl {
namespace {

Image pattern(int w, int h) {
  Image img(w, h);
  for (std::size_t i = 0; i < img.rgb.size(); ++i) img.rgb[i] = float(i % 17) / 16.0f;
  return img;
}

TEST(ImageCompare, IdenticalImagesHaveNoError) {
  const Image a = pattern(9, 7);
  const ImageError e = compare_images(a, a);
  EXPECT_EQ(e.rmse, 0.0);
  EXPECT_EQ(e.max_abs, 0.0);
  EXPECT_EQ(e.mean_abs, 0.0);
  EXPECT_TRUE(std::isinf(e.psnr) && e.psnr > 0.0);  // 20 log10(1 / 0)
  EXPECT_EQ(count_within(a, a, 0.0, 0.0).within, 63u);
}

TEST(ImageCompare, OnePixelDifference) {
  const Image ref = pattern(8, 5);
  Image img = ref;
  img.pixel(3, 2)[1] += 0.25f;  // exact in float: the pattern values are multiples of 1/16
  const ImageError e = compare_images(img, ref);
  EXPECT_DOUBLE_EQ(e.max_abs, 0.25);
  EXPECT_EQ(e.max_x, 3);
  EXPECT_EQ(e.max_y, 2);
  const double n = 8 * 5 * 3;  // OIIO averages over every channel of every pixel
  EXPECT_NEAR(e.mean_abs, 0.25 / n, 1e-12);
  EXPECT_NEAR(e.rmse, std::sqrt(0.0625 / n), 1e-12);
  EXPECT_NEAR(e.psnr, 20.0 * std::log10(1.0 / e.rmse), 1e-9);
  const ToleranceResult t = count_within(img, ref, 0.1, 0.0);
  EXPECT_EQ(t.pixels, 40u);
  EXPECT_EQ(t.within, 39u);
  EXPECT_DOUBLE_EQ(t.fraction_within(), 39.0 / 40.0);
}

TEST(ImageCompare, SizeMismatchThrows) {
  const Image a = pattern(8, 5), b = pattern(5, 8);
  EXPECT_THROW(compare_images(a, b), InputError);
  EXPECT_THROW(count_within(a, b, 1.0, 1.0), InputError);
  EXPECT_THROW(difference_image(a, b, 1.0), InputError);
}

TEST(ImageCompare, ToleranceIsAbsPlusRelativePerChannel) {
  Image ref(5, 1), img(5, 1);
  for (float& v : ref.rgb) v = 1.0f;
  img.rgb = ref.rgb;
  // abs 0.01 + rel 0.1 * |1| = 0.11 per channel.
  img.pixel(0, 0)[0] = 1.1f;   // |d| = 0.1 <= 0.11: within
  img.pixel(1, 0)[1] = 1.2f;   // 0.2: outside
  img.pixel(2, 0)[2] = 0.9f;   // 0.1: within (below the reference)
  img.pixel(3, 0)[0] = NAN;    // NaN is never within
  ref.pixel(4, 0)[2] = -2.0f;  // |ref| = 2: limit 0.21; img 1.0 differs by 3: outside
  const ToleranceResult t = count_within(img, ref, 0.01, 0.1);
  EXPECT_EQ(t.pixels, 5u);
  EXPECT_EQ(t.within, 2u);
  EXPECT_EQ(count_within(img, ref, 0.0, 0.0).within, 0u);
}

TEST(ImageCompare, DifferenceHeatMap) {
  Image ref(5, 1), img(5, 1);
  const float d[5] = {0.0f, 1.0f / 6.0f, 1.0f / 3.0f, 2.0f / 3.0f, 5.0f};
  for (int x = 0; x < 5; ++x) img.pixel(x, 0)[x % 3] = d[x];  // the difference sits in one channel
  const Image h = difference_image(img, ref, 1.0);
  auto expect_rgb = [&](int x, float r, float g, float b) {
    EXPECT_NEAR(h.pixel(x, 0)[0], r, 1e-6) << x;
    EXPECT_NEAR(h.pixel(x, 0)[1], g, 1e-6) << x;
    EXPECT_NEAR(h.pixel(x, 0)[2], b, 1e-6) << x;
  };
  expect_rgb(0, 0, 0, 0);     // black
  expect_rgb(1, 0.5f, 0, 0);  // half-way to red
  expect_rgb(2, 1, 0, 0);     // red
  expect_rgb(3, 1, 1, 0);     // yellow
  expect_rgb(4, 1, 1, 1);     // white (clamped)
  const Image scaled = difference_image(img, ref, 2.0);  // 1/6 * 2 = 1/3: red
  EXPECT_NEAR(scaled.pixel(1, 0)[0], 1.0f, 1e-6);
  EXPECT_NEAR(scaled.pixel(1, 0)[1], 0.0f, 1e-6);
}

}  // namespace
}  // namespace phongcl
