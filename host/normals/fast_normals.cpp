// Fast, deterministic per-vertex normals and the robust fallback of the comparison tool (issue 3,
// docs/NORMALS.md "Degenerate faces"), on the render path's per-face kernel (SCENE_FORMAT.md "Vertex normals").
#include "normals/fast_normals.h"

#include <algorithm>
#include <thread>

#include "core/error.h"
#include "normals/face_kernel.h"

namespace phongcl {
namespace {

using glm::dvec3;
using normals_detail::unit_or_zero;

// Sums in face order (blocks of face_block_size): the same additions, in the same order, as compute_vertex_normals'
// fan sums. With one thread every face, scattered; with more, only this thread's faces (those touching its vertex
// range, in increasing order), each adding only to its own vertices; a face on a range boundary is computed by both
// threads, with the same bits.
void accumulate(const TriMesh& mesh, NormalWeighting w, const VertexNormalIndex& index, int t,
                std::vector<dvec3>& sums) {
  const bool all = index.threads == 1;
  const std::uint32_t* ids = all ? nullptr : index.thread_faces[t].data();
  const std::size_t n = all ? mesh.triangles.size() : index.thread_faces[t].size();
  const std::uint32_t lo = index.vertex_begin[t], hi = index.vertex_begin[t + 1];
  const auto& T = mesh.triangles;
  normals_detail::FaceBlock block;
  for (std::size_t first = 0; first < n; first += normals_detail::face_block_size) {
    const std::size_t count = std::min(normals_detail::face_block_size, n - first);
    normals_detail::face_block(w, mesh.positions.data(), T.data(), ids, first, count, block);
    for (std::size_t i = 0; i < count; ++i) {
      if (block.degenerate[i]) continue;  // adding 0 * 0 would not change a bit
      const auto& tri = T[ids ? ids[first + i] : first + i];
      const dvec3 nf(block.nx[i], block.ny[i], block.nz[i]);
      const double wk[3] = {block.w0[i], block.w1[i], block.w2[i]};
      for (int k = 0; k < 3; ++k)
        if (all || (tri[k] >= lo && tri[k] < hi)) sums[tri[k]] += wk[k] * nf;
    }
  }
}

void run_threads(const TriMesh& mesh, NormalWeighting w, const VertexNormalIndex& index,
                 std::vector<dvec3>& normals) {
  const auto work = [&](int t) {
    accumulate(mesh, w, index, t, normals);
    for (std::uint32_t v = index.vertex_begin[t]; v < index.vertex_begin[t + 1]; ++v)
      normals[v] = unit_or_zero(normals[v]);
  };
  if (index.threads == 1) {
    work(0);
    return;
  }
  std::vector<std::thread> pool;
  for (int t = 1; t < index.threads; ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& th : pool) th.join();
}

// The fallback rules on "slots" (fans or vertices): fan_of(f, k) gives the slot of corner k of face f. Sums run in
// face order over the first-pass values, so the result does not depend on the order slots are repaired in.
template <class FanOf>
FallbackCounts repair(const TriMesh& mesh, std::vector<dvec3>& normals, const std::vector<std::uint8_t>& in_use,
                      FanOf fan_of) {
  FallbackCounts counts;
  constexpr std::uint32_t none = UINT32_MAX;
  std::vector<std::uint32_t> slot(normals.size(), none);
  std::vector<std::uint32_t> zero;
  for (std::size_t i = 0; i < normals.size(); ++i)
    if (in_use[i] && normals[i] == dvec3(0.0)) {
      slot[i] = static_cast<std::uint32_t>(zero.size());
      zero.push_back(static_cast<std::uint32_t>(i));
    }
  counts.zero_fans = zero.size();
  if (zero.empty()) return counts;
  std::vector<dvec3> directions(zero.size(), dvec3(0.0)), neighbours(zero.size(), dvec3(0.0));
  const auto& P = mesh.positions;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
    const auto& tri = mesh.triangles[f];
    const std::uint32_t s[3] = {fan_of(f, 0), fan_of(f, 1), fan_of(f, 2)};
    if (slot[s[0]] == none && slot[s[1]] == none && slot[s[2]] == none) continue;
    // Rule 1 input: the face's own direction, even below the degeneracy threshold (a needle still has one).
    const dvec3 dir = unit_or_zero(glm::cross(P[tri[1]] - P[tri[0]], P[tri[2]] - P[tri[0]]));
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t z = slot[s[k]];
      if (z == none) continue;
      directions[z] += dir;
      neighbours[z] += normals[s[(k + 1) % 3]] + normals[s[(k + 2) % 3]];
    }
  }
  for (std::size_t z = 0; z < zero.size(); ++z) {
    dvec3 n = unit_or_zero(directions[z]);
    if (n != dvec3(0.0)) {
      ++counts.face_directions;
    } else if ((n = unit_or_zero(neighbours[z])) != dvec3(0.0)) {
      ++counts.neighbours;
    } else {
      n = dvec3(0.0, 0.0, 1.0);
      ++counts.constant;
    }
    normals[zero[z]] = n;
  }
  return counts;
}

}  // namespace

