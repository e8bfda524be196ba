// Tests of the light expansion (docs/FORMAT.md "Lights" and the maps of "Sampling patterns"): pass-through lights,
// rect, disk, triangle and mesh emitters, box and sphere volumes, per-light generators, mesh-emitter shares.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <sstream>
#include <string>

#include "core/error.h"
#include "lights/emitter_mesh.h"
#include "lights/light_samples.h"
#include "lights/sampling.h"
#include "mesh/scene_geometry.h"
#include "scene/scene_reader.h"

using namespace phongcl;

namespace {

// Sums of M doubles of similar size: relative rounding grows like M * 2^-53; 1e-12 covers M up to ~10^4 with margin.
constexpr double sum_tolerance = 1e-12;

Light area_light(LightShape shape, Sampling sampling, std::uint32_t samples) {
  Light l;
  l.json_path = "/lights/0";
  l.type = LightType::area;
  l.shape = shape;
  l.sampling = sampling;
  l.samples = samples;
  l.radiance = glm::dvec3(2.0, 3.0, 4.0);
  l.seed = 17;
  return l;
}

Light rect_light(Sampling sampling, std::uint32_t samples) {
  Light l = area_light(LightShape::rect, sampling, samples);
  l.corner = glm::dvec3(-0.5, 2.0, -0.5);
  l.u = glm::dvec3(1.0, 0.0, 0.0);
  l.v = glm::dvec3(0.0, 0.0, 2.0);
  return l;
}

glm::dvec3 total_intensity(const ExpandedLights& e, std::uint32_t light) {
  glm::dvec3 sum(0.0);
  for (const LightSample& s : e.samples)
    if (s.light == light) sum += s.intensity;
  return sum;
}

void expect_near_rel(const glm::dvec3& a, const glm::dvec3& b, double rel) {
  for (int c = 0; c < 3; ++c) EXPECT_NEAR(a[c], b[c], rel * std::abs(b[c])) << "channel " << c;
}

const Sampling all_patterns[] = {Sampling::grid, Sampling::stratified, Sampling::random, Sampling::halton,
                                 Sampling::sobol};

// An octahedron with one extra degenerate (collinear) face at the end.
TriMesh octahedron_with_degenerate_face() {
  TriMesh m;
  m.positions = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}, {2, 0, 0}};
  m.triangles = {{0, 2, 4}, {2, 1, 4}, {1, 3, 4}, {3, 0, 4}, {2, 0, 5}, {1, 2, 5}, {3, 1, 5}, {0, 3, 5}, {0, 6, 1}};
  return m;
}

}  // namespace

// ---- pass-through lights -----------------------------------------------------------------------------------------

TEST(LightSamplesBasic, PointDirectionalSpot) {
  Scene scene;
  Light p;
  p.type = LightType::point;
  p.position = {1, 2, 3};
  p.intensity = {0.5, 0.6, 0.7};
  p.inverse_square = false;  // falloff "none"
  Light d;
  d.type = LightType::directional;
  d.direction = {0, -2, 0};
  d.intensity = {1, 1, 1};
  Light s;
  s.type = LightType::spot;
  s.position = {0, 1, 0};
  s.direction = {3, 0, 4};
  s.intensity = {2, 2, 2};
  s.cutoff = 30;
  s.soft_edge = 10;
  Light h = s;
  h.soft_edge = 0;
  scene.lights = {p, d, s, h};
  const ExpandedLights e = expand_lights(scene);
  ASSERT_EQ(e.samples.size(), 4u);
  EXPECT_EQ(e.samples_used, (std::vector<std::uint32_t>{1, 1, 1, 1}));

  EXPECT_EQ(e.samples[0].kind, SampleKind::point);
  EXPECT_EQ(e.samples[0].position, p.position);
  EXPECT_EQ(e.samples[0].intensity, p.intensity);
  EXPECT_FALSE(e.samples[0].inverse_square);

  EXPECT_EQ(e.samples[1].kind, SampleKind::directional);
  EXPECT_EQ(e.samples[1].axis, glm::dvec3(0, -1, 0));
  EXPECT_FALSE(e.samples[1].inverse_square);
  EXPECT_EQ(e.samples[1].light, 1u);

  EXPECT_EQ(e.samples[2].kind, SampleKind::spot);
  EXPECT_TRUE(e.samples[2].inverse_square);
  EXPECT_NEAR(glm::length(e.samples[2].axis - glm::dvec3(0.6, 0, 0.8)), 0.0, 1e-15);  // normalise: few ulps
  EXPECT_NEAR(e.samples[2].cos_cutoff, std::cos(30.0 * std::numbers::pi / 180.0), 1e-15);
  EXPECT_NEAR(e.samples[2].cos_inner, std::cos(20.0 * std::numbers::pi / 180.0), 1e-15);
  EXPECT_EQ(e.samples[3].cos_inner, e.samples[3].cos_cutoff);  // soft_edge 0: exactly equal, the hard edge
}

