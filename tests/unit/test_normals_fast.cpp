// Tests of the comparison tool's normals (docs/NORMALS.md): the fast path against the render path's
// compute_vertex_normals (same bits), thread-count determinism, closed forms (cube corner, icosahedron, sphere), the
// degenerate-face rules and fallback, crease splitting with the robust variant, and the OpenMesh peer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <limits>
#include <numeric>

#include <sys/mman.h>
#include <unistd.h>

#include "core/error.h"
#include "mesh/face_weights.h"
#include "mesh/mesh_io.h"
#include "mesh/shapes.h"
#include "mesh/vertex_normals.h"
#include "normals/face_kernel.h"
#include "normals/fast_normals.h"
#include "normals/metrics.h"
#include "normals/openmesh_peer.h"
#include "normals/surfaces.h"

namespace phongcl {
namespace {

using glm::dvec3;
constexpr NormalWeighting schemes[] = {NormalWeighting::uniform, NormalWeighting::area, NormalWeighting::angle,
                                       NormalWeighting::max};

std::vector<dvec3> fast(const TriMesh& m, NormalWeighting w, int threads = 1) {
  std::vector<dvec3> n;
  fast_vertex_normals(m, w, build_vertex_normal_index(m, threads), n);
  return n;
}

bool same_bits(const std::vector<dvec3>& a, const std::vector<dvec3>& b) {
  return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(dvec3)) == 0;
}

TEST(NormalsFast, CornerAngleMatchesAtan2) {
  // The Cephes atan behind the angle weight: within 4 ulps (relative 1e-15) of libm's atan2 over every fold
  // (y < |x|, y > |x|, near the 0.66 reduction point, obtuse x < 0, near 0 and near pi).
  for (double y : {1e-300, 1e-12, 0.1, 0.5, 0.65, 0.66, 0.67, 1.0, 3.0, 1e12})
    for (double x : {-1e12, -3.0, -1.0, -0.66, -1e-9, 0.0, 1e-9, 0.3, 0.66, 1.0, 1.5, 1e8}) {
      const double ref = std::atan2(y, x), got = normals_detail::corner_angle(y, x);
      EXPECT_NEAR(got, ref, 1e-15 * std::fabs(ref) + 1e-300) << y << " " << x;
    }
}

TEST(NormalsFast, BitIdenticalToRenderPathAndAcrossThreads) {
  // Crease 180 fans are vertices; the fast path must give the render path's bits (one implementation), and 2 or
  // 3 threads the bits of 1.
  SurfaceSpec spec;
  spec.kind = SurfaceKind::torus;
  spec.resolution = 24;
  const SurfaceMesh s = make_surface(spec);
  for (const NormalWeighting w : schemes) {
    SCOPED_TRACE(to_string(w));
    const CornerNormals cn = compute_vertex_normals(s.mesh, w, 180.0);
    ASSERT_EQ(cn.normals.size(), s.mesh.positions.size());
    const std::vector<dvec3> one = fast(s.mesh, w, 1);
    EXPECT_TRUE(same_bits(one, cn.normals));
    EXPECT_TRUE(same_bits(one, fast(s.mesh, w, 2)));
    EXPECT_TRUE(same_bits(one, fast(s.mesh, w, 3)));
    EXPECT_TRUE(same_bits(one, fast(s.mesh, w, 1)));  // and across runs
  }
}

TEST(NormalsFast, OneThreadBlockRunsOnShuffledVerticesAndIsolated) {
  // The 1-thread path zeroes each sum before its first face's block and normalises it after its last (runs of
  // VertexNormalIndex); a shuffled vertex numbering makes those runs short and scattered, and isolated vertices (at
  // both ends) must still come out zero. Same bits as 2 threads (which zero and normalise whole ranges).
  SurfaceSpec spec;
  spec.kind = SurfaceKind::torus;
  spec.resolution = 20;  // 2 * 20 * 20 cells: several blocks of 128 faces
  const SurfaceMesh s = make_surface(spec);
  const std::size_t nv = s.mesh.positions.size();
  std::vector<std::uint32_t> perm(nv);
  for (std::size_t v = 0; v < nv; ++v) perm[v] = static_cast<std::uint32_t>((v * 7919 + 13) % nv);
  ASSERT_EQ(std::gcd<std::size_t>(7919, nv), 1u);  // a permutation
  TriMesh m;
  m.positions.assign(nv + 2, dvec3(5.0));
  for (std::size_t v = 0; v < nv; ++v) m.positions[1 + perm[v]] = s.mesh.positions[v];  // 0 and nv + 1 isolated
  for (const auto& t : s.mesh.triangles) m.triangles.push_back({1 + perm[t[0]], 1 + perm[t[1]], 1 + perm[t[2]]});
  for (const NormalWeighting w : schemes) {
    SCOPED_TRACE(to_string(w));
    const std::vector<dvec3> one = fast(m, w, 1), ref = fast(s.mesh, w, 1);
    EXPECT_TRUE(same_bits(one, fast(m, w, 2)));
    EXPECT_EQ(one[0], dvec3(0.0));
    EXPECT_EQ(one[nv + 1], dvec3(0.0));
    bool same = true;
    for (std::size_t v = 0; v < nv; ++v) same = same && std::memcmp(&one[1 + perm[v]], &ref[v], sizeof(dvec3)) == 0;
    EXPECT_TRUE(same);  // renumbering changes no sum's operands or order
  }
}

TEST(NormalsFast, OneThreadScatterPlanOnHighValenceFans) {
  // The one-thread scatter plan sums up to 4 corners of a vertex per entry: a fan of 300 triangles around one
  // centre (all consecutive, so the centre has 128 corners in each full block, across 3 blocks) and a second fan
  // of 7 triangles (entries of 4 + 3 within one block) on a wavy rim must give the render path's bits, for every
  // scheme, like 2 threads (which add one corner at a time).
  TriMesh m;
  for (const auto& [centre, count] : {std::pair{dvec3(0.0), 300}, std::pair{dvec3(5, 0, 0.3), 7}}) {
    const auto c = static_cast<std::uint32_t>(m.positions.size());
    m.positions.push_back(centre);
    for (int i = 0; i <= count; ++i) {
      const double a = 2.0 * 3.14159265358979323846 * i / (count + 1);
      m.positions.push_back(centre + dvec3(std::cos(a), std::sin(a), 0.2 * std::sin(5.0 * a)));
    }
    for (int i = 0; i < count; ++i) m.triangles.push_back({c, c + 1 + i, c + 2 + i});
  }
  for (const NormalWeighting w : schemes) {
    SCOPED_TRACE(to_string(w));
    const std::vector<dvec3> one = fast(m, w, 1);
    EXPECT_TRUE(same_bits(one, compute_vertex_normals(m, w, 180.0).normals));
    EXPECT_TRUE(same_bits(one, fast(m, w, 2)));
  }
}

TEST(NormalsFast, EveryVectorCloneGivesTheBaselineBits) {
  // The face loops are compiled for AVX-512, AVX2 and baseline x86-64 (no FMA, fp-contract off); each clone the CPU
  // runs must give the baseline's bits, for every scheme, on the fast path (face products, batched normalisation):
  // an irregular torus, an irregular sphere at 1e6, and faces outside the direct
  // range (edges of 1e-40 and 1e40, redone by the scalar kernel, and a non-finite one) among ordinary ones.
  SurfaceSpec torus;
  torus.kind = SurfaceKind::torus;
  torus.resolution = 24;
  SurfaceSpec sphere;
  sphere.kind = SurfaceKind::sphere;
  sphere.resolution = 12;
  sphere.offset = 1e6;
  TriMesh odd = make_surface(torus).mesh;
  const std::size_t base = odd.positions.size();
  for (const double scale : {1e-40, 1e40}) {
    const auto v = static_cast<std::uint32_t>(odd.positions.size());
    odd.positions.insert(odd.positions.end(), {{0, 0, 0}, {scale, 0, 0}, {0, scale, 0}, {scale, scale, scale}});
    odd.triangles.insert(odd.triangles.begin() + 5, {{v, v + 1, v + 2}, {v + 1, v + 3, v + 2}});
  }
  odd.positions.push_back({std::numeric_limits<double>::infinity(), 0, 0});
  odd.triangles.push_back({0, 1, static_cast<std::uint32_t>(odd.positions.size() - 1)});
  ASSERT_GT(odd.positions.size(), base);
  // The vector gathers load 32 bytes per vertex and send each group of faces (8 for AVX-512, 4 for AVX2) that uses
  // the last vertex through the scalar gather: numbered backwards, the torus uses its last vertex in its first
  // faces, among full groups.
  TriMesh backwards = make_surface(torus).mesh;
  const auto last = static_cast<std::uint32_t>(backwards.positions.size() - 1);
  std::reverse(backwards.positions.begin(), backwards.positions.end());
  for (auto& t : backwards.triangles)
    for (auto& v : t) v = last - v;
  ASSERT_EQ(backwards.triangles[0][0], last);
  const TriMesh meshes[] = {make_surface(torus).mesh, make_surface(sphere).mesh, odd, backwards};
  using normals_detail::VectorIsa;
  struct Result {
    std::vector<dvec3> fast;
  };
  const auto run = [&](const TriMesh& m, NormalWeighting w) { return Result{fast(m, w)}; };
  ASSERT_TRUE(normals_detail::select_vector_isa(VectorIsa::baseline));
  std::vector<Result> expected;
  for (const TriMesh& m : meshes)
    for (const NormalWeighting w : schemes) expected.push_back(run(m, w));
  int clones = 0;
  for (const VectorIsa isa : {VectorIsa::avx2, VectorIsa::avx512}) {
    if (!normals_detail::select_vector_isa(isa)) continue;
    ++clones;
    SCOPED_TRACE(normals_detail::active_vector_isa());
    std::size_t k = 0;
    for (const TriMesh& m : meshes)
      for (const NormalWeighting w : schemes) {
        SCOPED_TRACE(to_string(w));
        const Result r = run(m, w);
        EXPECT_TRUE(same_bits(r.fast, expected[k].fast));
        ++k;
      }
  }
  ASSERT_TRUE(normals_detail::select_vector_isa(VectorIsa::best));
  // Any x86-64 CPU of the last decade has AVX2; a CPU (or build) without a vector clone cannot check the claim,
  // and says so.
  if (clones == 0) GTEST_SKIP() << "this CPU runs only the baseline clone: nothing to compare";
  std::printf("compared %d vector clone(s) with the baseline, now %s\n", clones, normals_detail::active_vector_isa());
}

// The render path (compute_vertex_normals: mesh/face_weights.h one face at a time, no vector code) and the
// comparison tool's fast path (normals/face_block.cpp, in each instruction-set clone the CPU runs) give the same
// bits: every face's unit normal and three weights, and every vertex normal at crease 180 (one fan per used vertex;
// an unused vertex is zero on the fast path and has no fan on the render path). On every CGAL mesh the reader takes
// and on the analytic surfaces, regular and irregular, at the origin and moved to 1e6.
TEST(NormalsFast, RenderPathAndEveryVectorCloneGiveTheSameBits) {
  std::vector<std::pair<std::string, TriMesh>> meshes;
  for (const auto& entry : std::filesystem::directory_iterator(PHONGCL_DATA_DIR "/cgal")) {
    const std::string ext = entry.path().extension().string();
    if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl") continue;
    try {
      meshes.emplace_back(entry.path().filename().string(), load_mesh(entry.path()));
    } catch (const InputError&) {
      continue;  // face-less or malformed files are refused by the reader: nothing to compare
    }
  }
  ASSERT_GT(meshes.size(), 50u) << "CGAL's meshes in data/cgal (data/fetch_meshes.sh)";
  for (const SurfaceKind kind : {SurfaceKind::sphere, SurfaceKind::torus, SurfaceKind::ellipsoid})
    for (const Tessellation tess : {Tessellation::regular, Tessellation::irregular})
      for (const double offset : {0.0, 1e6}) {
        SurfaceSpec spec;
        spec.kind = kind;
        spec.tessellation = tess;
        spec.resolution = 16;
        spec.offset = offset;
        meshes.emplace_back("surface", make_surface(spec).mesh);
      }
  using normals_detail::VectorIsa;
  std::vector<VectorIsa> isas;
  for (const VectorIsa isa : {VectorIsa::baseline, VectorIsa::avx2, VectorIsa::avx512})
    if (normals_detail::select_vector_isa(isa)) isas.push_back(isa);
  ASSERT_TRUE(normals_detail::select_vector_isa(VectorIsa::best));
  std::size_t faces = 0;
  for (const auto& [name, m] : meshes) {
    SCOPED_TRACE(name);
    for (const NormalWeighting w : schemes) {
      SCOPED_TRACE(to_string(w));
      const CornerNormals render = compute_vertex_normals(m, w, 180.0);
      for (const VectorIsa isa : isas) {
        ASSERT_TRUE(normals_detail::select_vector_isa(isa));
        SCOPED_TRACE(normals_detail::active_vector_isa());
        // Per face: the tool's block loop against the render path's scalar kernel.
        bool faces_same = true;
        normals_detail::FaceBlock block;
        const std::size_t nt = m.triangles.size();
        for (std::size_t first = 0; first < nt; first += normals_detail::face_block_size) {
          const std::size_t count = std::min(normals_detail::face_block_size, nt - first);
          normals_detail::face_block(w, m.positions.data(), m.positions.size(), m.triangles.data(), nullptr, first,
                                     count, block);
          for (std::size_t i = 0; i < count; ++i) {
            const auto& t = m.triangles[first + i];
            const face_weights::FaceResult r = face_weights::face_kernel(w, m.positions[t[0]], m.positions[t[1]],
                                                                         m.positions[t[2]]);
            const double got[6] = {block.nx[i], block.ny[i], block.nz[i], block.w0[i], block.w1[i], block.w2[i]};
            const double want[6] = {r.normal.x, r.normal.y, r.normal.z, r.w[0], r.w[1], r.w[2]};
            faces_same = faces_same && std::memcmp(got, want, sizeof got) == 0;
          }
        }
        EXPECT_TRUE(faces_same);
        // Per vertex: the fast path's sums against the render path's fans.
        const std::vector<dvec3> n = fast(m, w);
        ASSERT_EQ(n.size(), m.positions.size());
        std::vector<char> used(n.size(), 0);
        bool vertices_same = true;
        for (std::size_t f = 0; f < render.normals.size(); ++f) {
          used[render.fan_vertex[f]] = 1;
          const dvec3& got = n[render.fan_vertex[f]];
          vertices_same = vertices_same && std::memcmp(&got, &render.normals[f], sizeof(dvec3)) == 0;
        }
        for (std::size_t v = 0; v < n.size(); ++v) vertices_same = vertices_same && (used[v] || n[v] == dvec3(0.0));
        EXPECT_TRUE(vertices_same);
      }
      faces += m.triangles.size();
    }
  }
  ASSERT_TRUE(normals_detail::select_vector_isa(VectorIsa::best));
  std::printf("%zu meshes, %zu faces x %zu clone(s): the same bits on both paths\n", meshes.size(), faces / 4,
              isas.size());
}

TEST(NormalsFast, FaceLoopsNeverReadPastTheLastVertex) {
  // The vector gathers load 32 bytes per vertex (8 past its z): positions that end exactly at a page with no
  // access (a read past the last vertex would fault), faces using the last vertex in full groups of 8 and 4, in a
  // group's every slot and in the tail; every clone must run and give face_kernel's results.
  const long page = sysconf(_SC_PAGESIZE);
  void* map = mmap(nullptr, 2 * page, PROT_READ | PROT_WRITE, MAP_PRIVATE | MAP_ANONYMOUS, -1, 0);
  ASSERT_NE(map, MAP_FAILED);
  ASSERT_EQ(mprotect(static_cast<char*>(map) + page, page, PROT_NONE), 0);
  constexpr std::uint32_t nv = 40;
  auto* P = reinterpret_cast<dvec3*>(static_cast<char*>(map) + page) - nv;
  for (std::uint32_t v = 0; v < nv; ++v) P[v] = dvec3(std::cos(0.3 * v), std::sin(0.7 * v), 0.05 * v);
  std::vector<std::array<std::uint32_t, 3>> T;
  for (std::uint32_t f = 0; f < 61; ++f) {
    std::array<std::uint32_t, 3> t = {f % nv, (3 * f + 1) % nv, (7 * f + 5) % nv};
    if (f % 9 == 4 || f >= 58) t[f % 3] = nv - 1;  // the last vertex in groups 0-6 and the 5-face tail
    if (t[0] == t[1] || t[1] == t[2] || t[0] == t[2]) t = {nv - 1, f % 20, 20 + f % 19};
    T.push_back(t);
  }
  using normals_detail::VectorIsa;
  for (const VectorIsa isa : {VectorIsa::baseline, VectorIsa::avx2, VectorIsa::avx512}) {
    if (!normals_detail::select_vector_isa(isa)) continue;
    SCOPED_TRACE(normals_detail::active_vector_isa());
    for (const NormalWeighting w : schemes) {
      SCOPED_TRACE(to_string(w));
      normals_detail::FaceProducts out;
      normals_detail::face_products(w, P, nv, T.data(), nullptr, 0, T.size(), out);
      for (std::size_t i = 0; i < T.size(); ++i) {
        const auto r = normals_detail::face_kernel(w, P[T[i][0]], P[T[i][1]], P[T[i][2]]);
        for (int k = 0; k < 3; ++k)
          for (int c = 0; c < 3; ++c) ASSERT_EQ(out.at(k, c, i), r.w[k] * r.normal[c]) << i << " " << k;
      }
    }
  }
  ASSERT_TRUE(normals_detail::select_vector_isa(VectorIsa::best));
  munmap(map, 2 * page);
}

TEST(NormalsFast, CubeCornerAndIcosahedronClosedForms) {
  // Unit cube, faces split along the diagonal through the smallest corner: at vertex 0 = (0,0,0) each of the
  // three faces x=0, y=0, z=0 has two triangles there (45° + 45°, areas 1 + 1, Max: two 45° corners with legs
  // 1 and √2, sin 45°/√2 = 1/2 each), so every scheme is symmetric: -(1,1,1)/√3. Vertex 7 = (1,1,1) lies on one
  // triangle per face: again symmetric. 1e-15: ulps of O(1) sums.
  TriMesh m;
  for (int i = 0; i < 8; ++i) m.positions.push_back({i & 1, (i >> 1) & 1, (i >> 2) & 1});
  m.triangles = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 3, 1}, {0, 2, 3}, {4, 5, 7}, {4, 7, 6}};
  const dvec3 d = dvec3(1.0) / std::sqrt(3.0);
  for (const NormalWeighting w : schemes) {
    const std::vector<dvec3> n = fast(m, w);
    for (int k = 0; k < 3; ++k) {
      EXPECT_NEAR(n[0][k], -d[k], 1e-15) << to_string(w);
      EXPECT_NEAR(n[7][k], d[k], 1e-15) << to_string(w);
    }
  }
  // Regular icosahedron: radial at every vertex for every scheme (5-fold symmetry).
  const TriMesh ico = make_icosphere({0, 0, 0}, 1.0, 0);  // the 12 vertices (0, +-1, +-phi) ... normalised
  ASSERT_EQ(ico.triangles.size(), 20u);
  for (const NormalWeighting w : schemes) {
    const std::vector<dvec3> n = fast(ico, w, 2);
    for (std::size_t v = 0; v < 12; ++v)
      EXPECT_LT(angular_error_deg(n[v], glm::normalize(ico.positions[v])), 1e-12) << to_string(w);
  }
}

