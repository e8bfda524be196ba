// Tests of the double-precision reference renderer (docs/FORMAT.md "Camera", "Shading", "Lights" shading and
// shadows) and of its own BVH and watertight ray/triangle test, on tiny scenes built in code whose pixels have
// closed forms. Nothing here uses the scene reader, the mesh loader or the light expansion.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <functional>
#include <map>
#include <random>

#include "reference/analytic_irradiance.h"
#include "reference/reference_accel.h"
#include "reference/reference_renderer.h"

namespace phongcl {
namespace {

using glm::dvec3;
constexpr double pi = 3.14159265358979323846;

const char* name(Shading s) { return s == Shading::flat ? "flat" : s == Shading::phong ? "phong" : "gouraud"; }
const char* name(SpecularModel m) { return m == SpecularModel::phong ? "phong" : "blinn"; }

// ---- scene building helpers ----------------------------------------------------------------------------------

struct TestScene {
  Scene scene;
  SceneGeometry geo;
  ExpandedLights lights;

  int add_material(const dvec3& ka, const dvec3& kd, const dvec3& ks = dvec3(0.0), double shininess = 1.0) {
    Material m;
    m.ka = ka;
    m.kd = kd;
    m.ks = ks;
    m.shininess = shininess;
    scene.materials.push_back(m);
    return static_cast<int>(scene.materials.size()) - 1;
  }

  // Adds one object: world-space vertices, unit (or zero) vertex normals, triangles; colours default to kd.
  int add_mesh(const std::vector<dvec3>& p, const std::vector<dvec3>& n,
               const std::vector<std::array<std::uint32_t, 3>>& tris, int material, Shading shading,
               const std::vector<dvec3>& colors = {}) {
    const auto base = static_cast<std::uint32_t>(geo.positions.size());
    ObjectInfo info;
    info.material = material;
    info.shading = shading;
    info.vertex_colors = !colors.empty();
    info.first_triangle = static_cast<std::uint32_t>(geo.triangles.size());
    info.triangle_count = static_cast<std::uint32_t>(tris.size());
    for (std::size_t i = 0; i < p.size(); ++i) {
      geo.positions.push_back(p[i]);
      geo.normals.push_back(n[i]);
      geo.colors.push_back(colors.empty() ? scene.materials[material].kd : colors[i]);
    }
    const auto object = static_cast<std::uint32_t>(geo.objects.size());
    for (const auto& t : tris) {
      geo.triangles.push_back({t[0] + base, t[1] + base, t[2] + base});
      geo.triangle_object.push_back(object);
    }
    geo.objects.push_back(info);
    Object o;
    o.material = material;
    o.shading = shading;
    scene.objects.push_back(o);
    return static_cast<int>(object);
  }

  // The contract's quad: vertices c, c+u, c+u+v, c+v; triangles (0,1,2), (0,2,3); normal u x v.
  int add_quad(const dvec3& c, const dvec3& u, const dvec3& v, int material, Shading shading = Shading::flat) {
    const dvec3 n = glm::normalize(glm::cross(u, v));
    return add_mesh({c, c + u, c + u + v, c + v}, {n, n, n, n}, {{0, 1, 2}, {0, 2, 3}}, material, shading);
  }

  void camera(const dvec3& eye, const dvec3& target, double fov, int w, int h, const dvec3& up = {0, 1, 0}) {
    scene.camera.eye = eye;
    scene.camera.target = target;
    scene.camera.up = up;
    scene.camera.fov_y = fov;
    scene.camera.width = w;
    scene.camera.height = h;
  }

  void point_light(const dvec3& p, const dvec3& intensity, bool inverse_square = true) {
    LightSample s;
    s.kind = SampleKind::point;
    s.position = p;
    s.intensity = intensity;
    s.inverse_square = inverse_square;
    lights.samples.push_back(s);
  }
  void spot_light(const dvec3& p, const dvec3& dir, const dvec3& intensity, double cutoff, double soft) {
    LightSample s;
    s.kind = SampleKind::spot;
    s.position = p;
    s.axis = glm::normalize(dir);
    s.intensity = intensity;
    s.cos_cutoff = std::cos(cutoff * pi / 180.0);
    s.cos_inner = std::cos((cutoff - soft) * pi / 180.0);
    lights.samples.push_back(s);
  }
  void directional_light(const dvec3& dir, const dvec3& intensity) {
    LightSample s;
    s.kind = SampleKind::directional;
    s.axis = glm::normalize(dir);
    s.intensity = intensity;
    s.inverse_square = false;
    lights.samples.push_back(s);
  }
  void emitter_sample(const dvec3& p, const dvec3& n, const dvec3& intensity, bool two_sided = false) {
    LightSample s;
    s.kind = SampleKind::emitter;
    s.position = p;
    s.axis = n;
    s.intensity = intensity;
    s.two_sided = two_sided;
    lights.samples.push_back(s);
  }

