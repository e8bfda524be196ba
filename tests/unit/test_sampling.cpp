// Tests of the sampling patterns (docs/FORMAT.md "Sampling patterns"): SplitMix64 and the light generators, grid,
// stratified, random, Halton and Owen-scrambled Sobol point sets, and the sphere lattice.
#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

#include "lights/sampling.h"

using namespace phongcl;

namespace {

constexpr double two_pow_minus_32 = 0x1.0p-32;

// The contract's k for the sphere lattice, for counting cells independently of the implementation.
std::size_t lattice_cells_inside(long k) {
  std::size_t count = 0;
  for (long l = 0; l < k; ++l)
    for (long j = 0; j < k; ++j)
      for (long i = 0; i < k; ++i) {
        const long x = 2 * i + 1 - k, y = 2 * j + 1 - k, z = 2 * l + 1 - k;
        if (x * x + y * y + z * z < k * k) ++count;
      }
  return count;
}

}  // namespace

// ---- generator ---------------------------------------------------------------------------------------------------

TEST(SamplingSplitMix64, MatchesReferenceOutputs) {
  // Vigna's splitmix64.c (prng.di.unimi.it) started at 0; the same values come from an independent Python
  // transcription of the contract's formula.
  SplitMix64 g(0);
  EXPECT_EQ(g.next(), 0xe220a8397b1dcdafull);
  EXPECT_EQ(g.next(), 0x6e789e6aa1b965f4ull);
  EXPECT_EQ(g.next(), 0x06c45d188009454full);
  EXPECT_EQ(g.next(), 0xf88bb8a8724c81ecull);
  EXPECT_EQ(SplitMix64(12345).next(), 0x22118258a9d111a0ull);
}

TEST(SamplingSplitMix64, UniformIsTop53BitsAndInUnitInterval) {
  SplitMix64 a(7), b(7);
  for (int i = 0; i < 10000; ++i) {
    const double u = a.uniform();
    const std::uint64_t bits = b.next();
    ASSERT_EQ(u, static_cast<double>(bits >> 11) * 0x1.0p-53);  // exact: a 53-bit integer times a power of two
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
  }
  // The largest possible output maps below 1: (2^53 - 1) 2^-53.
  EXPECT_LT(static_cast<double>(~0ull >> 11) * 0x1.0p-53, 1.0);
}

TEST(SamplingSplitMix64, LightGeneratorStartsAtTheLPlusFirstOutput) {
  // Light 0 with seed 0: state = first output of SplitMix64(0); light 1: its second output (Python values).
  EXPECT_EQ(light_generator(0, 0).next(), SplitMix64(0xe220a8397b1dcdafull).next());
  EXPECT_EQ(light_generator(0, 0).next(), 0xa706dd2f4d197e6full);
  EXPECT_EQ(light_generator(0, 1).next(), 0x46b73e79f0c37c00ull);
  EXPECT_EQ(light_generator(0, 2).next(), SplitMix64(0x06c45d188009454full).next());
  // The largest seed the format allows works the same way (no overflow trouble: state arithmetic is mod 2^64).
  const std::uint64_t big = 1ull << 53;
  SplitMix64 root(big);
  root.next();
  EXPECT_EQ(light_generator(big, 1).next(), SplitMix64(root.next()).next());
}

// ---- grid and stratified -----------------------------------------------------------------------------------------

TEST(SamplingGrid, SquareCountsAndOrder) {
  SplitMix64 rng(1);
  const std::pair<std::uint32_t, std::size_t> cases[] = {{1, 1}, {2, 1}, {3, 4}, {30, 25}, {40, 36}, {64, 64},
                                                         {1024, 1024}};
  for (auto [n, m] : cases) EXPECT_EQ(sample_square(Sampling::grid, n, rng).size(), m) << "N = " << n;

  const auto p = sample_square(Sampling::grid, 9, rng);  // k = 3, j outer, i inner
  ASSERT_EQ(p.size(), 9u);
  for (std::uint32_t j = 0; j < 3; ++j)
    for (std::uint32_t i = 0; i < 3; ++i) {
      EXPECT_DOUBLE_EQ(p[j * 3 + i].x, (i + 0.5) / 3.0);
      EXPECT_DOUBLE_EQ(p[j * 3 + i].y, (j + 0.5) / 3.0);
    }
  // grid draws nothing from the generator.
  SplitMix64 a(5), b(5);
  sample_square(Sampling::grid, 100, a);
  sample_cube(Sampling::grid, 100, a);
  sample_ball(Sampling::grid, 100, a);
  EXPECT_EQ(a.next(), b.next());
}