// ---- area emitters -----------------------------------------------------------------------------------------------

TEST(LightSamplesArea, RectGridPositionsNormalAndWeights) {
  Scene scene;
  scene.lights = {rect_light(Sampling::grid, 4)};
  const ExpandedLights e = expand_lights(scene);
  ASSERT_EQ(e.samples.size(), 4u);
  EXPECT_EQ(e.samples_used[0], 4u);
  // Cell (i=1, j=0) is the second sample: corner + 0.75 u + 0.25 v.
  EXPECT_EQ(e.samples[1].position, glm::dvec3(0.25, 2.0, 0.0));
  for (const LightSample& s : e.samples) {
    EXPECT_EQ(s.kind, SampleKind::emitter);
    EXPECT_EQ(s.axis, glm::dvec3(0, -1, 0));  // normalize(u x v) = normalize((1,0,0) x (0,0,2))
    EXPECT_EQ(s.intensity, glm::dvec3(2, 3, 4) * (2.0 / 4.0));  // L_e A / M with A = |u x v| = 2
    EXPECT_TRUE(s.inverse_square);
    EXPECT_FALSE(s.two_sided);
  }
}

TEST(LightSamplesArea, IntensitiesSumToRadianceTimesArea) {
  for (Sampling pattern : all_patterns) {
    Scene scene;
    Light rect = rect_light(pattern, 50);
    Light disk = area_light(LightShape::disk, pattern, 50);
    disk.center = {1, 1, 1};
    disk.normal = {0, 0, -3};
    disk.radius = 0.4;
    disk.two_sided = true;
    Light tri = area_light(LightShape::triangle, pattern, 50);
    tri.p0 = {0, 0, 0};
    tri.p1 = {2, 0, 0};
    tri.p2 = {0, 3, 0};
    scene.lights = {rect, disk, tri};
    const ExpandedLights e = expand_lights(scene);
    const double areas[] = {2.0, std::numbers::pi * 0.16, 3.0};
    for (std::uint32_t l = 0; l < 3; ++l) {
      expect_near_rel(total_intensity(e, l), glm::dvec3(2, 3, 4) * areas[l], sum_tolerance);
      const std::uint32_t expected_m = (pattern == Sampling::grid || pattern == Sampling::stratified) ? 49 : 50;
      EXPECT_EQ(e.samples_used[l], expected_m) << to_string(pattern);
    }
    EXPECT_EQ(e.samples.size(), std::size_t{e.samples_used[0]} + e.samples_used[1] + e.samples_used[2]);
    for (const LightSample& s : e.samples) {
      if (s.light == 1) {
        EXPECT_TRUE(s.two_sided);
        EXPECT_EQ(s.axis, glm::dvec3(0, 0, -1));
        // In the disk's plane and inside it (1e-12: a few ulps of the map's arithmetic at radius 0.4).
        EXPECT_NEAR(s.position.z, 1.0, 1e-15);
        EXPECT_LE(glm::length(s.position - disk.center), 0.4 + 1e-12);
      }
      if (s.light == 2) {
        EXPECT_EQ(s.axis, glm::dvec3(0, 0, 1));
        // Inside the triangle x/2 + y/3 <= 1, x, y >= 0 (tolerance a few ulps).
        EXPECT_GE(s.position.x, -1e-15);
        EXPECT_GE(s.position.y, -1e-15);
        EXPECT_LE(s.position.x / 2 + s.position.y / 3, 1.0 + 1e-15);
        EXPECT_EQ(s.position.z, 0.0);
      }
    }
  }
}