  Image render(int threads = 2) const { return render_reference(scene, geo, lights, threads); }
};

// The contract's camera ray, written out again here so the test does not trust the renderer's.
dvec3 camera_dir(const Camera& c, int x, int y) {
  const dvec3 f = glm::normalize(c.target - c.eye);
  const dvec3 r = glm::normalize(glm::cross(f, c.up));
  const dvec3 u = glm::cross(r, f);
  const double ty = std::tan(c.fov_y * pi / 360.0), tx = ty * c.width / c.height;
  return glm::normalize(f + (2.0 * (x + 0.5) / c.width - 1.0) * tx * r + (1.0 - 2.0 * (y + 0.5) / c.height) * ty * u);
}

// Where pixel (x, y)'s ray meets the plane y = height (false if it does not, going forwards).
bool hit_plane_y(const Camera& c, int x, int y, double height, dvec3& p) {
  const dvec3 d = camera_dir(c, x, y);
  if (d.y == 0.0) return false;
  const double t = (height - c.eye.y) / d.y;
  if (!(t > 0.0)) return false;
  p = c.eye + t * d;
  return true;
}

dvec3 pixel(const Image& img, int x, int y) {
  const float* p = img.pixel(x, y);
  return dvec3(p[0], p[1], p[2]);
}

// Pixel values are stored as float: 2^-24 relative rounding, plus ~1e-15 from computing P from barycentrics
// rather than the test's analytic plane intersection. 1e-6 relative leaves a wide margin yet catches any wrong
// term (a missing cosine, a wrong r, a wrong exponent all change values by far more).
void expect_near_rel(const dvec3& got, const dvec3& want, double rel = 1e-6, const char* what = "") {
  for (int k = 0; k < 3; ++k)
    EXPECT_NEAR(got[k], want[k], rel * std::max(std::abs(want[k]), 1e-3)) << what << " channel " << k;
}

// An icosphere (docs/FORMAT.md "Objects" construction) for the shadow and robustness tests.
void icosphere(const dvec3& center, double radius, int subdivisions, std::vector<dvec3>& p,
               std::vector<std::array<std::uint32_t, 3>>& tris) {
  const double t = (1.0 + std::sqrt(5.0)) / 2.0;
  std::vector<dvec3> v = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                          {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  for (auto& q : v) q = glm::normalize(q);
  std::vector<std::array<std::uint32_t, 3>> f = {
      {0, 11, 5}, {0, 5, 1}, {0, 1, 7},   {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4},  {3, 4, 2},   {3, 2, 6}, {3, 6, 8},
      {3, 8, 9},  {4, 9, 5},  {2, 4, 11}, {6, 2, 10}, {8, 6, 7},   {9, 8, 1}};
  for (int s = 0; s < subdivisions; ++s) {
    std::map<std::pair<std::uint32_t, std::uint32_t>, std::uint32_t> mid;
    auto midpoint = [&](std::uint32_t a, std::uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = mid.find(key);
      if (it != mid.end()) return it->second;
      v.push_back(glm::normalize(v[a] + v[b]));
      return mid[key] = static_cast<std::uint32_t>(v.size() - 1);
    };
    std::vector<std::array<std::uint32_t, 3>> g;
    for (const auto& tr : f) {
      const std::uint32_t a = midpoint(tr[0], tr[1]), b = midpoint(tr[1], tr[2]), c = midpoint(tr[2], tr[0]);
      g.push_back({tr[0], a, c});
      g.push_back({tr[1], b, a});
      g.push_back({tr[2], c, b});
      g.push_back({a, b, c});
    }
    f = g;
  }
  p.clear();
  for (const auto& q : v) p.push_back(center + radius * q);
  tris = f;
}

// ---- camera, point lights, falloff ----------------------------------------------------------------------------

TEST(ReferenceRenderer, QuadUnderPointLightMatchesClosedForm) {
  for (bool inverse_square : {true, false}) {
    TestScene t;
    const dvec3 kd(0.8, 0.6, 0.4), light(0.3, 1.5, -0.2), intensity(2.0, 1.0, 0.5);
    t.scene.render.background = dvec3(0.1, 0.2, 0.3);
    t.add_quad({-1, 0, -1}, {0, 0, 2}, {2, 0, 0}, t.add_material(dvec3(0.0), kd));
    t.camera({0, 2.5, 2}, {0, 0, 0}, 60, 40, 32);  // not square: exercises t_x = t_y w / h
    t.point_light(light, intensity, inverse_square);
    const Image img = t.render();
    int inside = 0, outside = 0;
    for (int y = 0; y < 32; ++y)
      for (int x = 0; x < 40; ++x) {
        dvec3 p;
        const bool on_plane = hit_plane_y(t.scene.camera, x, y, 0.0, p);
        const double m = std::max(std::abs(p.x), std::abs(p.z));
        if (on_plane && m < 1.0 - 1e-9) {
          const dvec3 d = light - p;
          const double r2 = glm::dot(d, d), cos_theta = d.y / std::sqrt(r2);
          expect_near_rel(pixel(img, x, y), kd * intensity * cos_theta / (inverse_square ? r2 : 1.0));
          ++inside;
        } else if (!on_plane || m > 1.0 + 1e-9) {
          EXPECT_EQ(pixel(img, x, y), dvec3(glm::vec3(0.1f, 0.2f, 0.3f))) << x << "," << y;  // background
          ++outside;
        }
      }
    EXPECT_GT(inside, 200);
    EXPECT_GT(outside, 50);
  }
}

// render.supersampling k (docs/FORMAT.md "Camera"): each pixel is the mean of the closed-form values at the k^2
// points (x + (i + 0.5)/k, y + (j + 0.5)/k); k = 1 keeps the pixel centre.
TEST(ReferenceRenderer, SupersamplingIsTheBoxFilteredMeanOfSubSampleRays) {
  const dvec3 kd(0.8, 0.6, 0.4), light(0.3, 1.5, -0.2), intensity(2.0, 1.0, 0.5), background(0.1, 0.2, 0.3);
  for (int k : {1, 2, 3}) {
    TestScene t;
    t.scene.render.background = background;
    t.scene.render.supersampling = k;
    t.add_quad({-1, 0, -1}, {0, 0, 2}, {2, 0, 0}, t.add_material(dvec3(0.0), kd));
    t.camera({0, 2.5, 2}, {0, 0, 0}, 60, 20, 16);
    t.point_light(light, intensity);
    const Image img = t.render();
    const Camera& c = t.scene.camera;
    const dvec3 f = glm::normalize(c.target - c.eye), r = glm::normalize(glm::cross(f, c.up)), u = glm::cross(r, f);
    const double ty = std::tan(c.fov_y * pi / 360.0), tx = ty * c.width / c.height;
    int checked = 0, mixed = 0;
    for (int y = 0; y < c.height; ++y)
      for (int x = 0; x < c.width; ++x) {
        dvec3 want(0.0);
        int on_quad = 0;
        bool edge = false;
        for (int j = 0; j < k; ++j)
          for (int i = 0; i < k; ++i) {
            const double px = x + (i + 0.5) / k, py = y + (j + 0.5) / k;
            const dvec3 d = glm::normalize(f + (2.0 * px / c.width - 1.0) * tx * r + (1.0 - 2.0 * py / c.height) * ty * u);
            const double s = -c.eye.y / d.y;
            const dvec3 p = c.eye + s * d;
            const double m = std::max(std::abs(p.x), std::abs(p.z));
            if (d.y < 0.0 && m < 1.0 - 1e-9) {
              const dvec3 to = light - p;
              const double r2 = glm::dot(to, to);
              want += kd * intensity * (to.y / std::sqrt(r2)) / r2;
              ++on_quad;
            } else if (d.y < 0.0 && m <= 1.0 + 1e-9) {
              edge = true;  // a sub-sample on the quad's border: either side is right
            } else {
              want += background;
            }
          }
        if (edge) continue;
        want /= double(k * k);
        expect_near_rel(pixel(img, x, y), want, 1e-6, "supersampled");
        ++checked;
        mixed += on_quad > 0 && on_quad < k * k;
      }
    EXPECT_GT(checked, 250) << k;
    if (k > 1) {
      EXPECT_GE(mixed, 8) << "some pixels must straddle the quad's border at k = " << k;
    }
  }
}

TEST(ReferenceRenderer, SpotLightConeAndSoftEdge) {
  for (double soft : {0.0, 10.0}) {
    TestScene t;
    const dvec3 kd(0.5, 0.7, 0.9), light(0.1, 2.0, 0.05), intensity(3.0, 3.0, 3.0), axis(0, -1, 0);
    const double cutoff = 30.0;
    t.add_quad({-5, 0, -5}, {0, 0, 10}, {10, 0, 0}, t.add_material(dvec3(0.0), kd));
    t.camera({0, 5, 0.001}, {0, 0, 0}, 70, 48, 48, {0, 0, -1});
    t.spot_light(light, axis, intensity, cutoff, soft);
    const Image img = t.render();
    const double ca = std::cos(cutoff * pi / 180.0), cb = std::cos((cutoff - soft) * pi / 180.0);
    int dark = 0, full = 0, edge = 0;
    for (int y = 0; y < 48; ++y)
      for (int x = 0; x < 48; ++x) {
        dvec3 p;
        ASSERT_TRUE(hit_plane_y(t.scene.camera, x, y, 0.0, p));
        const dvec3 d = light - p;
        const double r2 = glm::dot(d, d), r = std::sqrt(r2);
        const double c = glm::dot(axis, -d / r);  // cosine of the angle off the spot axis
        const dvec3 unlit = kd * intensity * (d.y / r) / r2;
        if (c < ca - 1e-9) {
          EXPECT_EQ(pixel(img, x, y), dvec3(0.0)) << "outside the cone " << x << "," << y;
          ++dark;
        } else if (c > cb + 1e-9) {
          expect_near_rel(pixel(img, x, y), unlit, 1e-6, "inside the cone");
          ++full;
        } else if (soft > 0.0 && c > ca + 1e-9) {
          const double s = (c - ca) / (cb - ca), f = s * s * (3.0 - 2.0 * s);
          expect_near_rel(pixel(img, x, y), unlit * f, 1e-6, "soft edge");
          ++edge;
        }
      }
    EXPECT_GT(dark, 100);
    EXPECT_GT(full, 50);
    if (soft > 0.0) {
      EXPECT_GT(edge, 50);
    }
  }
}

// ---- specular: values worked out by hand ----------------------------------------------------------------------

// Eye (0,1,1), the 1x1 image's ray hits the origin of the plane y = 0 (N = +y), light at (1,1,0):
// v = (0,1,1)/sqrt2, l = (1,1,0)/sqrt2, r^2 = 2, N.l = 1/sqrt2.
// phong: R = 2(N.l)N - l = (-1,1,0)/sqrt2, v.R = 1/2, spec = (1/2)^4 = 1/16.
// blinn: H = normalize(l + v) = (1,2,1)/sqrt6, N.H = 2/sqrt6, spec = (4/6)^2 = 4/9.
// With I = 2 (I/r^2 = 1), kd = 0.5, ks = 0.25, ka = 1, ambient 0.02: pixel = 0.5/sqrt2 + 0.25 spec + 0.02.
TEST(ReferenceRenderer, SpecularHighlightByHand) {
  for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn}) {
    for (Shading shading : {Shading::flat, Shading::phong}) {
      TestScene t;
      t.scene.render.specular_model = model;
      t.scene.render.ambient = dvec3(0.02);
      t.add_quad({-1, 0, -1}, {0, 0, 2}, {2, 0, 0}, t.add_material(dvec3(1.0), dvec3(0.5), dvec3(0.25), 4.0),
                 shading);
      t.camera({0, 1, 1}, {0, 0, 0}, 10, 1, 1);
      t.point_light({1, 1, 0}, dvec3(2.0));
      const double spec = model == SpecularModel::phong ? 1.0 / 16.0 : 4.0 / 9.0;
      const double want = 0.5 / std::sqrt(2.0) + 0.25 * spec + 0.02;
      const dvec3 got = pixel(t.render(1), 0, 0);
      EXPECT_NEAR(got.x, want, 1e-7) << name(model);  // float storage: ulp(0.5) = 6e-8
      EXPECT_EQ(got.x, got.y);
      EXPECT_EQ(got.x, got.z);
    }
  }
}

// The light on the viewer's side with v.R < 0: phong's specular is exactly 0 (max(0, .)^s), only diffuse remains.
TEST(ReferenceRenderer, SpecularClampsNegativeCosine) {
  TestScene t;
  t.add_quad({-1, 0, -1}, {0, 0, 2}, {2, 0, 0}, t.add_material(dvec3(0.0), dvec3(0.5), dvec3(1.0), 3.0));
  t.camera({0, 1, 1}, {0, 0, 0}, 10, 1, 1);
  // l = (0,1,2)/sqrt5: R = 2(N.l)N - l = (0,1,-2)/sqrt5, v.R = (1 - 2)/sqrt10 < 0.
  t.point_light({0, 1, 2}, dvec3(5.0));
  const double want = 0.5 * 5.0 * (1.0 / std::sqrt(5.0)) / 5.0;
  EXPECT_NEAR(pixel(t.render(1), 0, 0).x, want, 1e-7);
}

// ---- anisotropic highlights: values worked out by hand ----------------------------------------------------------

// docs/FORMAT.md "Anisotropic highlights" on the one-pixel scene of SpecularHighlightByHand (N = +y,
// H = (1,2,1)/sqrt6, c = N.H = 2/sqrt6, I/r^2 = 1, kd 0.5, ks 0.25, ambient 0.02). The axis (2, 5, 1) projects onto
// the plane as T = (2,0,1)/sqrt5, B = N x T = (1,0,-2)/sqrt5: t = H.T = 3/sqrt30, b = H.B = -1/sqrt30,
// b^2 / (t^2 + b^2) = 1/10. With shininess_u 10, shininess_v 50: e = 10 + 40/10 = 14, spec = (4/6)^7 = (2/3)^7;
// swapped (50, 10): e = 50 - 40/10 = 46, spec = (2/3)^23. The same for both specular models (it replaces both).
TEST(ReferenceRenderer, AnisotropicHighlightByHand) {
  struct Case {
    dvec3 axis;
    dvec3 rotate;  // the object's transform rotation: the axis goes through M3
    double su, sv, spec;
    const char* what;
  };
  const Case cases[] = {
      {{2, 5, 1}, {0, 0, 0}, 10, 50, std::pow(2.0 / 3.0, 7), "u 10, v 50"},
      {{2, 5, 1}, {0, 0, 0}, 50, 10, std::pow(2.0 / 3.0, 23), "u 50, v 10"},
      // Ry(90) takes (x, y, z) to (z, y, -x): (1, 5, -2) -> (-2, 5, -1) = -(2, -5, 1), the same T up to its sign.
      {{1, 5, -2}, {0, 90, 0}, 10, 50, std::pow(2.0 / 3.0, 7), "axis through M3"},
      {{-4, -10, -2}, {0, 0, 0}, 10, 50, std::pow(2.0 / 3.0, 7), "axis scaled and negated"},
      // The axis along N: no tangent, e = (10 + 50) / 2 = 30, spec = (2/3)^15.
      {{0, 3, 0}, {0, 0, 0}, 10, 50, std::pow(2.0 / 3.0, 15), "axis along the normal"},
      // Equal exponents: exactly Blinn's (4/6)^2 = 4/9 with shininess 4.
      {{2, 5, 1}, {0, 0, 0}, 4, 4, 4.0 / 9.0, "isotropic limit"},
  };
  for (const Case& c : cases)
    for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn})
      for (Shading shading : {Shading::flat, Shading::phong}) {
        TestScene t;
        t.scene.render.specular_model = model;
        t.scene.render.ambient = dvec3(0.02);
        const int m = t.add_material(dvec3(1.0), dvec3(0.5), dvec3(0.25));
        t.scene.materials[m].anisotropic = true;
        t.scene.materials[m].anisotropy = Anisotropy{c.axis, c.su, c.sv};
        const int o = t.add_quad({-1, 0, -1}, {0, 0, 2}, {2, 0, 0}, m, shading);
        t.scene.objects[o].transform.rotate = c.rotate;  // the geometry is given in world space already
        t.camera({0, 1, 1}, {0, 0, 0}, 10, 1, 1);
        t.point_light({1, 1, 0}, dvec3(2.0));
        const double want = 0.5 / std::sqrt(2.0) + 0.25 * c.spec + 0.02;
        const dvec3 got = pixel(t.render(1), 0, 0);
        EXPECT_NEAR(got.x, want, 1e-7) << c.what << ", " << name(model) << ", " << name(shading);
        EXPECT_EQ(got.x, got.y);
        EXPECT_EQ(got.x, got.z);
      }
}