TEST(NormalsFast, MaxExactOnIrregularSphereNearAndFar) {
  // Every vertex of the irregular (cube) sphere lies on it, so Max is exact up to rounding: 1e-6°
  // at offset 0 (measured ~1e-12), 1e-5° at offset 1e6 (positions rounded to ~1e-10; cells pi/64 ~ 0.05, the
  // shortest edges of split near-collinear triangles ~0.1 cell: ~2e-8 rad ~ 1e-6°, docs/NORMALS.md).
  // The other schemes' mean error moves by less than 1 % between offset 0 and 1e6.
  SurfaceSpec spec;
  spec.kind = SurfaceKind::sphere;
  spec.resolution = 32;
  const SurfaceMesh near_s = make_surface(spec);
  spec.offset = 1e6;
  const SurfaceMesh far_s = make_surface(spec);
  for (const NormalWeighting w : schemes) {
    SCOPED_TRACE(to_string(w));
    const std::vector<dvec3> a = fast(near_s.mesh, w), b = fast(far_s.mesh, w);
    double mean_a = 0, mean_b = 0, max_a = 0, max_b = 0;
    for (std::size_t v = 0; v < a.size(); ++v) {
      const double ea = angular_error_deg(a[v], near_s.true_normals[v]);
      const double eb = angular_error_deg(b[v], far_s.true_normals[v]);
      mean_a += ea / a.size();
      mean_b += eb / a.size();
      max_a = std::max(max_a, ea);
      max_b = std::max(max_b, eb);
    }
    if (w == NormalWeighting::max) {
      EXPECT_LT(max_a, 1e-6);
      EXPECT_LT(max_b, 1e-5);
    } else {
      EXPECT_GT(mean_a, 0.01);  // not vacuous: these schemes are not exact here
      EXPECT_LT(std::fabs(mean_b - mean_a), 0.01 * mean_a);
    }
  }
}

