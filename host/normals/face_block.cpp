// The vectorised face loop of the vertex-normal weightings (SCENE_FORMAT.md "Vertex normals", issue 3 "fast"):
// gather a block of faces into structure-of-arrays, run the shared face_core over it, fix up faces outside the
// direct range with the scalar kernel. Compiled twice (AVX2 and baseline x86-64) and chosen at load time; neither
// clone may use FMA, so both give the same bits as the scalar face_kernel.
// -fno-trapping-math lets GCC execute both sides of the kernel's selects (the vectoriser needs that); it changes no
// result: IEEE operations round the same, only the (unused) floating-point exception flags may differ.
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC optimize("no-trapping-math")
#endif
#include <cmath>

#include "normals/face_kernel.h"

namespace phongcl::normals_detail {
namespace {

struct Coords {
  alignas(64) double e1x[face_block_size], e1y[face_block_size], e1z[face_block_size];
  alignas(64) double e2x[face_block_size], e2y[face_block_size], e2z[face_block_size];
};

#if defined(__x86_64__) && defined(__GNUC__) && !defined(__clang__)
#define PHONGCL_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define PHONGCL_CLONES
#endif

template <NormalWeighting W>
inline void core_loop(const Coords& c, std::size_t n, FaceBlock& out) {
  for (std::size_t i = 0; i < n; ++i) {
    const bool ok = face_core<W>(c.e1x[i], c.e1y[i], c.e1z[i], c.e2x[i], c.e2y[i], c.e2z[i], out.nx[i], out.ny[i],
                                 out.nz[i], out.w0[i], out.w1[i], out.w2[i]);
    out.degenerate[i] = ok ? 0.0 : 1.0;
  }
}

PHONGCL_CLONES void loop_uniform(const Coords& c, std::size_t n, FaceBlock& o) {
  core_loop<NormalWeighting::uniform>(c, n, o);
}
PHONGCL_CLONES void loop_area(const Coords& c, std::size_t n, FaceBlock& o) {
  core_loop<NormalWeighting::area>(c, n, o);
}
PHONGCL_CLONES void loop_angle(const Coords& c, std::size_t n, FaceBlock& o) {
  core_loop<NormalWeighting::angle>(c, n, o);
}
PHONGCL_CLONES void loop_max(const Coords& c, std::size_t n, FaceBlock& o) { core_loop<NormalWeighting::max>(c, n, o); }

}  // namespace

void face_block(NormalWeighting w, const dvec3* P, const std::array<std::uint32_t, 3>* T, const std::uint32_t* ids,
                std::size_t first, std::size_t count, FaceBlock& out) {
  Coords c{};
  unsigned char outside[face_block_size];
  for (std::size_t i = 0; i < count; ++i) {
    const auto& t = T[ids ? ids[first + i] : first + i];
    const dvec3 p0 = P[t[0]], e1 = P[t[1]] - p0, e2 = P[t[2]] - p0;
    c.e1x[i] = e1.x;
    c.e1y[i] = e1.y;
    c.e1z[i] = e1.z;
    c.e2x[i] = e2.x;
    c.e2y[i] = e2.y;
    c.e2z[i] = e2.z;
    const double m = std::max({std::fabs(e1.x), std::fabs(e1.y), std::fabs(e1.z), std::fabs(e2.x), std::fabs(e2.y),
                               std::fabs(e2.z)});
    outside[i] = !(m >= kernel_small && m <= kernel_large);
  }
  switch (w) {
    case NormalWeighting::uniform: loop_uniform(c, count, out); break;
    case NormalWeighting::area: loop_area(c, count, out); break;
    case NormalWeighting::angle: loop_angle(c, count, out); break;
    case NormalWeighting::max: loop_max(c, count, out); break;
    case NormalWeighting::file: return;
  }
  for (std::size_t i = 0; i < count; ++i) {
    if (!outside[i]) continue;
    const auto& t = T[ids ? ids[first + i] : first + i];
    const FaceResult r = face_kernel(w, P[t[0]], P[t[1]], P[t[2]]);
    out.nx[i] = r.normal.x;
    out.ny[i] = r.normal.y;
    out.nz[i] = r.normal.z;
    out.w0[i] = r.w[0];
    out.w1[i] = r.w[1];
    out.w2[i] = r.w[2];
    out.degenerate[i] = r.degenerate ? 1.0 : 0.0;
  }
}

}  // namespace phongcl::normals_detail
