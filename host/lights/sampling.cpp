// Point sets for sampled lights: SplitMix64, grid, stratified, random, Halton and Owen-scrambled Sobol patterns in
// [0,1)^2, [0,1)^3 and the unit ball, exactly as docs/FORMAT.md "Sampling patterns" fixes them (docs/SAMPLING.md).
#include "lights/sampling.h"

#include <array>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace phongcl {

namespace {

// ---- Sobol direction numbers ------------------------------------------------------------------------------------
// Joe & Kuo, "Constructing Sobol sequences with better two-dimensional projections", SIAM J. Sci. Comput. 30 (2008),
// file new-joe-kuo-6.21201. Dimension 1 (index 0) is van der Corput; the file's lines for dimensions 2 and 3 are
// "2 1 0 1" (s = 1, a = 0, m = {1}) and "3 2 1 1 3" (s = 2, a = 1, m = {1, 3}).
using DirectionNumbers = std::array<std::uint32_t, 32>;  // V_1 .. V_32, stored at [0] .. [31]

// The recurrence of Joe & Kuo (2008), eq. (3) written on V_k = m_k << (32 - k):
//   V_k = V_{k-s} ^ (V_{k-s} >> s) ^ XOR_{j=1..s-1} a_j V_{k-j},  a_j the j-th of the s-1 bits of a (MSB first).
constexpr DirectionNumbers make_direction_numbers(unsigned s, unsigned a, std::array<std::uint32_t, 2> m) {
  DirectionNumbers v{};
  for (unsigned k = 1; k <= s; ++k) v[k - 1] = m[k - 1] << (32 - k);
  for (unsigned k = s + 1; k <= 32; ++k) {
    std::uint32_t x = v[k - s - 1] ^ (v[k - s - 1] >> s);
    for (unsigned j = 1; j < s; ++j)
      if ((a >> (s - 1 - j)) & 1u) x ^= v[k - j - 1];
    v[k - 1] = x;
  }
  return v;
}

constexpr DirectionNumbers make_van_der_corput() {
  DirectionNumbers v{};
  for (unsigned k = 0; k < 32; ++k) v[k] = 1u << (31 - k);
  return v;
}

constexpr std::array<DirectionNumbers, 3> sobol_directions = {
    make_van_der_corput(),
    make_direction_numbers(1, 0, {1, 0}),
    make_direction_numbers(2, 1, {1, 3}),
};

// Published values (Joe & Kuo's file, checked in tests/unit/test_sampling.cpp as sequence values too).
static_assert(sobol_directions[1][1] == 0xC0000000u && sobol_directions[1][2] == 0xA0000000u);
static_assert(sobol_directions[2][1] == 0xC0000000u && sobol_directions[2][2] == 0x60000000u);

constexpr std::uint32_t reverse_bits(std::uint32_t x) {
  x = ((x >> 1) & 0x55555555u) | ((x & 0x55555555u) << 1);
  x = ((x >> 2) & 0x33333333u) | ((x & 0x33333333u) << 2);
  x = ((x >> 4) & 0x0F0F0F0Fu) | ((x & 0x0F0F0F0Fu) << 4);
  x = ((x >> 8) & 0x00FF00FFu) | ((x & 0x00FF00FFu) << 8);
  return (x >> 16) | (x << 16);
}

constexpr double two_pow_minus_32 = 0x1.0p-32;

// k for the square grid, the box lattice and the sphere lattice (docs/FORMAT.md "Sampling patterns").
std::uint32_t grid_k2(std::uint32_t n) {
  return static_cast<std::uint32_t>(std::max(1L, std::lround(std::sqrt(static_cast<double>(n)))));
}
std::uint32_t grid_k3(std::uint32_t n) {
  return static_cast<std::uint32_t>(std::max(1L, std::lround(std::cbrt(static_cast<double>(n)))));
}
std::uint32_t ball_k(std::uint32_t n) {
  return static_cast<std::uint32_t>(
      std::max(1L, std::lround(std::cbrt(6.0 * static_cast<double>(n) / std::numbers::pi))));
}

// Sobol points i = 0 .. n-1 in `dims` dimensions, each dimension Owen-scrambled with the top 32 bits of the
// generator's outputs 1 .. dims (drawn first, in dimension order).
template <int Dims>
std::vector<glm::vec<Dims, double>> sobol_points(std::uint32_t n, SplitMix64& rng) {
  std::array<std::uint32_t, Dims> seeds{};
  for (int d = 0; d < Dims; ++d) seeds[d] = static_cast<std::uint32_t>(rng.next() >> 32);
  std::vector<glm::vec<Dims, double>> points(n);
  for (std::uint32_t i = 0; i < n; ++i)
    for (int d = 0; d < Dims; ++d)
      points[i][d] = static_cast<double>(owen_scramble(sobol_unscrambled(d, i), seeds[d])) * two_pow_minus_32;
  return points;
}

// r = cbrt(s.x), z = 1 - 2 s.y, phi = 2 pi s.z: uniform in the unit ball (docs/FORMAT.md "Sampling patterns").
glm::dvec3 map_to_ball(const glm::dvec3& s) {
  const double r = std::cbrt(s.x);
  const double z = 1.0 - 2.0 * s.y;
  const double phi = 2.0 * std::numbers::pi * s.z;
  const double ring = std::sqrt(std::max(0.0, 1.0 - z * z));  // max: z is in [-1, 1], guard the rounding anyway
  return r * glm::dvec3(ring * std::cos(phi), ring * std::sin(phi), z);
}

}  // namespace