TEST(LightSamplesArea, TriangleMapUsesContractBarycentrics) {
  Scene scene;
  Light tri = area_light(LightShape::triangle, Sampling::halton, 1);
  tri.p0 = {0, 0, 0};
  tri.p1 = {4, 0, 0};
  tri.p2 = {0, 4, 0};
  scene.lights = {tri};
  // Halton n = 1 is s = (1/2, 1/3): b0 = 1 - sqrt(1/2), b1 = sqrt(1/2) / 3, p = b1 p1 + (1 - b0 - b1) p2.
  const ExpandedLights e = expand_lights(scene);
  const double r = std::sqrt(0.5), b0 = 1 - r, b1 = r / 3;
  EXPECT_NEAR(e.samples[0].position.x, 4 * b1, 1e-15);
  EXPECT_NEAR(e.samples[0].position.y, 4 * (1 - b0 - b1), 1e-15);
}

TEST(LightSamplesArea, ConcentricDiskCornerCases) {
  // a = 2s - 1 = 0: the centre, no division by zero.
  EXPECT_EQ(concentric_disk({0.5, 0.5}), glm::dvec2(0.0));
  // Axis points: a = (1, 0) -> rho 1, theta 0; a = (0, 1) and (0, -1) take the second branch (a.x = 0 there).
  const auto near = [](glm::dvec2 a, glm::dvec2 b) { return glm::length(a - b) < 1e-15; };
  EXPECT_TRUE(near(concentric_disk({1.0, 0.5}), {1, 0}));
  EXPECT_TRUE(near(concentric_disk({0.0, 0.5}), {-1, 0}));
  EXPECT_TRUE(near(concentric_disk({0.5, 1.0}), {0, 1}));
  EXPECT_TRUE(near(concentric_disk({0.5, 0.0}), {0, -1}));
  // The diagonal |a.x| = |a.y| takes the second branch: a = (-1, -1): rho = -1, theta = pi/4.
  const double h = std::sqrt(0.5);
  EXPECT_TRUE(near(concentric_disk({0.0, 0.0}), {-h, -h}));
  EXPECT_TRUE(near(concentric_disk({1.0, 1.0}), {h, h}));
  // Square rings map to circles: |map(s)| = max(|a.x|, |a.y|), and never NaN.
  SplitMix64 rng(3);
  for (int i = 0; i < 10000; ++i) {
    const glm::dvec2 s(rng.uniform(), rng.uniform());
    const glm::dvec2 a = 2.0 * s - 1.0;
    const glm::dvec2 d = concentric_disk(s);
    ASSERT_NEAR(glm::length(d), std::max(std::abs(a.x), std::abs(a.y)), 1e-14);
    ASSERT_LE(glm::length(d), 1.0 + 1e-15);
  }
}

TEST(LightSamplesArea, DiskFrameIsRightHandedOrthonormal) {
  for (glm::dvec3 n : {glm::dvec3(0, 0, 1), glm::dvec3(1, 0, 0), glm::dvec3(-0.95, 0.3, 0.1),
                       glm::normalize(glm::dvec3(-1, -0.9, -0.6))}) {
    n = glm::normalize(n);
    const DiskFrame f = disk_frame(n);
    EXPECT_NEAR(glm::length(f.t), 1.0, 1e-15);
    EXPECT_NEAR(glm::length(f.b), 1.0, 1e-15);
    EXPECT_NEAR(glm::dot(f.t, n), 0.0, 1e-15);
    EXPECT_NEAR(glm::dot(f.b, f.t), 0.0, 1e-15);
    EXPECT_NEAR(glm::length(glm::cross(f.t, f.b) - n), 0.0, 1e-15);
  }
  // |n.x| < 0.9 picks w = (1,0,0): for n = +z, t = normalize(x cross z) = -y.
  EXPECT_EQ(disk_frame({0, 0, 1}).t, glm::dvec3(0, -1, 0));
  // |n.x| >= 0.9 picks w = (0,1,0): for n = +x, t = y cross x = -z.
  EXPECT_EQ(disk_frame({1, 0, 0}).t, glm::dvec3(0, 0, -1));
}

