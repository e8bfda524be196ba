// Analytic sphere, torus and ellipsoid meshes with closed-form normals (issue 3 "Surfaces", docs/NORMALS.md):
// jitter, diagonals and 1-to-3 splits are drawn in parameter space, so every vertex lies exactly on the surface
// (before the offset), which Max's exactness on a sphere needs.
#include "normals/surfaces.h"

#include <algorithm>
#include <cmath>

#include "core/error.h"

namespace phongcl {
namespace {

using glm::dvec2;
using glm::dvec3;
constexpr double pi = 3.14159265358979323846;

// SplitMix64 (Steele, Lea and Flood 2014): tiny, seedable, the same stream on every platform (std distributions are
// not specified bit for bit).
struct Rng {
  std::uint64_t s;
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  double uniform() { return static_cast<double>(next() >> 11) * 0x1p-53; }  // [0, 1)
};

struct Shape {
  SurfaceKind kind;
  dvec3 axes{1.0};                 // sphere / ellipsoid semi-axes
  double major = 1.0, minor = 0.5; // torus
  dvec3 point(const dvec2& p) const {
    const double u = p.x, v = p.y;
    if (kind == SurfaceKind::torus)
      return {(major + minor * std::cos(v)) * std::cos(u), (major + minor * std::cos(v)) * std::sin(u),
              minor * std::sin(v)};
    return {axes.x * std::sin(v) * std::cos(u), axes.y * std::sin(v) * std::sin(u), axes.z * std::cos(v)};
  }
  dvec3 normal(const dvec2& p) const {
    const double u = p.x, v = p.y;
    if (kind == SurfaceKind::torus) return {std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
    const dvec3 x = point(p);
    return glm::normalize(dvec3(x.x / (axes.x * axes.x), x.y / (axes.y * axes.y), x.z / (axes.z * axes.z)));
  }
};

struct ParamTri {
  std::uint32_t v[3];
  dvec2 p[3];  // unwrapped parameters of its corners (for the split point)
};

}  // namespace

const char* to_string(SurfaceKind k) {
  switch (k) {
    case SurfaceKind::sphere: return "sphere";
    case SurfaceKind::torus: return "torus";
    case SurfaceKind::ellipsoid: return "ellipsoid";
  }
  return "?";
}
const char* to_string(Tessellation t) { return t == Tessellation::regular ? "regular" : "irregular"; }

SurfaceKind parse_surface_kind(const std::string& s) {
  for (SurfaceKind k : {SurfaceKind::sphere, SurfaceKind::torus, SurfaceKind::ellipsoid})
    if (s == to_string(k)) return k;
  throw UsageError("--surface: expected sphere, torus or ellipsoid, got '" + s + "'");
}
Tessellation parse_tessellation(const std::string& s) {
  if (s == "regular") return Tessellation::regular;
  if (s == "irregular") return Tessellation::irregular;
  throw UsageError("--tessellation: expected regular or irregular, got '" + s + "'");
}

SurfaceMesh make_surface(const SurfaceSpec& spec) {
  PHONGCL_CHECK(spec.resolution >= 3 && spec.resolution <= 20000, "resolution outside 3..20000");
  PHONGCL_CHECK(std::isfinite(spec.offset), "offset not finite");
  const int n = spec.resolution, nu = 2 * n;
  const bool irregular = spec.tessellation == Tessellation::irregular;
  Shape shape{spec.kind};
  if (spec.kind == SurfaceKind::ellipsoid) shape.axes = {1.0, 0.75, 0.5};
  Rng rng{spec.seed};
  const double du = 2.0 * pi / nu;
  const bool torus = spec.kind == SurfaceKind::torus;
  const double dv = torus ? 2.0 * pi / n : pi / n;
  const auto jitter = [&]() { return irregular ? (2.0 * rng.uniform() - 1.0) * 0.25 : 0.0; };

  // Vertex parameters. Torus: id = j * nu + i, j in [0, n). Sphere/ellipsoid: 0 the north pole (v = 0), then rows
  // j = 1 .. n - 1 (id = 1 + (j - 1) nu + i), then the south pole (v = pi).
  std::vector<dvec2> param;
  if (torus) {
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < nu; ++i) {
        const double a = jitter(), b = jitter();
        param.push_back({(i + a) * du, (j + b) * dv});
      }
  } else {
    param.push_back({0.0, 0.0});
    for (int j = 1; j < n; ++j)
      for (int i = 0; i < nu; ++i) {
        const double a = jitter(), b = jitter();
        param.push_back({(i + a) * du, (j + b) * dv});
      }
    param.push_back({0.0, pi});
  }
  const auto id = [&](int i, int j) -> std::uint32_t {
    const int ii = (i % nu + nu) % nu;
    if (torus) return static_cast<std::uint32_t>((j % n) * nu + ii);
    if (j == 0) return 0;
    if (j == n) return static_cast<std::uint32_t>(param.size() - 1);
    return static_cast<std::uint32_t>(1 + (j - 1) * nu + ii);
  };
  // Unwrapped parameter of grid point (i, j) (i may be nu, j may be n on the torus).
  const auto par = [&](int i, int j) -> dvec2 {
    dvec2 p = param[id(i, j)];
    if (i >= nu) p.x += 2.0 * pi;
    if (torus && j >= n) p.y += 2.0 * pi;
    return p;
  };

