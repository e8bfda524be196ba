// Tests of the comparison runner (issue 3, docs/NORMALS.md): analytic surfaces, the error metrics, the CSV columns,
// mesh files against the mean of the schemes, and the convergence fit.
#include <gtest/gtest.h>

#include <cmath>
#include <sstream>

#include "core/error.h"
#include "normals/comparison.h"
#include "normals/metrics.h"
#include "normals/surfaces.h"

namespace phongcl {
namespace {

using glm::dvec3;

TEST(NormalsComparison, SurfacesLieOnTheirShapes) {
  // Every vertex on the implicit surface (1e-14: rounding of sin/cos), true normals unit and outward (along the
  // gradient), triangles oriented outward, counts as documented, the same mesh for the same seed.
  for (const SurfaceKind k : {SurfaceKind::sphere, SurfaceKind::torus, SurfaceKind::ellipsoid})
    for (const Tessellation t : {Tessellation::regular, Tessellation::irregular}) {
      SCOPED_TRACE(std::string(to_string(k)) + " " + to_string(t));
      SurfaceSpec spec{k, t, 12, 0.0, 5};
      const SurfaceMesh s = make_surface(spec);
      const std::size_t grid = k == SurfaceKind::torus ? 2 * 12 * 12 : 2 * 12 * 11 + 2;
      const std::size_t base_tris = 2 * 24 * 12 - (k == SurfaceKind::torus ? 0 : 2 * 24);
      const std::size_t splits = t == Tessellation::irregular ? base_tris / 4 : 0;
      EXPECT_EQ(s.mesh.positions.size(), grid + splits);
      EXPECT_EQ(s.mesh.triangles.size(), base_tris + 2 * splits);
      for (std::size_t v = 0; v < s.mesh.positions.size(); ++v) {
        const dvec3 p = s.mesh.positions[v];
        double f = 0.0;
        dvec3 grad;
        if (k == SurfaceKind::torus) {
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
      // Outward: all of them on regular meshes; irregular ones may fold a few thin triangles near a pole in 3D
      // (consistent orientation is kept, not repaired per triangle), so 99 %.
      std::size_t outward = 0;
      for (const auto& tri : s.mesh.triangles) {
        const dvec3 c = glm::cross(s.mesh.positions[tri[1]] - s.mesh.positions[tri[0]],
                                   s.mesh.positions[tri[2]] - s.mesh.positions[tri[0]]);
        outward += glm::dot(c, s.true_normals[tri[0]]) > 0.0;
      }
      if (t == Tessellation::regular) {
        EXPECT_EQ(outward, s.mesh.triangles.size());
      } else {
        EXPECT_GE(outward, 0.99 * double(s.mesh.triangles.size()));
      }
      const SurfaceMesh again = make_surface(spec);
      EXPECT_EQ(again.mesh.positions, s.mesh.positions);
      EXPECT_EQ(again.mesh.triangles, s.mesh.triangles);
    }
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
  // area and angle converge at second order, on the irregular one every scheme at first order (bands as issue 3).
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
