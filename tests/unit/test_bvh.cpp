// Tests of the BVH build and the host traversal (bvh/bvh.h): structure (bounds, every triangle once, depth and leaf
// limits, determinism), differential closest/any hit against brute force, and watertightness on closed meshes.
#include <gtest/gtest.h>

#include <algorithm>
#include <bit>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

#include "bvh/bvh.h"

namespace phongcl {
namespace {

using Tri = std::array<glm::vec3, 3>;
using Tris = std::vector<Tri>;

// A platform-independent generator (std distributions differ between standard libraries): SplitMix64.
struct Rng {
  std::uint64_t s;
  explicit Rng(std::uint64_t seed) : s(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (s += 0x9e3779b97f4a7c15ull);
    z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ull;
    z = (z ^ (z >> 27)) * 0x94d049bb133111ebull;
    return z ^ (z >> 31);
  }
  float uniform() { return float(next() >> 40) * 0x1p-24f; }  // [0, 1)
  float range(float a, float b) { return a + (b - a) * uniform(); }
  std::uint32_t below(std::uint32_t n) { return std::uint32_t(next() % n); }
  glm::vec3 in_box(glm::vec3 lo, glm::vec3 hi) { return {range(lo.x, hi.x), range(lo.y, hi.y), range(lo.z, hi.z)}; }
};

struct Mesh {
  std::vector<glm::vec3> positions;
  std::vector<std::array<std::uint32_t, 3>> faces;
  Tris tris() const {
    Tris t;
    t.reserve(faces.size());
    for (const auto& f : faces) t.push_back({positions[f[0]], positions[f[1]], positions[f[2]]});
    return t;
  }
};

// Random soup in [-1, 1]^3 of triangles of very different sizes, with degenerate ones mixed in: collinear
// vertices, a repeated vertex, and all three vertices equal.
Tris random_soup(std::size_t n, std::uint64_t seed) {
  Rng rng(seed);
  Tris t;
  for (std::size_t i = 0; i < n; ++i) {
    const glm::vec3 c = rng.in_box(glm::vec3(-1), glm::vec3(1));
    const float size = std::pow(10.0f, rng.range(-3.0f, -0.5f));
    Tri tri{c + size * rng.in_box(glm::vec3(-1), glm::vec3(1)), c + size * rng.in_box(glm::vec3(-1), glm::vec3(1)),
            c + size * rng.in_box(glm::vec3(-1), glm::vec3(1))};
    switch (i % 50) {
      case 7: tri[2] = tri[0] + 2.0f * (tri[1] - tri[0]); break;  // collinear (zero area up to rounding)
      case 19: tri[2] = tri[1]; break;                            // repeated vertex: exactly zero area
      case 31: tri[1] = tri[2] = tri[0]; break;                   // a point
      default: break;
    }
    t.push_back(tri);
  }
  return t;
}

// Icosahedron subdivided `levels` times and projected on the unit sphere: closed, shared vertices, outward winding.
Mesh icosphere(int levels) {
  const float p = (1.0f + std::sqrt(5.0f)) / 2.0f;
  Mesh m;
  m.positions = {{-1, p, 0}, {1, p, 0}, {-1, -p, 0}, {1, -p, 0}, {0, -1, p}, {0, 1, p},
                 {0, -1, -p}, {0, 1, -p}, {p, 0, -1}, {p, 0, 1}, {-p, 0, -1}, {-p, 0, 1}};
  m.faces = {{0, 11, 5}, {0, 5, 1},  {0, 1, 7},  {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
             {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
             {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},  {9, 8, 1}};
  for (auto& v : m.positions) v = glm::normalize(v);
  for (int l = 0; l < levels; ++l) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      m.positions.push_back(glm::normalize(m.positions[a] + m.positions[b]));
      return mid[key] = std::uint32_t(m.positions.size() - 1);
    };
    decltype(m.faces) next;
    for (const auto& f : m.faces) {
      const std::uint32_t a = midpoint(f[0], f[1]), b = midpoint(f[1], f[2]), c = midpoint(f[2], f[0]);
      next.push_back({f[0], a, c});
      next.push_back({f[1], b, a});
      next.push_back({f[2], c, b});
      next.push_back({a, b, c});
    }
    m.faces = std::move(next);
  }
  for (auto& f : m.faces) {  // outward winding (convex and centred on the origin)
    const glm::vec3 a = m.positions[f[0]], b = m.positions[f[1]], c = m.positions[f[2]];
    if (glm::dot(glm::cross(b - a, c - a), a + b + c) < 0.0f) std::swap(f[1], f[2]);
  }
  return m;
}

// A tiny OFF reader for the test (polygons fan-triangulated), independent of mesh/mesh_io.
Mesh read_off(const std::string& file) {
  std::ifstream in(file);
  Mesh m;
  if (!in) return m;
  auto next_line = [&](std::string& line) {
    while (std::getline(in, line)) {
      const auto k = line.find('#');
      if (k != std::string::npos) line.resize(k);
      if (line.find_first_not_of(" \t\r") != std::string::npos) return true;
    }
    return false;
  };
  std::string line;
  if (!next_line(line) || line.substr(0, 3) != "OFF") return m;
  std::istringstream header(line.substr(3));
  std::size_t nv = 0, nf = 0;
  if (!(header >> nv >> nf)) {
    next_line(line);
    std::istringstream(line) >> nv >> nf;
  }
  for (std::size_t i = 0; i < nv && next_line(line); ++i) {
    std::istringstream s(line);
    glm::vec3 v;
    s >> v.x >> v.y >> v.z;
    m.positions.push_back(v);
  }
  for (std::size_t i = 0; i < nf && next_line(line); ++i) {
    std::istringstream s(line);
    std::size_t k;
    s >> k;
    std::vector<std::uint32_t> idx(k);
    for (auto& x : idx) s >> x;
    for (std::size_t j = 1; j + 1 < k; ++j) m.faces.push_back({idx[0], idx[j], idx[j + 1]});
  }
  return m;
}

double elapsed_ms(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

Bvh build_and_report(const char* name, const Tris& tris) {
  const auto t0 = std::chrono::steady_clock::now();
  Bvh bvh = build_bvh(tris);
  const double ms = elapsed_ms(t0);
  const BvhStats s = bvh_stats(bvh);
  std::printf("[bvh] %-12s %8zu triangles: %8zu nodes, %7zu leaves, max leaf %2zu, depth %2d, SAH cost %.2f, "
              "build %.1f ms\n",
              name, tris.size(), s.nodes, s.leaves, s.max_leaf_triangles, s.depth, s.sah_cost, ms);
  return bvh;
}

// Structure: children in range and reached once, each node's bounds are exactly the min/max of its triangles'
// vertices (so they contain them and the children's bounds), the leaves partition the order, and every triangle
// appears exactly once.
void check_structure(const Bvh& bvh, const Tris& tris) {
  ASSERT_FALSE(bvh.nodes.empty());
  ASSERT_EQ(bvh.triangle_order.size(), tris.size());
  std::vector<int> seen_tri(tris.size(), 0), seen_slot(tris.size(), 0), seen_node(bvh.nodes.size(), 0);
  struct Item {
    std::uint32_t node;
    int depth;
  };
  std::vector<Item> stack{{0, 0}};
  seen_node[0] = 1;
  auto contains = [](const PclBvhNode& outer, const PclBvhNode& inner) {
    for (int a = 0; a < 3; ++a)
      if (inner.bmin[a] < outer.bmin[a] || inner.bmax[a] > outer.bmax[a]) return false;
    return true;
  };
  while (!stack.empty()) {
    const Item it = stack.back();
    stack.pop_back();
    const PclBvhNode& n = bvh.nodes[it.node];
    ASSERT_LE(it.depth, bvh_max_depth);
    // Recompute the exact bounds of everything below this node.
    float lo[3] = {INFINITY, INFINITY, INFINITY}, hi[3] = {-INFINITY, -INFINITY, -INFINITY};
    std::vector<std::uint32_t> sub{it.node};
    while (!sub.empty()) {
      const PclBvhNode& m = bvh.nodes[sub.back()];
      sub.pop_back();
      if (m.count > 0) {
        for (std::uint32_t k = m.first; k < m.first + m.count; ++k)
          for (const glm::vec3& v : tris[bvh.triangle_order[k]])
            for (int a = 0; a < 3; ++a) lo[a] = std::min(lo[a], v[a]), hi[a] = std::max(hi[a], v[a]);
      } else {
        sub.push_back(m.first);
        sub.push_back(m.first + 1);
      }
    }
    if (it.depth < 12) {  // the exact recomputation is O(n) per node: do it for the top levels
      for (int a = 0; a < 3; ++a) {
        ASSERT_EQ(n.bmin[a], lo[a]);
        ASSERT_EQ(n.bmax[a], hi[a]);
      }
    }
    if (n.count > 0) {
      ASSERT_LE(n.count, std::uint32_t(bvh_max_leaf));
      ASSERT_LE(std::size_t(n.first) + n.count, tris.size());
      for (std::uint32_t k = n.first; k < n.first + n.count; ++k) {
        ++seen_slot[k];
        const std::uint32_t t = bvh.triangle_order[k];
        ASSERT_LT(t, tris.size());
        ++seen_tri[t];
        for (const glm::vec3& v : tris[t])
          for (int a = 0; a < 3; ++a) ASSERT_TRUE(n.bmin[a] <= v[a] && v[a] <= n.bmax[a]);
      }
    } else {
      ASSERT_LT(std::size_t(n.first) + 1, bvh.nodes.size());
      for (std::uint32_t c : {n.first, n.first + 1}) {
        ASSERT_EQ(seen_node[c], 0) << "node " << c << " has two parents";
        seen_node[c] = 1;
        ASSERT_TRUE(contains(n, bvh.nodes[c]));
        stack.push_back({c, it.depth + 1});
      }
    }
  }
  for (std::size_t i = 0; i < tris.size(); ++i) {
    ASSERT_EQ(seen_tri[i], 1) << "triangle " << i;
    ASSERT_EQ(seen_slot[i], 1) << "slot " << i;
  }
  for (std::size_t i = 0; i < bvh.nodes.size(); ++i) ASSERT_EQ(seen_node[i], 1) << "unreachable node " << i;
}

bool same_hit(const BvhHit& a, const BvhHit& b) {
  if (a.hit != b.hit) return false;
  if (!a.hit) return true;
  return a.triangle == b.triangle && std::bit_cast<std::uint32_t>(a.t) == std::bit_cast<std::uint32_t>(b.t) &&
         std::bit_cast<std::uint32_t>(a.b1) == std::bit_cast<std::uint32_t>(b.b1) &&
         std::bit_cast<std::uint32_t>(a.b2) == std::bit_cast<std::uint32_t>(b.b2);
}

// Rays from random origins around the mesh at points on random triangles: interior (random barycentrics), on an
// edge (random or midpoint) or exactly a vertex. A third of them get a finite tmax around the target distance, so
// the tmax cut of both traversals is exercised too. BVH closest hit must equal brute force bit for bit and any hit
// must agree with it.
void differential(const char* name, const Tris& tris, int rays, std::uint64_t seed) {
  const Bvh bvh = build_and_report(name, tris);
  check_structure(bvh, tris);
  glm::vec3 lo(INFINITY), hi(-INFINITY);
  for (const Tri& t : tris)
    for (const glm::vec3& v : t) lo = glm::min(lo, v), hi = glm::max(hi, v);
  const glm::vec3 c = 0.5f * (lo + hi), r = hi - lo;
  Rng rng(seed);
  int hits = 0, interior_aims = 0, interior_hits = 0;
  for (int i = 0; i < rays; ++i) {
    const Tri& tri = tris[rng.below(std::uint32_t(tris.size()))];
    const int mode = i % 4;
    glm::vec3 target;
    float u = rng.range(0.01f, 0.98f), v = rng.range(0.01f, 0.99f - u);
    if (mode == 0 || mode == 1) {
      target = (1.0f - u - v) * tri[0] + u * tri[1] + v * tri[2];
    } else if (mode == 2) {
      const int e = int(rng.below(3));
      const float s = (i % 8 == 2) ? 0.5f : rng.uniform();
      target = (1.0f - s) * tri[e] + s * tri[(e + 1) % 3];
    } else {
      target = tri[rng.below(3)];
    }
    const glm::vec3 o = c + rng.in_box(-r, r);
    const glm::vec3 d = target - o;
    const float tmax = (i % 3 == 0) ? rng.range(0.5f, 1.5f) : INFINITY;
    const BvhHit a = bvh_closest_hit(bvh, tris, o, d, tmax);
    const BvhHit b = brute_closest_hit(tris, o, d, tmax);
    ASSERT_TRUE(same_hit(a, b)) << name << " ray " << i << ": bvh (" << a.hit << ", " << a.triangle << ", " << a.t
                                << ") brute (" << b.hit << ", " << b.triangle << ", " << b.t << ")";
    ASSERT_EQ(bvh_any_hit(bvh, tris, o, d, tmax), a.hit) << name << " ray " << i;
    if (a.hit) {
      ++hits;
      ASSERT_TRUE(a.t > 0.0f && a.t <= tmax);
      ASSERT_TRUE(std::isfinite(a.b1) && std::isfinite(a.b2));
    }
    // A ray through a triangle's interior at a non-grazing angle must hit something no later than the target
    // (t = 1 up to rounding). Grazing rays (|cos| < 0.05) and degenerate triangles are skipped: zero area, or the
    // soup's collinear ones, whose float cross product is rounding noise (|n| < 1e-4 * longest edge^2).
    const glm::vec3 n = glm::cross(tri[1] - tri[0], tri[2] - tri[0]);
    const float e2 = std::max({glm::dot(tri[1] - tri[0], tri[1] - tri[0]), glm::dot(tri[2] - tri[1], tri[2] - tri[1]),
                               glm::dot(tri[0] - tri[2], tri[0] - tri[2])});
    if (mode <= 1 && tmax == INFINITY && glm::length(n) > 1e-4f * e2 &&
        std::abs(glm::dot(glm::normalize(n), glm::normalize(d))) > 0.05f) {
      ++interior_aims;
      if (a.hit && a.t <= 1.0f + 1e-5f) ++interior_hits;
    }
  }
  EXPECT_EQ(interior_hits, interior_aims) << name;
  std::printf("[bvh] %-12s %d rays, %d hits, %d/%d interior aims hit\n", name, rays, hits, interior_hits,
              interior_aims);
}

TEST(Bvh, RandomSoupMatchesBruteForce) { differential("soup", random_soup(3000, 1), 10000, 11); }

TEST(Bvh, IcosphereMatchesBruteForce) { differential("icosphere", icosphere(4).tris(), 10000, 12); }

Mesh bunny() { return read_off(PHONGCL_DATA_DIR "/cgal/bunny00.off"); }

TEST(Bvh, BunnyMatchesBruteForce) {
  const Mesh m = bunny();
  ASSERT_EQ(m.faces.size(), 75408u) << "data/cgal/bunny00.off missing? run data/fetch_meshes.sh";
  // Brute force costs 75k triangle tests (~10 ns each) a ray: 1,000 rays keep this test near one second. (The
  // smaller meshes above take 10,000; an 800,000-ray run over more seeds matched too when this was written.)
  differential("bunny", m.tris(), 1000, 13);
}

TEST(Bvh, Deterministic) {
  const Tris t = random_soup(5000, 2);
  const Bvh a = build_bvh(t), b = build_bvh(t);
  ASSERT_EQ(a.nodes.size(), b.nodes.size());
  EXPECT_EQ(0, std::memcmp(a.nodes.data(), b.nodes.data(), a.nodes.size() * sizeof(PclBvhNode)));
  EXPECT_EQ(a.triangle_order, b.triangle_order);
}

TEST(Bvh, EmptyAndSingle) {
  const Bvh empty = build_bvh({});
  EXPECT_TRUE(empty.nodes.empty());
  EXPECT_FALSE(bvh_closest_hit(empty, {}, glm::vec3(0), glm::vec3(0, 0, 1), INFINITY).hit);
  const Tris one{{glm::vec3(-1, -1, 2), glm::vec3(1, -1, 2), glm::vec3(0, 1, 2)}};
  const Bvh b = build_bvh(one);
  ASSERT_EQ(b.nodes.size(), 1u);
  EXPECT_EQ(b.nodes[0].count, 1u);
  const BvhHit h = bvh_closest_hit(b, one, glm::vec3(0), glm::vec3(0, 0, 1), INFINITY);
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.t, 2.0f);  // exact: the sheared z of every vertex is 2
  // tmax is inclusive, and a hit behind the origin or past tmax is none.
  EXPECT_TRUE(bvh_any_hit(b, one, glm::vec3(0), glm::vec3(0, 0, 1), 2.0f));
  EXPECT_FALSE(bvh_any_hit(b, one, glm::vec3(0), glm::vec3(0, 0, 1), 1.999f));
  EXPECT_FALSE(bvh_any_hit(b, one, glm::vec3(0), glm::vec3(0, 0, -1), INFINITY));
  // Barycentrics reproduce the hit point: at (0, 0, 2), b1 = 0.25, b2 = 0.5 (exact in float).
  EXPECT_FLOAT_EQ(h.b1, 0.25f);
  EXPECT_FLOAT_EQ(h.b2, 0.5f);
}

// All centroids coincide: SAH has no plane, so big nodes are split by the median of the order; leaves stay <= 16.
// Equal-t hits go to the lowest index.
TEST(Bvh, CoincidentCentroidsStayBounded) {
  Tris same(1000, Tri{glm::vec3(0, 0, 0), glm::vec3(1, 0, 0), glm::vec3(0, 1, 0)});
  for (std::size_t i = 0; i < same.size(); i += 2) same[i] = {same[i][0], same[i][2], same[i][1]};  // both windings
  const Bvh bvh = build_and_report("coincident", same);
  check_structure(bvh, same);
  EXPECT_LE(bvh_stats(bvh).max_leaf_triangles, std::size_t(bvh_max_leaf));
  const BvhHit h = bvh_closest_hit(bvh, same, glm::vec3(0.25f, 0.25f, 1.0f), glm::vec3(0, 0, -1), INFINITY);
  ASSERT_TRUE(h.hit);
  EXPECT_EQ(h.triangle, 0u);
  EXPECT_EQ(h.t, 1.0f);

  Tris points(500, Tri{glm::vec3(3), glm::vec3(3), glm::vec3(3)});  // zero-area points, zero-area root box
  const Bvh pb = build_and_report("points", points);
  check_structure(pb, points);
  EXPECT_FALSE(bvh_closest_hit(pb, points, glm::vec3(0), glm::vec3(1), INFINITY).hit);
}

// Centroids spread geometrically (ratio 2^(1/16)): binned SAH peels a few triangles off per level and would make a
// chain thousands of nodes deep; the depth budget switches to median splits so depth stays <= bvh_max_depth.
TEST(Bvh, ExponentialSpreadDepthBounded) {
  Tris t;
  for (int k = 0; k < 3000; ++k) {
    const float x = float(std::exp2(k / 16.0) * 1e-30);  // 1e-30 ... 1e-30 * 2^187 ~ 2e26: finite floats
    const float s = x * 0.01f;
    t.push_back({glm::vec3(x, 0, 0), glm::vec3(x + s, s, 0), glm::vec3(x, s, s)});
  }
  const Bvh bvh = build_and_report("exponential", t);
  check_structure(bvh, t);
  EXPECT_LE(bvh_stats(bvh).depth, bvh_max_depth);
  Rng rng(5);
  for (int i = 0; i < 2000; ++i) {  // the traversal still equals brute force
    const Tri& tri = t[rng.below(std::uint32_t(t.size()))];
    const glm::vec3 target = (tri[0] + tri[1] + tri[2]) / 3.0f;
    const glm::vec3 o = target + glm::vec3(rng.range(-1, 1), rng.range(-1, 1), 1.0f) * std::abs(target.x);
    const glm::vec3 d = target - o;
    const BvhHit a = bvh_closest_hit(bvh, t, o, d, INFINITY), b = brute_closest_hit(t, o, d, INFINITY);
    ASSERT_TRUE(same_hit(a, b)) << i;
  }
}

// Watertightness (Woop et al. 2013): short rays that cross a closed mesh exactly at a shared edge (its midpoint or
// a random point on it) or exactly at a vertex must hit. The ray runs along -n, n the mean of the adjacent face
// normals, from delta = 0.1 * (shortest adjacent edge) in front of the point to delta behind it, so it crosses
// every adjacent face plane transversally and only the adjacent faces are near: a gap between them is a miss.
// Points whose adjacent faces are too folded for such a direction (n.n_f > -0.05 for some face) are skipped.
void watertight(const char* name, const Mesh& m, std::size_t max_samples, std::uint64_t seed) {
  const Tris tris = m.tris();
  const Bvh bvh = build_bvh(tris);
  std::map<std::pair<std::uint32_t, std::uint32_t>, std::vector<std::uint32_t>> edge_faces;
  std::vector<std::vector<std::uint32_t>> vertex_faces(m.positions.size());
  for (std::uint32_t f = 0; f < m.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      edge_faces[std::minmax(m.faces[f][k], m.faces[f][(k + 1) % 3])].push_back(f);
      vertex_faces[m.faces[f][k]].push_back(f);
    }
  for (const auto& [e, fs] : edge_faces) ASSERT_EQ(fs.size(), 2u) << name << " is not closed";
  std::vector<glm::dvec3> normal(m.faces.size());
  for (std::size_t f = 0; f < m.faces.size(); ++f) {
    const glm::dvec3 a = m.positions[m.faces[f][0]], b = m.positions[m.faces[f][1]], c = m.positions[m.faces[f][2]];
    normal[f] = glm::cross(b - a, c - a);
    normal[f] = glm::length(normal[f]) > 0.0 ? glm::normalize(normal[f]) : glm::dvec3(0);
  }
  auto shortest_edge = [&](const std::vector<std::uint32_t>& fs) {
    double s = INFINITY;
    for (std::uint32_t f : fs)
      for (int k = 0; k < 3; ++k)
        s = std::min(s, glm::distance(glm::dvec3(m.positions[m.faces[f][k]]),
                                      glm::dvec3(m.positions[m.faces[f][(k + 1) % 3]])));
    return s;
  };
  Rng rng(seed);
  std::size_t rays = 0, misses = 0, skipped = 0;
  auto shoot = [&](glm::vec3 p, const std::vector<std::uint32_t>& fs) {
    glm::dvec3 n(0);
    for (std::uint32_t f : fs) n += normal[f];
    if (glm::length(n) == 0.0) return ++skipped, void();
    n = glm::normalize(n);
    for (std::uint32_t f : fs)
      if (glm::dot(n, normal[f]) < 0.05) return ++skipped, void();
    const double delta = 0.1 * shortest_edge(fs);
    const glm::vec3 d = glm::vec3(-n * delta);
    const glm::vec3 o = p - d;  // the ray o + t d passes p at t = 1 (up to rounding), tmax = 2
    ++rays;
    const BvhHit h = bvh_closest_hit(bvh, tris, o, d, 2.0f);
    const bool any = bvh_any_hit(bvh, tris, o, d, 2.0f);
    if (!h.hit || !any) ++misses;
  };
  std::vector<std::pair<std::uint32_t, std::uint32_t>> edges;
  for (const auto& [e, fs] : edge_faces) edges.push_back(e);
  const std::size_t edge_samples = std::min(edges.size(), max_samples);
  for (std::size_t i = 0; i < edge_samples; ++i) {
    const auto e = edges.size() == edge_samples ? edges[i] : edges[rng.below(std::uint32_t(edges.size()))];
    const glm::vec3 a = m.positions[e.first], b = m.positions[e.second];
    shoot(0.5f * (a + b), edge_faces[e]);
    const float s = rng.uniform();
    shoot((1.0f - s) * a + s * b, edge_faces[e]);
  }
  const std::size_t vertex_samples = std::min(m.positions.size(), max_samples);
  for (std::size_t i = 0; i < vertex_samples; ++i) {
    const std::uint32_t v = m.positions.size() == vertex_samples ? std::uint32_t(i)
                                                                  : rng.below(std::uint32_t(m.positions.size()));
    shoot(m.positions[v], vertex_faces[v]);
  }
  std::printf("[bvh] %-12s watertight: %zu rays at edges and vertices, %zu misses, %zu skipped (folded)\n", name,
              rays, misses, skipped);
  EXPECT_EQ(misses, 0u) << name;
  EXPECT_LT(double(skipped), 0.02 * double(rays + skipped)) << name << ": too few usable samples";
}

TEST(Bvh, WatertightIcosphere) { watertight("icosphere", icosphere(5), 40000, 21); }

TEST(Bvh, WatertightBunny) {
  const Mesh m = bunny();
  ASSERT_EQ(m.faces.size(), 75408u) << "data/cgal/bunny00.off missing? run data/fetch_meshes.sh";
  watertight("bunny", m, 20000, 22);
}

// Build time (reported; asserted only against a generous bound, since the machine is shared): the target is
// well under 100 ms for the bunny and about 1 s for 1M triangles on one core.
TEST(Bvh, BuildTime) {
  const Mesh m = bunny();
  ASSERT_FALSE(m.faces.empty());
  const Tris bt = m.tris();
  auto t0 = std::chrono::steady_clock::now();
  const Bvh b = build_bvh(bt);
  const double bunny_ms = elapsed_ms(t0);
  const Tris soup = random_soup(1000000, 3);
  t0 = std::chrono::steady_clock::now();
  const Bvh s = build_bvh(soup);
  const double soup_ms = elapsed_ms(t0);
  const BvhStats bs = bvh_stats(b), ss = bvh_stats(s);
  std::printf("[bvh] build: bunny %.1f ms (depth %d, SAH %.2f), 1M soup %.0f ms (depth %d, SAH %.2f)\n", bunny_ms,
              bs.depth, bs.sah_cost, soup_ms, ss.depth, ss.sah_cost);
  EXPECT_LT(bunny_ms, 1000.0);
  EXPECT_LT(soup_ms, 10000.0);
}

}  // namespace
}  // namespace phongcl