// ---- SplitMix64 (Steele, Lea & Flood, "Fast splittable pseudorandom number generators", OOPSLA 2014) ------------
std::uint64_t SplitMix64::next() {
  state_ += 0x9e3779b97f4a7c15ull;
  std::uint64_t z = state_;
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
  return z ^ (z >> 31);
}

SplitMix64 light_generator(std::uint64_t seed, std::uint32_t light_index) {
  SplitMix64 root(seed);
  std::uint64_t state = 0;
  for (std::uint32_t l = 0; l <= light_index; ++l) state = root.next();  // the (L+1)-th output
  return SplitMix64(state);
}

// ---- low-discrepancy building blocks ----------------------------------------------------------------------------
double radical_inverse(std::uint32_t base, std::uint64_t n) {
  PHONGCL_CHECK(base >= 2, "radical inverse base must be at least 2");
  // Reverse the digits into an integer and divide once by base^digits, so the result is the correctly rounded
  // value of the exact rational (any two careful implementations agree to the last bit for n < 2^53 / base).
  std::uint64_t reversed = 0, denominator = 1;
  while (n > 0) {
    reversed = reversed * base + n % base;
    denominator *= base;
    n /= base;
  }
  return static_cast<double>(reversed) / static_cast<double>(denominator);
}

std::uint32_t sobol_unscrambled(std::uint32_t dimension, std::uint32_t index) {
  PHONGCL_CHECK(dimension < sobol_directions.size(), "Sobol dimension out of range (0, 1, 2)");
  const DirectionNumbers& v = sobol_directions[dimension];
  std::uint32_t x = 0;
  for (unsigned k = 0; index != 0; ++k, index >>= 1)
    if (index & 1u) x ^= v[k];
  return x;
}

// Burley, "Practical hash-based Owen scrambling", JCGT 9(4), 2020: the Laine-Karras style hash applied to the
// bit-reversed value is a nested uniform (Owen) scramble of the original bits.
std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed) {
  x = reverse_bits(x);
  x ^= x * 0x3d20adeau;
  x += seed;
  x *= (seed >> 16) | 1u;
  x ^= x * 0x05526c56u;
  x ^= x * 0x53a22864u;
  return reverse_bits(x);
}

// ---- point sets -------------------------------------------------------------------------------------------------
std::vector<glm::dvec2> sample_square(Sampling pattern, std::uint32_t n, SplitMix64& rng) {
  PHONGCL_CHECK(n >= 1, "a sampled light needs at least one sample");
  std::vector<glm::dvec2> points;
  switch (pattern) {
    case Sampling::grid:
    case Sampling::stratified: {
      const std::uint32_t k = grid_k2(n);
      const double kd = k;
      points.reserve(static_cast<std::size_t>(k) * k);
      for (std::uint32_t j = 0; j < k; ++j)
        for (std::uint32_t i = 0; i < k; ++i) {
          if (pattern == Sampling::grid) {
            points.emplace_back((i + 0.5) / kd, (j + 0.5) / kd);
          } else {
            const double a = rng.uniform();  // a before b: the contract's draw order
            const double b = rng.uniform();
            points.emplace_back((i + a) / kd, (j + b) / kd);
          }
        }
      break;
    }
    case Sampling::random:
      points.reserve(n);
      for (std::uint32_t i = 0; i < n; ++i) {
        const double x = rng.uniform();  // sequenced: argument evaluation order is unspecified in C++
        const double y = rng.uniform();
        points.emplace_back(x, y);
      }
      break;
    case Sampling::halton:
      points.reserve(n);
      for (std::uint32_t i = 1; i <= n; ++i) points.emplace_back(radical_inverse(2, i), radical_inverse(3, i));
      break;
    case Sampling::sobol:
      points = sobol_points<2>(n, rng);
      break;
  }
  return points;
}

