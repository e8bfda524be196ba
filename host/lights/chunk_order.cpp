// The spread visiting order of a light's sample chunks (lights/chunk_order.h).
#include "lights/chunk_order.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numeric>

#include "lights/sampling.h"

namespace phongcl {

std::vector<std::uint32_t> spread_chunk_order(const std::vector<glm::dvec3>& centroids, const glm::dvec3& lo,
                                              const glm::dvec3& hi) {
  const std::size_t n = centroids.size();
  std::vector<std::uint32_t> order(n);
  std::iota(order.begin(), order.end(), 0u);
  if (n <= 2 || n > 4096) return order;
  // The axes with an extent, largest first: Sobol dimension d goes to axes[d].
  std::array<int, 3> axes = {0, 1, 2};
  std::stable_sort(axes.begin(), axes.end(), [&](int a, int b) { return hi[a] - lo[a] > hi[b] - lo[b]; });
  int dims = 0;
  while (dims < 3 && hi[axes[dims]] - lo[axes[dims]] > 0) ++dims;
  if (dims == 0) return order;
  std::vector<std::array<double, 3>> u(n);
  for (std::size_t i = 0; i < n; ++i)
    for (int d = 0; d < dims; ++d) {
      const int a = axes[d];
      u[i][d] = (centroids[i][a] - lo[a]) / (hi[a] - lo[a]);
    }
  // Sobol points of a 2^j prefix lie on multiples of 2^-j, the borders of the cells they stratify: a shift by half
  // a step of the finest level used (2^b >= n) moves them into the cells, so a regular grid of chunk centroids is
  // matched cell for cell instead of by the ties of centroid jitter.
  int bits = 0;
  while ((std::size_t(1) << bits) < n) ++bits;
  const double shift = std::ldexp(0.5, -bits);
  std::vector<char> used(n, 0);
  for (std::size_t k = 0; k < n; ++k) {
    std::array<double, 3> q{};
    for (int d = 0; d < dims; ++d)
      q[d] = std::ldexp(
                 static_cast<double>(sobol_unscrambled(static_cast<std::uint32_t>(d), static_cast<std::uint32_t>(k))),
                 -32) +
             shift;
    std::size_t best = n;
    double best_d2 = std::numeric_limits<double>::infinity();
    for (std::size_t i = 0; i < n; ++i) {
      if (used[i]) continue;
      double d2 = 0;
      for (int d = 0; d < dims; ++d) d2 += (u[i][d] - q[d]) * (u[i][d] - q[d]);
      if (d2 < best_d2) {
        best_d2 = d2;
        best = i;
      }
    }
    used[best] = 1;
    order[k] = static_cast<std::uint32_t>(best);
  }
  return order;
}

}  // namespace phongcl