TEST(LightSamplesArea, EachLightUsesItsOwnGenerator) {
  Scene scene;
  scene.lights = {rect_light(Sampling::random, 8), rect_light(Sampling::random, 8)};  // same seed, L = 0 and 1
  const ExpandedLights e = expand_lights(scene);
  ASSERT_EQ(e.samples.size(), 16u);
  EXPECT_NE(e.samples[0].position, e.samples[8].position);
  SplitMix64 g = light_generator(17, 1);
  const auto s = sample_square(Sampling::random, 8, g);
  for (int i = 0; i < 8; ++i)
    EXPECT_EQ(e.samples[8 + i].position, glm::dvec3(-0.5, 2.0, -0.5) + s[i].x * glm::dvec3(1, 0, 0) +
                                             s[i].y * glm::dvec3(0, 0, 2));
}

// ---- mesh emitters -----------------------------------------------------------------------------------------------

TEST(LightSamplesMesh, SharesSumToNAndTiesGoToLowerFace) {
  EXPECT_EQ(emitter_shares({1, 1, 1}, 3, 4), (std::vector<std::uint32_t>{2, 1, 1}));
  EXPECT_EQ(emitter_shares({1, 1, 1}, 3, 2), (std::vector<std::uint32_t>{1, 1, 0}));
  EXPECT_EQ(emitter_shares({1, 1, 1}, 3, 3), (std::vector<std::uint32_t>{1, 1, 1}));
  // 10 * {1,2,3}/6 = 1.67, 3.33, 5: floors 1, 3, 5, one left for the largest fraction (face 0).
  EXPECT_EQ(emitter_shares({1, 2, 3}, 6, 10), (std::vector<std::uint32_t>{2, 3, 5}));
  // A tiny face can get nothing.
  EXPECT_EQ(emitter_shares({1e-6, 1, 1}, 2 + 1e-6, 2), (std::vector<std::uint32_t>{0, 1, 1}));
  // Exact binary fractions: N A_t / A = 0.5, 1.5, 1.5, 1.5; floors 0, 1, 1, 1; the two left over go to the two
  // lowest of the four tied faces.
  EXPECT_EQ(emitter_shares({0.5, 1.5, 1.5, 1.5}, 5.0, 5), (std::vector<std::uint32_t>{1, 2, 1, 1}));
  // A larger fraction beats a lower index: 0.25, 1.75, 1.0 -> the one left goes to face 1.
  EXPECT_EQ(emitter_shares({0.25, 1.75, 1.0}, 3.0, 3), (std::vector<std::uint32_t>{0, 2, 1}));
  SplitMix64 rng(2);
  for (int trial = 0; trial < 200; ++trial) {
    std::vector<double> areas(1 + rng.next() % 40);
    double total = 0;
    for (double& a : areas) total += a = rng.uniform() + 1e-3;
    const auto n = static_cast<std::uint32_t>(1 + rng.next() % 1000);
    const auto shares = emitter_shares(areas, total, n);
    std::uint64_t sum = 0;
    for (std::size_t t = 0; t < areas.size(); ++t) {
      sum += shares[t];
      // Largest-remainder rounding never moves a share by more than one from N A_t / A.
      EXPECT_LE(std::abs(shares[t] - n * areas[t] / total), 1.0 + 1e-9);
    }
    ASSERT_EQ(sum, n);
  }
}

TEST(LightSamplesMesh, EmitterMeshWorldAreasDegenerateFacesAndMirror) {
  const TriMesh m = octahedron_with_degenerate_face();
  // Scale 2: each face of the unit octahedron has area sqrt(3)/2, times 4 in world space.
  const EmitterMesh e = make_emitter_mesh(m, glm::dmat4(glm::dmat3(2.0)), "test");
  ASSERT_EQ(e.triangles.size(), 8u);  // the collinear face 8 is dropped
  EXPECT_EQ(e.faces.back(), 7u);
  EXPECT_NEAR(e.total_area, 8 * 4 * std::sqrt(3.0) / 2, 1e-12);
  for (std::size_t t = 0; t < 8; ++t) {
    EXPECT_NEAR(e.areas[t], 2 * std::sqrt(3.0), 1e-12);
    const glm::dvec3 centroid = (e.triangles[t][0] + e.triangles[t][1] + e.triangles[t][2]) / 3.0;
    EXPECT_GT(glm::dot(e.normals[t], centroid), 0.0);  // outward
    EXPECT_NEAR(glm::length(e.normals[t]), 1.0, 1e-15);
  }
  // A mirror (det < 0) keeps the normals outward, as for objects.
  glm::dmat4 mirror(1.0);
  mirror[0][0] = -1.0;
  const EmitterMesh f = make_emitter_mesh(m, mirror, "test");
  for (std::size_t t = 0; t < 8; ++t) {
    const glm::dvec3 centroid = (f.triangles[t][0] + f.triangles[t][1] + f.triangles[t][2]) / 3.0;
    EXPECT_GT(glm::dot(f.normals[t], centroid), 0.0);
  }
  TriMesh flat;
  flat.positions = {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}};
  flat.triangles = {{0, 1, 2}};
  EXPECT_THROW(make_emitter_mesh(flat, glm::dmat4(1.0), "test"), InputError);
}