TEST(SamplingGrid, CubeCountsAndXFastest) {
  SplitMix64 rng(1);
  EXPECT_EQ(sample_cube(Sampling::grid, 27, rng).size(), 27u);
  EXPECT_EQ(sample_cube(Sampling::grid, 20, rng).size(), 27u);  // round(cbrt 20) = round(2.71) = 3
  EXPECT_EQ(sample_cube(Sampling::grid, 3, rng).size(), 1u);    // round(1.44) = 1
  const auto p = sample_cube(Sampling::grid, 8, rng);
  ASSERT_EQ(p.size(), 8u);
  EXPECT_EQ(p[1], glm::dvec3(0.75, 0.25, 0.25));  // x fastest
  EXPECT_EQ(p[2], glm::dvec3(0.25, 0.75, 0.25));  // then y
  EXPECT_EQ(p[4], glm::dvec3(0.25, 0.25, 0.75));  // then z
}

TEST(SamplingGrid, SphereLatticeCounts) {
  SplitMix64 rng(1);
  // The conformance scene's "sphere volume (grid, 20 -> 19 points)": k = round(cbrt(120/pi)) = round(3.37) = 3,
  // and of the 27 cells the 8 corners (sum of squares 12 >= 9) fall outside: 19.
  const auto p20 = sample_ball(Sampling::grid, 20, rng);
  EXPECT_EQ(p20.size(), 19u);
  EXPECT_EQ(lattice_cells_inside(3), 19u);
  // N = 34: k = round(cbrt(204/pi)) = round(4.02) = 4: 8 cells at (+-1,+-1,+-1)/4 and 24 with one +-3: 32.
  EXPECT_EQ(sample_ball(Sampling::grid, 34, rng).size(), 32u);
  EXPECT_EQ(lattice_cells_inside(4), 32u);
  // N = 1: k = 1, the one cell centre (the origin) is inside.
  const auto p1 = sample_ball(Sampling::grid, 1, rng);
  ASSERT_EQ(p1.size(), 1u);
  EXPECT_EQ(p1[0], glm::dvec3(0.0));
  // k = 3: the first kept centre is (0, 0, -2/3) (cells with z index 0 and x, y away from the middle are out).
  EXPECT_DOUBLE_EQ(p20[0].x, 0.0);
  EXPECT_DOUBLE_EQ(p20[0].y, -2.0 / 3.0);
  EXPECT_DOUBLE_EQ(p20[0].z, -2.0 / 3.0);
  for (const auto& q : p20) EXPECT_LT(glm::dot(q, q), 1.0);
}

TEST(SamplingStratified, SquareOnePointPerCellDrawnAThenB) {
  SplitMix64 rng = light_generator(3, 2), copy = rng;
  const auto p = sample_square(Sampling::stratified, 40, rng);  // k = 6
  ASSERT_EQ(p.size(), 36u);
  for (std::uint32_t j = 0; j < 6; ++j)
    for (std::uint32_t i = 0; i < 6; ++i) {
      const double a = copy.uniform(), b = copy.uniform();
      const glm::dvec2& q = p[j * 6 + i];
      EXPECT_EQ(q.x, (i + a) / 6.0);
      EXPECT_EQ(q.y, (j + b) / 6.0);
      EXPECT_GE(q.x, i / 6.0);  // within its own cell
      EXPECT_LE(q.x, (i + 1) / 6.0);
    }
  EXPECT_EQ(rng.next(), copy.next());  // exactly 2 draws per cell
}

