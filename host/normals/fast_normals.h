// The comparison tool's vertex normals (docs/NORMALS.md): the render path's weightings (docs/FORMAT.md
// "Vertex normals", the same per-face kernel, the same bits) computed fast and deterministically over a
// face-to-vertex index, threads partitioned by vertex ranges, plus the robust variant whose deterministic fallback
// gives every vertex that lies on a face a unit normal (the render path keeps its zero fans instead).
#pragma once
#include <cstddef>
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/tri_mesh.h"
#include "mesh/vertex_normals.h"
#include "scene/scene.h"

namespace phongcl {

// Topology prepared once per mesh and thread count (like OpenMesh's halfedge structure, it is not part of a timed
// normal computation: it depends on the triangles only, never on the positions). Thread t owns the vertices
// [vertex_begin[t], vertex_begin[t + 1]) and walks, in increasing order, the faces that touch them; each vertex's
// sum therefore runs over its faces in face order whatever the thread count, which makes the result bit-identical
// for every thread count.
struct VertexNormalIndex {
  std::size_t vertices = 0, triangles = 0;
  int threads = 1;
  std::vector<std::uint32_t> vertex_begin;             // threads + 1 entries
  std::vector<std::vector<std::uint32_t>> thread_faces;  // empty when threads == 1 (all faces)
  std::vector<std::uint32_t> valence;                  // faces per vertex (0: isolated)
  std::size_t isolated = 0;                            // vertices on no face
  // One thread only (topology too; docs/NORMALS.md "Speed"), for block k of normals_detail::face_block_size faces:
  // - The scatter plan. Each vertex with corners in the block gets entries of up to 4 of its corners, in face order:
  //   plan_vertex[e] and, per corner, its code 3 k' B + i into the block's FaceProducts (plan_corner). The entries
  //   come in 8 classes, plan_class[8 k + c] entries each: "opening" (the vertex's first face is in this block: its
  //   sum starts from +0) with 4, 3, 2, 1 corners, then "continuing" (adds to the stored sum) with 4, 3, 2, 1; a
  //   vertex with more than 4 corners in a block has one entry per 4, in order. An entry sums its corners in
  //   registers: the same additions in the same order as adding one corner at a time to memory (so the same bits),
  //   without the store-to-load chains of consecutive faces sharing a vertex, and with fixed trip counts per class.
  // - close_runs: vertex runs [close_runs[2 i], close_runs[2 i + 1]) for i in [close_offsets[k],
  //   close_offsets[k + 1]) whose last face lies in the block, normalised right after it (still in cache).
  // Isolated vertices (isolated_runs, zeroed first) close in block 0.
  static constexpr int plan_classes = 8, plan_max_corners = 4;
  std::vector<std::uint32_t> plan_vertex;
  std::vector<std::uint16_t> plan_corner, plan_class;
  std::vector<std::uint32_t> close_offsets, close_runs, isolated_runs;
};

VertexNormalIndex build_vertex_normal_index(const TriMesh& mesh, int threads);

// How the robust variant repaired fans whose weighted sum was zero (all their faces degenerate), in rule order.
struct FallbackCounts {
  std::size_t zero_fans = 0;       // fans (or vertices) whose weighted sum was zero
  std::size_t face_directions = 0; // rule 1: the sum of the unit directions of the fan's non-zero cross products
  std::size_t neighbours = 0;      // rule 2: the sum of the normals at the other corners of the fan's faces
  std::size_t constant = 0;        // rule 3: +z
};

// One unit-or-zero normal per vertex, no creases (crease_angle 180): bit-identical to compute_vertex_normals'
// fans at 180. Isolated vertices get zero. weighting must not be "file".
void fast_vertex_normals(const TriMesh& mesh, NormalWeighting weighting, const VertexNormalIndex& index,
                         std::vector<glm::dvec3>& normals);

// The robust rule on per-vertex normals from fast_vertex_normals: every zero normal of a non-isolated vertex is
// replaced (rules of FallbackCounts, evaluated against the first-pass normals, so the result is order-free).
FallbackCounts apply_vertex_fallbacks(const TriMesh& mesh, const VertexNormalIndex& index,
                                      std::vector<glm::dvec3>& normals);

// fast_vertex_normals followed by apply_vertex_fallbacks, the same bits and counts; the zero test is fused into the
// normalisation, so a mesh with no zero fan (the usual case) costs no extra pass.
FallbackCounts robust_vertex_normals(const TriMesh& mesh, NormalWeighting weighting, const VertexNormalIndex& index,
                                     std::vector<glm::dvec3>& normals);

// compute_vertex_normals (creases and all) with the same fallback applied to its zero fans.
CornerNormals compute_vertex_normals_robust(const TriMesh& mesh, NormalWeighting weighting, double crease_angle,
                                            FallbackCounts* counts = nullptr);

}  // namespace phongcl
