// The per-face arithmetic of every vertex-normal weighting (docs/FORMAT.md "Vertex normals"), scalar and inline:
// unit face normal, the format's degeneracy test and the three corner weights, in double, from the face's own edges
// (a local origin at its first vertex: absolute coordinates never enter a cross product), and unit_or_zero. The
// render path (mesh/vertex_normals.cpp) runs it one face at a time. The comparison tool's vectorised block loops
// (normals/face_block.cpp) inline the same functions, which are straight-line code with selects only, so that a
// compiler can vectorise them without changing a bit (tests/unit/test_normals_fast.cpp checks both paths agree).
#pragma once
#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace phongcl::face_weights {


using glm::dvec3;

// Edges whose largest component lies in [2^-100, 2^100] are computed directly: no product of squared edge lengths
// used below (Max: |e1|²|e2|²|e3|² ≈ m⁶ ≤ 2^600) can overflow or underflow. Outside, the face is scaled by an exact
// power of two first (face_kernel).
inline constexpr double kernel_small = 0x1p-100, kernel_large = 0x1p100;
// docs/FORMAT.md: degenerate when |c| <= 1e-12 |e1| |e2|, tested squared.
inline constexpr double degenerate_ratio_sq = 1e-24;

// atan2(y, x) for y > 0 (the corner angle from |e1 x e2| and e1 . e2): Cephes' atan (Moshier; rational 4/5
// approximation on |t| <= 0.66, relative error about 1e-16) after folding into [0, 1] by swapping y and |x|. Written
// without branches (selects only) so that the face loop vectorises; libm's atan2 with its unpredictable branches
// made the angle weighting four times slower than the uniform one. The result is within a few ulps of atan2.
// In three steps so that the face kernel can share its divisions between corners (angle_divide, angle_weights):
// atan_fold gives the folded argument t = num / den, atan_rational the rational's p and q at t, atan_finish the
// angle from t and p / q.
// Cephes' constants: pi/2 in double and the low bits it misses.
inline constexpr double atan_pi_2 = 1.57079632679489661923, atan_morebits = 6.123233995736765886130e-17;
static_assert(0.5 * atan_pi_2 == 0.78539816339744830962, "halving is exact: double(pi/2) / 2 is double(pi/4)");
struct AtanFold {
  double num, den;  // den >= y > 0
  double offset;    // pi/4 when the argument was reduced (see below), else 0
  bool swap, negative;
};
[[gnu::always_inline]] inline AtanFold atan_fold(double y, double x) {
  // Every operation runs unconditionally and is then selected: a conditional floating-point operation "could trap"
  // (GCC's default -ftrapping-math) and would stop the if-conversion that the vectoriser needs.
  AtanFold a;
  const double ax = std::fabs(x);
  a.swap = y > ax;
  const double lo = a.swap ? ax : y, hi = a.swap ? y : ax;
  // t = lo / hi in [0, 1]; above 0.66 use atan(t) = pi/4 + atan((lo - hi) / (lo + hi)).
  const double hi66 = 0.66 * hi, diff = lo - hi, sum = lo + hi;
  const bool reduce = lo > hi66;
  a.num = reduce ? diff : lo;
  a.den = reduce ? sum : hi;
  a.offset = reduce ? 0.5 * atan_pi_2 + 0.5 * atan_morebits : 0.0;  // pi/4 and its low bits
  a.negative = x < 0.0;
  return a;
}
[[gnu::always_inline]] inline void atan_rational(double t, double& p, double& q) {
  const double z = t * t;
  p = z * ((((-8.750608600031904122785e-1 * z - 1.615753718733365076637e1) * z - 7.500855792314704667340e1) * z -
            1.228866684490136173410e2) * z - 6.485021904942025371773e1);
  // q >= 194.55 (z >= 0) and < 460 (z <= 0.66^2): a product of three q never over- or underflows.
  q = ((((z + 2.485846490142306297962e1) * z + 1.650270098316988542046e2) * z + 4.328810604912902668951e2) * z +
       4.853903996359136964868e2) * z + 1.945506571482613964425e2;
}
[[gnu::always_inline]] inline double atan_finish(const AtanFold& a, double t, double p_over_q) {
  constexpr double pi = 3.14159265358979323846, pi_2 = atan_pi_2, morebits = atan_morebits;
  const double a0 = t + t * p_over_q;
  const double a1 = a0 + a.offset;
  const double a1s = (pi_2 - a1) + morebits;  // atan(y/|x|) = pi/2 - atan(|x|/y)
  const double a2 = a.swap ? a1s : a1;
  const double a2n = (pi - a2) + 2.0 * morebits;
  return a.negative ? a2n : a2;
}
inline double corner_angle(double y, double x) {
  const AtanFold a = atan_fold(y, x);
  const double t = a.num / a.den;
  double p, q;
  atan_rational(t, p, q);
  return atan_finish(a, t, p / q);
}