TEST(SamplingStratified, CubeThreeDrawsPerCell) {
  SplitMix64 rng(11), copy = rng;
  const auto p = sample_cube(Sampling::stratified, 8, rng);
  ASSERT_EQ(p.size(), 8u);
  for (std::uint32_t l = 0; l < 2; ++l)
    for (std::uint32_t j = 0; j < 2; ++j)
      for (std::uint32_t i = 0; i < 2; ++i) {
        const double a = copy.uniform(), b = copy.uniform(), c = copy.uniform();
        EXPECT_EQ(p[(l * 2 + j) * 2 + i], glm::dvec3((i + a) / 2.0, (j + b) / 2.0, (l + c) / 2.0));
      }
  EXPECT_EQ(rng.next(), copy.next());
}

TEST(SamplingStratified, SphereDrawsInEveryCellAndKeepsInside) {
  SplitMix64 rng(21), copy = rng;
  const auto p = sample_ball(Sampling::stratified, 20, rng);  // k = 3, 27 cells drawn
  std::vector<glm::dvec3> expected;
  for (int l = 0; l < 3; ++l)
    for (int j = 0; j < 3; ++j)
      for (int i = 0; i < 3; ++i) {
        const double a = copy.uniform(), b = copy.uniform(), c = copy.uniform();
        const glm::dvec3 q(2.0 * (i + a) / 3.0 - 1.0, 2.0 * (j + b) / 3.0 - 1.0, 2.0 * (l + c) / 3.0 - 1.0);
        if (glm::dot(q, q) < 1.0) expected.push_back(q);
      }
  EXPECT_EQ(p, expected);
  EXPECT_EQ(rng.next(), copy.next());  // 81 draws, also for the cells whose point was dropped
  // M depends on the seed: across 50 seeds it takes more than one value, and never exceeds the 27 cells.
  std::set<std::size_t> counts;
  for (std::uint64_t s = 0; s < 50; ++s) {
    SplitMix64 g(s);
    const auto q = sample_ball(Sampling::stratified, 20, g);
    counts.insert(q.size());
    for (const auto& x : q) ASSERT_LT(glm::dot(x, x), 1.0);
  }
  EXPECT_GT(counts.size(), 1u);
  EXPECT_LE(*counts.rbegin(), 27u);
}

// ---- random, Halton ----------------------------------------------------------------------------------------------

TEST(SamplingRandom, PointsAreConsecutiveUniforms) {
  SplitMix64 rng(99), copy = rng;
  const auto p2 = sample_square(Sampling::random, 5, rng);
  ASSERT_EQ(p2.size(), 5u);
  for (const auto& q : p2) {
    const double x = copy.uniform(), y = copy.uniform();
    EXPECT_EQ(q, glm::dvec2(x, y));
  }
  const auto p3 = sample_cube(Sampling::random, 4, rng);
  ASSERT_EQ(p3.size(), 4u);
  for (const auto& q : p3) {
    const double x = copy.uniform(), y = copy.uniform(), z = copy.uniform();
    EXPECT_EQ(q, glm::dvec3(x, y, z));
  }
}

TEST(SamplingHalton, RadicalInverseFirstValues) {
  // Exact rationals; radical_inverse divides once, so the results are the correctly rounded doubles.
  const double phi2[] = {0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875, 0.0625};
  const double phi3[] = {1.0 / 3, 2.0 / 3, 1.0 / 9, 4.0 / 9, 7.0 / 9, 2.0 / 9, 5.0 / 9, 8.0 / 9, 1.0 / 27};
  const double phi5[] = {0.2, 0.4, 0.6, 0.8, 0.04, 0.24};
  for (int n = 1; n <= 8; ++n) EXPECT_EQ(radical_inverse(2, n), phi2[n - 1]) << n;
  for (int n = 1; n <= 9; ++n) EXPECT_EQ(radical_inverse(3, n), phi3[n - 1]) << n;
  for (int n = 1; n <= 6; ++n) EXPECT_EQ(radical_inverse(5, n), phi5[n - 1]) << n;
  EXPECT_EQ(radical_inverse(2, 0), 0.0);
  // A large index stays in [0, 1): 2^24 - 1 in base 3.
  const double big = radical_inverse(3, (1u << 24) - 1);
  EXPECT_GE(big, 0.0);
  EXPECT_LT(big, 1.0);
}

