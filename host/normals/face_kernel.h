// The comparison tool's vectorised loops over blocks of faces (defined in normals/face_block.cpp): the per-face
// arithmetic of mesh/face_weights.h (the render path's, so the same bits) run over structure-of-arrays blocks in
// instruction-set clones (AVX-512, AVX2, baseline x86-64) chosen at run time, and a batched unit_or_zero. Only the
// tool's fast path (normals/fast_normals.cpp) uses them; the render path never does.
#pragma once
#include <array>
#include <cstddef>
#include <cstdint>

#include <glm/glm.hpp>

#include "mesh/face_weights.h"
#include "scene/scene.h"

namespace phongcl::normals_detail {

// The scalar kernel (face_core, face_kernel, unit_or_zero, ...) under the tool's names.
using namespace phongcl::face_weights;
using glm::dvec3;

// Faces [first, first + count) (count <= face_block_size; 128 keeps a block's arrays in L1) of a triangle list,
// as structure-of-arrays: normal, weights, degenerate flag. Gathers the coordinates, runs face_core over the block
// in a loop the compiler vectorises (AVX-512 or AVX2 where the CPU has it, no FMA: the same bits as the scalar
// kernel), then redoes faces outside the direct range with face_kernel. `vertices` is the number of positions (the
// vector clones load 32 bytes per vertex, so faces that use the last one take the scalar gather). Defined in
// normals/face_block.cpp.
inline constexpr std::size_t face_block_size = 128;
struct FaceBlock {
  alignas(64) double nx[face_block_size], ny[face_block_size], nz[face_block_size];
  alignas(64) double w0[face_block_size], w1[face_block_size], w2[face_block_size];
  alignas(64) double degenerate[face_block_size];  // 1 or 0 (a double keeps the loop in one lane width)
};
void face_block(NormalWeighting w, const dvec3* positions, std::size_t vertices,
                const std::array<std::uint32_t, 3>* triangles, const std::uint32_t* face_ids, std::size_t first,
                std::size_t count, FaceBlock& out);

// The same faces as corner contributions w_k * n_f (component-wise, so the same bits as weight * face_normal in
// the render path's sums): what the fast path adds into its vertex sums, computed in the vectorised loop.
struct FaceProducts {
  // Component c (0: x, 1: y, 2: z) of corner k's w_k * n for face i is v[(3 k + c) * face_block_size + i]; the
  // scatter plan of the fast path (normals/fast_normals.h) addresses corners by that flat "corner code" 3 k B + i.
  alignas(64) double v[9 * face_block_size];
  alignas(64) double degenerate[face_block_size];  // 1 or 0
  double& at(int k, int c, std::size_t i) { return v[(3 * k + c) * face_block_size + i]; }
  double at(int k, int c, std::size_t i) const { return v[(3 * k + c) * face_block_size + i]; }
};
void face_products(NormalWeighting w, const dvec3* positions, std::size_t vertices,
                   const std::array<std::uint32_t, 3>* triangles, const std::uint32_t* face_ids, std::size_t first,
                   std::size_t count, FaceProducts& out);

// The instruction-set clones of the block loops above and below (face_block.cpp). By default the widest one the CPU
// runs (best); select_vector_isa switches every later call to another (tests compare their bits; do not call it
// while normals are being computed) and returns false, changing nothing, when the CPU or the build lacks it.
enum class VectorIsa { best, avx512, avx2, baseline };
bool select_vector_isa(VectorIsa isa);
const char* active_vector_isa();  // "avx512", "avx2" or "baseline"

// unit_or_zero (mesh/face_weights.h) on v[0, n), in place, vectorised: the same bits. Returns how many results
// are zero.
std::size_t unit_or_zero_all(dvec3* v, std::size_t n);

}  // namespace phongcl::normals_detail