// ---- back faces ------------------------------------------------------------------------------------------------

TEST(ReferenceRenderer, BackFaceFlipsBothNormals) {
  const dvec3 kd(0.6, 0.5, 0.4), light(0.2, 1.2, 0.3);
  for (Shading shading : {Shading::flat, Shading::phong, Shading::gouraud}) {
    // The same quad twice: once facing the camera (+y), once facing away (u and v swapped: -y, with -y vertex
    // normals). Seen from above, the back face flips Ng and N, so both images agree.
    TestScene front, back;
    for (TestScene* t : {&front, &back}) {
      t->scene.render.ambient = dvec3(0.1);
      t->camera({0, 3, 1}, {0, 0, 0}, 50, 16, 16);
      t->point_light(light, dvec3(1.5));
    }
    front.add_quad({-2, 0, -2}, {0, 0, 4}, {4, 0, 0}, front.add_material(dvec3(0.5), kd), shading);
    back.add_quad({-2, 0, -2}, {4, 0, 0}, {0, 0, 4}, back.add_material(dvec3(0.5), kd), shading);
    ASSERT_EQ(back.geo.normals[0], dvec3(0, -1, 0));
    const Image a = front.render(), b = back.render();
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) {
        expect_near_rel(pixel(b, x, y), pixel(a, x, y), 1e-6, name(shading));
        EXPECT_GT(pixel(a, x, y).x, 0.05 + 0.01);  // lit, not just ambient
      }
    // A light below the plane: the seen side faces away from it, only ambient 0.5 * 0.1 remains.
    back.lights.samples.clear();
    back.point_light({0.2, -1.0, 0.3}, dvec3(1.5));
    const Image c = back.render();
    for (int y = 0; y < 16; ++y)
      for (int x = 0; x < 16; ++x) EXPECT_NEAR(pixel(c, x, y).x, 0.05, 1e-8) << name(shading);
  }
}