VertexNormalIndex build_vertex_normal_index(const TriMesh& mesh, int threads) {
  PHONGCL_CHECK(threads >= 1 && threads <= 256, "threads outside 1..256");
  VertexNormalIndex index;
  const std::size_t nv = mesh.positions.size(), nt = mesh.triangles.size();
  PHONGCL_CHECK(nv < std::size_t(UINT32_MAX) && nt < std::size_t(UINT32_MAX), "mesh too large");
  index.vertices = nv;
  index.triangles = nt;
  index.threads = threads;
  index.valence.assign(nv, 0);
  for (const auto& t : mesh.triangles)
    for (const auto v : t) {
      PHONGCL_CHECK(v < nv, "triangle index out of range");
      ++index.valence[v];
    }
  index.isolated = static_cast<std::size_t>(std::count(index.valence.begin(), index.valence.end(), 0u));
  const std::size_t chunk = (nv + threads - 1) / threads;
  index.vertex_begin.resize(threads + 1);
  for (int t = 0; t <= threads; ++t) index.vertex_begin[t] = static_cast<std::uint32_t>(std::min(nv, t * chunk));
  if (threads > 1) {
    index.thread_faces.resize(threads);
    for (std::size_t f = 0; f < nt; ++f) {
      int owners[3];
      for (int k = 0; k < 3; ++k) owners[k] = static_cast<int>(mesh.triangles[f][k] / chunk);
      for (int k = 0; k < 3; ++k)
        if ((k < 1 || owners[k] != owners[0]) && (k < 2 || owners[k] != owners[1]))
          index.thread_faces[owners[k]].push_back(static_cast<std::uint32_t>(f));
    }
  }
  return index;
}

void fast_vertex_normals(const TriMesh& mesh, NormalWeighting weighting, const VertexNormalIndex& index,
                         std::vector<glm::dvec3>& normals) {
  PHONGCL_CHECK(index.vertices == mesh.positions.size() && index.triangles == mesh.triangles.size(),
                "index built for another mesh");
  normals.assign(mesh.positions.size(), dvec3(0.0));
  PHONGCL_CHECK(weighting != NormalWeighting::file, "file normals have no weighting");
  run_threads(mesh, weighting, index, normals);
}

FallbackCounts apply_vertex_fallbacks(const TriMesh& mesh, const VertexNormalIndex& index,
                                      std::vector<glm::dvec3>& normals) {
  std::vector<std::uint8_t> in_use(normals.size());
  for (std::size_t v = 0; v < normals.size(); ++v) in_use[v] = index.valence[v] > 0;
  return repair(mesh, normals, in_use, [&](std::size_t f, int k) { return mesh.triangles[f][k]; });
}

CornerNormals compute_vertex_normals_robust(const TriMesh& mesh, NormalWeighting weighting, double crease_angle,
                                            FallbackCounts* counts) {
  CornerNormals cn = compute_vertex_normals(mesh, weighting, crease_angle);
  const std::vector<std::uint8_t> in_use(cn.normals.size(), 1);  // every fan has at least one corner
  const FallbackCounts c =
      repair(mesh, cn.normals, in_use, [&](std::size_t f, int k) { return cn.corners[f][k]; });
  if (counts) *counts = c;
  return cn;
}

}  // namespace phongcl