struct FaceResult {
  dvec3 normal{0.0};        // unit, or zero when degenerate
  double w[3] = {0, 0, 0};  // weights at corners 0, 1, 2 (0 when degenerate)
  bool degenerate = true;
};

// face_core (below) in stages: the block loop of the angle weighting runs them as separate loops, which keeps the
// out-of-order core busy across faces instead of waiting on one face's chain of divisions (same operations, same
// bits). face_cross: c = e1 x e2, len = |c| (1 for a degenerate face), okd = 1 or 0, |e1|², |e2|²; returns ok.
[[gnu::always_inline]] inline bool face_cross(double e1x, double e1y, double e1z, double e2x, double e2y, double e2z,
                                              double& cx, double& cy, double& cz, double& len, double& okd,
                                              double& a2, double& b2) {
  cx = e1y * e2z - e1z * e2y;
  cy = e1z * e2x - e1x * e2z;
  cz = e1x * e2y - e1y * e2x;
  const double cc = cx * cx + cy * cy + cz * cz;
  a2 = e1x * e1x + e1y * e1y + e1z * e1z;
  b2 = e2x * e2x + e2y * e2y + e2z * e2z;
  const bool ok = (cc > degenerate_ratio_sq * a2 * b2) & (cc <= 1.7976931348623157e308);  // NaN and inf fail
  okd = ok ? 1.0 : 0.0;
  // |c|, or 1 for a degenerate face. A select, not cc * okd + (1 - okd): GCC if-converts that into two square roots
  // (of cc and of cc * 0 + 1, which it may not fold), and the angle loop then spends 25 more divider cycles per
  // 8 faces; sqrt(1) folds to 1.
  len = std::sqrt(ok ? cc : 1.0);
  return ok;
}
// The unit normal c * inv (inv = 1 / |c|), masked by multiplication, not selects: GCC sinks a selected operand's
// computation into a branch, and a conditional division "could trap" (-ftrapping-math), which stops the vectoriser.
// A degenerate face's normal is then +-0 (compares equal to zero everywhere).
[[gnu::always_inline]] inline void face_unit(double cx, double cy, double cz, double inv, double okd, double& nx,
                                             double& ny, double& nz) {
  nx = cx * inv * okd;
  ny = cy * inv * okd;
  nz = cz * inv * okd;
}

// The dot products of the angle weighting's corners 0 and 1 (|e1 x e2| is the same 2 * area at every corner;
// only the dot products differ). e3 = p2 - p1 = e2 - e1.
[[gnu::always_inline]] inline void angle_dots(double e1x, double e1y, double e1z, double e2x, double e2y, double e2z,
                                              double& d0, double& d1) {
  const double e3x = e2x - e1x, e3y = e2y - e1y, e3z = e2z - e1z;
  d0 = e1x * e2x + e1y * e2y + e1z * e2z;
  d1 = -(e1x * e3x + e1y * e3y + e1z * e3z);
}

