// A linear RGB float image (row 0 the top row), the output of every renderer.
#pragma once
#include <cstddef>
#include <vector>

namespace phongcl {

struct Image {
  int width = 0, height = 0;
  std::vector<float> rgb;  // width * height * 3, row-major, linear

  Image() = default;
  Image(int w, int h) : width(w), height(h), rgb(static_cast<std::size_t>(w) * h * 3, 0.0f) {}
  float* pixel(int x, int y) { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
  const float* pixel(int x, int y) const { return &rgb[(static_cast<std::size_t>(y) * width + x) * 3]; }
};

}  // namespace phongcl