TEST(NormalsFast, DegenerateRulesAndFallback) {
  // Zero area (collinear), a zero-length edge and a sub-threshold needle get weight 0; a vertex whose faces are
  // all degenerate gets, in the robust variant: rule 1 (the needle's own direction), rule 2 (neighbours' normals)
  // for the collinear fan touching a good face's vertex, or rule 3 (+z) for an isolated collinear triangle. The
  // render path keeps its zeros.
  TriMesh m;
  m.positions = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0},      // 0-2: a good triangle, normal +z
                 {1.5, 0, 0.5}, {2, 0, 1},              // 3-4: collinear with vertex 1 (zero area)
                 {5, 0, 0}, {6, 0, 0}, {5.5, 1e-14, 0},  // 5-7: a needle below the threshold, direction +z
                 {9, 9, 9}, {9, 9, 9}, {9, 9, 9},       // 8-10: all coincident
                 {7, 7, 7}};                            // 11: isolated
  m.triangles = {{0, 1, 2}, {1, 3, 4}, {5, 6, 7}, {8, 9, 10}};
  for (const NormalWeighting w : schemes) {
    SCOPED_TRACE(to_string(w));
    const VertexNormalIndex index = build_vertex_normal_index(m, 1);
    EXPECT_EQ(index.isolated, 1u);
    std::vector<dvec3> n;
    fast_vertex_normals(m, w, index, n);
    EXPECT_EQ(n[0], dvec3(0, 0, 1));
    EXPECT_EQ(n[1], dvec3(0, 0, 1));  // the collinear face adds nothing
    for (const std::uint32_t v : {3u, 4u, 5u, 6u, 7u, 8u, 9u, 10u, 11u}) EXPECT_EQ(n[v], dvec3(0.0)) << v;
    const FallbackCounts c = apply_vertex_fallbacks(m, index, n);
    EXPECT_EQ(c.zero_fans, 8u);         // 3, 4, 5, 6, 7, 8, 9, 10 (not the isolated 11)
    EXPECT_EQ(c.face_directions, 3u);   // the needle's 5, 6, 7
    EXPECT_EQ(c.neighbours, 2u);        // 3 and 4 see vertex 1's +z
    EXPECT_EQ(c.constant, 3u);          // 8, 9, 10
    for (const std::uint32_t v : {3u, 4u, 5u, 6u, 7u, 8u, 9u, 10u}) EXPECT_EQ(n[v], dvec3(0, 0, 1)) << v;
    EXPECT_EQ(n[11], dvec3(0.0));       // isolated vertices get no normal
    // The robust crease variant on the same mesh: the same repairs, per fan.
    FallbackCounts cc;
    const CornerNormals rn = compute_vertex_normals_robust(m, w, 30.0, &cc);
    EXPECT_EQ(cc.zero_fans, 9u);  // below 180 vertex 1's collinear corner is a fan of its own (no shared edge)
    for (const auto& f : rn.normals) EXPECT_NEAR(glm::length(f), 1.0, 1e-15);
  }
}

