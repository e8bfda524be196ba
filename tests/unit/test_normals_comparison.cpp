// Tests of the comparison runner (docs/NORMALS.md): analytic surfaces, the error metrics, the CSV columns,
// mesh files against the mean of the schemes, and the convergence fit.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>
#include <utility>

#include "core/error.h"
#include "normals/comparison.h"
#include "normals/metrics.h"
#include "normals/surfaces.h"

namespace phongcl {
namespace {

using glm::dvec3;

TEST(NormalsComparison, SurfacesLieOnTheirShapes) {
  // Every vertex on the implicit surface (1e-14: rounding of sin/cos/tan and of q/|q|), true normals unit and
  // outward (along the gradient), counts as documented (torus 2N × N cells; sphere and ellipsoid a cube sphere,
  // 6N² cells, 6N² + 2 vertices with cube edges and corners shared), the same mesh for the same seed.
  for (const SurfaceKind k : {SurfaceKind::sphere, SurfaceKind::torus, SurfaceKind::ellipsoid})
    for (const Tessellation t : {Tessellation::regular, Tessellation::irregular}) {
      SCOPED_TRACE(std::string(to_string(k)) + " " + to_string(t));
      SurfaceSpec spec{k, t, 12, 0.0, 5};
      const SurfaceMesh s = make_surface(spec);
      const bool torus = k == SurfaceKind::torus;
      const std::size_t grid = torus ? 2 * 12 * 12 : 6 * 12 * 12 + 2;
      const std::size_t base_tris = torus ? 2 * 24 * 12 : 12 * 12 * 12;
      const std::size_t splits = t == Tessellation::irregular ? base_tris / 4 : 0;
      EXPECT_EQ(s.mesh.positions.size(), grid + splits);
      EXPECT_EQ(s.mesh.triangles.size(), base_tris + 2 * splits);
      EXPECT_DOUBLE_EQ(s.cell, torus ? M_PI / 12 : M_PI / 24);
      for (std::size_t v = 0; v < s.mesh.positions.size(); ++v) {
        const dvec3 p = s.mesh.positions[v];
        double f = 0.0;
        dvec3 grad;
        if (torus) {
          const double q = std::sqrt(p.x * p.x + p.y * p.y);
          f = (q - 1.0) * (q - 1.0) + p.z * p.z - 0.25;
          grad = dvec3((q - 1.0) * p.x / q, (q - 1.0) * p.y / q, p.z);
        } else {
          const dvec3 ax = k == SurfaceKind::sphere ? dvec3(1.0) : dvec3(1.0, 0.75, 0.5);
          f = glm::dot(p / ax, p / ax) - 1.0;
          grad = p / (ax * ax);
        }
        EXPECT_NEAR(f, 0.0, 1e-14);
        EXPECT_LT(angular_error_deg(s.true_normals[v], grad), 1e-10);
      }
      // Outward: every triangle, regular or irregular (the cube sphere has no poles where a jittered triangle could
      // fold; ±0.25 cell keeps every parameter triangle counter-clockwise).
      std::size_t outward = 0;
      for (const auto& tri : s.mesh.triangles) {
        const dvec3 c = glm::cross(s.mesh.positions[tri[1]] - s.mesh.positions[tri[0]],
                                   s.mesh.positions[tri[2]] - s.mesh.positions[tri[0]]);
        outward += glm::dot(c, s.true_normals[tri[0]]) > 0.0;
      }
      EXPECT_EQ(outward, s.mesh.triangles.size());
      // Closed and consistently oriented: every directed edge once, its reverse once (so every edge has exactly two
      // triangles, traversing it in opposite directions). A vertex of a cube edge duplicated between two faces, or
      // a face with the wrong orientation, breaks this.
      std::map<std::pair<std::uint32_t, std::uint32_t>, int> directed;
      for (const auto& tri : s.mesh.triangles)
        for (int e = 0; e < 3; ++e) ++directed[{tri[e], tri[(e + 1) % 3]}];
      std::size_t bad = 0;
      for (const auto& [edge, count] : directed) {
        const auto rev = directed.find({edge.second, edge.first});
        bad += count != 1 || rev == directed.end() || rev->second != 1;
      }
      EXPECT_EQ(bad, 0u);
      EXPECT_EQ(directed.size(), 3 * s.mesh.triangles.size());
      // Closed genus 0 (sphere, ellipsoid) or 1 (torus): V - E + F = 2 or 0.
      const long euler = long(s.mesh.positions.size()) - long(directed.size() / 2) + long(s.mesh.triangles.size());
      EXPECT_EQ(euler, torus ? 0 : 2);
      const SurfaceMesh again = make_surface(spec);
      EXPECT_EQ(again.mesh.positions, s.mesh.positions);
      EXPECT_EQ(again.mesh.triangles, s.mesh.triangles);
    }
}

TEST(NormalsComparison, CubeSphereIrregularMovesEdgeVerticesAlongTheEdge) {
  // Irregular vs regular cube sphere, same N: the grid vertices (the first 6N² + 2, in the same order) all move
  // except the 8 cube corners; a vertex on a cube edge (two cube coordinates ±1 on the regular mesh, i.e. two of
  // |x|, |y|, |z| equal and largest) stays on that edge: the same two coordinates keep |q_a| = |q_b| = max.
  const int n = 8;
  const SurfaceMesh reg = make_surface({SurfaceKind::sphere, Tessellation::regular, n, 0.0, 5});
  const SurfaceMesh irr = make_surface({SurfaceKind::sphere, Tessellation::irregular, n, 0.0, 5});
  const std::size_t grid = 6 * n * n + 2;
  ASSERT_EQ(reg.mesh.positions.size(), grid);
  std::size_t fixed = 0, on_edge = 0;
  for (std::size_t v = 0; v < grid; ++v) {
    const dvec3 a = reg.mesh.positions[v], b = irr.mesh.positions[v];
    fixed += a == b;
    const dvec3 qa = glm::abs(a) / std::max({std::fabs(a.x), std::fabs(a.y), std::fabs(a.z)});
    const dvec3 qb = glm::abs(b) / std::max({std::fabs(b.x), std::fabs(b.y), std::fabs(b.z)});
    int ones = 0;
    for (int k = 0; k < 3; ++k) ones += std::fabs(qa[k] - 1.0) < 1e-12;
    if (ones == 2) {
      ++on_edge;
      for (int k = 0; k < 3; ++k)
        if (std::fabs(qa[k] - 1.0) < 1e-12) {
          EXPECT_NEAR(qb[k], 1.0, 1e-12) << v;  // the vertex left neither face of its edge
        }
      // moved by at most 0.25 cell (pi / (2n) at most on the sphere, plus rounding)
      EXPECT_LT(glm::length(a - b), 0.25 * M_PI / (2 * n) + 1e-12);
    }
  }
  EXPECT_EQ(fixed, 8u);
  EXPECT_EQ(on_edge, 12u * (n - 1));
}

TEST(NormalsComparison, AngularErrorAccurateNearZero) {
  // atan2 keeps 1e-9 degree differences that acos would round to 0 or to ~1e-6.
  const double a = 1e-9 * M_PI / 180.0;
  EXPECT_NEAR(angular_error_deg(dvec3(0, 0, 1), dvec3(std::sin(a), 0, std::cos(a))), 1e-9, 1e-18);
  EXPECT_NEAR(angular_error_deg(dvec3(1, 0, 0), dvec3(-1, 0, 0)), 180.0, 1e-12);
  EXPECT_TRUE(std::isnan(angular_error_deg(dvec3(NAN, 0, 0), dvec3(1, 0, 0))));
  const ErrorStats s = summarize_errors({1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, NAN});
  EXPECT_EQ(s.count, 20u);
  EXPECT_EQ(s.nan_count, 1u);
  EXPECT_DOUBLE_EQ(s.mean, 10.5);
  EXPECT_DOUBLE_EQ(s.p95, 19.0);  // nearest rank: the ceil(0.95 * 20) = 19th smallest
  EXPECT_DOUBLE_EQ(s.max, 20.0);
  EXPECT_NEAR(s.rms, std::sqrt(2870.0 / 20.0), 1e-12);
}

TEST(NormalsComparison, CsvColumnsAndRows) {
  SurfaceSpec spec{SurfaceKind::sphere, Tessellation::irregular, 10, 0.0, 3};
  SurfaceMesh s = make_surface(spec);
  ComparisonInput in{"sphere", "irregular", std::move(s.mesh), std::move(s.true_normals), s.cell};
  ComparisonOptions opt;
  opt.repeat = 1;
  opt.verify_threads = 2;
  const ComparisonResult r = run_comparison(in, opt);
  EXPECT_EQ(csv_header(), "surface,tessellation,vertices,scheme,mean_deg,rms_deg,p95_deg,max_deg,nan_count,"
                          "ms_per_mvert\n");
  std::istringstream rows(csv_rows(r));
  std::string line;
  std::vector<std::string> names;
  while (std::getline(rows, line)) {
    EXPECT_EQ(std::count(line.begin(), line.end(), ','), 9) << line;
    EXPECT_EQ(line.rfind("sphere,irregular," + std::to_string(r.vertices) + ",", 0), 0u) << line;
    names.push_back(line.substr(line.find(',', line.find(',', line.find(',') + 1) + 1) + 1));
  }
  ASSERT_EQ(r.rows.size(), 5u);
  for (const SchemeRow& row : r.rows) {
    EXPECT_EQ(row.stats.nan_count + row.stats.zero_count, 0u);
    EXPECT_TRUE(row.repeats_identical);
    if (row.scheme != "openmesh") {
      EXPECT_TRUE(row.threads_identical) << row.scheme;
    }
    if (row.scheme == "max") {
      EXPECT_LT(row.stats.max, 1e-6);  // exact on a sphere
    }
  }
  EXPECT_EQ(names.size(), 5u);
  EXPECT_THROW(parse_scheme_list("uniform,cotan"), UsageError);
}

TEST(NormalsComparison, ShuffledOrderIsTheSameMesh) {
  // --shuffle: a permutation of the vertices (true normals and colours with them) and of the faces, each face's
  // corners in their order; the same seed gives the same order. The errors are those of the original order up to
  // the rounding of the sums, which now run over each vertex's faces in another order (1e-12 of each statistic).
  SurfaceSpec spec{SurfaceKind::torus, Tessellation::irregular, 12, 0.0, 3};
  SurfaceMesh s = make_surface(spec);
  ComparisonInput in{"torus", "irregular", s.mesh, s.true_normals, s.cell};
  for (std::size_t v = 0; v < in.mesh.positions.size(); ++v) in.mesh.colors.push_back(dvec3(double(v), 0.0, 0.0));
  ComparisonInput a = in, b = in, c = in;
  shuffle_order(a, 7);
  shuffle_order(b, 7);
  shuffle_order(c, 8);
  EXPECT_EQ(a.tessellation, "irregular shuffled");
  EXPECT_TRUE(a.mesh.positions == b.mesh.positions && a.mesh.triangles == b.mesh.triangles);
  EXPECT_FALSE(a.mesh.positions == c.mesh.positions);
  ASSERT_EQ(a.mesh.positions.size(), in.mesh.positions.size());
  ASSERT_EQ(a.mesh.triangles.size(), in.mesh.triangles.size());
  std::vector<int> seen(in.mesh.positions.size(), 0);
  std::size_t moved = 0;
  for (std::size_t v = 0; v < a.mesh.positions.size(); ++v) {
    const auto old = static_cast<std::size_t>(a.mesh.colors[v].x);  // the colour carries the old index
    ASSERT_LT(old, seen.size());
    ++seen[old];
    moved += old != v;
    EXPECT_EQ(a.mesh.positions[v], in.mesh.positions[old]);
    EXPECT_EQ(a.truth[v], in.truth[old]);
  }
  EXPECT_EQ(std::count(seen.begin(), seen.end(), 1), std::ptrdiff_t(seen.size()));  // a bijection
  EXPECT_GT(moved, seen.size() / 2);
  // Faces: the same triangles (as old-index triples with the corner order kept), in another order.
  const auto old_triple = [&](const std::array<std::uint32_t, 3>& t) {
    return std::array<std::uint32_t, 3>{static_cast<std::uint32_t>(a.mesh.colors[t[0]].x),
                                        static_cast<std::uint32_t>(a.mesh.colors[t[1]].x),
                                        static_cast<std::uint32_t>(a.mesh.colors[t[2]].x)};
  };
  std::vector<std::array<std::uint32_t, 3>> got, want = in.mesh.triangles;
  for (const auto& t : a.mesh.triangles) got.push_back(old_triple(t));
  EXPECT_FALSE(got == want);
  std::sort(got.begin(), got.end());
  std::sort(want.begin(), want.end());
  EXPECT_TRUE(got == want);
  ComparisonOptions opt;
  opt.repeat = 1;
  opt.verify_threads = 2;
  const ComparisonResult r0 = run_comparison(in, opt), r1 = run_comparison(a, opt);
  ASSERT_EQ(r0.rows.size(), r1.rows.size());
  for (std::size_t k = 0; k < r0.rows.size(); ++k) {
    SCOPED_TRACE(r0.rows[k].scheme);
    EXPECT_NEAR(r1.rows[k].stats.mean, r0.rows[k].stats.mean, 1e-12 * r0.rows[k].stats.mean);
    EXPECT_NEAR(r1.rows[k].stats.max, r0.rows[k].stats.max, 1e-12 * r0.rows[k].stats.max);
    EXPECT_TRUE(r1.rows[k].threads_identical);
  }
}

TEST(NormalsComparison, MeshFileComparesAgainstTheMean) {
  // Without truth: errors against the normalised mean of phongcl's schemes, creases reported at crease 40.
  TriMesh m;
  for (int i = 0; i < 8; ++i) m.positions.push_back({i & 1, (i >> 1) & 1, (i >> 2) & 1});
  m.triangles = {{0, 4, 6}, {0, 6, 2}, {1, 3, 7}, {1, 7, 5}, {0, 1, 5}, {0, 5, 4},
                 {2, 6, 7}, {2, 7, 3}, {0, 3, 1}, {0, 2, 3}, {4, 5, 7}, {4, 7, 6}};
  ComparisonInput in{"cube", "mesh-vs-mean", m, {}, 0.0};
  ComparisonOptions opt;
  opt.repeat = 1;
  opt.crease_angle = 40.0;
  const ComparisonResult r = run_comparison(in, opt);
  EXPECT_TRUE(r.against_mean);
  EXPECT_EQ(r.crease_edges, 12u);
  EXPECT_EQ(r.vertices_split, 8u);
  EXPECT_EQ(r.slots, 24u);
  for (const SchemeRow& row : r.rows) {
    if (row.scheme != "openmesh") {
      EXPECT_LT(row.stats.max, 1e-12) << row.scheme;  // every fan is a face normal
    }
  }
}

TEST(NormalsComparison, ConvergenceOrders) {
  // A small ladder (resolutions 8 ... 64, 3 halvings; the CLI default is 5 levels): on the regular torus uniform,
  // area and angle converge at second order, on the irregular one every scheme at first order (the bands of
  // docs/NORMALS.md "Measured").
  ComparisonOptions opt;
  opt.repeat = 1;
  opt.schemes = {"uniform", "area", "angle", "max"};
  const ConvergenceResult reg = run_convergence({SurfaceKind::torus, Tessellation::regular, 8, 0.0, 1}, 4, opt);
  for (const ConvergenceFit& f : reg.fits)
    if (f.scheme != "max") {
      EXPECT_GT(f.order, 1.7) << f.scheme;
      EXPECT_LT(f.order, 2.3) << f.scheme;
    }
  const ConvergenceResult irr = run_convergence({SurfaceKind::torus, Tessellation::irregular, 8, 0.0, 1}, 4, opt);
  for (const ConvergenceFit& f : irr.fits) {
    EXPECT_GT(f.order, 0.8) << f.scheme;
    EXPECT_LT(f.order, 1.3) << f.scheme;
  }
}

}  // namespace
}  // namespace phongcl