TEST(LightSamplesMesh, OctahedronLightAllPatterns) {
  // The conformance scene's mesh light: octa.off (8 equal faces) scaled by 0.12. 48 samples: 6 per face.
  for (Sampling pattern : all_patterns) {
    Scene scene;
    Light l = area_light(LightShape::mesh, pattern, 48);
    l.file = PHONGCL_REFERENCE_DIR "/meshes/octa.off";
    l.transform.scale = glm::dvec3(0.12);
    l.transform.translate = {0.4, 1.3, 1.4};
    scene.lights = {l};
    const ExpandedLights e = expand_lights(scene);
    // grid/stratified: each face's 6 points make a k = round(sqrt 6) = 2 pattern: 8 * 4 = 32.
    const std::uint32_t m = (pattern == Sampling::grid || pattern == Sampling::stratified) ? 32 : 48;
    ASSERT_EQ(e.samples_used[0], m) << to_string(pattern);
    ASSERT_EQ(e.samples.size(), m);
    const double face_area = std::sqrt(3.0) / 2 * 0.12 * 0.12;  // unit-octahedron face sqrt(3)/2, scaled
    expect_near_rel(total_intensity(e, 0), glm::dvec3(2, 3, 4) * (8 * face_area), sum_tolerance);
    // Samples are dealt out in face order, each on its face's plane with the face normal (outward here).
    const std::uint32_t per_face = m / 8;
    for (std::size_t i = 0; i < m; ++i) {
      const LightSample& s = e.samples[i];
      const glm::dvec3 local = (s.position - glm::dvec3(0.4, 1.3, 1.4)) / 0.12;
      // On the octahedron |x| + |y| + |z| = 1 (1e-12: rounding of the transform and its inverse).
      EXPECT_NEAR(std::abs(local.x) + std::abs(local.y) + std::abs(local.z), 1.0, 1e-12);
      EXPECT_NEAR(glm::dot(s.axis, local), 1.0 / std::sqrt(3.0), 1e-12);  // n . p = 1/sqrt(3) on the face plane
      if (i % per_face != 0) {
        EXPECT_EQ(s.axis, e.samples[i - 1].axis) << "face order broken at " << i;
      }
    }
  }
}

// ---- volumes -----------------------------------------------------------------------------------------------------

TEST(LightSamplesVolume, BoxAndSphereCountsInsideAndSums) {
  for (Sampling pattern : all_patterns) {
    Scene scene;
    Light box;
    box.type = LightType::volume;
    box.shape = LightShape::box;
    box.min = {-1.6, 0.3, 1.0};
    box.max = {-1.2, 0.6, 1.4};
    box.intensity = {0.6, 0.9, 0.6};
    box.samples = 27;
    box.sampling = pattern;
    box.seed = 3;
    Light sphere = box;
    sphere.shape = LightShape::sphere;
    sphere.center = {1.6, 0.8, -1.2};
    sphere.radius = 0.2;
    sphere.samples = 20;
    scene.lights = {box, sphere};
    const ExpandedLights e = expand_lights(scene);
    EXPECT_EQ(e.samples_used[0], 27u);
    if (pattern == Sampling::grid) {
      EXPECT_EQ(e.samples_used[1], 19u);  // the conformance scene's 20 -> 19
    } else if (pattern != Sampling::stratified) {
      EXPECT_EQ(e.samples_used[1], 20u);
    }
    for (std::uint32_t l = 0; l < 2; ++l)
      expect_near_rel(total_intensity(e, l), box.intensity, sum_tolerance);
    for (const LightSample& s : e.samples) {
      EXPECT_EQ(s.kind, SampleKind::point);
      EXPECT_TRUE(s.inverse_square);
      if (s.light == 0) {
        for (int c = 0; c < 3; ++c) {
          EXPECT_GE(s.position[c], box.min[c]);
          EXPECT_LE(s.position[c], box.max[c]);
        }
      } else {
        EXPECT_LE(glm::length(s.position - sphere.center), 0.2 * (1 + 1e-12));  // ulps of center + r p
      }
    }
  }
}