TEST(NormalsFast, CgalMeshesRobustNoNaNOrZero) {
  // degtri_sliding.off and every CGAL mesh with a face, every scheme, crease 180 (fast path) and 40
  // (robust crease variant): every normal of a non-isolated vertex is unit (1e-14), none NaN or zero.
  namespace fs = std::filesystem;
  std::size_t meshes = 0;
  for (const auto& entry : fs::directory_iterator(PHONGCL_DATA_DIR "/cgal")) {
    if (entry.path().extension() != ".off") continue;
    TriMesh m;
    try {
      m = load_mesh(entry.path());
    } catch (const std::exception&) {
      continue;  // face-less files are refused by the reader (InputError); they have nothing to normal
    }
    ++meshes;
    SCOPED_TRACE(entry.path().filename().string());
    const VertexNormalIndex index = build_vertex_normal_index(m, 1);
    for (const NormalWeighting w : schemes) {
      std::vector<dvec3> n;
      fast_vertex_normals(m, w, index, n);
      apply_vertex_fallbacks(m, index, n);
      std::size_t bad = 0;
      for (std::size_t v = 0; v < n.size(); ++v)
        if (index.valence[v] > 0 && !(std::fabs(glm::length(n[v]) - 1.0) < 1e-14)) ++bad;
      EXPECT_EQ(bad, 0u) << to_string(w);
      const CornerNormals cn = compute_vertex_normals_robust(m, w, 40.0);
      bad = 0;
      for (const auto& f : cn.normals)
        if (!(std::fabs(glm::length(f) - 1.0) < 1e-14)) ++bad;
      EXPECT_EQ(bad, 0u) << to_string(w) << " crease 40";
    }
  }
  EXPECT_GE(meshes, 130u);
}

