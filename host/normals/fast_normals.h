// The comparison tool's vertex normals (issue 3, docs/NORMALS.md): the render path's weightings (SCENE_FORMAT.md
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
  // One thread only (topology too): for block k of normals_detail::face_block_size faces, the vertex runs
  // [begin, end) whose first face lies in it ("open": zeroed just before the block's contributions are added) and
  // those whose last face lies in it ("close": normalised right after), runs open_runs[2 i], open_runs[2 i + 1] for
  // i in [open_offsets[k], open_offsets[k + 1]) (likewise close). The sums are then zeroed and normalised while in
  // cache instead of in two passes over the whole array; the same operations in the same order, so the same bits.
  // Isolated vertices open and close in block 0 (zero, counted as zero).
  std::vector<std::uint32_t> open_offsets, open_runs, close_offsets, close_runs;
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
