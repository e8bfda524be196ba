// The vectorised loops of the vertex-normal weightings (docs/FORMAT.md "Vertex normals", docs/NORMALS.md "Measured"),
// the comparison tool's fast path: gather a block of faces into structure-of-arrays, run the render path's face_core
// (mesh/face_weights.h) over it (normals and weights, or the corner contributions w * n), fix up faces outside the
// direct range with the scalar kernel; and the batched unit_or_zero. Compiled three times (AVX-512 with 512-bit
// vectors, AVX2, baseline x86-64) and chosen once at run time; no clone may contract a * b + c into an FMA
// (AVX-512 implies FMA in GCC), so all give the same bits as the scalar face_kernel and unit_or_zero.
// CMakeLists.txt compiles this file with -ffp-contract=off (no FMA) and -fno-trapping-math, which lets GCC execute
// both sides of the kernel's selects (the vectoriser needs that); it changes no result: IEEE operations round the
// same, only the (unused) floating-point exception flags may differ.
#include <atomic>
#include <cmath>
#include <type_traits>

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#include <immintrin.h>
#endif

#include "normals/face_kernel.h"

namespace phongcl::normals_detail {
namespace {

struct Coords {
  alignas(64) double e1x[face_block_size], e1y[face_block_size], e1z[face_block_size];
  alignas(64) double e2x[face_block_size], e2y[face_block_size], e2z[face_block_size];
  alignas(64) double outside[face_block_size];  // 1: outside the direct range, redone by the scalar kernel
  unsigned any_outside;                         // 1 when there is any (0: nothing to redo)
};

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define PHONGCL_X86_CLONES 1
#define PHONGCL_TARGET_512 __attribute__((target("avx512f,avx512vl,avx512dq,prefer-vector-width=512")))
#define PHONGCL_TARGET_256 __attribute__((target("avx2")))
#else
#define PHONGCL_X86_CLONES 0
#endif

#define PHONGCL_INLINE inline __attribute__((always_inline))

// Edges of the faces [first, first + n) of the block (a local origin at p0), into c from entry at.
PHONGCL_INLINE void gather(const dvec3* P, const std::array<std::uint32_t, 3>* T, const std::uint32_t* ids,
                           std::size_t first, std::size_t n, Coords& c, std::size_t at = 0) {
  const auto edges = [&](std::size_t i, const std::array<std::uint32_t, 3>& t) {
    const double* p0 = &P[t[0]].x;
    const double* p1 = &P[t[1]].x;
    const double* p2 = &P[t[2]].x;
    c.e1x[i] = p1[0] - p0[0];
    c.e1y[i] = p1[1] - p0[1];
    c.e1z[i] = p1[2] - p0[2];
    c.e2x[i] = p2[0] - p0[0];
    c.e2y[i] = p2[1] - p0[1];
    c.e2z[i] = p2[2] - p0[2];
  };
  if (ids) {
    for (std::size_t i = 0; i < n; ++i) edges(at + i, T[ids[first + i]]);
  } else {
    const auto* Tb = T + first;
    for (std::size_t i = 0; i < n; ++i) edges(at + i, Tb[i]);
  }
}

// The range test of face_kernel on the gathered edges.
PHONGCL_INLINE void range_test(std::size_t n, Coords& c) {
  for (std::size_t i = 0; i < n; ++i) {
    const double m = std::max(std::max(std::max(std::fabs(c.e1x[i]), std::fabs(c.e1y[i])),
                                       std::max(std::fabs(c.e1z[i]), std::fabs(c.e2x[i]))),
                              std::max(std::fabs(c.e2y[i]), std::fabs(c.e2z[i])));
    c.outside[i] = (m >= kernel_small && m <= kernel_large) ? 0.0 : 1.0;  // NaN: outside
  }
  // An integer OR, not a floating-point sum: that would be a serial chain of additions (no reassociation).
  unsigned any = 0;
  for (std::size_t i = 0; i < n; ++i) any |= c.outside[i] != 0.0;
  c.any_outside = any;
}

#if PHONGCL_X86_CLONES
// The vector clones' gather of consecutive faces: each vertex as one 256-bit load (x, y, z and 8 bytes of the next
// vertex, which the transposes drop), the edges subtracted there (the same subtractions, so the same bits) and
// transposed into the structure-of-arrays: about half the instructions of 9 scalar loads, 6 subtractions and 6
// stores per face. The loads reach 8 bytes past a vertex, so a group of faces that uses the last vertex goes through
// the scalar gather (one vector max over its indices); faces given through a face list never come here.
// AVX-512: 8 faces a group, two per 512-bit register, 7 permutes per edge.
PHONGCL_TARGET_512 PHONGCL_INLINE void transpose_edges_512(__m512d e0, __m512d e1, __m512d e2, __m512d e3, double* x,
                                                           double* y, double* z) {
  // e_q = [x y z - | x y z -] of faces 2q and 2q + 1.
  const __m512i xy = _mm512_set_epi64(13, 9, 5, 1, 12, 8, 4, 0), zz = _mm512_set_epi64(14, 10, 6, 2, 14, 10, 6, 2);
  const __m512i lo = _mm512_set_epi64(11, 10, 9, 8, 3, 2, 1, 0), hi = _mm512_set_epi64(15, 14, 13, 12, 7, 6, 5, 4);
  const __m512d xy01 = _mm512_permutex2var_pd(e0, xy, e1), xy23 = _mm512_permutex2var_pd(e2, xy, e3);
  const __m512d z01 = _mm512_permutex2var_pd(e0, zz, e1), z23 = _mm512_permutex2var_pd(e2, zz, e3);
  _mm512_store_pd(x, _mm512_permutex2var_pd(xy01, lo, xy23));
  _mm512_store_pd(y, _mm512_permutex2var_pd(xy01, hi, xy23));
  _mm512_store_pd(z, _mm512_permutex2var_pd(z01, lo, z23));
}
// (GCC 12 reports _mm512_insertf64x4's own _mm512_undefined_pd as maybe uninitialised.)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
PHONGCL_TARGET_512 PHONGCL_INLINE void gather_512(const dvec3* P, std::size_t vertices,
                                                  const std::array<std::uint32_t, 3>* T, std::size_t first,
                                                  std::size_t n, Coords& c) {
  const std::uint32_t* t = T[first].data();
  const __m512i last = _mm512_set1_epi32(static_cast<int>(vertices - 1));
  const double* base = &P[0].x;
  const auto pair = [base](std::uint32_t a, std::uint32_t b) PHONGCL_TARGET_512 {
    return _mm512_insertf64x4(_mm512_zextpd256_pd512(_mm256_loadu_pd(base + 3 * std::size_t(a))),
                              _mm256_loadu_pd(base + 3 * std::size_t(b)), 1);
  };
  std::size_t i = 0;
  for (; i + 8 <= n; i += 8) {
    const std::uint32_t* f = t + 3 * i;
    // The 24 indices against the last vertex (whose 256-bit load would leave the array): such groups go scalar.
    const __m512i top = _mm512_max_epu32(_mm512_loadu_si512(f), _mm512_zextsi256_si512(_mm256_loadu_si256(
                                                                    reinterpret_cast<const __m256i*>(f + 16))));
    if (_mm512_cmpge_epu32_mask(top, last) != 0) [[unlikely]] {
      gather(P, T, nullptr, first + i, 8, c, i);
      continue;
    }
#define PHONGCL_EDGES(q)                                                                                            \
  const __m512d p0_##q = pair(f[6 * q], f[6 * q + 3]), p1_##q = pair(f[6 * q + 1], f[6 * q + 4]);                   \
  const __m512d p2_##q = pair(f[6 * q + 2], f[6 * q + 5]);                                                          \
  const __m512d e1_##q = _mm512_sub_pd(p1_##q, p0_##q), e2_##q = _mm512_sub_pd(p2_##q, p0_##q);
    PHONGCL_EDGES(0)
    PHONGCL_EDGES(1)
    PHONGCL_EDGES(2)
    PHONGCL_EDGES(3)
#undef PHONGCL_EDGES
    transpose_edges_512(e1_0, e1_1, e1_2, e1_3, c.e1x + i, c.e1y + i, c.e1z + i);
    transpose_edges_512(e2_0, e2_1, e2_2, e2_3, c.e2x + i, c.e2y + i, c.e2z + i);
  }
  gather(P, T, nullptr, first + i, n - i, c, i);
}
#pragma GCC diagnostic pop

// AVX2: 4 faces a group, one per 256-bit register, 7 shuffles per edge.
PHONGCL_TARGET_256 PHONGCL_INLINE void transpose_edges_256(__m256d e0, __m256d e1, __m256d e2, __m256d e3, double* x,
                                                           double* y, double* z) {
  // e_q = [x y z -] of face q.
  const __m256d xz01 = _mm256_unpacklo_pd(e0, e1), y01 = _mm256_unpackhi_pd(e0, e1);  // x0 x1 z0 z1, y0 y1 - -
  const __m256d xz23 = _mm256_unpacklo_pd(e2, e3), y23 = _mm256_unpackhi_pd(e2, e3);
  _mm256_store_pd(x, _mm256_permute2f128_pd(xz01, xz23, 0x20));
  _mm256_store_pd(y, _mm256_permute2f128_pd(y01, y23, 0x20));
  _mm256_store_pd(z, _mm256_permute2f128_pd(xz01, xz23, 0x31));
}
PHONGCL_TARGET_256 PHONGCL_INLINE void gather_256(const dvec3* P, std::size_t vertices,
                                                  const std::array<std::uint32_t, 3>* T, std::size_t first,
                                                  std::size_t n, Coords& c) {
  const std::uint32_t* t = T[first].data();
  const __m256i last = _mm256_set1_epi32(static_cast<int>(vertices - 1));
  const double* base = &P[0].x;
  const auto at = [base](std::uint32_t v) PHONGCL_TARGET_256 { return _mm256_loadu_pd(base + 3 * std::size_t(v)); };
  std::size_t i = 0;
  for (; i + 4 <= n; i += 4) {
    const std::uint32_t* f = t + 3 * i;
    // The 12 indices against the last vertex: max(top, last) == top where top >= last.
    const __m256i top = _mm256_max_epu32(
        _mm256_loadu_si256(reinterpret_cast<const __m256i*>(f)),
        _mm256_zextsi128_si256(_mm_loadu_si128(reinterpret_cast<const __m128i*>(f + 8))));
    if (_mm256_movemask_epi8(_mm256_cmpeq_epi32(_mm256_max_epu32(top, last), top)) != 0) [[unlikely]] {
      gather(P, T, nullptr, first + i, 4, c, i);
      continue;
    }
#define PHONGCL_EDGES(q)                                                                                            \
  const __m256d p0_##q = at(f[3 * q]);                                                                              \
  const __m256d e1_##q = _mm256_sub_pd(at(f[3 * q + 1]), p0_##q), e2_##q = _mm256_sub_pd(at(f[3 * q + 2]), p0_##q);
    PHONGCL_EDGES(0)
    PHONGCL_EDGES(1)
    PHONGCL_EDGES(2)
    PHONGCL_EDGES(3)
#undef PHONGCL_EDGES
    transpose_edges_256(e1_0, e1_1, e1_2, e1_3, c.e1x + i, c.e1y + i, c.e1z + i);
    transpose_edges_256(e2_0, e2_1, e2_2, e2_3, c.e2x + i, c.e2y + i, c.e2z + i);
  }
  gather(P, T, nullptr, first + i, n - i, c, i);
}
#endif
// The baseline clone's gather of consecutive faces: the plain one.
PHONGCL_INLINE void gather_plain(const dvec3* P, std::size_t, const std::array<std::uint32_t, 3>* T,
                                 std::size_t first, std::size_t n, Coords& c) {
  gather(P, T, nullptr, first, n, c);
}

// The weighted normals w_k * n of face i's three corners, in FaceProducts' layout.
PHONGCL_INLINE void store_products(FaceProducts& out, std::size_t i, double w0, double w1, double w2, double nx,
                                   double ny, double nz) {
  out.at(0, 0, i) = w0 * nx;
  out.at(0, 1, i) = w0 * ny;
  out.at(0, 2, i) = w0 * nz;
  out.at(1, 0, i) = w1 * nx;
  out.at(1, 1, i) = w1 * ny;
  out.at(1, 2, i) = w1 * nz;
  out.at(2, 0, i) = w2 * nx;
  out.at(2, 1, i) = w2 * ny;
  out.at(2, 2, i) = w2 * nz;
}

// The kernels on gathered, range-tested edges.
template <NormalWeighting W>
PHONGCL_INLINE void body_block(std::size_t n, FaceBlock& out, const Coords& c) {
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = face_core<W>(c.e1x[i], c.e1y[i], c.e1z[i], c.e2x[i], c.e2y[i], c.e2z[i], out.nx[i], out.ny[i],
                                 out.nz[i], out.w0[i], out.w1[i], out.w2[i]);
    out.degenerate[i] = ok ? 0.0 : 1.0;
  }
}

// The angle weighting's staged loop (see face_cross): cross products, dot products and atan folds; then the first
// shared division, the unit normals and the rationals; then the second division, the weights and the products.
struct AngleStages {
  alignas(64) double cx[face_block_size], cy[face_block_size], cz[face_block_size], len[face_block_size];
  alignas(64) double okd[face_block_size];
  alignas(64) double num0[face_block_size], den0[face_block_size], off0[face_block_size], sw0[face_block_size];
  alignas(64) double neg0[face_block_size];
  alignas(64) double num1[face_block_size], den1[face_block_size], off1[face_block_size], sw1[face_block_size];
  alignas(64) double neg1[face_block_size];
  alignas(64) double t0[face_block_size], p0[face_block_size], q0[face_block_size];
  alignas(64) double t1[face_block_size], p1[face_block_size], q1[face_block_size];
};

// A fold through the stage arrays (its flags as doubles 1 or 0: the loops stay in one lane width).
PHONGCL_INLINE void store_fold(const AtanFold& a, std::size_t i, double* num, double* den, double* off, double* sw,
                               double* neg) {
  num[i] = a.num;
  den[i] = a.den;
  off[i] = a.offset;
  sw[i] = a.swap ? 1.0 : 0.0;
  neg[i] = a.negative ? 1.0 : 0.0;
}
PHONGCL_INLINE AtanFold load_fold(std::size_t i, const double* num, const double* den, const double* off,
                                  const double* sw, const double* neg) {
  return AtanFold{num[i], den[i], off[i], sw[i] != 0.0, neg[i] != 0.0};
}

// The angle weights are finite (in [0, pi]) for every face, degenerate ones included (|c| is taken as 1 there), and
// a degenerate face's normal is already +-0: w * n is then +-0 with or without masked_weight's * 0, so the products
// skip it (the same bits as store_products(masked_weight(v, okd), ...)).
PHONGCL_INLINE void angle_products(std::size_t n, FaceProducts& out, const Coords& c) {
  AngleStages g;
  for (std::size_t i = 0; i < n; ++i) {
    double a2, b2, d0, d1;
    const bool ok = face_cross(c.e1x[i], c.e1y[i], c.e1z[i], c.e2x[i], c.e2y[i], c.e2z[i], g.cx[i], g.cy[i],
                               g.cz[i], g.len[i], g.okd[i], a2, b2);
    out.degenerate[i] = ok ? 0.0 : 1.0;
    angle_dots(c.e1x[i], c.e1y[i], c.e1z[i], c.e2x[i], c.e2y[i], c.e2z[i], d0, d1);
    store_fold(atan_fold(g.len[i], d0), i, g.num0, g.den0, g.off0, g.sw0, g.neg0);
    store_fold(atan_fold(g.len[i], d1), i, g.num1, g.den1, g.off1, g.sw1, g.neg1);
  }
  for (std::size_t i = 0; i < n; ++i) {
    double inv;
    angle_divide(g.len[i], load_fold(i, g.num0, g.den0, g.off0, g.sw0, g.neg0),
                 load_fold(i, g.num1, g.den1, g.off1, g.sw1, g.neg1), inv, g.t0[i], g.t1[i]);
    face_unit(g.cx[i], g.cy[i], g.cz[i], inv, g.okd[i], g.cx[i], g.cy[i], g.cz[i]);  // now the unit normal
    atan_rational(g.t0[i], g.p0[i], g.q0[i]);
    atan_rational(g.t1[i], g.p1[i], g.q1[i]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    double v0, v1, v2;
    angle_weights(load_fold(i, g.num0, g.den0, g.off0, g.sw0, g.neg0), g.t0[i], g.p0[i], g.q0[i],
                  load_fold(i, g.num1, g.den1, g.off1, g.sw1, g.neg1), g.t1[i], g.p1[i], g.q1[i], v0, v1, v2);
    store_products(out, i, v0, v1, v2, g.cx[i], g.cy[i], g.cz[i]);
  }
}

template <NormalWeighting W>
PHONGCL_INLINE void body_products(std::size_t n, FaceProducts& out, const Coords& c) {
  if constexpr (W == NormalWeighting::angle) {
    angle_products(n, out, c);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) {
    double nx, ny, nz, w0, w1, w2;
    const bool ok = face_core<W>(c.e1x[i], c.e1y[i], c.e1z[i], c.e2x[i], c.e2y[i], c.e2z[i], nx, ny, nz, w0, w1, w2);
    store_products(out, i, w0, w1, w2, nx, ny, nz);
    out.degenerate[i] = ok ? 0.0 : 1.0;
  }
}

// v * (1 / sqrt(v . v)) where the largest component is in [2^-500, 2^500] (unit_or_zero's direct branch, same
// operations); the others are multiplied by 1 (unchanged) and flagged for the scalar unit_or_zero. Through
// structure-of-arrays copies, which the vectoriser turns into permutes.
PHONGCL_INLINE void body_unit(double* v, std::size_t n, double* flag) {
  alignas(64) double x[face_block_size], y[face_block_size], z[face_block_size];
  for (std::size_t i = 0; i < n; ++i) {
    x[i] = v[3 * i];
    y[i] = v[3 * i + 1];
    z[i] = v[3 * i + 2];
  }
  for (std::size_t i = 0; i < n; ++i) {
    const double m = std::max(std::max(std::fabs(x[i]), std::fabs(y[i])), std::fabs(z[i]));
    const bool direct = m >= 0x1p-500 && m <= 0x1p500;
    const double s = std::sqrt(x[i] * x[i] + y[i] * y[i] + z[i] * z[i]);
    const double inv = 1.0 / (direct ? s : 1.0);
    x[i] = x[i] * inv;
    y[i] = y[i] * inv;
    z[i] = z[i] * inv;
    flag[i] = direct ? 0.0 : 1.0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    v[3 * i] = x[i];
    v[3 * i + 1] = y[i];
    v[3 * i + 2] = z[i];
  }
}

// One block of faces for every layout: FaceBlock (normals and weights) or FaceProducts (corner contributions).
template <NormalWeighting W, class Out>
PHONGCL_INLINE void body_faces(std::size_t n, Out& out, const Coords& c) {
  if constexpr (std::is_same_v<Out, FaceBlock>)
    body_block<W>(n, out, c);
  else
    body_products<W>(n, out, c);
}

template <class Out>
using FacesFn = void (*)(const dvec3*, std::size_t, const std::array<std::uint32_t, 3>*, const std::uint32_t*,
                         std::size_t, std::size_t, Out&, Coords&);
using UnitFn = void (*)(double*, std::size_t, double*);

#define PHONGCL_DEFINE_VARIANT(SUFFIX, TARGET, GATHER)                                                            \
  template <NormalWeighting W, class Out>                                                                         \
  TARGET void faces_##SUFFIX(const dvec3* P, std::size_t nv, const std::array<std::uint32_t, 3>* T,               \
                             const std::uint32_t* ids, std::size_t first, std::size_t n, Out& out, Coords& c) {   \
    if (ids || nv < 2)                                                                                            \
      gather(P, T, ids, first, n, c); /* a face list, or no vertex to read past */                                \
    else                                                                                                          \
      GATHER(P, nv, T, first, n, c);                                                                              \
    range_test(n, c);                                                                                             \
    body_faces<W>(n, out, c);                                                                                     \
  }                                                                                                               \
  TARGET void unit_##SUFFIX(double* v, std::size_t n, double* flag) { body_unit(v, n, flag); }

PHONGCL_DEFINE_VARIANT(base, , gather_plain)
#if PHONGCL_X86_CLONES
PHONGCL_DEFINE_VARIANT(v512, PHONGCL_TARGET_512, gather_512)
PHONGCL_DEFINE_VARIANT(v256, PHONGCL_TARGET_256, gather_256)
#endif

struct Dispatch {
  FacesFn<FaceBlock> block[4];
  FacesFn<FaceProducts> products[4];
  UnitFn unit;
};


#define PHONGCL_TABLE(SUFFIX)                                                                                       \
  Dispatch {                                                                                                      \
    {faces_##SUFFIX<NormalWeighting::uniform, FaceBlock>, faces_##SUFFIX<NormalWeighting::area, FaceBlock>,       \
     faces_##SUFFIX<NormalWeighting::angle, FaceBlock>, faces_##SUFFIX<NormalWeighting::max, FaceBlock>},          \
        {faces_##SUFFIX<NormalWeighting::uniform, FaceProducts>,                                                  \
         faces_##SUFFIX<NormalWeighting::area, FaceProducts>,                                                     \
         faces_##SUFFIX<NormalWeighting::angle, FaceProducts>,                                                    \
         faces_##SUFFIX<NormalWeighting::max, FaceProducts>},                                                     \
        unit_##SUFFIX                                                                                             \
  }

const Dispatch base_table = PHONGCL_TABLE(base);
#if PHONGCL_X86_CLONES
const Dispatch v512_table = PHONGCL_TABLE(v512), v256_table = PHONGCL_TABLE(v256);
#endif

// The table of a clone, or null when this CPU (or build) cannot run it; best: the widest it runs.
const Dispatch* table_for(VectorIsa isa) {
#if PHONGCL_X86_CLONES
  __builtin_cpu_init();
  const bool has512 = __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512vl") &&
                      __builtin_cpu_supports("avx512dq");
  const bool has256 = __builtin_cpu_supports("avx2");
  switch (isa) {
    case VectorIsa::best: return has512 ? &v512_table : has256 ? &v256_table : &base_table;
    case VectorIsa::avx512: return has512 ? &v512_table : nullptr;
    case VectorIsa::avx2: return has256 ? &v256_table : nullptr;
    case VectorIsa::baseline: return &base_table;
  }
  return nullptr;
#else
  return isa == VectorIsa::best || isa == VectorIsa::baseline ? &base_table : nullptr;
#endif
}

// Chosen once: the widest clone the CPU runs (select_vector_isa may change it). Every clone gives the same bits
// (no FMA, IEEE operations).
std::atomic<const Dispatch*> active{nullptr};
const Dispatch& dispatch() {
  const Dispatch* d = active.load(std::memory_order_acquire);
  if (!d) [[unlikely]] {
    d = table_for(VectorIsa::best);
    active.store(d, std::memory_order_release);
  }
  return *d;
}

int slot(NormalWeighting w) {
  switch (w) {
    case NormalWeighting::uniform: return 0;
    case NormalWeighting::area: return 1;
    case NormalWeighting::angle: return 2;
    case NormalWeighting::max: return 3;
    case NormalWeighting::file: break;
  }
  return -1;
}

}  // namespace

namespace {
// Faces whose coordinates fell outside the vector loop's safe range (c.outside) are redone by the scalar kernel,
// with its exact power-of-two rescaling; `store` writes face i's result into the caller's block layout.
template <class Store>
void redo_outside(NormalWeighting w, const dvec3* P, const std::array<std::uint32_t, 3>* T, const std::uint32_t* ids,
                  std::size_t first, std::size_t count, const Coords& c, Store store) {
  if (c.any_outside == 0) [[likely]]
    return;
  for (std::size_t i = 0; i < count; ++i) {
    if (c.outside[i] == 0.0) [[likely]]
      continue;
    const auto& t = T[ids ? ids[first + i] : first + i];
    store(i, face_kernel(w, P[t[0]], P[t[1]], P[t[2]]));
  }
}
}  // namespace

void face_block(NormalWeighting w, const dvec3* P, std::size_t vertices, const std::array<std::uint32_t, 3>* T,
                const std::uint32_t* ids, std::size_t first, std::size_t count, FaceBlock& out) {
  const int s = slot(w);
  if (s < 0) return;
  Coords c;
  dispatch().block[s](P, vertices, T, ids, first, count, out, c);
  redo_outside(w, P, T, ids, first, count, c, [&](std::size_t i, const FaceResult& r) {
    out.nx[i] = r.normal.x;
    out.ny[i] = r.normal.y;
    out.nz[i] = r.normal.z;
    out.w0[i] = r.w[0];
    out.w1[i] = r.w[1];
    out.w2[i] = r.w[2];
    out.degenerate[i] = r.degenerate ? 1.0 : 0.0;
  });
}

void face_products(NormalWeighting w, const dvec3* P, std::size_t vertices, const std::array<std::uint32_t, 3>* T,
                   const std::uint32_t* ids, std::size_t first, std::size_t count, FaceProducts& out) {
  const int s = slot(w);
  if (s < 0) return;
  Coords c;
  dispatch().products[s](P, vertices, T, ids, first, count, out, c);
  redo_outside(w, P, T, ids, first, count, c, [&](std::size_t i, const FaceResult& r) {
    store_products(out, i, r.w[0], r.w[1], r.w[2], r.normal.x, r.normal.y, r.normal.z);
    out.degenerate[i] = r.degenerate ? 1.0 : 0.0;
  });
}

bool select_vector_isa(VectorIsa isa) {
  const Dispatch* d = table_for(isa);
  if (!d) return false;
  active.store(d, std::memory_order_release);
  return true;
}

const char* active_vector_isa() {
  const Dispatch* d = &dispatch();
#if PHONGCL_X86_CLONES
  if (d == &v512_table) return "avx512";
  if (d == &v256_table) return "avx2";
#endif
  return d == &base_table ? "baseline" : "?";
}

std::size_t unit_or_zero_all(dvec3* v, std::size_t n) {
  static_assert(sizeof(dvec3) == 3 * sizeof(double), "dvec3 is three packed doubles");
  const UnitFn fn = dispatch().unit;
  alignas(64) double flag[face_block_size];
  std::size_t zeros = 0;
  for (std::size_t first = 0; first < n; first += face_block_size) {
    const std::size_t count = std::min(face_block_size, n - first);
    fn(&v[first].x, count, flag);
    for (std::size_t i = 0; i < count; ++i) {
      if (flag[i] == 0.0) [[likely]]
        continue;
      v[first + i] = unit_or_zero(v[first + i]);  // x * 1 left it unchanged
      zeros += v[first + i] == dvec3(0.0);
    }
  }
  return zeros;
}

}  // namespace phongcl::normals_detail