TEST(NormalsFast, DegtriSlidingNeedsTheFallbackOnlyWhereDegenerate) {
  const TriMesh m = load_mesh(PHONGCL_DATA_DIR "/cgal/degtri_sliding.off");
  for (const NormalWeighting w : schemes) {
    const VertexNormalIndex index = build_vertex_normal_index(m, 1);
    std::vector<dvec3> n;
    fast_vertex_normals(m, w, index, n);
    apply_vertex_fallbacks(m, index, n);
    for (std::size_t v = 0; v < n.size(); ++v) {
      ASSERT_TRUE(std::isfinite(n[v].x) && std::isfinite(n[v].y) && std::isfinite(n[v].z));
      if (index.valence[v]) {
        EXPECT_NEAR(glm::length(n[v]), 1.0, 1e-14) << to_string(w) << " vertex " << v;
      }
    }
  }
}

TEST(NormalsFast, FandiskCreasesKeepSharpEdges) {
  // At crease 40 every corner's normal is within 30° of its own face's normal (sharp edges kept), the
  // edge and split counts are today's (710 creases; a change means the crease rule changed), and at 180 the same
  // mesh has corners far off their face normal (so the 30° bound is not vacuous).
  const TriMesh m = load_mesh(PHONGCL_DATA_DIR "/cgal/fandisk.off");
  for (const NormalWeighting w : schemes) {
    SCOPED_TRACE(to_string(w));
    FallbackCounts fb;
    const CornerNormals cn = compute_vertex_normals_robust(m, w, 40.0, &fb);
    EXPECT_EQ(cn.crease_edges, 710u);
    EXPECT_EQ(cn.vertices_split, 698u);
    EXPECT_EQ(fb.zero_fans, 0u);
    double worst40 = 0.0, worst180 = 0.0;
    const CornerNormals smooth = compute_vertex_normals(m, w, 180.0);
    for (std::size_t t = 0; t < m.triangles.size(); ++t) {
      const auto& tri = m.triangles[t];
      const dvec3 ng = glm::normalize(
          glm::cross(m.positions[tri[1]] - m.positions[tri[0]], m.positions[tri[2]] - m.positions[tri[0]]));
      for (int k = 0; k < 3; ++k) {
        worst40 = std::max(worst40, angular_error_deg(cn.normals[cn.corners[t][k]], ng));
        worst180 = std::max(worst180, angular_error_deg(smooth.normals[smooth.corners[t][k]], ng));
      }
    }
    EXPECT_LT(worst40, 30.0);
    EXPECT_GT(worst180, 40.0);
  }
}