// The angle weighting's first division, shared by 1 / |c| and the folded atan arguments of corners 0 and 1:
// r = 1 / (len den0 den1), inv = den0 den1 r, t_k = num_k den_j len r. Each result is within 3 ulps (it moves a
// unit normal's length, not its direction, and an angle by about 1 ulp). In range: len >= 2^-240 for a face that
// is not degenerate (edges >= 2^-100, |c| > 1e-12 |e1| |e2|) and 1 otherwise, den_k >= len, len <= 2^202 and
// den_k <= 2^203, so the product lies in [2^-720, 2^608].
[[gnu::always_inline]] inline void angle_divide(double len, const AtanFold& f0, const AtanFold& f1, double& inv,
                                                double& t0, double& t1) {
  const double dd = f0.den * f1.den;
  const double r = 1.0 / (len * dd);
  const double lr = len * r;
  inv = dd * r;
  t0 = f0.num * (f1.den * lr);
  t1 = f1.num * (f0.den * lr);
}

// Corners 0 and 1 through the atan, their rationals p_k / q_k sharing the second division (q_k in [194, 460], so the
// product is safe; each quotient is then within 2 ulps, which moves an angle by about 1 ulp); corner 2 as
// pi - v0 - v1 (the angles of a triangle sum to pi): 2 divisions per face (with angle_divide) instead of 6. Its
// absolute error is a few ulps of pi (< 1e-15 rad), negligible against the about 2 pi of weight around a vertex;
// clamped at 0 for a needle whose third angle is below that.
[[gnu::always_inline]] inline void angle_weights(const AtanFold& f0, double t0, double p0, double q0,
                                                 const AtanFold& f1, double t1, double p1, double q1, double& v0,
                                                 double& v1, double& v2) {
  const double s = 1.0 / (q0 * q1);
  v0 = atan_finish(f0, t0, p0 * (q1 * s));
  v1 = atan_finish(f1, t1, p1 * (q0 * s));
  constexpr double pi_hi = 3.14159265358979311600e+00, pi_lo = 1.22464679914735317723e-16;  // pi = hi + lo
  const double rest = ((pi_hi - v0) - v1) + pi_lo;
  v2 = rest > 0.0 ? rest : 0.0;
}

// A weight that overflows (Max at a needle with an edge near underflow) drops the face out: 0, never inf or NaN.
[[gnu::always_inline]] inline double masked_weight(double v, double okd) {
  constexpr double big = 1.7976931348623157e308;
  return (v <= big ? v : 0.0) * okd;
}

// The per-face arithmetic on edges e1 = p1 - p0, e2 = p2 - p0 in the direct range: straight-line code with selects
// only, inlined into the scalar face_kernel below and into the comparison tool's vectorised block loops, so every
// path gives the same bits (always inlined: a call in the block loop would stop its vectorisation). Returns false
// when the face is degenerate (normal and weights then 0).
template <NormalWeighting W>
[[gnu::always_inline]] inline bool face_core(double e1x, double e1y, double e1z, double e2x, double e2y, double e2z,
                                             double& nx, double& ny, double& nz, double& w0, double& w1,
                                             double& w2) {
  double cx, cy, cz, len, okd, a2, b2;
  const bool ok = face_cross(e1x, e1y, e1z, e2x, e2y, e2z, cx, cy, cz, len, okd, a2, b2);
  double v0 = 1.0, v1 = 1.0, v2 = 1.0;
  if constexpr (W == NormalWeighting::angle) {
    double d0, d1, inv, t0, t1, p0, q0, p1, q1;
    angle_dots(e1x, e1y, e1z, e2x, e2y, e2z, d0, d1);
    const AtanFold f0 = atan_fold(len, d0), f1 = atan_fold(len, d1);
    angle_divide(len, f0, f1, inv, t0, t1);
    face_unit(cx, cy, cz, inv, okd, nx, ny, nz);
    atan_rational(t0, p0, q0);
    atan_rational(t1, p1, q1);
    angle_weights(f0, t0, p0, q0, f1, t1, p1, q1, v0, v1, v2);
  } else {
    face_unit(cx, cy, cz, 1.0 / len, okd, nx, ny, nz);
  }
  if constexpr (W == NormalWeighting::area) {
    v0 = v1 = v2 = len;
  } else if constexpr (W == NormalWeighting::max) {
    // |e1 x e2| / (|a|² |b|²) with the corner's two edges (Max 1999), one division for all three corners.
    const double e3x = e2x - e1x, e3y = e2y - e1y, e3z = e2z - e1z;
    const double c2 = e3x * e3x + e3y * e3y + e3z * e3z;
    const double prod = a2 * b2 * c2;
    const double r = len / (prod + (1.0 - okd));  // a degenerate face's prod may be 0
    v0 = r * c2;
    v1 = r * b2;
    v2 = r * a2;
  }
  w0 = masked_weight(v0, okd);
  w1 = masked_weight(v1, okd);
  w2 = masked_weight(v2, okd);
  return ok;
}