std::vector<glm::dvec3> sample_cube(Sampling pattern, std::uint32_t n, SplitMix64& rng) {
  PHONGCL_CHECK(n >= 1, "a sampled light needs at least one sample");
  std::vector<glm::dvec3> points;
  switch (pattern) {
    case Sampling::grid:
    case Sampling::stratified: {
      const std::uint32_t k = grid_k3(n);
      const double kd = k;
      points.reserve(static_cast<std::size_t>(k) * k * k);
      for (std::uint32_t l = 0; l < k; ++l)  // z slowest, x fastest
        for (std::uint32_t j = 0; j < k; ++j)
          for (std::uint32_t i = 0; i < k; ++i) {
            if (pattern == Sampling::grid) {
              points.emplace_back((i + 0.5) / kd, (j + 0.5) / kd, (l + 0.5) / kd);
            } else {
              const double a = rng.uniform();
              const double b = rng.uniform();
              const double c = rng.uniform();
              points.emplace_back((i + a) / kd, (j + b) / kd, (l + c) / kd);
            }
          }
      break;
    }
    case Sampling::random:
      points.reserve(n);
      for (std::uint32_t i = 0; i < n; ++i) {
        const double x = rng.uniform();
        const double y = rng.uniform();
        const double z = rng.uniform();
        points.emplace_back(x, y, z);
      }
      break;
    case Sampling::halton:
      points.reserve(n);
      for (std::uint32_t i = 1; i <= n; ++i)
        points.emplace_back(radical_inverse(2, i), radical_inverse(3, i), radical_inverse(5, i));
      break;
    case Sampling::sobol:
      points = sobol_points<3>(n, rng);
      break;
  }
  return points;
}

std::vector<glm::dvec3> sample_ball(Sampling pattern, std::uint32_t n, SplitMix64& rng) {
  PHONGCL_CHECK(n >= 1, "a sampled light needs at least one sample");
  if (pattern != Sampling::grid && pattern != Sampling::stratified) {
    std::vector<glm::dvec3> points = sample_cube(pattern, n, rng);
    for (glm::dvec3& p : points) p = map_to_ball(p);
    return points;
  }
  // The k^3 lattice over the bounding cube [-1,1]^3, x fastest. Cell (i, j, l) has its centre at (2i + 1 - k)/k
  // in ball coordinates; grid keeps the centres inside the ball, tested in integers so no rounding decides.
  // Stratified draws a point in EVERY cell (so the draws do not depend on which cells are kept) and keeps it when
  // x^2 + y^2 + z^2 < 1 with x = 2(i + a)/k - 1: strictly inside, like the lattice test.
  const std::uint32_t k = ball_k(n);
  const double kd = k;
  const std::int64_t ki = k;
  std::vector<glm::dvec3> points;
  for (std::uint32_t l = 0; l < k; ++l)
    for (std::uint32_t j = 0; j < k; ++j)
      for (std::uint32_t i = 0; i < k; ++i) {
        if (pattern == Sampling::grid) {
          const std::int64_t x = 2 * std::int64_t(i) + 1 - ki, y = 2 * std::int64_t(j) + 1 - ki,
                             z = 2 * std::int64_t(l) + 1 - ki;
          if (x * x + y * y + z * z < ki * ki)
            points.emplace_back(static_cast<double>(x) / kd, static_cast<double>(y) / kd,
                                static_cast<double>(z) / kd);
        } else {
          const double a = rng.uniform();
          const double b = rng.uniform();
          const double c = rng.uniform();
          const glm::dvec3 p(2.0 * (i + a) / kd - 1.0, 2.0 * (j + b) / kd - 1.0, 2.0 * (l + c) / kd - 1.0);
          if (glm::dot(p, p) < 1.0) points.push_back(p);
        }
      }
  return points;
}

}  // namespace phongcl
