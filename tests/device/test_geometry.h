// Geometry shared by the differential traversal tests (test_device_bvh.cpp, test_device_packets.cpp): meshes as
// float triangles, the set of meshes each traversal is checked on, a jittered planar grid for crack tests, and
// targets on triangles (interiors, edges, vertices) to aim rays at.
#pragma once
#include <array>
#include <cstdint>
#include <glm/glm.hpp>
#include <random>
#include <string>
#include <vector>

#include "mesh/mesh_io.h"

namespace phongcl::test {

using Tris = std::vector<std::array<glm::vec3, 3>>;

Tris to_float(const TriMesh& mesh);

struct TestMesh {
  std::string name;
  Tris tris;
  bool closed;  // rays aimed at its surface must hit it (false also where targets round off the surface)
};
TestMesh icosphere_mesh();            // subdivision 4, 5,120 triangles, closed
TestMesh box_mesh();                  // 12 triangles, closed
std::vector<TestMesh> cgal_meshes();  // bunny00, fandisk, knot1 (closed) and the open strip degtri_sliding
TestMesh far_icosphere_mesh();        // at 1e4, where float spacing is 1e-3 (targets round off the surface)

// An n x n grid of unit cells in the plane y = 0, interior vertices jittered by up to 0.3, each cell split along a
// random diagonal; the outer boundary is exactly [0, n]^2.
Tris jittered_grid(int n, std::uint32_t seed);

// The triangles whose area is above rounding (1e-12 of the mesh's squared size): rays are aimed at these.
std::vector<std::uint32_t> aimable_triangles(const Tris& tris);

// A point of triangle t: kind 0 inside (uniform), 1 on an edge, 2 a vertex.
glm::vec3 surface_target(const std::array<glm::vec3, 3>& t, int kind, std::mt19937& rng);

// Bounds of the mesh's vertices.
std::array<glm::vec3, 2> bounds_of(const Tris& tris);

}  // namespace phongcl::test
