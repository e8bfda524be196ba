// Globally adaptive Genz-Malik cubature (reference/adaptive_cubature.h).
#include "reference/adaptive_cubature.h"

#include <cmath>
#include <queue>
#include <vector>

#include "core/error.h"

namespace phongcl::ref {

namespace {

// Genz and Malik 1980, "An adaptive algorithm for numerical integration over an n-dimensional rectangular region",
// J. Comput. Appl. Math. 6(4): a degree-7 rule with an embedded degree-5 rule, 2^d + 2d^2 + 2d + 1 points.
const double kLambda2 = std::sqrt(9.0 / 70.0), kLambda4 = std::sqrt(9.0 / 10.0), kLambda5 = std::sqrt(9.0 / 19.0);

struct Region {
  std::array<double, 3> center{0.5, 0.5, 0.5}, half{0.5, 0.5, 0.5};
  std::array<double, 2> value{0, 0}, error{0, 0};
  int split_axis = 0;
  double priority = 0.0;  // error[0] + error[1]
  bool operator<(const Region& o) const { return priority < o.priority; }
};

class Rule {
 public:
  Rule(int dims, const std::function<void(const double*, double*)>& f) : dims_(dims), f_(f) {
    const double d = dims;
    w1_ = (12824.0 - 9120.0 * d + 400.0 * d * d) / 19683.0;
    w2_ = 980.0 / 6561.0;
    w3_ = (1820.0 - 400.0 * d) / 19683.0;
    w4_ = 200.0 / 19683.0;
    w5_ = 6859.0 / 19683.0 / std::ldexp(1.0, dims);
    v1_ = (729.0 - 950.0 * d + 50.0 * d * d) / 729.0;
    v2_ = 245.0 / 486.0;
    v3_ = (265.0 - 100.0 * d) / 1458.0;
    v4_ = 25.0 / 729.0;
  }
  long evaluations() const { return evaluations_; }

  // The degree-7 value, |degree 7 - degree 5| as the error, and the axis of the largest fourth difference.
  void apply(Region& r) {
    const int d = dims_;
    std::array<double, 2> f0 = eval(r.center.data());
    std::array<double, 2> s2{0, 0}, s3{0, 0}, s4{0, 0}, s5{0, 0};
    double worst = -1.0;
    for (int i = 0; i < d; ++i) {
      std::array<double, 2> a2 = offset1(r, i, kLambda2), a3 = offset1(r, i, kLambda4);
      // Fourth difference along axis i (both components), to choose where to split.
      double diff = 0.0;
      for (int k = 0; k < 2; ++k) {
        s2[k] += a2[k];
        s3[k] += a3[k];
        diff += std::abs(a2[k] - 2.0 * f0[k] - (kLambda2 * kLambda2 / (kLambda4 * kLambda4)) * (a3[k] - 2.0 * f0[k]));
      }
      if (diff > worst) {
        worst = diff;
        r.split_axis = i;
      }
    }
    double x[3];
    for (int i = 0; i < d; ++i)
      for (int j = i + 1; j < d; ++j)
        for (int si = -1; si <= 1; si += 2)
          for (int sj = -1; sj <= 1; sj += 2) {
            for (int k = 0; k < 3; ++k) x[k] = r.center[k];
            x[i] += si * kLambda4 * r.half[i];
            x[j] += sj * kLambda4 * r.half[j];
            add(s4, eval(x));
          }
    for (int corner = 0; corner < (1 << d); ++corner) {
      for (int k = 0; k < 3; ++k) x[k] = r.center[k];
      for (int i = 0; i < d; ++i) x[i] += ((corner >> i) & 1 ? 1.0 : -1.0) * kLambda5 * r.half[i];
      add(s5, eval(x));
    }
    double volume = 1.0;
    for (int i = 0; i < d; ++i) volume *= 2.0 * r.half[i];
    for (int k = 0; k < 2; ++k) {
      const double r7 = w1_ * f0[k] + w2_ * s2[k] + w3_ * s3[k] + w4_ * s4[k] + w5_ * s5[k];
      const double r5 = v1_ * f0[k] + v2_ * s2[k] + v3_ * s3[k] + v4_ * s4[k];
      r.value[k] = volume * r7;
      r.error[k] = volume * std::abs(r7 - r5);
    }
    r.priority = r.error[0] + r.error[1];
  }

 private:
  std::array<double, 2> eval(const double* x) {
    double out[2] = {0.0, 0.0};
    f_(x, out);
    ++evaluations_;
    return {out[0], out[1]};
  }
  static void add(std::array<double, 2>& s, const std::array<double, 2>& v) {
    s[0] += v[0];
    s[1] += v[1];
  }
  // f(c + lambda h_i e_i) + f(c - lambda h_i e_i).
  std::array<double, 2> offset1(const Region& r, int i, double lambda) {
    double x[3] = {r.center[0], r.center[1], r.center[2]};
    x[i] = r.center[i] + lambda * r.half[i];
    std::array<double, 2> s = eval(x);
    x[i] = r.center[i] - lambda * r.half[i];
    add(s, eval(x));
    return s;
  }

  int dims_;
  const std::function<void(const double*, double*)>& f_;
  double w1_, w2_, w3_, w4_, w5_, v1_, v2_, v3_, v4_;
  long evaluations_ = 0;
};

}  // namespace

CubatureResult integrate_unit_cube(int dims, const std::function<void(const double*, double*)>& f, double rel_tol,
                                   double abs_tol, long max_evaluations) {
  PHONGCL_CHECK(dims == 2 || dims == 3, "integrate_unit_cube: dims must be 2 or 3");
  Rule rule(dims, f);
  const long per_region = (1L << dims) + 2L * dims * dims + 2L * dims + 1;
  std::priority_queue<Region> leaves;
  std::array<double, 2> total{0, 0}, error{0, 0};
  auto push = [&](Region r) {
    rule.apply(r);
    for (int k = 0; k < 2; ++k) {
      total[k] += r.value[k];
      error[k] += r.error[k];
    }
    leaves.push(r);
  };
  auto done = [&]() {
    return error[0] + error[1] <= abs_tol + rel_tol * (std::abs(total[0]) + std::abs(total[1]));
  };
  Region root;
  if (dims == 2) root.center[2] = root.half[2] = 0.0;
  push(root);
  while (!done() && rule.evaluations() + 2 * per_region <= max_evaluations) {
    const Region r = leaves.top();
    leaves.pop();
    for (int k = 0; k < 2; ++k) {
      total[k] -= r.value[k];
      error[k] -= r.error[k];
    }
    // Halve along the axis where the integrand's fourth difference is largest.
    for (int side = -1; side <= 1; side += 2) {
      Region child = r;
      child.half[r.split_axis] = r.half[r.split_axis] / 2;
      child.center[r.split_axis] = r.center[r.split_axis] + side * child.half[r.split_axis];
      push(child);
    }
  }
  // Running sums drift by rounding as leaves come and go: add the leaves up again.
  total = {0, 0};
  error = {0, 0};
  for (; !leaves.empty(); leaves.pop()) {
    const Region& r = leaves.top();
    for (int k = 0; k < 2; ++k) {
      total[k] += r.value[k];
      error[k] += r.error[k];
    }
  }
  CubatureResult out;
  out.value = total;
  out.error = error;
  out.evaluations = rule.evaluations();
  out.converged = done();
  return out;
}

}  // namespace phongcl::ref