TEST(NormalsFast, OpenMeshPeerIsTheUniformMean) {
  // OpenMesh's update_vertex_normals() is the unweighted mean of unit face normals: our uniform scheme up to the
  // summation order (1e-12°), and our weightings written on its halfedge structure agree with the fast path.
  SurfaceSpec spec;
  spec.kind = SurfaceKind::ellipsoid;
  spec.resolution = 16;
  const SurfaceMesh s = make_surface(spec);
  const PeerRun peer = openmesh_vertex_normals(s.mesh, 2);
  EXPECT_EQ(peer.faces_rejected, 0u);
  EXPECT_TRUE(peer.bit_identical);
  const std::vector<dvec3> uni = fast(s.mesh, NormalWeighting::uniform);
  for (std::size_t v = 0; v < uni.size(); ++v) EXPECT_LT(angular_error_deg(peer.normals[v], uni[v]), 1e-12);
  for (const NormalWeighting w : schemes) {
    const std::vector<dvec3> he = openmesh_weighted_normals(s.mesh, w), ours = fast(s.mesh, w);
    for (std::size_t v = 0; v < ours.size(); ++v) EXPECT_LT(angular_error_deg(he[v], ours[v]), 1e-12) << to_string(w);
  }
}

}  // namespace
}  // namespace phongcl