TEST(LightSamplesVolume, SphereGridIsScaledCentredLattice) {
  Scene scene;
  Light l;
  l.type = LightType::volume;
  l.shape = LightShape::sphere;
  l.center = {1, 2, 3};
  l.radius = 3;
  l.intensity = {1, 1, 1};
  l.samples = 20;
  l.sampling = Sampling::grid;
  scene.lights = {l};
  const ExpandedLights e = expand_lights(scene);
  ASSERT_EQ(e.samples.size(), 19u);
  // k = 3 cells of size 2 (radius 3, cube side 6): centres at centre + {-2, 0, 2}; the first kept is (0,-2,-2).
  // 1e-15: the centres are (2i + 1 - k)/k in doubles, times the radius: off by an ulp at most.
  EXPECT_NEAR(glm::length(e.samples[0].position - glm::dvec3(1, 0, 1)), 0.0, 1e-15);
  EXPECT_EQ(e.samples[9].position, glm::dvec3(1, 2, 3));  // the middle cell is the 10th kept (5 + 4 before it)
}

TEST(LightSamplesVolume, StratifiedSphereMayKeepNothingWithoutNaN) {
  // N = 1: k = 1, one draw in the bounding cube kept with probability pi/6. Some seed drops it: M = 0, no sample.
  bool saw_empty = false, saw_one = false;
  for (std::uint64_t seed = 0; seed < 40; ++seed) {
    Scene scene;
    Light l;
    l.type = LightType::volume;
    l.shape = LightShape::sphere;
    l.radius = 1;
    l.intensity = {1, 1, 1};
    l.samples = 1;
    l.sampling = Sampling::stratified;
    l.seed = seed;
    scene.lights = {l};
    const ExpandedLights e = expand_lights(scene);
    ASSERT_EQ(e.samples.size(), e.samples_used[0]);
    if (e.samples.empty()) saw_empty = true;
    for (const LightSample& s : e.samples) {
      saw_one = true;
      ASSERT_EQ(s.intensity, glm::dvec3(1.0));
    }
  }
  EXPECT_TRUE(saw_empty);
  EXPECT_TRUE(saw_one);
}

// ---- the conformance scene ---------------------------------------------------------------------------------------

TEST(LightSamplesConformance, SampleCountsPerLight) {
  const Scene scene = read_scene(PHONGCL_REFERENCE_DIR "/conformance.json");
  const ExpandedLights e = expand_lights(scene);
  // rect grid 64 -> 64; disk stratified 40 -> 36; triangle halton 30; octa sobol 48; box random 27;
  // sphere grid 20 -> 19; spot, directional, two points: 1 each.
  EXPECT_EQ(e.samples_used, (std::vector<std::uint32_t>{64, 36, 30, 48, 27, 19, 1, 1, 1, 1}));
  std::size_t total = 0;
  for (auto m : e.samples_used) total += m;
  EXPECT_EQ(e.samples.size(), total);
  for (std::size_t i = 1; i < e.samples.size(); ++i) EXPECT_LE(e.samples[i - 1].light, e.samples[i].light);
}

namespace {

// A brute-force ray caster over a SceneGeometry for the floor check below: objects and chunks of 32 consecutive
// triangles (meshes are spatially coherent in face order) are culled by their boxes; Moller-Trumbore hits in double.
class BruteCaster {
 public:
  BruteCaster(const SceneGeometry& g, std::size_t objects) : g_(g) {
    for (std::size_t o = 0; o < objects; ++o) {
      Node object = make_node(g.objects[o].first_triangle, g.objects[o].triangle_count);
      for (std::uint32_t c = 0; c < object.count; c += 32)
        object.chunks.push_back(make_node(object.first + c, std::min<std::uint32_t>(32, object.count - c)));
      nodes_.push_back(std::move(object));
    }
  }
  // Whether any triangle is hit at t in (0, t_max).
  bool occluded(const glm::dvec3& o, const glm::dvec3& d, double t_max) const {
    const glm::dvec3 inv = 1.0 / d;
    for (const Node& object : nodes_) {
      if (!crosses(object, o, inv, t_max)) continue;
      for (const Node& chunk : object.chunks) {
        if (!crosses(chunk, o, inv, t_max)) continue;
        for (std::uint32_t t = chunk.first; t < chunk.first + chunk.count; ++t)
          if (hit(t, o, d) < t_max) return true;
      }
    }
    return false;
  }

