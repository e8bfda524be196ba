// Analytic sphere, torus and ellipsoid meshes with closed-form normals (docs/NORMALS.md "Surfaces"): the
// torus on a (u, v) grid, sphere and ellipsoid on a pole-free cube sphere; jitter, diagonals and 1-to-3 splits are
// drawn in parameter space, so every vertex lies exactly on the surface (before the offset), which Max's exactness
// on a sphere needs.
#include "normals/surfaces.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <tuple>
#include <unordered_map>
#include <utility>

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

// Torus R = 1, r = 0.5: u around z, v around the tube.
struct Torus {
  double major = 1.0, minor = 0.5;
  dvec3 point(const dvec2& p) const {
    const double u = p.x, v = p.y;
    return {(major + minor * std::cos(v)) * std::cos(u), (major + minor * std::cos(v)) * std::sin(u),
            minor * std::sin(v)};
  }
  dvec3 normal(const dvec2& p) const {
    const double u = p.x, v = p.y;
    return {std::cos(v) * std::cos(u), std::cos(v) * std::sin(u), std::sin(v)};
  }
};

struct ParamTri {
  std::uint32_t v[3];
  dvec2 p[3];  // parameters of its corners (unwrapped on the torus), for the split point
};

// The two counter-clockwise triangles of grid cell (i, j): diagonal (i, j)-(i + 1, j + 1), or the other one.
template <class Tri>
void diagonal_cell(const Tri& tri, int i, int j, bool other) {
  if (!other) {
    tri(i, j, i + 1, j, i + 1, j + 1);
    tri(i, j, i + 1, j + 1, i, j + 1);
  } else {
    tri(i, j, i + 1, j, i, j + 1);
    tri(i + 1, j, i + 1, j + 1, i, j + 1);
  }
}

// floor(T / 4) distinct triangles to split when irregular: a partial Fisher-Yates shuffle.
std::vector<std::uint8_t> choose_splits(std::size_t count, bool irregular, Rng& rng) {
  std::vector<std::uint8_t> split(count, 0);
  if (!irregular) return split;
  std::vector<std::uint32_t> order(count);
  for (std::size_t k = 0; k < order.size(); ++k) order[k] = static_cast<std::uint32_t>(k);
  const std::size_t m = count / 4;
  for (std::size_t k = 0; k < m; ++k) {
    const std::size_t r = k + static_cast<std::size_t>(rng.next() % (order.size() - k));
    std::swap(order[k], order[r]);
    split[order[k]] = 1;
  }
  return split;
}

// Emits the triangles in order, a split one as three around the surface point of its parameter centroid
// (`at(tri, centroid)` -> (point, true normal)), keeping the parameter-space orientation of every triangle.
template <class At>
void emit_with_splits(const std::vector<ParamTri>& tris, const std::vector<std::uint8_t>& split,
                      std::vector<dvec3>& local, SurfaceMesh& out, const At& at) {
  auto& mesh = out.mesh;
  for (std::size_t t = 0; t < tris.size(); ++t) {
    const ParamTri& pt = tris[t];
    if (!split[t]) {
      mesh.triangles.push_back({pt.v[0], pt.v[1], pt.v[2]});
      continue;
    }
    const dvec2 c = (pt.p[0] + pt.p[1] + pt.p[2]) / 3.0;
    const std::uint32_t m = static_cast<std::uint32_t>(local.size());
    const auto [x, nrm] = at(pt, c);
    local.push_back(x);
    out.true_normals.push_back(nrm);
    mesh.triangles.push_back({pt.v[0], pt.v[1], m});
    mesh.triangles.push_back({pt.v[1], pt.v[2], m});
    mesh.triangles.push_back({pt.v[2], pt.v[0], m});
  }
}

void offset_positions(const std::vector<dvec3>& local, double offset, TriMesh& mesh) {
  mesh.positions.resize(local.size());
  for (std::size_t v = 0; v < local.size(); ++v) mesh.positions[v] = local[v] + dvec3(offset);
}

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

