// Fast, deterministic per-vertex normals and the robust fallback of the comparison tool
// (docs/NORMALS.md "Degenerate faces"), on the render path's per-face kernel (docs/FORMAT.md "Vertex normals").
#include "normals/fast_normals.h"

#include <algorithm>
#include <thread>

#include "core/error.h"
#include "normals/face_kernel.h"

namespace phongcl {
namespace {

using glm::dvec3;
using normals_detail::unit_or_zero;

// One class of the scatter plan (VertexNormalIndex): n entries of C corners each, summed in registers. An opening
// entry starts from +0 + c (not c: +0 + -0 is +0, as when adding to a zeroed sum).
template <int C, bool Open>
[[gnu::always_inline]] inline void add_plan_entries(const double* products, dvec3* sums, const std::uint32_t*& vertex,
                                              const std::uint16_t*& corner, unsigned n) {
  constexpr std::size_t B = normals_detail::face_block_size;
  for (unsigned e = 0; e < n; ++e) {
    dvec3& s = sums[vertex[e]];
    double x = Open ? 0.0 : s.x, y = Open ? 0.0 : s.y, z = Open ? 0.0 : s.z;
    for (int j = 0; j < C; ++j) {
      const unsigned c = corner[j];
      x += products[c];
      y += products[c + B];
      z += products[c + 2 * B];
    }
    corner += C;
    s = dvec3(x, y, z);
  }
  vertex += n;
}

// One thread: faces in plain order (no face list), the block's products added by the scatter plan, each sum
// normalised right after its last face's block (VertexNormalIndex), while it is still in cache.
std::size_t accumulate_one(const TriMesh& mesh, NormalWeighting w, const VertexNormalIndex& index, dvec3* sums) {
  constexpr std::size_t B = normals_detail::face_block_size;
  const std::size_t n = mesh.triangles.size();
  const std::size_t blocks = index.close_offsets.size() - 1;
  const auto* T = mesh.triangles.data();
  const auto* P = mesh.positions.data();
  const std::uint32_t* close = index.close_runs.data();
  const std::uint32_t* vertex = index.plan_vertex.data();
  const std::uint16_t* corner = index.plan_corner.data();
  for (std::size_t r = 0; r < index.isolated_runs.size(); r += 2)
    std::fill(sums + index.isolated_runs[r], sums + index.isolated_runs[r + 1], dvec3(0.0));
  std::size_t zeros = 0;
  normals_detail::FaceProducts b;
  for (std::size_t k = 0; k < blocks; ++k) {
    const std::size_t first = k * B;
    const std::size_t count = first < n ? std::min(B, n - first) : 0;
    normals_detail::face_products(w, P, mesh.positions.size(), T, nullptr, first, count, b);
    const std::uint16_t* cls = &index.plan_class[VertexNormalIndex::plan_classes * k];
    add_plan_entries<4, true>(b.v, sums, vertex, corner, cls[0]);
    add_plan_entries<3, true>(b.v, sums, vertex, corner, cls[1]);
    add_plan_entries<2, true>(b.v, sums, vertex, corner, cls[2]);
    add_plan_entries<1, true>(b.v, sums, vertex, corner, cls[3]);
    add_plan_entries<4, false>(b.v, sums, vertex, corner, cls[4]);
    add_plan_entries<3, false>(b.v, sums, vertex, corner, cls[5]);
    add_plan_entries<2, false>(b.v, sums, vertex, corner, cls[6]);
    add_plan_entries<1, false>(b.v, sums, vertex, corner, cls[7]);
    for (std::uint32_t r = index.close_offsets[k]; r < index.close_offsets[k + 1]; ++r)
      zeros += normals_detail::unit_or_zero_all(sums + close[2 * r], close[2 * r + 1] - close[2 * r]);
  }
  return zeros;
}

// Sums in face order (blocks of face_block_size): the same additions, in the same order, as compute_vertex_normals'
// fan sums (the contributions w_k * n_f come from the vectorised face loop, the same products as there). A
// degenerate face adds +-0 (its normal and weights are 0), which changes no bit of a sum that starts at +0, so
// there is no test. With one thread every face; with more, only this thread's faces (those touching its vertex
// range, in increasing order), each adding only to its own vertices; a face on a range boundary is computed by
// both threads, with the same bits. Then the thread's range is normalised. Returns the number of zero normals.
std::size_t accumulate(const TriMesh& mesh, NormalWeighting w, const VertexNormalIndex& index, int t, dvec3* sums) {
  if (index.threads == 1) return accumulate_one(mesh, w, index, sums);
  // Thread t walks the faces touching its vertex range [lo, hi) in face order and adds only to its own vertices.
  const std::uint32_t* ids = index.thread_faces[t].data();
  const std::size_t n = index.thread_faces[t].size();
  const std::uint32_t lo = index.vertex_begin[t], hi = index.vertex_begin[t + 1];
  const auto* T = mesh.triangles.data();
  std::fill(sums + lo, sums + hi, dvec3(0.0));
  normals_detail::FaceProducts b;
  for (std::size_t first = 0; first < n; first += normals_detail::face_block_size) {
    const std::size_t count = std::min(normals_detail::face_block_size, n - first);
    normals_detail::face_products(w, mesh.positions.data(), mesh.positions.size(), T, ids, first, count, b);
    for (std::size_t i = 0; i < count; ++i) {
      const auto& tri = T[ids[first + i]];
      if (tri[0] >= lo && tri[0] < hi) sums[tri[0]] += dvec3(b.at(0, 0, i), b.at(0, 1, i), b.at(0, 2, i));
      if (tri[1] >= lo && tri[1] < hi) sums[tri[1]] += dvec3(b.at(1, 0, i), b.at(1, 1, i), b.at(1, 2, i));
      if (tri[2] >= lo && tri[2] < hi) sums[tri[2]] += dvec3(b.at(2, 0, i), b.at(2, 1, i), b.at(2, 2, i));
    }
  }
  return normals_detail::unit_or_zero_all(sums + lo, hi - lo);
}

// Returns the number of zero normals (isolated vertices included).
std::size_t run_threads(const TriMesh& mesh, NormalWeighting w, const VertexNormalIndex& index,
                        std::vector<dvec3>& normals) {
  std::vector<std::size_t> zeros(index.threads, 0);
  const auto work = [&](int t) { zeros[t] = accumulate(mesh, w, index, t, normals.data()); };
  if (index.threads == 1) {
    work(0);
  } else {
    std::vector<std::thread> pool;
    for (int t = 1; t < index.threads; ++t) pool.emplace_back(work, t);
    work(0);
    for (auto& th : pool) th.join();
  }
  std::size_t total = 0;
  for (const auto z : zeros) total += z;
  return total;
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
  if (threads == 1) {
    constexpr std::size_t B = normals_detail::face_block_size;
    constexpr int C = VertexNormalIndex::plan_max_corners;
    const std::size_t blocks = std::max<std::size_t>(1, (nt + B - 1) / B);
    // Each vertex's last block (isolated: block 0), bucketed by block in increasing vertex order (counting sort)
    // and merged into runs of consecutive vertices.
    std::vector<std::uint32_t> last_block(nv, 0);
    for (std::size_t f = 0; f < nt; ++f)
      for (const auto v : mesh.triangles[f]) last_block[v] = static_cast<std::uint32_t>(f / B);
    {
      std::vector<std::uint32_t> start(blocks + 1, 0);
      for (std::size_t v = 0; v < nv; ++v) ++start[last_block[v] + 1];
      for (std::size_t k = 0; k < blocks; ++k) start[k + 1] += start[k];
      std::vector<std::uint32_t> order(nv), fill(start.begin(), start.end() - 1);
      for (std::size_t v = 0; v < nv; ++v) order[fill[last_block[v]]++] = static_cast<std::uint32_t>(v);
      index.close_offsets.assign(blocks + 1, 0);
      for (std::size_t k = 0; k < blocks; ++k) {
        for (std::uint32_t i = start[k]; i < start[k + 1]; ++i) {
          const std::uint32_t v = order[i];
          if (i > start[k] && index.close_runs.back() == v) {
            index.close_runs.back() = v + 1;  // extends the current run
          } else {
            index.close_runs.push_back(v);
            index.close_runs.push_back(v + 1);
          }
        }
        index.close_offsets[k + 1] = static_cast<std::uint32_t>(index.close_runs.size() / 2);
      }
    }
    for (std::size_t v = 0; v < nv; ++v)
      if (index.valence[v] == 0) {
        if (!index.isolated_runs.empty() && index.isolated_runs.back() == v) {
          ++index.isolated_runs.back();
        } else {
          index.isolated_runs.push_back(static_cast<std::uint32_t>(v));
          index.isolated_runs.push_back(static_cast<std::uint32_t>(v + 1));
        }
      }
    // The scatter plan, block by block: the block's vertices in order of first corner, their corner codes in face
    // order, cut into entries of at most C corners and emitted class by class.
    index.plan_class.assign(VertexNormalIndex::plan_classes * blocks, 0);
    index.plan_corner.reserve(3 * nt);
    std::vector<std::uint32_t> slot(nv, UINT32_MAX), verts, offset, fill;
    std::vector<std::uint16_t> codes;
    std::vector<std::uint8_t> opened(nv, 0);
    std::vector<std::uint32_t> bucket[VertexNormalIndex::plan_classes];  // (vertex, first code index, count)
    for (std::size_t k = 0; k < blocks; ++k) {
      const std::size_t first = k * B, count = first < nt ? std::min(B, nt - first) : 0;
      verts.clear();
      offset.assign(1, 0);
      for (std::size_t i = 0; i < count; ++i)
        for (const auto v : mesh.triangles[first + i])
          if (slot[v] == UINT32_MAX) {
            slot[v] = static_cast<std::uint32_t>(verts.size());
            verts.push_back(v);
            offset.push_back(0);
          }
      for (std::size_t i = 0; i < count; ++i)
        for (const auto v : mesh.triangles[first + i]) ++offset[slot[v] + 1];
      for (std::size_t j = 0; j < verts.size(); ++j) offset[j + 1] += offset[j];
      codes.assign(3 * count, 0);
      fill.assign(offset.begin(), offset.end() - 1);
      for (std::size_t i = 0; i < count; ++i)
        for (int c = 0; c < 3; ++c)
          codes[fill[slot[mesh.triangles[first + i][c]]]++] = static_cast<std::uint16_t>(3 * c * B + i);
      for (auto& b : bucket) b.clear();
      for (std::size_t j = 0; j < verts.size(); ++j) {
        const std::uint32_t v = verts[j];
        for (std::uint32_t at = offset[j]; at < offset[j + 1]; at += C) {
          const std::uint32_t n = std::min<std::uint32_t>(C, offset[j + 1] - at);
          const int cls = (opened[v] ? C : 0) + (C - static_cast<int>(n));
          opened[v] = 1;
          bucket[cls].insert(bucket[cls].end(), {v, at, n});
        }
        slot[v] = UINT32_MAX;
      }
      for (int cls = 0; cls < VertexNormalIndex::plan_classes; ++cls) {
        const auto& e = bucket[cls];
        index.plan_class[VertexNormalIndex::plan_classes * k + cls] = static_cast<std::uint16_t>(e.size() / 3);
        for (std::size_t r = 0; r < e.size(); r += 3) {
          index.plan_vertex.push_back(e[r]);
          index.plan_corner.insert(index.plan_corner.end(), codes.begin() + e[r + 1],
                                   codes.begin() + e[r + 1] + e[r + 2]);
        }
      }
    }
  } else {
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
  PHONGCL_CHECK(weighting != NormalWeighting::file, "file normals have no weighting");
  normals.resize(mesh.positions.size());  // every thread zeroes its own range first
  run_threads(mesh, weighting, index, normals);
}

FallbackCounts robust_vertex_normals(const TriMesh& mesh, NormalWeighting weighting, const VertexNormalIndex& index,
                                     std::vector<glm::dvec3>& normals) {
  PHONGCL_CHECK(index.vertices == mesh.positions.size() && index.triangles == mesh.triangles.size(),
                "index built for another mesh");
  PHONGCL_CHECK(weighting != NormalWeighting::file, "file normals have no weighting");
  normals.resize(mesh.positions.size());
  // Isolated vertices are always zero; any other zero needs the fallback pass (the same as
  // apply_vertex_fallbacks, which finds nothing to do otherwise).
  if (run_threads(mesh, weighting, index, normals) == index.isolated) return FallbackCounts{};
  return apply_vertex_fallbacks(mesh, index, normals);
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