 private:
  struct Node {
    glm::dvec3 lo{std::numeric_limits<double>::infinity()}, hi{-std::numeric_limits<double>::infinity()};
    std::uint32_t first = 0, count = 0;
    std::vector<Node> chunks;
  };
  Node make_node(std::uint32_t first, std::uint32_t count) const {
    Node n;
    n.first = first;
    n.count = count;
    for (std::uint32_t t = first; t < first + count; ++t)
      for (std::uint32_t v : g_.triangles[t]) {
        n.lo = glm::min(n.lo, g_.positions[v]);
        n.hi = glm::max(n.hi, g_.positions[v]);
      }
    // Pad by 1e-9 relative so flat boxes and grazing rays are never culled by rounding.
    const glm::dvec3 pad = 1e-9 * (1.0 + glm::abs(n.lo) + glm::abs(n.hi));
    n.lo -= pad;
    n.hi += pad;
    return n;
  }
  static bool crosses(const Node& n, const glm::dvec3& o, const glm::dvec3& inv, double t_max) {
    double t0 = 0.0, t1 = t_max;
    for (int a = 0; a < 3; ++a) {
      double ta = (n.lo[a] - o[a]) * inv[a], tb = (n.hi[a] - o[a]) * inv[a];
      if (ta > tb) std::swap(ta, tb);
      t0 = std::max(t0, ta);
      t1 = std::min(t1, tb);
    }
    return t0 <= t1;
  }
  double hit(std::uint32_t t, const glm::dvec3& o, const glm::dvec3& d) const {
    const glm::dvec3 p0 = g_.positions[g_.triangles[t][0]];
    const glm::dvec3 e1 = g_.positions[g_.triangles[t][1]] - p0, e2 = g_.positions[g_.triangles[t][2]] - p0;
    const glm::dvec3 pv = glm::cross(d, e2);
    const double det = glm::dot(e1, pv);
    const double none = std::numeric_limits<double>::infinity();
    if (det == 0.0) return none;
    const glm::dvec3 tv = o - p0;
    const double u = glm::dot(tv, pv) / det;
    if (u < 0.0 || u > 1.0) return none;
    const glm::dvec3 qv = glm::cross(tv, e1);
    const double v = glm::dot(d, qv) / det;
    if (v < 0.0 || u + v > 1.0) return none;
    const double dist = glm::dot(e2, qv) / det;
    return dist > 0.0 ? dist : none;
  }
  const SceneGeometry& g_;
  std::vector<Node> nodes_;
};

}  // namespace