TEST(SamplingHalton, PatternStartsAtIndexOneAndDrawsNothing) {
  SplitMix64 rng(4), copy = rng;
  const auto p = sample_square(Sampling::halton, 3, rng);
  ASSERT_EQ(p.size(), 3u);
  EXPECT_EQ(p[0], glm::dvec2(0.5, 1.0 / 3));
  EXPECT_EQ(p[2], glm::dvec2(0.75, 1.0 / 9));
  const auto q = sample_cube(Sampling::halton, 2, rng);
  EXPECT_EQ(q[1], glm::dvec3(0.25, 2.0 / 3, 0.4));
  EXPECT_EQ(rng.next(), copy.next());
}

// ---- Sobol -------------------------------------------------------------------------------------------------------

TEST(SamplingSobol, UnscrambledNaturalOrder) {
  // x_i = XOR of V_k over the set bits of i (natural order, as the contract says), for V from new-joe-kuo-6.21201.
  const double d0[] = {0, 0.5, 0.25, 0.75, 0.125, 0.625, 0.375, 0.875};  // van der Corput
  const double d1[] = {0, 0.5, 0.75, 0.25, 0.625, 0.125, 0.375, 0.875};  // V = 0x8.., 0xC.., 0xA..
  const double d2[] = {0, 0.5, 0.75, 0.25, 0.375, 0.875, 0.625, 0.125};  // V = 0x8.., 0xC.., 0x6..
  for (std::uint32_t i = 0; i < 8; ++i) {
    EXPECT_EQ(sobol_unscrambled(0, i) * two_pow_minus_32, d0[i]) << i;
    EXPECT_EQ(sobol_unscrambled(1, i) * two_pow_minus_32, d1[i]) << i;
    EXPECT_EQ(sobol_unscrambled(2, i) * two_pow_minus_32, d2[i]) << i;
  }
}

TEST(SamplingSobol, GrayCodeOrderMatchesPublishedSequence) {
  // Joe & Kuo's own generator (and e.g. SciPy's unscrambled Sobol) emit the points in Gray-code order
  // x_{g(i)}, g(i) = i ^ (i >> 1). The published first points of dimensions 1-3 are:
  const double pub[8][3] = {{0, 0, 0},           {0.5, 0.5, 0.5},     {0.75, 0.25, 0.25},  {0.25, 0.75, 0.75},
                            {0.375, 0.375, 0.625}, {0.875, 0.875, 0.125}, {0.625, 0.125, 0.875}, {0.125, 0.625, 0.375}};
  for (std::uint32_t i = 0; i < 8; ++i)
    for (std::uint32_t d = 0; d < 3; ++d)
      EXPECT_EQ(sobol_unscrambled(d, i ^ (i >> 1)) * two_pow_minus_32, pub[i][d]) << i << ", " << d;
  // Higher direction numbers: dimension 2 has V_4 = 0xF0000000, dimension 3 has V_4 = 0x90000000, V_5 = 0xE8000000
  // (m = 1, 3, 3, 9, 29 in the Joe-Kuo recurrence for s = 2, a = 1).
  EXPECT_EQ(sobol_unscrambled(1, 8), 0xF0000000u);
  EXPECT_EQ(sobol_unscrambled(2, 8), 0x90000000u);
  EXPECT_EQ(sobol_unscrambled(2, 16), 0xE8000000u);
}