  std::vector<ParamTri> tris;
  const auto tri = [&](int i0, int j0, int i1, int j1, int i2, int j2) {
    tris.push_back({{id(i0, j0), id(i1, j1), id(i2, j2)}, {par(i0, j0), par(i1, j1), par(i2, j2)}});
  };
  const int j_first = torus ? 0 : 1, j_last = torus ? n : n - 1;  // quad rows [j_first, j_last)
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < nu; ++i) {
      if (!torus && j == 0) {  // north cap: the pole's parameter for this cell is (u of the cell centre, 0)
        tris.push_back({{0, id(i + 1, 1), id(i, 1)}, {dvec2((i + 0.5) * du, 0.0), par(i + 1, 1), par(i, 1)}});
        continue;
      }
      if (!torus && j == n - 1) {
        const std::uint32_t s = id(0, n);
        tris.push_back({{id(i, j), id(i + 1, j), s}, {par(i, j), par(i + 1, j), dvec2((i + 0.5) * du, pi)}});
        continue;
      }
      if (j < j_first || j >= j_last) continue;
      const bool other = irregular && (rng.next() >> 63);
      if (!other) {
        tri(i, j, i + 1, j, i + 1, j + 1);
        tri(i, j, i + 1, j + 1, i, j + 1);
      } else {
        tri(i, j, i + 1, j, i, j + 1);
        tri(i + 1, j, i + 1, j + 1, i, j + 1);
      }
    }

  SurfaceMesh out;
  out.cell = pi / n;
  std::vector<dvec3> local(param.size());
  for (std::size_t v = 0; v < param.size(); ++v) {
    local[v] = shape.point(param[v]);
    out.true_normals.push_back(shape.normal(param[v]));
  }
  if (!torus) {  // exact poles (sin(pi) is not 0 in double)
    local.front() = {0.0, 0.0, shape.axes.z};
    out.true_normals.front() = {0.0, 0.0, 1.0};
    local.back() = {0.0, 0.0, -shape.axes.z};
    out.true_normals.back() = {0.0, 0.0, -1.0};
  }

  std::vector<std::uint8_t> split(tris.size(), 0);
  if (irregular) {
    // floor(T / 4) distinct triangles: a partial Fisher-Yates shuffle.
    std::vector<std::uint32_t> order(tris.size());
    for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint32_t>(k);
    const std::size_t m = tris.size() / 4;
    for (std::size_t k = 0; k < m; ++k) {
      const std::size_t r = k + static_cast<std::size_t>(rng.next() % (order.size() - k));
      std::swap(order[k], order[r]);
      split[order[k]] = 1;
    }
  }
  auto& mesh = out.mesh;
  // Every parameter-space triangle above is counter-clockwise in (u, v). The torus map keeps that orientation
  // outward, the sphere's (v from the north pole) turns it inward: one global flip, never per triangle (a per-triangle
  // fix would turn a folded triangle near a pole into an inconsistently oriented fan and break Max's exactness).
  const bool flip = !torus;
  const auto emit = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c) {
    if (flip) std::swap(b, c);
    mesh.triangles.push_back({a, b, c});
  };
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const ParamTri& pt = tris[t];
    if (!split[t]) {
      emit(pt.v[0], pt.v[1], pt.v[2]);
      continue;
    }
    const dvec2 c = (pt.p[0] + pt.p[1] + pt.p[2]) / 3.0;
    const std::uint32_t m = static_cast<std::uint32_t>(local.size());
    local.push_back(shape.point(c));
    out.true_normals.push_back(shape.normal(c));
    emit(pt.v[0], pt.v[1], m);
    emit(pt.v[1], pt.v[2], m);
    emit(pt.v[2], pt.v[0], m);
  }
  mesh.positions.resize(local.size());
  for (std::size_t v = 0; v < local.size(); ++v) mesh.positions[v] = local[v] + dvec3(spec.offset);
  return out;
}

}  // namespace phongcl