// The kernel for one face, any coordinates: the direct range through face_core; outside it the edges are scaled by
// an exact power of two 2^-k (so normals and angles are those of the scaled face, bit for bit), area weights
// multiplied by 2^(2k) and Max weights divided by it; weights that over- or underflow become 0 (the face drops out,
// never a NaN), and non-finite coordinates make the face degenerate.
template <NormalWeighting W>
inline FaceResult face_kernel(const dvec3& p0, const dvec3& p1, const dvec3& p2) {
  FaceResult r;
  dvec3 e1 = p1 - p0, e2 = p2 - p0;
  const double m = std::max({std::fabs(e1.x), std::fabs(e1.y), std::fabs(e1.z), std::fabs(e2.x), std::fabs(e2.y),
                             std::fabs(e2.z)});
  double scale2 = 1.0;
  if (!(m >= kernel_small && m <= kernel_large)) {
    if (!(m > 0.0) || !std::isfinite(m)) return r;
    int k = 0;
    std::frexp(m, &k);  // m = f * 2^k, f in [0.5, 1)
    e1 = dvec3(std::ldexp(e1.x, -k), std::ldexp(e1.y, -k), std::ldexp(e1.z, -k));
    e2 = dvec3(std::ldexp(e2.x, -k), std::ldexp(e2.y, -k), std::ldexp(e2.z, -k));
    scale2 = std::ldexp(1.0, 2 * k);
  }
  r.degenerate = !face_core<W>(e1.x, e1.y, e1.z, e2.x, e2.y, e2.z, r.normal.x, r.normal.y, r.normal.z, r.w[0],
                               r.w[1], r.w[2]);
  if (scale2 != 1.0) {
    for (double& w : r.w) {
      if constexpr (W == NormalWeighting::area) w *= scale2;
      if constexpr (W == NormalWeighting::max) w /= scale2;
      if (!std::isfinite(w)) w = 0.0;
    }
  }
  return r;
}

inline FaceResult face_kernel(NormalWeighting w, const dvec3& p0, const dvec3& p1, const dvec3& p2) {
  switch (w) {
    case NormalWeighting::uniform: return face_kernel<NormalWeighting::uniform>(p0, p1, p2);
    case NormalWeighting::area: return face_kernel<NormalWeighting::area>(p0, p1, p2);
    case NormalWeighting::angle: return face_kernel<NormalWeighting::angle>(p0, p1, p2);
    case NormalWeighting::max: return face_kernel<NormalWeighting::max>(p0, p1, p2);
    case NormalWeighting::file: break;
  }
  return FaceResult{};
}

// normalize() that never makes NaN: zero (or non-finite) gives exactly zero; tiny or huge sums are scaled by an
// exact power of two first so the squared length cannot under- or overflow. v * (1 / |v|): one division instead of
// three (the division unit bounds the batched loop), each component within 1.5 ulps of v_i / |v|.
inline dvec3 unit_or_zero(const dvec3& v) {
  const double m = std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)});
  if (!(m > 0.0) || !std::isfinite(m)) return dvec3(0.0);
  // The comparison tool's batched unit_or_zero_all does the same operations, so every path keeps the same bits.
  if (m >= 0x1p-500 && m <= 0x1p500) [[likely]]
    return v * (1.0 / std::sqrt(glm::dot(v, v)));
  int k = 0;
  std::frexp(m, &k);
  const dvec3 s(std::ldexp(v.x, -k), std::ldexp(v.y, -k), std::ldexp(v.z, -k));
  return s * (1.0 / std::sqrt(glm::dot(s, s)));
}

}  // namespace phongcl::face_weights