// ---- normals: phong interpolation and gouraud ------------------------------------------------------------------

struct Tri1 {
  dvec3 p[3] = {{-1, 0, 1}, {1, 0, 1}, {0, 0, -1}};  // (p1-p0) x (p2-p0) = (0, 4, 0): faces +y
};

// Barycentric weights of a point in the triangle (areas projected onto y = 0).
std::array<double, 3> barycentric(const Tri1& t, const dvec3& q) {
  auto area = [](const dvec3& a, const dvec3& b, const dvec3& c) { return glm::cross(b - a, c - a).y; };
  const double total = area(t.p[0], t.p[1], t.p[2]);
  return {area(q, t.p[1], t.p[2]) / total, area(t.p[0], q, t.p[2]) / total, area(t.p[0], t.p[1], q) / total};
}

// Blinn-free phong lighting of one point from a list of point lights (the contract's formula, written out again).
dvec3 lighting(const dvec3& p, const dvec3& n, const dvec3& eye, const dvec3& kd, const dvec3& ks, double s,
               const std::vector<std::pair<dvec3, dvec3>>& lights) {
  dvec3 sum(0.0);
  const dvec3 v = glm::normalize(eye - p);
  for (const auto& [pos, intensity] : lights) {
    const dvec3 d = pos - p;
    const double r2 = glm::dot(d, d);
    const dvec3 l = d / std::sqrt(r2);
    const double k = glm::dot(n, l);
    if (k <= 0.0) continue;
    const double spec = std::pow(std::max(0.0, glm::dot(v, 2.0 * k * n - l)), s);
    sum += intensity * (kd * k + ks * spec) / r2;
  }
  return sum;
}

TEST(ReferenceRenderer, GouraudInterpolatesVertexLighting) {
  const Tri1 tri;
  const dvec3 n[3] = {glm::normalize(dvec3(0.6, 1, 0)), glm::normalize(dvec3(-0.3, 1, 0.2)),
                      glm::normalize(dvec3(0.1, 1, -0.9))};
  const dvec3 colors[3] = {{1, 0.2, 0.1}, {0.1, 0.9, 0.3}, {0.2, 0.3, 1}};
  const dvec3 kd(0.7, 0.5, 0.3), ka(0.4, 0.4, 0.4), ks(0.3, 0.2, 0.1), ambient(0.05, 0.1, 0.15);
  const double s = 8.0;
  // The second light sits low at -x: vertex 0's normal leans to +x and gets N.l <= 0 from it ("nothing at all").
  const std::vector<std::pair<dvec3, dvec3>> lights = {{{0.4, 1.0, 0.3}, {1.0, 0.9, 0.8}},
                                                       {{-3.0, 0.6, 0.0}, {2.0, 2.0, 2.0}}};
  ASSERT_LE(glm::dot(n[0], glm::normalize(lights[1].first - tri.p[0])), 0.0);
  const dvec3 eye(0.2, 2.0, 1.5);
  for (bool vertex_colors : {false, true}) {
    for (Shading shading : {Shading::gouraud, Shading::phong}) {
      TestScene t;
      t.scene.render.ambient = ambient;
      const int mat = t.add_material(ka, kd, ks, s);
      t.add_mesh({tri.p[0], tri.p[1], tri.p[2]}, {n[0], n[1], n[2]}, {{0, 1, 2}}, mat, shading,
                 vertex_colors ? std::vector<dvec3>{colors[0], colors[1], colors[2]} : std::vector<dvec3>{});
      t.camera(eye, {0, 0, 0.2}, 60, 24, 24);
      for (const auto& [p, i] : lights) t.point_light(p, i);
      const Image img = t.render();
      int count = 0;
      for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
          dvec3 q;
          if (!hit_plane_y(t.scene.camera, x, y, 0.0, q)) continue;
          const auto b = barycentric(tri, q);
          if (std::min({b[0], b[1], b[2]}) < 1e-6) continue;  // outside or on the border
          dvec3 want(0.0), kd_p(0.0), n_p(0.0);
          for (int i = 0; i < 3; ++i) {
            const dvec3 kd_i = vertex_colors ? colors[i] : kd;
            if (shading == Shading::gouraud) want += b[i] * lighting(tri.p[i], n[i], eye, kd_i, ks, s, lights);
            kd_p += b[i] * kd_i;
            n_p += b[i] * n[i];
          }
          if (shading == Shading::phong) want = lighting(q, glm::normalize(n_p), eye, kd_p, ks, s, lights);
          want += (vertex_colors ? kd_p : ka) * ambient;  // vertex colours replace ka too
          expect_near_rel(pixel(img, x, y), want, 1e-6, shading == Shading::gouraud ? "gouraud" : "phong");
          ++count;
        }
      EXPECT_GT(count, 100);
    }
  }
}

// The anisotropic exponent of docs/FORMAT.md "Anisotropic highlights" at one point, from point lights (written
// out again from the format: the reference's own code is not trusted here).
dvec3 anisotropic_lighting(const dvec3& p, const dvec3& n, const dvec3& eye, const dvec3& kd, const dvec3& ks,
                           const dvec3& axis, double su, double sv,
                           const std::vector<std::pair<dvec3, dvec3>>& lights) {
  dvec3 sum(0.0);
  const dvec3 v = glm::normalize(eye - p);
  const dvec3 a = glm::normalize(axis);
  const dvec3 T = glm::normalize(a - glm::dot(a, n) * n), B = glm::cross(n, T);
  for (const auto& [pos, intensity] : lights) {
    const dvec3 d = pos - p;
    const double r2 = glm::dot(d, d);
    const dvec3 l = d / std::sqrt(r2);
    const double k = glm::dot(n, l);
    if (k <= 0.0) continue;
    const dvec3 H = glm::normalize(l + v);
    const double t = glm::dot(H, T), b = glm::dot(H, B);
    const double e = (su * t * t + sv * b * b) / (t * t + b * b);  // the format's other spelling of e
    sum += intensity * (kd * k + ks * std::pow(std::max(0.0, glm::dot(n, H)), e)) / r2;
  }
  return sum;
}

