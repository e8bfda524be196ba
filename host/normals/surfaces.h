// Analytic test surfaces of the normal-weighting comparison (docs/NORMALS.md "Surfaces"): sphere, torus
// and ellipsoid with closed-form normals, tessellated regularly or irregularly in parameter space (the sphere and
// ellipsoid as a pole-free cube sphere), every vertex mapped exactly onto the surface, then moved by an offset.
// Positions are double.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/tri_mesh.h"

namespace phongcl {

enum class SurfaceKind { sphere, torus, ellipsoid };
enum class Tessellation { regular, irregular };

struct SurfaceSpec {
  SurfaceKind kind = SurfaceKind::torus;
  Tessellation tessellation = Tessellation::irregular;
  int resolution = 100;   // N: torus 2N cells around u, N along v; sphere/ellipsoid N cells per cube-face edge (>= 3)
  double offset = 0.0;    // the surface is translated by (offset, offset, offset)
  std::uint64_t seed = 1;
};

struct SurfaceMesh {
  TriMesh mesh;
  std::vector<glm::dvec3> true_normals;  // unit, one per vertex
  double cell = 0.0;  // parameter cell size (radians; cube sphere: pi / (2N) at a face centre), for convergence fits
};

// Shapes: unit sphere; torus R = 1, r = 0.5 (u around z, v around the tube, both periodic); ellipsoid with semi-axes
// (1, 0.75, 0.5). Torus: 2N × N cells, 2N² vertices, 4N² triangles before splits.
// Sphere and ellipsoid: a cube sphere, six N × N grids on the faces of [-1, 1]³ in the equal-angle map (lattice
// coordinate c -> tan((2c/N - 1) π/4)), each cube point q mapped to q/|q| (ellipsoid: then scaled by its semi-axes);
// vertices on cube edges and corners are shared: 6N² + 2 vertices, 6N² cells, 12N² triangles before splits, closed.
// irregular: interior vertices jittered by up to ±0.25 cell in u and v (cube sphere: face-interior vertices in both,
// vertices on cube edges along the edge only, corners not at all), one random diagonal per quad cell, and
// floor(T / 4) of the T triangles (a seeded random choice) split 1-to-3 at their parameter-space centroid mapped
// onto the surface. regular: no jitter, every diagonal from (i, j) to (i + 1, j + 1), no splits.
// Triangles are oriented outward, consistently (from their counter-clockwise orientation in parameter space).
SurfaceMesh make_surface(const SurfaceSpec& spec);

const char* to_string(SurfaceKind);
const char* to_string(Tessellation);
SurfaceKind parse_surface_kind(const std::string&);      // UsageError on an unknown name
Tessellation parse_tessellation(const std::string&);     // UsageError on an unknown name

}  // namespace phongcl
