// Geometry shared by the differential traversal tests (test_geometry.h).
#include "test_geometry.h"

#include "device_support.h"
#include "mesh/shapes.h"

namespace phongcl::test {

Tris to_float(const TriMesh& m) {
  Tris t;
  for (const auto& f : m.triangles)
    t.push_back({glm::vec3(m.positions[f[0]]), glm::vec3(m.positions[f[1]]), glm::vec3(m.positions[f[2]])});
  return t;
}

TestMesh icosphere_mesh() {
  return {"icosphere s=4", to_float(make_icosphere({0.3, -0.2, 0.1}, 1.5, 4)), true};
}
TestMesh box_mesh() {
  return {"box", to_float(make_box({-1, -2, -0.5}, {1, 0.5, 3})), true};
}
TestMesh far_icosphere_mesh() {
  return {"icosphere at 1e4", to_float(make_icosphere({1e4, -2e4, 5e3}, 3.0, 3)), false};
}

std::vector<TestMesh> cgal_meshes() {
  // bunny00, fandisk and knot1 are closed (no boundary or non-manifold edge); degtri_sliding is an open strip.
  std::vector<TestMesh> out;
  for (const char* name : {"bunny00", "fandisk", "knot1", "degtri_sliding"})
    out.push_back({name, to_float(load_mesh(data_dir() / "cgal" / (std::string(name) + ".off"))),
                   std::string(name) != "degtri_sliding"});
  return out;
}

Tris jittered_grid(int n, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<float> u(-0.3f, 0.3f);
  std::vector<glm::vec3> p;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i) p.emplace_back(i + (i % n ? u(rng) : 0.0f), 0.0f, j + (j % n ? u(rng) : 0.0f));
  Tris tris;
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      if (rng() % 2) {
        tris.push_back({p[a], p[b], p[d]});
        tris.push_back({p[a], p[d], p[c]});
      } else {
        tris.push_back({p[a], p[b], p[c]});
        tris.push_back({p[b], p[d], p[c]});
      }
    }
  return tris;
}

std::array<glm::vec3, 2> bounds_of(const Tris& tris) {
  glm::vec3 lo(1e30f), hi(-1e30f);
  for (const auto& t : tris)
    for (const auto& p : t) {
      lo = glm::min(lo, p);
      hi = glm::max(hi, p);
    }
  return {lo, hi};
}

std::vector<std::uint32_t> aimable_triangles(const Tris& tris) {
  const auto b = bounds_of(tris);
  const float size = glm::length(b[1] - b[0]);
  std::vector<std::uint32_t> good;
  for (std::uint32_t i = 0; i < tris.size(); ++i)
    if (glm::length(glm::cross(tris[i][1] - tris[i][0], tris[i][2] - tris[i][0])) > 1e-12f * size * size)
      good.push_back(i);
  return good;
}

glm::vec3 surface_target(const std::array<glm::vec3, 3>& t, int kind, std::mt19937& rng) {
  std::uniform_real_distribution<float> u(0.0f, 1.0f);
  if (kind == 0) {
    float a = u(rng), b = u(rng);
    if (a + b > 1.0f) {
      a = 1.0f - a;
      b = 1.0f - b;
    }
    return t[0] + a * (t[1] - t[0]) + b * (t[2] - t[0]);
  }
  if (kind == 1) {
    const int e = static_cast<int>(rng() % 3);
    return glm::mix(t[e], t[(e + 1) % 3], u(rng));
  }
  return t[rng() % 3];
}

}  // namespace phongcl::test
