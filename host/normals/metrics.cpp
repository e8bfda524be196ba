// Angular error and its summary statistics for the normal-weighting comparison (docs/NORMALS.md "Error metrics").
#include "normals/metrics.h"

#include <algorithm>
#include <cmath>

namespace phongcl {

double angular_error_deg(const glm::dvec3& a, const glm::dvec3& b) {
  return std::atan2(glm::length(glm::cross(a, b)), glm::dot(a, b)) * (180.0 / 3.14159265358979323846);
}

ErrorStats summarize_errors(std::vector<double> errors_deg) {
  ErrorStats s;
  std::vector<double> finite;
  finite.reserve(errors_deg.size());
  double sum = 0.0, sum2 = 0.0;
  for (const double e : errors_deg) {
    if (!std::isfinite(e)) {
      ++s.nan_count;
      continue;
    }
    finite.push_back(e);
    sum += e;
    sum2 += e * e;
    s.max = std::max(s.max, e);
  }
  s.count = finite.size();
  if (s.count == 0) return s;
  s.mean = sum / double(s.count);
  s.rms = std::sqrt(sum2 / double(s.count));
  const std::size_t rank = static_cast<std::size_t>(std::ceil(0.95 * double(s.count)));
  const auto nth = finite.begin() + static_cast<std::ptrdiff_t>(std::max<std::size_t>(rank, 1) - 1);
  std::nth_element(finite.begin(), nth, finite.end());
  s.p95 = *nth;
  return s;
}

}  // namespace phongcl