// Gouraud evaluates the anisotropic highlight at each vertex with that vertex's normal (T follows it, docs/FORMAT.md
// "Anisotropic highlights"), then interpolates; phong with the interpolated normal, for both specular models.
TEST(ReferenceRenderer, AnisotropicGouraudAndPhongFollowTheNormal) {
  const Tri1 tri;
  const dvec3 n[3] = {glm::normalize(dvec3(0.6, 1, 0)), glm::normalize(dvec3(-0.3, 1, 0.2)),
                      glm::normalize(dvec3(0.1, 1, -0.9))};
  const dvec3 kd(0.7, 0.5, 0.3), ks(0.6, 0.5, 0.4), axis(1, 0.3, 0.4);
  const double su = 6, sv = 90;
  const std::vector<std::pair<dvec3, dvec3>> lights = {{{0.4, 1.0, 0.3}, {1.0, 0.9, 0.8}},
                                                       {{-1.5, 0.8, 1.0}, {2.0, 2.0, 2.0}}};
  const dvec3 eye(0.2, 2.0, 1.5);
  for (SpecularModel model : {SpecularModel::phong, SpecularModel::blinn})
    for (Shading shading : {Shading::gouraud, Shading::phong}) {
      TestScene t;
      t.scene.render.specular_model = model;
      const int mat = t.add_material(dvec3(0.0), kd, ks);
      t.scene.materials[mat].anisotropic = true;
      t.scene.materials[mat].anisotropy = Anisotropy{axis, su, sv};
      t.add_mesh({tri.p[0], tri.p[1], tri.p[2]}, {n[0], n[1], n[2]}, {{0, 1, 2}}, mat, shading);
      t.camera(eye, {0, 0, 0.2}, 60, 24, 24);
      for (const auto& [p, i] : lights) t.point_light(p, i);
      const Image img = t.render();
      int count = 0;
      for (int y = 0; y < 24; ++y)
        for (int x = 0; x < 24; ++x) {
          dvec3 q;
          if (!hit_plane_y(t.scene.camera, x, y, 0.0, q)) continue;
          const auto b = barycentric(tri, q);
          if (std::min({b[0], b[1], b[2]}) < 1e-6) continue;
          dvec3 want(0.0), n_p(0.0);
          for (int i = 0; i < 3; ++i) {
            if (shading == Shading::gouraud)
              want += b[i] * anisotropic_lighting(tri.p[i], n[i], eye, kd, ks, axis, su, sv, lights);
            n_p += b[i] * n[i];
          }
          if (shading == Shading::phong)
            want = anisotropic_lighting(q, glm::normalize(n_p), eye, kd, ks, axis, su, sv, lights);
          expect_near_rel(pixel(img, x, y), want, 1e-6, name(shading));
          ++count;
        }
      EXPECT_GT(count, 100);
    }
}

// Zero vertex normals (a degenerate fan): phong interpolates them as zero, and a zero sum falls back to Ng;
// gouraud uses Ng at a zero-normal vertex.
TEST(ReferenceRenderer, ZeroVertexNormals) {
  const Tri1 tri;
  const dvec3 n0 = glm::normalize(dvec3(0.5, 1, 0)), ng(0, 1, 0), zero(0.0), kd(0.8), eye(0, 2, 1);
  const std::vector<std::pair<dvec3, dvec3>> lights = {{{0.7, 1.2, 0.1}, {1.0, 1.0, 1.0}}};
  struct Case {
    Shading shading;
    dvec3 n1, n2;
  };
  for (const Case& c : {Case{Shading::phong, zero, zero}, Case{Shading::phong, zero, n0},
                        Case{Shading::gouraud, zero, n0}}) {
    for (bool all_zero : {false, true}) {
      const dvec3 nv0 = all_zero ? zero : n0;
      TestScene t;
      t.add_mesh({tri.p[0], tri.p[1], tri.p[2]}, {nv0, c.n1, c.n2}, {{0, 1, 2}}, t.add_material(dvec3(0), kd),
                 c.shading);
      t.camera(eye, {0, 0, 0.2}, 60, 16, 16);
      t.point_light(lights[0].first, lights[0].second);
      const Image img = t.render();
      for (int y = 0; y < 16; ++y)
        for (int x = 0; x < 16; ++x) {
          dvec3 q;
          if (!hit_plane_y(t.scene.camera, x, y, 0.0, q)) continue;
          const auto b = barycentric(tri, q);
          if (std::min({b[0], b[1], b[2]}) < 1e-6) continue;
          const dvec3 nv[3] = {nv0, c.n1, c.n2};
          dvec3 want(0.0);
          if (c.shading == Shading::gouraud) {
            for (int i = 0; i < 3; ++i)
              want += b[i] * lighting(tri.p[i], nv[i] == zero ? ng : nv[i], eye, kd, dvec3(0), 1, lights);
          } else {
            const dvec3 sum = b[0] * nv[0] + b[1] * nv[1] + b[2] * nv[2];
            want = lighting(q, sum == zero ? ng : glm::normalize(sum), eye, kd, dvec3(0), 1, lights);
          }
          expect_near_rel(pixel(img, x, y), want);
        }
    }
  }
}

// ---- shadows ----------------------------------------------------------------------------------------------------

// A square occluder (|x|, |z| < 0.3 at y = 1) between a point light and the floor: floor pixels whose segment to
// the light crosses the square are exactly ambient, all others equal the render without shadows bit for bit.
TEST(ReferenceRenderer, OccluderCastsExactGeometricShadow) {
  const dvec3 light(0.2, 3.0, 0.1);
  auto make = [&](bool shadows) {
    TestScene t;
    t.scene.render.shadows = shadows;
    t.scene.render.ambient = dvec3(0.05);
    t.add_quad({-2, 0, -2}, {0, 0, 4}, {4, 0, 0}, t.add_material(dvec3(1, 0, 0), dvec3(0.7, 0, 0)));
    t.add_quad({-0.3, 1, -0.3}, {0, 0, 0.6}, {0.6, 0, 0}, t.add_material(dvec3(0, 1, 0), dvec3(0, 0.7, 0)));
    t.camera({0.5, 6, 3}, {0, 0, 0}, 45, 64, 64);
    t.point_light(light, dvec3(9.0));
    return t;
  };
  const TestScene on = make(true), off = make(false);
  const Image a = on.render(), b = off.render();
  int shadowed = 0, lit = 0;
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) {
      if (pixel(b, x, y).y > 0.0) continue;  // the occluder itself (green)
      dvec3 p;
      if (!hit_plane_y(on.scene.camera, x, y, 0.0, p) || std::max(std::abs(p.x), std::abs(p.z)) > 2.0 - 1e-9)
        continue;
      const dvec3 q = p + (light - p) * ((1.0 - p.y) / (light.y - p.y));  // crossing of the plane y = 1
      const double m = std::max(std::abs(q.x), std::abs(q.z));
      // The margin only has to exceed rounding (~1e-15): the shadow boundary is exact.
      if (m < 0.3 - 1e-9) {
        EXPECT_EQ(pixel(a, x, y), dvec3(glm::vec3(0.05f, 0, 0))) << "should be in shadow " << x << "," << y;
        ++shadowed;
      } else if (m > 0.3 + 1e-9) {
        EXPECT_EQ(pixel(a, x, y), pixel(b, x, y)) << "should be lit " << x << "," << y;
        ++lit;
      }
    }
  EXPECT_GT(shadowed, 40);
  EXPECT_GT(lit, 1000);
}