TEST(SamplingSobol, DirectionNumbersMatchDocumentedTable) {
  // docs/SAMPLING.md lists V_1 .. V_32 for dimensions 2 and 3; x at index 2^(k-1) is V_k. The tables were derived
  // with an independent Python transcription of the Joe-Kuo recurrence.
  const std::uint32_t d2[32] = {
      0x80000000, 0xC0000000, 0xA0000000, 0xF0000000, 0x88000000, 0xCC000000, 0xAA000000, 0xFF000000,
      0x80800000, 0xC0C00000, 0xA0A00000, 0xF0F00000, 0x88880000, 0xCCCC0000, 0xAAAA0000, 0xFFFF0000,
      0x80008000, 0xC000C000, 0xA000A000, 0xF000F000, 0x88008800, 0xCC00CC00, 0xAA00AA00, 0xFF00FF00,
      0x80808080, 0xC0C0C0C0, 0xA0A0A0A0, 0xF0F0F0F0, 0x88888888, 0xCCCCCCCC, 0xAAAAAAAA, 0xFFFFFFFF};
  const std::uint32_t d3[32] = {
      0x80000000, 0xC0000000, 0x60000000, 0x90000000, 0xE8000000, 0x5C000000, 0x8E000000, 0xC5000000,
      0x68800000, 0x9CC00000, 0xEE600000, 0x55900000, 0x80680000, 0xC09C0000, 0x60EE0000, 0x90550000,
      0xE8808000, 0x5CC0C000, 0x8E606000, 0xC5909000, 0x6868E800, 0x9C9C5C00, 0xEEEE8E00, 0x5555C500,
      0x8000E880, 0xC0005CC0, 0x60008E60, 0x9000C590, 0xE8006868, 0x5C009C9C, 0x8E00EEEE, 0xC5005555};
  for (unsigned k = 0; k < 32; ++k) {
    EXPECT_EQ(sobol_unscrambled(0, 1u << k), 1u << (31 - k)) << k;
    EXPECT_EQ(sobol_unscrambled(1, 1u << k), d2[k]) << k;
    EXPECT_EQ(sobol_unscrambled(2, 1u << k), d3[k]) << k;
  }
  // The largest index the format allows (N = 2^24 points: i = 2^24 - 1) is the XOR of V_1 .. V_24.
  std::uint32_t x = 0;
  for (unsigned k = 0; k < 24; ++k) x ^= d3[k];
  EXPECT_EQ(sobol_unscrambled(2, (1u << 24) - 1), x);
}

TEST(SamplingSobol, OwenScrambleIsNestedPermutation) {
  // An Owen scramble permutes values so that the top t output bits depend only on the top t input bits, and it
  // is a bijection. Checked on random inputs sharing a prefix.
  SplitMix64 rng(123);
  for (int trial = 0; trial < 2000; ++trial) {
    const auto seed = static_cast<std::uint32_t>(rng.next() >> 32);
    const auto x = static_cast<std::uint32_t>(rng.next() >> 32);
    const int t = static_cast<int>(rng.next() % 32) + 1;
    const std::uint32_t low_mask = t == 32 ? 0u : (0xFFFFFFFFu >> t);
    const std::uint32_t y = (x & ~low_mask) | (static_cast<std::uint32_t>(rng.next()) & low_mask);
    const std::uint32_t xs = owen_scramble(x, seed), ys = owen_scramble(y, seed);
    ASSERT_EQ(xs & ~low_mask, ys & ~low_mask) << "t = " << t;
  }
  // Bijection on the 2^16 values with the low 16 bits zero would not show much; check all 8-bit prefixes map to
  // distinct 8-bit prefixes (a permutation at that depth).
  std::set<std::uint32_t> prefixes;
  for (std::uint32_t v = 0; v < 256; ++v) prefixes.insert(owen_scramble(v << 24, 0xdeadbeefu) >> 24);
  EXPECT_EQ(prefixes.size(), 256u);
  // A non-trivial seed changes the values (the scramble is not the identity).
  int changed = 0;
  for (std::uint32_t i = 1; i < 64; ++i)
    changed += owen_scramble(sobol_unscrambled(0, i), 0x12345678u) != sobol_unscrambled(0, i);
  EXPECT_GT(changed, 32);
}

