// Error metrics of the normal-weighting comparison (docs/NORMALS.md "Error metrics"): the angle between
// two normals as atan2(|a x b|, a . b) in double (acos loses about 1e-6 degrees near zero) and its summary.
#pragma once
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

namespace phongcl {

// Degrees in [0, 180]; NaN when either vector has a NaN component. Not meaningful for zero vectors (the caller
// counts those separately).
double angular_error_deg(const glm::dvec3& a, const glm::dvec3& b);

struct ErrorStats {
  std::size_t count = 0;       // finite errors summarised
  std::size_t nan_count = 0;   // normals with a NaN or infinite component
  std::size_t zero_count = 0;  // zero-length normals
  double mean = 0.0, rms = 0.0, p95 = 0.0, max = 0.0;  // degrees, over the finite errors
};

// Summary of errors in degrees; NaN entries are counted in nan_count and left out. p95 is the nearest-rank 95th
// percentile (the ceil(0.95 n)-th smallest). Sums in input order (deterministic).
ErrorStats summarize_errors(std::vector<double> errors_deg);

}  // namespace phongcl