// No speckles: a plane and a flat-shaded icosphere under grazing light 2 degrees above the plane's horizon
// (directional, and a far point light), also far from the origin. Every sphere pixel and every plane pixel
// outside the sphere's shadow equals the unshadowed render exactly; the plane inside the shadow is ambient only.
TEST(ReferenceRenderer, NoSelfShadowingUnderGrazingLight) {
  const double elev = 2.0 * pi / 180.0, azimuth = 0.3;
  const dvec3 lu(std::cos(elev) * std::cos(azimuth), std::sin(elev), std::cos(elev) * std::sin(azimuth));
  for (const dvec3& shift : {dvec3(0.0), dvec3(300, -100, 200)}) {
    // The shadow ray leaves the plane 256 float ulps of its y above it (the kernels' offset rule, which the
    // reference follows); the lit/shadow classification below keeps that much margin.
    const double plane_offset =
        std::abs(shift.y) < 1.0 / 32.0 ? 1.0 / 65536.0 : 256.0 * std::ldexp(1.0, std::ilogb(shift.y) - 23);
    for (bool directional : {true, false}) {
      const double radius = 1.0;
      const dvec3 center = shift + dvec3(0, 1.05, 0);
      const dvec3 far_light = shift + dvec3(0, 0, 0) + 60.0 * lu;
      auto make = [&](bool shadows) {
        TestScene t;
        t.scene.render.shadows = shadows;
        t.scene.render.ambient = dvec3(0.01);
        t.add_quad(shift + dvec3(-8, 0, -8), {0, 0, 16}, {16, 0, 0}, t.add_material(dvec3(1, 0, 0), dvec3(1, 0, 0)),
                   Shading::phong);
        std::vector<dvec3> p;
        std::vector<std::array<std::uint32_t, 3>> tris;
        icosphere(center, radius, 3, p, tris);
        const std::vector<dvec3> n(p.size(), dvec3(0.0));
        t.add_mesh(p, n, tris, t.add_material(dvec3(0, 1, 0), dvec3(0, 1, 0)), Shading::flat);
        t.camera(shift + dvec3(2.5, 3.5, 6), shift + dvec3(-1, 0.3, 0), 60, 80, 80);
        if (directional) {
          t.directional_light(-lu, dvec3(1.0));
        } else {
          t.point_light(far_light, dvec3(3600.0));
        }
        return t;
      };
      const TestScene on = make(true), off = make(false);
      const Image a = on.render(), b = off.render();
      int sphere = 0, lit_plane = 0, shadow_plane = 0, speckles = 0;
      for (int y = 0; y < 80; ++y)
        for (int x = 0; x < 80; ++x) {
          const dvec3 pb = pixel(b, x, y), pa = pixel(a, x, y);
          if (pb.y > 0.0) {  // sphere (green): convex and above the plane's reach, never shadowed
            ++sphere;
            speckles += pa != pb;
            continue;
          }
          dvec3 p;
          if (pb.x <= 0.0 || !hit_plane_y(on.scene.camera, x, y, shift.y, p)) continue;  // background
          const dvec3 dir = directional ? lu : glm::normalize(far_light - p);
          // Distance from the sphere's centre to the shadow ray's line (the ray runs forwards past the sphere).
          const dvec3 c = center - p;
          const double along = glm::dot(c, dir), dist = glm::length(c - along * dir);
          if (along > 0.0 && dist < 0.95 * radius) {  // inside the polyhedron's inscribed sphere (> 0.99 R)
            EXPECT_EQ(pa, dvec3(glm::vec3(0.01f, 0, 0)));
            ++shadow_plane;
          } else if (along < 0.0 || dist > radius * 1.001 + plane_offset) {
            ++lit_plane;
            speckles += pa != pb;
          }
        }
      EXPECT_EQ(speckles, 0) << "directional " << directional << " shift " << shift.x;
      EXPECT_GT(sphere, 300);
      EXPECT_GT(lit_plane, 1000);
      EXPECT_GT(shadow_plane, 30);
    }
  }
}

// Shadow rays ignore hits within 1e-4 r of the light: a light lying exactly on a wall is not blocked by the wall.
TEST(ReferenceRenderer, ShadowIgnoresHitsNextToTheLight) {
  TestScene t;
  t.add_quad({-2, 0, -2}, {0, 0, 4}, {4, 0, 0}, t.add_material(dvec3(0), dvec3(1)));
  // A vertical wall at x = 1 facing -x; the light sits exactly on it.
  t.add_quad({1, 0, -2}, {0, 2, 0}, {0, 0, 4}, t.add_material(dvec3(0), dvec3(1)));
  t.camera({-1, 3, 0}, {-1, 0, 0}, 20, 8, 8, {0, 0, -1});
  t.point_light({1, 1, 0}, dvec3(1.0));
  const Image img = t.render();
  for (int y = 0; y < 8; ++y)
    for (int x = 0; x < 8; ++x) {
      dvec3 p;
      ASSERT_TRUE(hit_plane_y(t.scene.camera, x, y, 0.0, p));
      const dvec3 d = dvec3(1, 1, 0) - p;
      const double r2 = glm::dot(d, d);
      expect_near_rel(pixel(img, x, y), dvec3(d.y / std::sqrt(r2) / r2));
    }
}

// Phong shading near the terminator: the light is below the geometric plane (Ng.l < 0) but above the shading
// normal's (N.l > 0). The shadow ray leaves on the light's side, i.e. below the surface, so the surface does not
// shadow itself; geometry below it does block.
TEST(ReferenceRenderer, ShadowRayLeavesOnTheLightsSideOfThePlane) {
  const dvec3 n = glm::normalize(dvec3(1, 0.3, 0)), l = glm::normalize(dvec3(1, -0.1, 0));
  ASSERT_GT(glm::dot(n, l), 0.0);
  auto make = [&](bool shadows, bool floor_below) {
    TestScene t;
    t.scene.render.shadows = shadows;
    const int m = t.add_material(dvec3(0), dvec3(0.9));
    t.add_mesh({{-1, 0, -1}, {-1, 0, 1}, {1, 0, 1}, {1, 0, -1}}, {n, n, n, n}, {{0, 1, 2}, {0, 2, 3}}, m,
               Shading::phong);
    if (floor_below) t.add_quad({-50, -0.5, -50}, {0, 0, 100}, {100, 0, 0}, m);
    t.camera({0, 3, 0.5}, {0, 0, 0}, 30, 12, 12);
    t.directional_light(-l, dvec3(1.0));
    return t;
  };
  ASSERT_GT(make(true, false).geo.triangles.size(), 0u);
  const Image on = make(true, false).render(), off = make(false, false).render();
  const Image blocked = make(true, true).render();
  for (int y = 0; y < 12; ++y)
    for (int x = 0; x < 12; ++x) {
      dvec3 p;
      ASSERT_TRUE(hit_plane_y(make(true, false).scene.camera, x, y, 0.0, p));
      if (std::max(std::abs(p.x), std::abs(p.z)) > 1.0 - 1e-9) continue;
      EXPECT_GT(pixel(off, x, y).x, 0.1);
      EXPECT_EQ(pixel(on, x, y), pixel(off, x, y)) << x << "," << y;
      EXPECT_EQ(pixel(blocked, x, y), dvec3(0.0)) << x << "," << y;  // the floor below is in the way
    }
}

// Emitter samples: one-sided ones light only the side their normal faces; two-sided use |n_L . l|.
TEST(ReferenceRenderer, EmitterSidedness) {
  auto make = [&](const dvec3& n_l, bool two_sided) {
    TestScene t;
    t.add_quad({-2, 0, -2}, {0, 0, 4}, {4, 0, 0}, t.add_material(dvec3(0), dvec3(1)));
    t.camera({0, 3, 2}, {0, 0, 0}, 40, 10, 10);
    for (int i = 0; i < 16; ++i)
      t.emitter_sample(dvec3(-0.3 + 0.2 * (i % 4), 1.5, -0.3 + 0.2 * (i / 4)), n_l, dvec3(0.1), two_sided);
    return t.render();
  };
  const Image down = make({0, -1, 0}, false), up = make({0, 1, 0}, false), up2 = make({0, 1, 0}, true);
  for (int y = 0; y < 10; ++y)
    for (int x = 0; x < 10; ++x) {
      EXPECT_GT(pixel(down, x, y).x, 0.0);
      EXPECT_EQ(pixel(up, x, y), dvec3(0.0));            // facing away from the floor
      EXPECT_EQ(pixel(up2, x, y), pixel(down, x, y));  // |n_L . l| = max(0, -n_L . l) of the flipped normal
    }
}

// ---- robustness and determinism ---------------------------------------------------------------------------------

