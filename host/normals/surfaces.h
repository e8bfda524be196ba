// Analytic test surfaces of the normal-weighting comparison (issue 3, docs/NORMALS.md "Surfaces"): sphere, torus
// and ellipsoid with closed-form normals, tessellated regularly or irregularly in parameter space, every vertex
// mapped exactly onto the surface, then moved by an offset. Positions are double.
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
  int resolution = 100;   // N: 2N cells around u, N cells along v (>= 3)
  double offset = 0.0;    // the surface is translated by (offset, offset, offset)
  std::uint64_t seed = 1;
};

struct SurfaceMesh {
  TriMesh mesh;
  std::vector<glm::dvec3> true_normals;  // unit, one per vertex
  double cell = 0.0;                     // parameter cell size (radians), for convergence fits
};

// Shapes: unit sphere; torus R = 1, r = 0.5 (u around z, v around the tube, both periodic); ellipsoid with semi-axes
// (1, 0.75, 0.5). Sphere and ellipsoid: v from pole to pole, 2N (N - 1) + 2 vertices; torus 2N² vertices.
// irregular: interior vertices jittered by up to ±0.25 cell in u and v, one random diagonal per quad cell, and
// floor(T / 4) of the T triangles (a seeded random choice) split 1-to-3 at their parameter-space centroid mapped
// onto the surface. regular: no jitter, every diagonal from (i, j) to (i + 1, j + 1), no splits.
// Triangles are oriented outward, consistently (from their counter-clockwise orientation in parameter space).
SurfaceMesh make_surface(const SurfaceSpec& spec);

const char* to_string(SurfaceKind);
const char* to_string(Tessellation);
SurfaceKind parse_surface_kind(const std::string&);      // UsageError on an unknown name
Tessellation parse_tessellation(const std::string&);     // UsageError on an unknown name

}  // namespace phongcl
