// Globally adaptive cubature in double over the unit square or cube, for the exact light integrals
// (reference/exact_lights.h, docs/SAMPLING.md "Exact references"): Genz and Malik's degree-7 rule with its embedded
// degree-5 rule on each region (17 points in 2D, 33 in 3D), |degree 7 - degree 5| as the region's error estimate,
// and the region of largest estimate halved next, along the axis of its largest fourth difference (the strategy of
// Genz and Malik 1980 and of Johnson's hcubature). The estimate is that of the degree-5 value, so for a smooth
// integrand it overstates the error of the degree-7 value that is returned. Two integrands at once: they share the
// evaluation points.
#pragma once
#include <array>
#include <functional>

namespace phongcl::ref {

struct CubatureResult {
  std::array<double, 2> value{0.0, 0.0};
  std::array<double, 2> error{0.0, 0.0};  // the summed error estimates of the leaves
  long evaluations = 0;
  bool converged = false;  // error[0] + error[1] <= abs_tol + rel_tol (|value[0]| + |value[1]|)
};

// f(x, out) writes the two integrands at x in [0,1]^dims (dims 2 or 3; out is zeroed before each call). Stops
// when error[0] + error[1] <= abs_tol + rel_tol (|value[0]| + |value[1]|), or before max_evaluations would be
// passed.
CubatureResult integrate_unit_cube(int dims, const std::function<void(const double* x, double* out)>& f,
                                   double rel_tol, double abs_tol, long max_evaluations);

}  // namespace phongcl::ref