// From inside a closed icosphere every camera ray must hit (no holes at edges or vertices), and with rays aimed
// exactly at vertices and edge midpoints none may slip through.
TEST(ReferenceAccel, WatertightClosedMesh) {
  std::vector<dvec3> p;
  std::vector<std::array<std::uint32_t, 3>> tris;
  icosphere(dvec3(0.1, -0.2, 0.3), 1.7, 2, p, tris);
  const ref::Accel accel(p, tris);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-0.5, 0.5);
  int rays = 0;
  for (int i = 0; i < 200; ++i) {
    const dvec3 origin = dvec3(0.1, -0.2, 0.3) + dvec3(u(rng), u(rng), u(rng));
    for (const auto& t : tris) {
      // Aim at a vertex and at an edge midpoint of every triangle.
      for (const dvec3& target : {p[t[0]], 0.5 * (p[t[0]] + p[t[1]])}) {
        const ref::Ray ray(origin, target - origin);
        ASSERT_TRUE(accel.any_hit(ray, 0.0, 2.0)) << "hole at " << target.x << "," << target.y;
        ASSERT_TRUE(accel.closest_hit(ray, 0.0, 2.0).hit);
        ++rays;
      }
    }
  }
  EXPECT_EQ(rays, 200 * 2 * static_cast<int>(tris.size()));
  // And through the renderer: camera inside, background red, every pixel must show the sphere.
  TestScene ts;
  ts.scene.render.background = dvec3(1, 0, 0);
  ts.scene.render.ambient = dvec3(1);
  ts.add_mesh(p, std::vector<dvec3>(p.size(), dvec3(0)), tris, ts.add_material(dvec3(0, 1, 0), dvec3(0)),
              Shading::flat);
  ts.camera({0.1, -0.2, 0.3}, {0.5, 0.1, 0.3}, 150, 64, 64);
  const Image img = ts.render();
  for (int y = 0; y < 64; ++y)
    for (int x = 0; x < 64; ++x) ASSERT_EQ(pixel(img, x, y), dvec3(0, 1, 0)) << x << "," << y;
}

// Rays exactly through the shared diagonal of a quad and through the centre vertex of a triangle fan hit.
TEST(ReferenceAccel, EdgeAndVertexHitsExactly) {
  const std::vector<dvec3> quad = {{-1, -1, 0}, {1, -1, 0}, {1, 1, 0}, {-1, 1, 0}};
  const ref::Accel a(quad, {{0, 1, 2}, {0, 2, 3}});
  for (int i = -99; i <= 99; ++i) {
    const double s = i / 100.0;
    for (const dvec3& dir : {dvec3(0, 0, -1), dvec3(0.3, -0.2, -1), dvec3(-0.7, 0.4, -0.5)}) {
      const dvec3 target(s, s, 0);  // on the diagonal
      const ref::Ray ray(target - 3.0 * dir, dir);
      const ref::Hit h = a.closest_hit(ray, 0.0, 10.0);
      ASSERT_TRUE(h.hit) << s;
      EXPECT_NEAR(h.t, 3.0, 1e-12);
      // Straight down the ray meets the diagonal exactly (edge function exactly 0 in both triangles): the equal-t
      // hits tie and the lower index wins.
      if (dir.x == 0.0) {
        EXPECT_EQ(h.triangle, 0u);
      }
    }
  }
  // A closed fan of 7 triangles around the vertex c (not planar), rays from above aimed at c.
  const dvec3 c(0.3, 0.2, 0.1);
  std::vector<dvec3> fan = {c};
  std::vector<std::array<std::uint32_t, 3>> ft;
  for (int k = 0; k < 7; ++k) {
    const double phi = 2 * pi * k / 7;
    fan.push_back(c + dvec3(std::cos(phi), std::sin(phi), -0.3 + 0.1 * std::sin(3 * phi)));
    ft.push_back({0, static_cast<std::uint32_t>(k + 1), static_cast<std::uint32_t>((k + 1) % 7 + 1)});
  }
  const ref::Accel f(fan, ft);
  std::mt19937_64 rng(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int i = 0; i < 5000; ++i) {
    const dvec3 origin = c + dvec3(u(rng), u(rng), 1.0 + std::abs(u(rng)));  // steeper than the fan
    ASSERT_TRUE(f.any_hit(ref::Ray(origin, c - origin), 0.0, 2.0)) << i;
  }
}

// The BVH answers exactly like the brute-force loop: same triangle, same t bits, same barycentrics.
TEST(ReferenceAccel, MatchesBruteForce) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1, 1);
  std::vector<dvec3> p;
  std::vector<std::array<std::uint32_t, 3>> tris;
  for (int i = 0; i < 3000; ++i) {
    const dvec3 c(2 * u(rng), 2 * u(rng), 2 * u(rng));
    const double size = i % 10 == 0 ? 0.5 : 0.08;  // a few large triangles overlap many boxes
    for (int k = 0; k < 3; ++k) p.push_back(c + size * dvec3(u(rng), u(rng), u(rng)));
    const auto b = static_cast<std::uint32_t>(3 * i);
    tris.push_back({b, b + 1, b + 2});
  }
  // Duplicates of earlier triangles (equal t everywhere): the lowest index must win in both.
  for (int i = 0; i < 50; ++i) tris.push_back(tris[static_cast<std::size_t>(i * 7)]);
  const ref::Accel accel(p, tris);
  EXPECT_LT(accel.depth(), 20);
  int hits = 0;
  for (int i = 0; i < 4000; ++i) {
    const dvec3 o(3 * u(rng), 3 * u(rng), 3 * u(rng));
    dvec3 d(u(rng), u(rng), u(rng));
    if (i % 2 == 0) {  // half the rays aimed at a random triangle's vertex, so many hit (and hit edges exactly)
      const auto& tri = tris[static_cast<std::size_t>(std::abs(u(rng)) * 3000)];
      d = p[tri[i % 3]] - o;
    }
    if (i % 7 == 0) d.x = 0.0;  // axis-parallel components exercise the slab test's infinities
    if (i % 11 == 0) d.y = 0.0;
    if (d == dvec3(0.0)) continue;
    const ref::Ray ray(o, d);
    const double tmax = i % 2 ? std::numeric_limits<double>::infinity() : 2.0 * std::abs(u(rng));
    const ref::Hit a = accel.closest_hit(ray, 0.0, tmax), b = accel.brute_force_closest_hit(ray, 0.0, tmax);
    ASSERT_EQ(a.hit, b.hit) << i;
    EXPECT_EQ(accel.any_hit(ray, 0.0, tmax), b.hit) << i;
    EXPECT_EQ(accel.brute_force_any_hit(ray, 0.0, tmax), b.hit) << i;
    if (!a.hit) continue;
    ++hits;
    EXPECT_EQ(a.triangle, b.triangle) << i;
    EXPECT_EQ(a.t, b.t) << i;
    EXPECT_EQ(a.b1, b.b1) << i;
    EXPECT_NEAR(a.b0 + a.b1 + a.b2, 1.0, 1e-12);
  }
  EXPECT_GT(hits, 1000);
}

TEST(ReferenceRenderer, ThreadCountDoesNotChangeBits) {
  TestScene t;
  t.scene.render.ambient = dvec3(0.02);
  t.scene.render.specular_model = SpecularModel::blinn;
  t.add_quad({-3, 0, -3}, {0, 0, 6}, {6, 0, 0}, t.add_material(dvec3(1), dvec3(0.6), dvec3(0.3), 20.0),
             Shading::phong);
  std::vector<dvec3> p;
  std::vector<std::array<std::uint32_t, 3>> tris;
  icosphere({0, 0.8, 0}, 0.7, 3, p, tris);
  std::vector<dvec3> n;
  for (const dvec3& q : p) n.push_back(glm::normalize(q - dvec3(0, 0.8, 0)));
  t.add_mesh(p, n, tris, t.add_material(dvec3(1), dvec3(0.2, 0.5, 0.8), dvec3(0.5), 40.0), Shading::gouraud);
  t.camera({1, 2, 3}, {0, 0.5, 0}, 50, 37, 29);
  t.point_light({2, 3, 1}, dvec3(5, 4, 3));
  t.spot_light({-1, 3, 0}, {0.3, -1, 0}, dvec3(6), 35, 8);
  t.directional_light({-0.2, -1, -0.4}, dvec3(0.3));
  for (int i = 0; i < 16; ++i)
    t.emitter_sample(dvec3(-0.5 + 0.25 * (i % 4), 2.5, -0.5 + 0.25 * (i / 4)), {0, -1, 0}, dvec3(0.2));
  const Image one = t.render(1), two = t.render(2), three = t.render(3);
  ASSERT_EQ(one.rgb.size(), two.rgb.size());
  EXPECT_EQ(std::memcmp(one.rgb.data(), two.rgb.data(), one.rgb.size() * sizeof(float)), 0);
  EXPECT_EQ(std::memcmp(one.rgb.data(), three.rgb.data(), one.rgb.size() * sizeof(float)), 0);
  double total = 0.0;
  for (float v : one.rgb) {
    EXPECT_TRUE(std::isfinite(v));
    total += v;
  }
  EXPECT_GT(total, 10.0);  // the scene is actually lit
}