TEST(SamplingSobol, PatternUsesFirstOutputsAsSeeds) {
  SplitMix64 rng = light_generator(9, 3), copy = rng;
  const auto p = sample_square(Sampling::sobol, 16, rng);
  const auto s0 = static_cast<std::uint32_t>(copy.next() >> 32), s1 = static_cast<std::uint32_t>(copy.next() >> 32);
  ASSERT_EQ(p.size(), 16u);
  for (std::uint32_t i = 0; i < 16; ++i) {
    EXPECT_EQ(p[i].x, owen_scramble(sobol_unscrambled(0, i), s0) * two_pow_minus_32);
    EXPECT_EQ(p[i].y, owen_scramble(sobol_unscrambled(1, i), s1) * two_pow_minus_32);
  }
  SplitMix64 rng3(77), copy3 = rng3;
  const auto q = sample_cube(Sampling::sobol, 4, rng3);
  std::uint32_t s[3];
  for (auto& x : s) x = static_cast<std::uint32_t>(copy3.next() >> 32);
  for (std::uint32_t i = 0; i < 4; ++i)
    for (int d = 0; d < 3; ++d) EXPECT_EQ(q[i][d], owen_scramble(sobol_unscrambled(d, i), s[d]) * two_pow_minus_32);
}

TEST(SamplingSobol, ScrambledPrefixesAreZeroM2Nets) {
  // Dimensions 1-2 of Sobol's sequence form a (0,2)-sequence and Owen scrambling keeps that (Owen 1995): every
  // prefix of 2^m points puts exactly one point in each elementary interval [a 2^-p, (a+1) 2^-p) x
  // [b 2^-(m-p), (b+1) 2^-(m-p)), for every p = 0..m. Each dimension alone is a (0,1)-sequence, also dimension 3.
  // (Dimension pairs (1,3) and (2,3) are not (0,2)-sequences, so they are not checked.)
  for (std::uint64_t seed : {0ull, 5ull, 1234567ull}) {
    SplitMix64 rng = light_generator(seed, 0);
    const auto p = sample_cube(Sampling::sobol, 4096, rng);
    for (int m = 0; m <= 12; ++m) {
      const std::size_t n = std::size_t{1} << m;
      for (int pbits = 0; pbits <= m; ++pbits) {
        std::set<std::pair<std::uint64_t, std::uint64_t>> cells;
        for (std::size_t i = 0; i < n; ++i)
          cells.emplace(static_cast<std::uint64_t>(std::ldexp(p[i].x, pbits)),
                        static_cast<std::uint64_t>(std::ldexp(p[i].y, m - pbits)));
        ASSERT_EQ(cells.size(), n) << "seed " << seed << ", m = " << m << ", p = " << pbits;
      }
      std::set<std::uint64_t> z;
      for (std::size_t i = 0; i < n; ++i) z.insert(static_cast<std::uint64_t>(std::ldexp(p[i].z, m)));
      ASSERT_EQ(z.size(), n) << "dimension 3, m = " << m;
    }
    for (const auto& q : p)
      for (int d = 0; d < 3; ++d) {
        ASSERT_GE(q[d], 0.0);
        ASSERT_LT(q[d], 1.0);
      }
  }
}

TEST(SamplingBall, MappedSequencesStayInsideTheBall) {
  for (Sampling s : {Sampling::random, Sampling::halton, Sampling::sobol}) {
    SplitMix64 rng(8);
    const auto p = sample_ball(s, 500, rng);
    ASSERT_EQ(p.size(), 500u);
    // r = cbrt(s.x) < 1 and the direction is unit up to rounding: |p|^2 <= 1 + 1e-12 (a few ulps of slack).
    for (const auto& q : p) ASSERT_LE(glm::dot(q, q), 1.0 + 1e-12) << to_string(s);
  }
  // Halton point n = 1 is s = (1/2, 1/3, 1/5): r = cbrt(1/2), z = 1/3, phi = 2 pi / 5.
  SplitMix64 rng(0);
  const glm::dvec3 q = sample_ball(Sampling::halton, 1, rng)[0];
  const double r = std::cbrt(0.5), z = 1.0 / 3.0, ring = std::sqrt(1.0 - z * z), phi = 2.0 * M_PI / 5.0;
  EXPECT_NEAR(q.x, r * ring * std::cos(phi), 1e-15);  // 1e-15: a few ulps of the same double formula
  EXPECT_NEAR(q.y, r * ring * std::sin(phi), 1e-15);
  EXPECT_NEAR(q.z, r * z, 1e-15);
}