TEST(LightSamplesConformance, FloorPixelsMatchIndependentReference) {
  // The conformance references were rendered by an independent implementation of the contract. Floor pixels
  // (a flat, upward quad at y = -0.4935, the scene's last object) have a closed form given the light samples:
  // ambient plus, per sample, the Phong terms of docs/FORMAT.md "Shading", with the samples' shadows tested by
  // brute force. Every light kind and pattern reaches the floor (grid rect, stratified disk, two-sided halton
  // triangle, sobol mesh, random box, grid sphere), so a different reading of any pattern, generator or map moves
  // these pixels: changing one light's seed breaks from 5 (mesh) to 194 (box) of the 261 pixels, and the Sobol
  // points in Gray-code instead of natural order break 4. Tolerance: the reference README's 1e-4 + 1e-4 |ref|.
  // Only "conformance": its blinn twin has the same lights and would check the specular model, not the lights.
  for (const char* name : {"conformance"}) {
    const std::string base = std::string(PHONGCL_REFERENCE_DIR) + "/" + name;
    const Scene scene = read_scene(base + ".json");
    const ExpandedLights lights = expand_lights(scene);
    const SceneGeometry geometry = build_scene_geometry(scene);
    ASSERT_EQ(scene.objects.back().kind, ShapeKind::quad);
    const BruteCaster caster(geometry, scene.objects.size() - 1);  // the floor is a plane: it shadows nothing here
    const Object& floor = scene.objects.back();
    const Material& mat = scene.materials[floor.material];
    const Camera& cam = scene.camera;
    const glm::dvec3 f = glm::normalize(cam.target - cam.eye), r = glm::normalize(glm::cross(f, cam.up));
    const glm::dvec3 up = glm::cross(r, f);
    const double ty = std::tan(cam.fov_y * std::numbers::pi / 360.0), tx = ty * cam.width / cam.height;

    std::ifstream csv(base + ".pixels.csv");
    ASSERT_TRUE(csv) << base;
    std::string line;
    std::getline(csv, line);  // header
    int floor_pixels = 0;
    while (std::getline(csv, line)) {
      std::replace(line.begin(), line.end(), ',', ' ');
      std::istringstream row(line);
      int x = 0, y = 0;
      glm::dvec3 ref;
      row >> x >> y >> ref.r >> ref.g >> ref.b;
      const glm::dvec3 d = glm::normalize(f + (2.0 * (x + 0.5) / cam.width - 1.0) * tx * r +
                                          (1.0 - 2.0 * (y + 0.5) / cam.height) * ty * up);
      const double t = (floor.corner.y - cam.eye.y) / d.y;
      if (!(t > 0.0)) continue;
      const glm::dvec3 p = cam.eye + t * d;
      if (p.x < floor.corner.x || p.x > floor.corner.x + 6 || p.z < floor.corner.z || p.z > floor.corner.z + 6)
        continue;
      if (caster.occluded(cam.eye, d, t)) continue;  // another object in front of the floor
      ++floor_pixels;
      const glm::dvec3 n(0, 1, 0), v = glm::normalize(cam.eye - p);
      glm::dvec3 color = mat.ka * scene.render.ambient;
      for (const LightSample& s : lights.samples) {
        glm::dvec3 l;
        double r2 = 1.0, dist = std::numeric_limits<double>::infinity();
        if (s.kind == SampleKind::directional) {
          l = -s.axis;
        } else {
          const glm::dvec3 to = s.position - p;
          r2 = glm::dot(to, to);
          dist = std::sqrt(r2);
          l = to / dist;
        }
        if (!s.inverse_square) r2 = 1.0;
        const double k = glm::dot(n, l);
        if (k <= 0.0) continue;
        glm::dvec3 intensity = s.intensity;
        if (s.kind == SampleKind::spot) {
          const double c = glm::dot(s.axis, -l);
          double factor = c >= s.cos_cutoff ? 1.0 : 0.0;
          if (s.cos_inner != s.cos_cutoff) {
            const double u = std::clamp((c - s.cos_cutoff) / (s.cos_inner - s.cos_cutoff), 0.0, 1.0);
            factor = u * u * (3.0 - 2.0 * u);
          }
          intensity *= factor;
        } else if (s.kind == SampleKind::emitter) {
          intensity *= s.two_sided ? std::abs(glm::dot(s.axis, l)) : std::max(0.0, -glm::dot(s.axis, l));
        }
        if (intensity == glm::dvec3(0.0)) continue;
        // Shadow ray from just above the floor; hits closer to the light than 1e-4 r are ignored.
        const double t_max = std::isinf(dist) ? 1e30 : dist * (1.0 - 1e-4);
        if (caster.occluded(p + 1e-7 * n, l, t_max)) continue;
        const double spec = scene.render.specular_model == SpecularModel::phong
                                ? std::pow(std::max(0.0, glm::dot(v, 2.0 * k * n - l)), mat.shininess)
                                : std::pow(std::max(0.0, glm::dot(n, glm::normalize(l + v))), mat.shininess);
        color += (mat.kd * intensity * k + mat.ks * intensity * spec) / r2;
      }
      for (int c = 0; c < 3; ++c)
        EXPECT_NEAR(color[c], ref[c], 1e-4 + 1e-4 * std::abs(ref[c])) << name << " pixel " << x << "," << y;
    }
    EXPECT_GT(floor_pixels, 200) << name;  // 261 listed floor pixels are visible; guard against a vacuous pass
  }
}
