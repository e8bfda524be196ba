// The shipping packet any-hit traversals (kernels/traverse_packet.cl: 16 shadow rays from one origin, over the
// 4-wide and the binary BVH) equal a loop over every triangle with the same packet triangle test, for 10,000 rays
// per mesh aimed at triangle interiors, edges and vertices, with random live-lane masks and finite and infinite t
// ranges; rays aimed at a closed mesh or at the edges of a planar grid never slip through (watertight: the edge
// functions of a shared edge are exactly negated, which needs FP_CONTRACT off); the scalar kernel variant, the same
// code one lane at a time (kernels/lanes.h), gives the same answers.
#include <gtest/gtest.h>

#include <cstring>
#include <random>

#include "bvh/bvh.h"
#include "bvh/bvh4.h"
#include "device_support.h"
#include "test_geometry.h"

namespace phongcl {
namespace {

using test::Tris;

// The scene as the renderer packs it: both BVHs and the triangles in leaf order; `bvh4` picks the traversal.
// `packets` false: the scalar kernel variant, the same traversal one lane at a time (kernels/lanes.h).
PackedScene packed_triangles(const Tris& tris, bool bvh4, bool packets = true) {
  const Bvh bvh = build_bvh(tris);
  PackedScene s;
  s.nodes = bvh.nodes;
  s.nodes4 = collapse_bvh4(bvh);
  s.features.bvh4 = bvh4;
  s.features.packets = packets;
  for (std::uint32_t src : bvh.triangle_order)
    for (int k = 0; k < 3; ++k) s.tri_verts.push_back(glm::vec4(tris[src][k], 0.0f));
  return s;
}

struct Packets {
  std::vector<glm::vec4> origins, lanes;  // ClRenderer::occluded_packets' layout
  std::vector<int> kind;                  // per lane: 0 interior, 1 edge, 2 vertex target
  std::vector<float> tmax;
};

std::uint32_t lane_mask_of(const glm::vec4& origin) {
  std::uint32_t m;
  std::memcpy(&m, &origin.w, 4);
  return m;
}

// Packets of 16 rays from one random point around the mesh, each lane aimed at a point of a random non-degenerate
// triangle (a third interiors, a third edges, a third vertices), until `rays` lanes are live. t ranges:
// interior targets end just short of it (shadow rays, 1 - 1e-4), go past it (1.5) or to infinity, a third each;
// edge and vertex targets go past or to infinity.
Packets aimed_packets(const Tris& tris, int rays, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  const auto [lo, hi] = test::bounds_of(tris);
  const float size = glm::length(hi - lo);
  const std::vector<std::uint32_t> good = test::aimable_triangles(tris);
  Packets p;
  for (int live = 0; live < rays;) {
    const int k = static_cast<int>(p.origins.size());
    glm::vec3 dir;
    do {
      dir = glm::vec3(u(rng), u(rng), u(rng)) * 2.0f - 1.0f;
    } while (glm::dot(dir, dir) > 1.0f || glm::dot(dir, dir) < 1e-4f);
    const glm::vec3 origin = 0.5f * (lo + hi) + glm::normalize(dir) * size * (0.75f + 2.0f * u(rng));
    // Two packets in three fully live, the third with a random non-empty mask.
    std::uint32_t mask = k % 3 ? 0xffffu : 0u;
    while (mask == 0) mask = rng() & 0xffffu;
    live += __builtin_popcount(mask);
    float m;
    std::memcpy(&m, &mask, 4);
    p.origins.push_back(glm::vec4(origin, m));
    for (int i = 0; i < PCL_PACKET; ++i) {
      const int kind = (k * PCL_PACKET + i) % 3;
      const glm::vec3 target = test::surface_target(tris[good[rng() % good.size()]], kind, rng);
      // Shadow-like ranges that end just short of the target only for interior targets: a range that ends within
      // rounding of a vertex or edge of a grazing triangle makes the triangle test's t = T / den (den tiny) land on
      // either side of tmax, and the brute-force loop then reports a hit that the BVH's boxes rightly exclude
      // (found: a vertex-aimed ray, t = 0.99981 for a true 1, den = 4e-5, tmax = 1 - 1e-4).
      const int range = kind == 0 ? static_cast<int>(rng() % 3) : 1 + static_cast<int>(rng() % 2);
      const float tmax = range == 0 ? 1.0f - 1e-4f : range == 1 ? 1.5f : INFINITY;
      p.lanes.push_back(glm::vec4(target - origin, tmax));
      p.kind.push_back(kind);
      p.tmax.push_back(tmax);
    }
  }
  return p;
}

struct Comparison {
  int live = 0, blocked = 0, mismatched = 0, interior_through = 0, interior_past = 0;
};

Comparison compare_with_brute(const Tris& tris, const Packets& p, bool bvh4) {
  const PackedScene s = packed_triangles(tris, bvh4);
  const PacketTrace bvh = test::device().occluded_packets(s, p.origins, p.lanes);
  const PacketTrace brute = test::device().occluded_packets(s, p.origins, p.lanes, true);
  // The scalar variant traces the same rays one lane at a time through the same functions: the same answers.
  const PacketTrace scalar = test::device().occluded_packets(packed_triangles(tris, bvh4, false), p.origins, p.lanes);
  Comparison c;
  int scalar_mismatched = 0;
  for (std::size_t k = 0; k < p.origins.size(); ++k)
    scalar_mismatched += __builtin_popcount(bvh.blocked[k] ^ scalar.blocked[k]);
  EXPECT_EQ(scalar_mismatched, 0) << "the scalar variant's answers differ from the packets'";
  for (std::size_t k = 0; k < p.origins.size(); ++k) {
    const std::uint32_t mask = lane_mask_of(p.origins[k]);
    EXPECT_EQ(bvh.blocked[k] & ~mask, 0u) << "a dead lane reported blocked, packet " << k;
    c.mismatched += __builtin_popcount(bvh.blocked[k] ^ brute.blocked[k]);
    c.live += __builtin_popcount(mask);
    c.blocked += __builtin_popcount(brute.blocked[k]);
    for (int i = 0; i < PCL_PACKET; ++i) {
      const std::size_t lane = k * PCL_PACKET + i;
      // A live lane aimed at an interior point whose range goes past it must be blocked (at or before the target).
      if (((mask >> i) & 1u) && p.kind[lane] == 0 && p.tmax[lane] > 1.0f) {
        ++c.interior_past;
        c.interior_through += !((brute.blocked[k] >> i) & 1u);
      }
    }
  }
  return c;
}

void expect_equal_to_brute(const test::TestMesh& m) {
  const Tris& tris = m.tris;
  const bool closed = m.closed;
  const char* name = m.name.c_str();
  const Packets p = aimed_packets(tris, 10000, 5);
  for (bool bvh4 : {true, false}) {
    const Comparison c = compare_with_brute(tris, p, bvh4);
    EXPECT_EQ(c.mismatched, 0) << name << (bvh4 ? " (4-wide BVH)" : " (binary BVH)");
    if (!bvh4) continue;
    EXPECT_GT(c.blocked, c.live / 10) << name << ": too few blocked rays to test anything";
    EXPECT_LT(c.blocked, c.live) << name << ": every ray blocked";
    if (closed) {
      EXPECT_EQ(c.interior_through, 0) << name;
    }
    std::printf("%s: %zu triangles, %d live rays, %d blocked, %d of %d interior-aimed rays through\n", name,
                tris.size(), c.live, c.blocked, c.interior_through, c.interior_past);
  }
}

}  // namespace

TEST(DevicePackets, IcosphereEqualsBruteForceAndIsWatertight) { expect_equal_to_brute(test::icosphere_mesh()); }

TEST(DevicePackets, BoxEqualsBruteForceAndIsWatertight) { expect_equal_to_brute(test::box_mesh()); }

TEST(DevicePackets, CgalMeshesEqualBruteForce) {
  for (const auto& m : test::cgal_meshes()) expect_equal_to_brute(m);
}

TEST(DevicePackets, FarFromOriginEqualsBruteForce) { expect_equal_to_brute(test::far_icosphere_mesh()); }

TEST(DevicePackets, NoCracksBetweenCoplanarTriangles) {
  // A jittered planar grid seen from above, every lane aimed at a point of it (edges and vertices included) with a
  // range past it: a lane that is not blocked went through a crack. With contraction of a*b - c*d into fma, the
  // edge functions of a shared edge are no longer exactly negated and rays slip through (286 of 194,149 at the
  // edges of a planar grid, measured on PoCL).
  const int n = 24;
  const Tris tris = test::jittered_grid(n, 3);
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  Packets pk = aimed_packets(tris, 10000, 11);
  int inside = 0, through = 0;
  for (std::size_t k = 0; k < pk.origins.size(); ++k) {
    // One origin above the plane per packet; every lane live and aimed past its target.
    const glm::vec3 o(n * 0.5f + 4.0f * u(rng), 6.0f + std::fabs(u(rng)) * 5.0f, n * 0.5f + 4.0f * u(rng));
    const std::uint32_t all = 0xffffu;
    float m;
    std::memcpy(&m, &all, 4);
    const glm::vec3 old_o(pk.origins[k]);
    pk.origins[k] = glm::vec4(o, m);
    for (int i = 0; i < PCL_PACKET; ++i) {
      glm::vec4& l = pk.lanes[k * PCL_PACKET + i];
      const glm::vec3 target = old_o + glm::vec3(l);
      l = glm::vec4(target - o, 1.5f);
    }
  }
  const PackedScene s = packed_triangles(tris, true);
  const PacketTrace r = test::device().occluded_packets(s, pk.origins, pk.lanes);
  const PacketTrace brute = test::device().occluded_packets(s, pk.origins, pk.lanes, true);
  int brute_through = 0, vertex_aimed = 0, vertex_through = 0;
  for (std::size_t k = 0; k < pk.origins.size(); ++k)
    for (int i = 0; i < PCL_PACKET; ++i) {
      const glm::vec3 target = glm::vec3(pk.origins[k]) + glm::vec3(pk.lanes[k * PCL_PACKET + i]);
      if (!(target.x > 0.01f && target.x < n - 0.01f && target.z > 0.01f && target.z < n - 0.01f)) continue;
      const bool passed = !((r.blocked[k] >> i) & 1u);
      brute_through += !((brute.blocked[k] >> i) & 1u);
      if (pk.kind[k * PCL_PACKET + i] == 2) {
        ++vertex_aimed;
        vertex_through += passed;
      } else {
        ++inside;
        through += passed;
      }
    }
  EXPECT_EQ(brute_through, through + vertex_through);
  EXPECT_GT(inside, 6000);
  EXPECT_EQ(through, 0);  // interiors and edges: watertight
  // At a vertex the Pluecker edge functions of the edges through it are rounding noise of either sign, and when
  // all of a fan's come out with one sign no triangle of the fan claims the ray (Woop et al. 2013 avoid this with a
  // per-ray shear, the primary rays' test). Measured: 9 of 3,657 here; 60 with FP contraction, which fails the bound.
  EXPECT_LT(vertex_through, vertex_aimed / 100);
  std::printf("grid: %d edge and interior rays, %d through; %d vertex-aimed rays, %d through\n", inside, through,
              vertex_aimed, vertex_through);
}

}  // namespace phongcl