namespace {

// The torus: a (u, v) grid, 2N x N cells, both directions periodic (unchanged since its convergence figures were
// measured; the random stream is drawn in the same order).
SurfaceMesh make_torus(const SurfaceSpec& spec) {
  const int n = spec.resolution, nu = 2 * n;
  const bool irregular = spec.tessellation == Tessellation::irregular;
  const Torus shape;
  Rng rng{spec.seed};
  const double du = 2.0 * pi / nu, dv = 2.0 * pi / n;
  const auto jitter = [&]() { return irregular ? (2.0 * rng.uniform() - 1.0) * 0.25 : 0.0; };

  // Vertex parameters, id = j * nu + i, j in [0, n).
  std::vector<dvec2> param;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < nu; ++i) {
      const double a = jitter(), b = jitter();
      param.push_back({(i + a) * du, (j + b) * dv});
    }
  const auto id = [&](int i, int j) -> std::uint32_t {
    return static_cast<std::uint32_t>((j % n) * nu + (i % nu + nu) % nu);
  };
  // Unwrapped parameter of grid point (i, j) (i may be nu, j may be n).
  const auto par = [&](int i, int j) -> dvec2 {
    dvec2 p = param[id(i, j)];
    if (i >= nu) p.x += 2.0 * pi;
    if (j >= n) p.y += 2.0 * pi;
    return p;
  };
  std::vector<ParamTri> tris;
  const auto tri = [&](int i0, int j0, int i1, int j1, int i2, int j2) {
    tris.push_back({{id(i0, j0), id(i1, j1), id(i2, j2)}, {par(i0, j0), par(i1, j1), par(i2, j2)}});
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < nu; ++i) diagonal_cell(tri, i, j, irregular && (rng.next() >> 63));

  SurfaceMesh out;
  out.cell = pi / n;
  std::vector<dvec3> local(param.size());
  for (std::size_t v = 0; v < param.size(); ++v) {
    local[v] = shape.point(param[v]);
    out.true_normals.push_back(shape.normal(param[v]));
  }
  // Every parameter-space triangle is counter-clockwise in (u, v); the torus map keeps that orientation outward.
  emit_with_splits(tris, choose_splits(tris.size(), irregular, rng), local, out,
                   [&](const ParamTri&, const dvec2& c) { return std::pair(shape.point(c), shape.normal(c)); });
  offset_positions(local, spec.offset, out.mesh);
  return out;
}

