// BVH traversal on the device equals a brute-force loop over every triangle (same primitive, same t, bitwise), for
// 10,000 rays per mesh aimed at triangle interiors, edges and vertices; and rays aimed at the surface of a closed
// mesh never slip through it (watertightness).
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "bvh/bvh.h"
#include "device_support.h"
#include "test_geometry.h"

namespace phongcl {
namespace {

struct RaySet {
  std::vector<glm::vec4> origins, dirs;
};

// Rays from random points around the mesh towards a point of a random non-degenerate triangle: a third at
// interiors, a third on edges, a third exactly at vertices.
RaySet aimed_rays(const test::Tris& tris, int count, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const auto box = test::bounds_of(tris);
  const float size = glm::length(box[1] - box[0]);
  const std::vector<std::uint32_t> good = test::aimable_triangles(tris);
  RaySet r;
  for (int i = 0; i < count; ++i) {
    const glm::vec3 target = test::surface_target(tris[good[rng() % good.size()]], i % 3, rng);
    glm::vec3 dir;
    do {
      dir = glm::vec3(u(rng), u(rng), u(rng)) * 2.0f - 1.0f;
    } while (glm::dot(dir, dir) > 1.0f || glm::dot(dir, dir) < 1e-4f);
    const glm::vec3 origin = target + glm::normalize(dir) * size * (0.5f + 2.0f * u(rng));
    r.origins.push_back(glm::vec4(origin, INFINITY));
    r.dirs.push_back(glm::vec4(target - origin, 0.0f));
  }
  return r;
}

struct Comparison {
  int mismatched_triangle = 0, mismatched_t = 0, mismatched_any = 0, misses = 0;
};

Comparison compare_bvh_with_brute(const test::Tris& tris, int rays, std::uint32_t seed) {
  const Bvh bvh = build_bvh(tris);
  std::vector<glm::vec4> tv;  // triangles in BVH order, as the renderer packs them
  for (std::uint32_t src : bvh.triangle_order)
    for (int k = 0; k < 3; ++k) tv.push_back(glm::vec4(tris[src][k], 0.0f));
  const RaySet r = aimed_rays(tris, rays, seed);
  const TraceResult a = test::device().trace_rays(bvh.nodes, tv, r.origins, r.dirs);
  const TraceResult b = test::device().trace_rays_brute(tv, r.origins, r.dirs);
  Comparison c;
  for (int i = 0; i < rays; ++i) {
    c.mismatched_triangle += a.triangle[i] != b.triangle[i];
    c.mismatched_t += std::memcmp(&a.t[i], &b.t[i], sizeof(float)) != 0;
    c.mismatched_any += a.any[i] != b.any[i] || a.any[i] != (b.triangle[i] != ~0u);
    // Only interior targets count: o + d is not exactly the target (both are rounded), so a ray aimed at a convex
    // edge or corner may rightly pass just outside it. Cracks between triangles are tested on a planar grid below.
    if (i % 3 == 0) c.misses += b.triangle[i] == ~0u;
  }
  return c;
}

void expect_equal_to_brute(const test::TestMesh& m) {
  const test::Tris& tris = m.tris;
  const bool closed = m.closed;
  const char* name = m.name.c_str();
  const Comparison c = compare_bvh_with_brute(tris, 10000, 7);
  EXPECT_EQ(c.mismatched_triangle, 0) << name;
  EXPECT_EQ(c.mismatched_t, 0) << name;
  EXPECT_EQ(c.mismatched_any, 0) << name;
  // A ray aimed at a point of a closed surface crosses it at or before that point.
  if (closed) {
    EXPECT_EQ(c.misses, 0) << name;
  }
  std::printf("%s: %zu triangles, 10000 rays, %d misses\n", name, tris.size(), c.misses);
}

}  // namespace

TEST(DeviceBvh, IcosphereEqualsBruteForceAndIsWatertight) { expect_equal_to_brute(test::icosphere_mesh()); }

TEST(DeviceBvh, BoxEqualsBruteForceAndIsWatertight) { expect_equal_to_brute(test::box_mesh()); }

TEST(DeviceBvh, CgalMeshesEqualBruteForce) {
  for (const auto& m : test::cgal_meshes()) expect_equal_to_brute(m);
}

TEST(DeviceBvh, NoCracksBetweenCoplanarTriangles) {
  // A jittered planar grid seen from above: every ray aimed at it, at edges too (rounded off the edge onto one of
  // the two coplanar neighbours), must hit: a miss is a crack. Edge targets are counted here.
  const int n = 24;
  const test::Tris tris = test::jittered_grid(n, 3);
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  const Bvh bvh = build_bvh(tris);
  std::vector<glm::vec4> tv;
  for (std::uint32_t src : bvh.triangle_order)
    for (int k = 0; k < 3; ++k) tv.push_back(glm::vec4(tris[src][k], 0.0f));
  RaySet r = aimed_rays(tris, 10000, 11);
  int interior_edges = 0;
  for (std::size_t i = 0; i < r.origins.size(); ++i) {
    // Every origin above the plane, and only targets off the grid's outer boundary.
    glm::vec3 target = glm::vec3(r.origins[i]) + glm::vec3(r.dirs[i]);
    glm::vec3 o = target + glm::vec3(0.3f * u(rng), 1.0f + std::fabs(u(rng)), 0.3f * u(rng)) * 5.0f;
    r.origins[i] = glm::vec4(o, INFINITY);
    r.dirs[i] = glm::vec4(target - o, 0.0f);
    interior_edges += target.x > 0.01f && target.x < n - 0.01f && target.z > 0.01f && target.z < n - 0.01f;
  }
  const TraceResult a = test::device().trace_rays(bvh.nodes, tv, r.origins, r.dirs);
  int misses = 0;
  for (std::size_t i = 0; i < r.origins.size(); ++i) {
    glm::vec3 target = glm::vec3(r.origins[i]) + glm::vec3(r.dirs[i]);
    const bool inside = target.x > 0.01f && target.x < n - 0.01f && target.z > 0.01f && target.z < n - 0.01f;
    misses += inside && a.triangle[i] == ~0u;
  }
  EXPECT_GT(interior_edges, 9000);
  EXPECT_EQ(misses, 0);
}

TEST(DeviceBvh, FarFromOriginEqualsBruteForce) {
  // Geometry at 1e4: float spacing there is 1e-3, and BVH and brute force must still agree bit for bit. (Targets are
  // rounded by 1e-3 there, off the surface, so misses are not counted.)
  expect_equal_to_brute(test::far_icosphere_mesh());
}

}  // namespace phongcl