// A point light at the shading point's own position contributes nothing and never makes NaN.
TEST(ReferenceRenderer, LightOnTheSurfaceIsFinite) {
  TestScene t;
  t.add_quad({-1, 0, -1}, {0, 0, 2}, {2, 0, 0}, t.add_material(dvec3(0), dvec3(1)));
  t.camera({0, 1, 1}, {0, 0, 0}, 10, 1, 1);
  t.point_light({0, 0, 0}, dvec3(1));  // exactly where the centre ray hits (to rounding)
  const dvec3 v = pixel(t.render(1), 0, 0);
  EXPECT_TRUE(std::isfinite(v.x) && std::isfinite(v.y) && std::isfinite(v.z));
}

// ---- area lights: rendered Monte Carlo sums converge to the closed forms ----------------------------------------

// Grid samples of the contract's maps (written out here, not taken from lights/): cell centres, j outer, i inner.
std::vector<dvec3> grid_points(int k, const std::function<dvec3(double, double)>& map) {
  std::vector<dvec3> out;
  for (int j = 0; j < k; ++j)
    for (int i = 0; i < k; ++i) out.push_back(map((i + 0.5) / k, (j + 0.5) / k));
  return out;
}

TEST(ReferenceRenderer, AreaLightGridConvergesToClosedForm) {
  const dvec3 radiance(3.0, 2.0, 1.0);
  enum Shape { rect, triangle, disk };
  for (Shape shape : {rect, triangle, disk}) {
    double prev = 1e300, last = 0.0;
    for (int k : {1, 2, 4, 8, 16, 32}) {
      TestScene t;
      t.add_quad({-4, 0, -4}, {0, 0, 8}, {8, 0, 0}, t.add_material(dvec3(0), dvec3(1)));
      t.camera({0, 4, 3}, {0, 0, 0}, 40, 9, 9);
      // Emitters at height 1.5, facing down.
      const dvec3 c(-0.4, 1.5, -0.3), u(0.9, 0, 0), v(0, 0, 0.7);  // rect: u x v = (0, -0.63, 0)
      const dvec3 t0(-0.5, 1.5, 0.4), t1(0.6, 1.5, -0.4), t2(0.3, 1.5, 0.6);
      const dvec3 dc(0.1, 1.5, 0.2), dn(0, -1, 0);
      const double dr = 0.5;
      std::vector<dvec3> pts;
      double area;
      dvec3 n_l;
      if (shape == rect) {
        pts = grid_points(k, [&](double a, double b) { return c + a * u + b * v; });
        area = glm::length(glm::cross(u, v));
        n_l = glm::normalize(glm::cross(u, v));
      } else if (shape == triangle) {
        pts = grid_points(k, [&](double a, double b) {
          const double b0 = 1 - std::sqrt(a), b1 = b * std::sqrt(a);
          return b0 * t0 + b1 * t1 + (1 - b0 - b1) * t2;
        });
        area = 0.5 * glm::length(glm::cross(t1 - t0, t2 - t0));
        n_l = glm::normalize(glm::cross(t1 - t0, t2 - t0));
      } else {
        // Shirley-Chiu concentric map in the frame t = normalize(w x n), b = n x t, w = (1,0,0).
        const dvec3 ft = glm::normalize(glm::cross(dvec3(1, 0, 0), dn)), fb = glm::cross(dn, ft);
        pts = grid_points(k, [&](double a, double b) {
          const double x = 2 * a - 1, y = 2 * b - 1;
          if (x == 0.0 && y == 0.0) return dc;
          double rho, th;
          if (std::abs(x) > std::abs(y)) {
            rho = x;
            th = pi / 4 * (y / x);
          } else {
            rho = y;
            th = pi / 2 - pi / 4 * (x / y);
          }
          return dc + dr * rho * (std::cos(th) * ft + std::sin(th) * fb);
        });
        area = pi * dr * dr;
        n_l = dn;
      }
      ASSERT_LT(n_l.y, 0.0);
      for (const dvec3& q : pts) t.emitter_sample(q, n_l, radiance * (area / pts.size()));
      const Image img = t.render();
      double err = 0.0;
      for (int y = 0; y < 9; ++y)
        for (int x = 0; x < 9; ++x) {
          dvec3 q;
          ASSERT_TRUE(hit_plane_y(t.scene.camera, x, y, 0.0, q));
          const dvec3 up(0, 1, 0);
          const double e = shape == rect       ? ref::rect_irradiance(c, u, v, q, up)
                           : shape == triangle ? ref::triangle_irradiance(t0, t1, t2, q, up)
                                               : ref::disk_irradiance(dc, dn, dr, q, up);
          ASSERT_GT(e, 0.0);
          for (int ch = 0; ch < 3; ++ch)
            err = std::max(err, std::abs(pixel(img, x, y)[ch] - radiance[ch] * e) / (radiance[ch] * e));
        }
      // Midpoint-rule error falls like 1/k^2 for the smooth rect integrand (the triangle's and disk's maps have
      // kinks, so only "decreasing"): require a real decrease from k = 1 to 32 and a small final error.
      if (k >= 4) {
        EXPECT_LT(err, prev) << "shape " << shape << " k " << k;
      }
      prev = err;
      last = err;
      if (std::getenv("PHONGCL_VERBOSE")) std::printf("shape %d k %d max rel err %.3g\n", shape, k, err);
    }
    // Measured: rect 7.7e-5, triangle 8.7e-4, disk 1.7e-4 at k = 32 (k = 1: ~0.1); bounds at about 2.5x.
    const double bound[3] = {2e-4, 2e-3, 5e-4};
    EXPECT_LT(last, bound[shape]) << "shape " << shape;
  }
}

// A rough speed check on a 100k-triangle mesh (not a benchmark: it only guards against a degenerate BVH).
TEST(ReferenceRenderer, LargeMeshRendersQuickly) {
  TestScene t;
  std::vector<dvec3> p;
  std::vector<std::array<std::uint32_t, 3>> tris;
  icosphere({0, 0, 0}, 1.0, 6, p, tris);  // 81920 triangles
  std::vector<dvec3> n;
  for (const dvec3& q : p) n.push_back(glm::normalize(q));
  t.add_mesh(p, n, tris, t.add_material(dvec3(0.1), dvec3(0.8), dvec3(0.2), 16), Shading::phong);
  t.add_quad({-3, -1, -3}, {0, 0, 6}, {6, 0, 0}, t.add_material(dvec3(0.1), dvec3(0.5)));
  t.camera({0, 1, 4}, {0, 0, 0}, 40, 64, 64);
  for (int i = 0; i < 16; ++i) t.point_light({std::cos(i * 0.4) * 3, 3, std::sin(i * 0.4) * 3}, dvec3(0.5));
  const auto start = std::chrono::steady_clock::now();
  const Image img = t.render(2);
  const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  EXPECT_LT(s, 20.0);  // measured ~0.5 s on 2 cores; 40x headroom for a loaded machine
  EXPECT_GT(pixel(img, 32, 32).x, 0.1);
}

}  // namespace
}  // namespace phongcl