// Sphere and ellipsoid: a cube sphere (no poles). The cube [-1, 1]^3 carries an integer lattice [0, N]^3 on its
// surface, N cells per face edge; a lattice coordinate c maps to tan((2c / N - 1) pi / 4) (the equal-angle map of
// Ronchi, Iacono and Paolucci 1996: cells of nearly equal angular size, pi / (2N) at a face centre), the cube point
// q to q / |q| on the unit sphere, and that through the diagonal scale `axes` onto the ellipsoid. Each global vertex
// is one lattice point computed once, so vertices on cube edges and corners are shared by the faces meeting there.
SurfaceMesh make_cube_sphere(const SurfaceSpec& spec) {
  const int n = spec.resolution;
  const bool irregular = spec.tessellation == Tessellation::irregular;
  const dvec3 axes = spec.kind == SurfaceKind::ellipsoid ? dvec3(1.0, 0.75, 0.5) : dvec3(1.0);
  Rng rng{spec.seed};
  const auto jitter = [&]() { return irregular ? (2.0 * rng.uniform() - 1.0) * 0.25 : 0.0; };
  const double nd = static_cast<double>(n);
  // Lattice coordinate -> cube coordinate; the cube's faces exactly at -1 and 1 (tan(pi / 4) is not 1 in double).
  const auto cube = [&](double c) {
    if (c == 0.0) return -1.0;
    if (c == nd) return 1.0;
    return std::tan((2.0 * c / nd - 1.0) * (pi / 4.0));
  };
  const auto on_surface = [&](const dvec3& lattice) {
    const dvec3 q(cube(lattice.x), cube(lattice.y), cube(lattice.z));
    const dvec3 s = q / std::sqrt(glm::dot(q, q));  // on the unit sphere up to rounding
    // Ellipsoid x = axes * s; its gradient x / axes^2 = s / axes (closed form, no differentiation of the map).
    return std::pair(axes * s, glm::normalize(s / axes));
  };

  // Face f = 2k + (0 for the side at lattice 0, 1 for N) is normal to axis k. Its parameters (u, v) are the lattice
  // coordinates along axes a = (k + 1) % 3 and b = (k + 2) % 3, swapped on the side at 0, so that du x dv points
  // outward on every face: counter-clockwise in (u, v) is outward after the radial projection.
  struct Face {
    int k, ua, va;
    double fixed;
  };
  std::array<Face, 6> faces{};
  for (int k = 0; k < 3; ++k) {
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    faces[2 * k] = {k, b, a, 0.0};
    faces[2 * k + 1] = {k, a, b, nd};
  }
  const auto lattice_of = [&](const Face& f, const dvec2& uv) {
    dvec3 l(0.0);
    l[f.k] = f.fixed;
    l[f.ua] = uv.x;
    l[f.va] = uv.y;
    return l;
  };

  // Vertices: each lattice point once, in face order then grid order; jitter drawn when the point is created.
  // Strictly interior face points move by up to +-0.25 cell in u and v; points on a cube edge move by up to
  // +-0.25 cell along the edge only (the same for both faces sharing it, and they stay on both); corners stay.
  const std::uint64_t side = static_cast<std::uint64_t>(n) + 1;
  std::unordered_map<std::uint64_t, std::uint32_t> boundary;  // lattice key -> id, for points on cube edges
  std::vector<dvec3> lattice;                                 // jittered lattice position of each vertex
  std::vector<std::uint32_t> grid(6 * side * side);           // (face, i, j) -> vertex id
  for (int fi = 0; fi < 6; ++fi) {
    const Face& f = faces[fi];
    for (int j = 0; j <= n; ++j)
      for (int i = 0; i <= n; ++i) {
        const dvec3 l = lattice_of(f, dvec2(i, j));
        std::uint32_t v;
        const bool edge_i = i == 0 || i == n, edge_j = j == 0 || j == n;
        if (!edge_i && !edge_j) {
          v = static_cast<std::uint32_t>(lattice.size());
          const double a = jitter(), b = jitter();
          lattice.push_back(lattice_of(f, dvec2(i + a, j + b)));
        } else {
          const std::uint64_t key = (static_cast<std::uint64_t>(l.x) * side + static_cast<std::uint64_t>(l.y)) * side +
                                    static_cast<std::uint64_t>(l.z);
          const auto [it, fresh] = boundary.try_emplace(key, static_cast<std::uint32_t>(lattice.size()));
          v = it->second;
          if (fresh) {
            dvec3 moved = l;
            if (edge_i != edge_j) moved[edge_i ? f.va : f.ua] += jitter();  // along the edge; corners fixed
            lattice.push_back(moved);
          }
        }
        grid[(static_cast<std::size_t>(fi) * side + j) * side + i] = v;
      }
  }

  // Triangles, in each face's own (u, v): two per cell, the diagonal at random when irregular.
  std::vector<ParamTri> tris;
  std::vector<std::uint8_t> tri_face;
  for (int fi = 0; fi < 6; ++fi) {
    const Face& f = faces[fi];
    const auto par = [&](int i, int j) {
      const dvec3& l = lattice[grid[(static_cast<std::size_t>(fi) * side + j) * side + i]];
      return dvec2(l[f.ua], l[f.va]);
    };
    const auto tri = [&](int i0, int j0, int i1, int j1, int i2, int j2) {
      const auto id = [&](int i, int j) { return grid[(static_cast<std::size_t>(fi) * side + j) * side + i]; };
      tris.push_back({{id(i0, j0), id(i1, j1), id(i2, j2)}, {par(i0, j0), par(i1, j1), par(i2, j2)}});
      tri_face.push_back(static_cast<std::uint8_t>(fi));
    };
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) diagonal_cell(tri, i, j, irregular && (rng.next() >> 63));
  }

  SurfaceMesh out;
  out.cell = pi / (2.0 * nd);
  std::vector<dvec3> local(lattice.size());
  out.true_normals.resize(lattice.size());
  for (std::size_t v = 0; v < lattice.size(); ++v) std::tie(local[v], out.true_normals[v]) = on_surface(lattice[v]);
  emit_with_splits(tris, choose_splits(tris.size(), irregular, rng), local, out,
                   [&](const ParamTri& t, const dvec2& c) {
                     return on_surface(lattice_of(faces[tri_face[&t - tris.data()]], c));
                   });
  offset_positions(local, spec.offset, out.mesh);
  return out;
}

}  // namespace

SurfaceMesh make_surface(const SurfaceSpec& spec) {
  PHONGCL_CHECK(spec.resolution >= 3 && spec.resolution <= 20000, "resolution outside 3..20000");
  PHONGCL_CHECK(std::isfinite(spec.offset), "offset not finite");
  return spec.kind == SurfaceKind::torus ? make_torus(spec) : make_cube_sphere(spec);
}

}  // namespace phongcl
