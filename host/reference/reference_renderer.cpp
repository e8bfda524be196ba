// The double-precision CPU reference renderer: docs/FORMAT.md "Camera" (supersampling included), "Shading",
// "Anisotropic highlights" and the shading and shadow parts of "Lights", evaluated straight from the contract's
// formulas over SceneGeometry and ExpandedLights. The oracle
// the kernels are compared with; it uses only reference/reference_accel.h for ray casting.
#include "reference/reference_renderer.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "core/error.h"
#include "reference/exact_lights.h"
#include "reference/reference_accel.h"

namespace phongcl {

namespace {

using glm::dvec3;

// Shadow-ray origins leave the surface by the rule the kernels use (docs/ROBUSTNESS.md "Offsets"): along the unit
// normal by 2^-18 m, m the largest coordinate magnitude, relative to the eye, of the vertices the point comes from
// (the hit triangle's three; for a gouraud vertex, its fan's). The contract leaves the offset open ("an offset
// that prevents self-intersection"), and the offset is a modelling choice rather than an arithmetic precision:
// shadow rays that leave from behind the geometric plane (N.l > 0 > Ng.l) graze the neighbouring triangles, and
// there the offset decides; with the kernels' rule the two agree there too. Being proportional to distances, the
// rule does not change when the scene is moved or scaled. Evaluated in double, in world coordinates.
dvec3 offset_origin(const dvec3& p, const dvec3& n, double m) { return p + std::ldexp(m, -18) * n; }
double max_abs(const dvec3& v) { return std::max({std::abs(v.x), std::abs(v.y), std::abs(v.z)}); }
// docs/FORMAT.md "Lights": shadow hits closer to the light than 1e-4 r are ignored.
constexpr double light_gap = 1e-4;


dvec3 safe_normalize(const dvec3& v, const dvec3& fallback) {
  const double len = glm::length(v);
  return (len > 0.0 && std::isfinite(len)) ? v / len : fallback;
}

double smoothstep(double a, double b, double x) {
  const double t = std::clamp((x - a) / (b - a), 0.0, 1.0);
  return t * t * (3.0 - 2.0 * t);
}

struct Context {
  const Scene& scene;
  const SceneGeometry& geometry;
  const ExpandedLights& lights;
  const ref::Accel& accel;
  dvec3 eye;
  std::vector<double> fan_magnitude;  // per vertex: max over its triangles of their vertices' |p - eye|_inf
  std::vector<dvec3> object_axis;     // per object: a = normalize(M3 axis) of an anisotropic material, else 0
  // ReferenceOptions::exact_lights: per Scene::lights entry, the exact integral of an area or volume light (its
  // samples are then skipped), empty for the others.
  std::vector<std::optional<ref::ExactLight>> exact;
  ref::ExactTolerance tolerance;
};

// The estimated error and the work of the exact integrals of one pixel or of the whole image.
struct ExactTally {
  double error = 0.0;  // the pixel's estimated absolute error, summed over lights, channels at their largest
  long evaluations = 0, unconverged = 0;
};

// The material terms at one shading point.
struct Surface {
  dvec3 kd{0.0}, ks{0.0};
  double shininess = 1.0;
  const Material* anisotropic = nullptr;  // a material with `anisotropy`: its exponents replace shininess
  dvec3 axis{0.0};                        // then the object's world axis a
};

// docs/FORMAT.md "Anisotropic highlights": spec = max(0, N.H)^e, H = normalize(l + v), T = normalize(a - (a.N)N),
// B = N x T, t = H.T, b = H.B, e = su + (sv - su) b^2 / (t^2 + b^2); e = (su + sv)/2 where |a - (a.N)N| <= 1e-6 or
// t^2 + b^2 = 0; spec = 0 where l + v = 0. Written out here from the format, in double.
double anisotropic_spec(const Anisotropy& an, const dvec3& a, const dvec3& n, const dvec3& l, const dvec3& v) {
  const double hl = glm::length(l + v);
  if (!(hl > 0.0)) return 0.0;
  const dvec3 h = (l + v) / hl;
  const double su = an.shininess_u, sv = an.shininess_v;
  double e = (su + sv) / 2.0;
  const dvec3 tangent = a - glm::dot(a, n) * n;
  const double tangent_length = glm::length(tangent);
  if (tangent_length > 1e-6) {
    const dvec3 t_axis = tangent / tangent_length;
    const dvec3 b_axis = glm::cross(n, t_axis);
    const double t = glm::dot(h, t_axis), b = glm::dot(h, b_axis);
    if (t * t + b * b > 0.0) e = su + (sv - su) * b * b / (t * t + b * b);
  }
  return std::pow(std::max(0.0, glm::dot(n, h)), e);
}

// The specular factor of docs/FORMAT.md "Shading" for the unit direction l to a light point, with k = N.l > 0.
double specular_factor(const Context& ctx, const Surface& m, const dvec3& n, const dvec3& v, const dvec3& l,
                       double k) {
  if (m.anisotropic) return anisotropic_spec(m.anisotropic->anisotropy, m.axis, n, l, v);
  if (ctx.scene.render.specular_model == SpecularModel::blinn) {
    const double hl = glm::length(l + v);
    return hl > 0.0 ? std::pow(std::max(0.0, glm::dot(n, (l + v) / hl)), m.shininess) : 0.0;
  }
  const dvec3 refl = 2.0 * k * n - l;  // reflect(-l, N)
  return std::pow(std::max(0.0, glm::dot(v, refl)), m.shininess);
}

double max_component(const dvec3& c) { return std::max({std::abs(c.x), std::abs(c.y), std::abs(c.z)}); }

// How a shadow ray leaves the shading point.
struct ShadowOrigin {
  dvec3 point{0.0};
  dvec3 normal{0.0};        // unit: the geometric normal (per-pixel) or the vertex normal (gouraud)
  bool side_of_light = true;  // per-pixel: leave on the side of the plane facing the light; gouraud: along +normal
  double magnitude = 0.0;     // the offset's m (offset_origin)
};

bool blocked(const Context& ctx, const ShadowOrigin& so, const dvec3& l, const LightSample& s, double r) {
  // Per pixel: the side of the geometric plane facing the light (a light exactly in the plane counts as the +Ng
  // side); gouraud: along the vertex normal.
  const dvec3 origin = offset_origin(
      so.point, (!so.side_of_light || glm::dot(so.normal, l) >= 0.0) ? so.normal : -so.normal, so.magnitude);
  if (s.kind == SampleKind::directional) {
    const ref::Ray ray(origin, l);
    return ctx.accel.any_hit(ray, 0.0, std::numeric_limits<double>::infinity());
  }
  const dvec3 to_light = s.position - origin;
  const double dist = glm::length(to_light);
  const double tmax = dist - light_gap * r;  // hits within 1e-4 r of the light do not count
  if (!(tmax > 0.0)) return false;
  const ref::Ray ray(origin, to_light / dist);
  return ctx.accel.any_hit(ray, 0.0, tmax);
}

// docs/FORMAT.md "Shading": the sum over all light samples (in sample order) of
// kd I k / r^2 + ks I spec / r^2 at point p with unit shading normal n and unit view vector v, shadows included.
dvec3 direct_lighting(const Context& ctx, const dvec3& p, const dvec3& n, const dvec3& v, const Surface& m,
                      const ShadowOrigin& so, ExactTally& tally) {
  const bool shadows = ctx.scene.render.shadows;
  dvec3 sum(0.0);
  const bool has_specular = m.ks != dvec3(0.0);
  for (std::size_t i = 0; i < ctx.exact.size(); ++i) {
    if (!ctx.exact[i]) continue;
    const ref::ExactTerms t = ctx.exact[i]->integrate(
        p, n,
        has_specular ? ref::SpecularFactor([&](const dvec3& l) { return specular_factor(ctx, m, n, v, l, glm::dot(n, l)); })
                     : ref::SpecularFactor(),
        ctx.tolerance);
    const Light& light = ctx.scene.lights[i];
    const dvec3 power = ctx.exact[i]->is_area() ? light.radiance : light.intensity;
    sum += power * (m.kd * t.diffuse + m.ks * t.specular);
    tally.error += max_component(power) * std::max(max_component(m.kd), max_component(m.ks)) * t.error;
    tally.evaluations += t.evaluations;
    tally.unconverged += t.converged ? 0 : 1;
  }
  for (const LightSample& s : ctx.lights.samples) {
    if (!ctx.exact.empty() && ctx.exact[s.light]) continue;  // integrated exactly above
    dvec3 l;
    double r = 0.0, inv_r2 = 1.0;
    if (s.kind == SampleKind::directional) {
      l = -s.axis;
    } else {
      const dvec3 d = s.position - p;
      const double r2 = glm::dot(d, d);
      // A sample exactly at the shading point has no direction: it contributes nothing (no NaN, no infinity).
      if (!(r2 > 0.0)) continue;
      r = std::sqrt(r2);
      l = d / r;
      if (s.inverse_square) inv_r2 = 1.0 / r2;
    }
    const double k = glm::dot(n, l);
    if (!(k > 0.0)) continue;  // nothing at all where N.l <= 0
    dvec3 intensity = s.intensity;
    if (s.kind == SampleKind::spot) {
      const double c = glm::dot(s.axis, -l);
      const double f = (s.cos_cutoff == s.cos_inner) ? (c >= s.cos_cutoff ? 1.0 : 0.0)
                                                     : smoothstep(s.cos_cutoff, s.cos_inner, c);
      if (f == 0.0) continue;  // outside the cone: no shadow ray
      intensity *= f;
    } else if (s.kind == SampleKind::emitter) {
      const double c = glm::dot(s.axis, -l);
      const double f = s.two_sided ? std::abs(c) : std::max(0.0, c);
      if (f == 0.0) continue;  // behind a one-sided emitter: no shadow ray
      intensity *= f;
    }
    const double spec = specular_factor(ctx, m, n, v, l, k);
    const dvec3 c = intensity * inv_r2 * (m.kd * k + m.ks * spec);
    if (c == dvec3(0.0)) continue;  // adds nothing whether shadowed or not
    if (shadows && blocked(ctx, so, l, s, r)) continue;
    sum += c;
  }
  return sum;
}

// The linear colour of one camera ray (docs/FORMAT.md "Camera" gives the ray, "Shading" the rest).
dvec3 shade_ray(const Context& ctx, const dvec3& dir, ExactTally& tally) {
  const SceneGeometry& g = ctx.geometry;
  const ref::Ray ray(ctx.eye, dir);
  const ref::Hit hit = ctx.accel.closest_hit(ray, 0.0, std::numeric_limits<double>::infinity());
  if (!hit.hit) return ctx.scene.render.background;

  const auto& tri = g.triangles[hit.triangle];
  const dvec3 &p0 = g.positions[tri[0]], &p1 = g.positions[tri[1]], &p2 = g.positions[tri[2]];
  const double b[3] = {hit.b0, hit.b1, hit.b2};
  // The hit point from the barycentric weights: on the triangle to rounding, unlike eye + t dir.
  const dvec3 p = b[0] * p0 + b[1] * p1 + b[2] * p2;
  const dvec3 v = safe_normalize(ctx.eye - p, -dir);
  dvec3 ng = safe_normalize(glm::cross(p1 - p0, p2 - p0), v);
  const bool back = glm::dot(ng, v) < 0.0;
  if (back) ng = -ng;

  const std::uint32_t object = g.triangle_object[hit.triangle];
  const ObjectInfo& obj = g.objects[object];
  const Material& mat = ctx.scene.materials[obj.material];
  const Material* anisotropic = mat.anisotropic ? &mat : nullptr;
  dvec3 ka = mat.ka, kd = mat.kd;
  if (obj.vertex_colors) {
    kd = b[0] * g.colors[tri[0]] + b[1] * g.colors[tri[1]] + b[2] * g.colors[tri[2]];
    ka = kd;
  }
  const dvec3 ambient = ka * ctx.scene.render.ambient;

  if (obj.shading == Shading::gouraud) {
    // The lighting at each vertex with its own normal, view vector and colour, then interpolated unclamped.
    dvec3 sum(0.0);
    for (int i = 0; i < 3; ++i) {
      const std::uint32_t vi = tri[i];
      const dvec3& pv = g.positions[vi];
      dvec3 nv = g.normals[vi];
      if (nv == dvec3(0.0)) {
        nv = ng;  // a zero fan normal: the hit face's geometric normal, already facing as the hit
      } else if (back) {
        nv = -nv;
      }
      const dvec3 vv = safe_normalize(ctx.eye - pv, nv);
      // The tangent follows the vertex normal nv (negated on back faces) through direct_lighting's n.
      const Surface s{obj.vertex_colors ? g.colors[vi] : mat.kd, mat.ks, mat.shininess, anisotropic,
                      ctx.object_axis[object]};
      const ShadowOrigin so{pv, nv, false, ctx.fan_magnitude[vi]};
      ExactTally vertex;
      sum += b[i] * direct_lighting(ctx, pv, nv, vv, s, so, vertex);
      tally.error += std::abs(b[i]) * vertex.error;
      tally.evaluations += vertex.evaluations;
      tally.unconverged += vertex.unconverged;
    }
    return sum + ambient;
  }

  dvec3 n = ng;
  if (obj.shading == Shading::phong) {
    const dvec3 sn = b[0] * g.normals[tri[0]] + b[1] * g.normals[tri[1]] + b[2] * g.normals[tri[2]];
    // Negating the interpolated normal equals interpolating the negated vertex normals; a zero sum gives Ng.
    n = safe_normalize(back ? -sn : sn, ng);
  }
  const Surface s{kd, mat.ks, mat.shininess, anisotropic, ctx.object_axis[object]};
  const double m = std::max({max_abs(p0 - ctx.eye), max_abs(p1 - ctx.eye), max_abs(p2 - ctx.eye)});
  const ShadowOrigin so{p, ng, true, m};
  return direct_lighting(ctx, p, n, v, s, so, tally) + ambient;
}

float to_float(double x) {
  // Double results beyond float range (a light almost touching a surface) saturate instead of becoming inf.
  PHONGCL_CHECK(!std::isnan(x), "reference renderer produced NaN");
  return static_cast<float>(std::clamp(x, -static_cast<double>(std::numeric_limits<float>::max()),
                                       static_cast<double>(std::numeric_limits<float>::max())));
}

}  // namespace

Image render_reference(const Scene& scene, const SceneGeometry& geometry, const ExpandedLights& lights,
                       int threads) {
  return render_reference(scene, geometry, lights, threads, ReferenceOptions{}, nullptr);
}

Image render_reference(const Scene& scene, const SceneGeometry& geometry, const ExpandedLights& lights, int threads,
                       const ReferenceOptions& options, ExactReport* report) {
  const Camera& cam = scene.camera;
  PHONGCL_CHECK(cam.width >= 1 && cam.height >= 1, "reference renderer: bad image size");
  PHONGCL_CHECK(geometry.normals.size() == geometry.positions.size() &&
                    geometry.colors.size() == geometry.positions.size() &&
                    geometry.triangle_object.size() == geometry.triangles.size(),
                "reference renderer: inconsistent SceneGeometry arrays");
  for (const ObjectInfo& o : geometry.objects)
    PHONGCL_CHECK(o.material >= 0 && static_cast<std::size_t>(o.material) < scene.materials.size(),
                  "reference renderer: material index out of range");
  for (std::uint32_t obj : geometry.triangle_object)
    PHONGCL_CHECK(obj < geometry.objects.size(), "reference renderer: object index out of range");

  const ref::Accel accel(geometry.positions, geometry.triangles);
  PHONGCL_CHECK(geometry.objects.size() == scene.objects.size(), "reference renderer: one ObjectInfo per object");
  Context ctx{scene, geometry, lights, accel, cam.eye, {}, {}, {}, {}};
  // docs/FORMAT.md "Anisotropic highlights": a = normalize(M3 axis), M3 the 3x3 part of the object's transform.
  for (std::size_t i = 0; i < geometry.objects.size(); ++i) {
    const Material& m = scene.materials[geometry.objects[i].material];
    dvec3 a(0.0);
    if (m.anisotropic) a = glm::normalize(glm::dmat3(scene.objects[i].transform.matrix()) * m.anisotropy.axis);
    ctx.object_axis.push_back(a);
  }
  if (options.exact_lights) {
    PHONGCL_CHECK(!scene.render.shadows, "reference renderer: exact light integrals are for unshadowed scenes");
    ctx.tolerance = options.tolerance;
    for (const Light& l : scene.lights) {
      if (l.type == LightType::area || l.type == LightType::volume)
        ctx.exact.emplace_back(std::in_place, l, scene.file);
      else
        ctx.exact.emplace_back();
    }
  }
  std::vector<double> own(geometry.positions.size());
  for (std::size_t i = 0; i < own.size(); ++i) own[i] = max_abs(geometry.positions[i] - cam.eye);
  ctx.fan_magnitude = own;
  for (const auto& t : geometry.triangles) {
    const double m = std::max({own[t[0]], own[t[1]], own[t[2]]});
    for (std::uint32_t v : t) ctx.fan_magnitude[v] = std::max(ctx.fan_magnitude[v], m);
  }

  // docs/FORMAT.md "Camera", in double.
  const dvec3 f = glm::normalize(cam.target - cam.eye);
  const dvec3 r = glm::normalize(glm::cross(f, cam.up));
  const dvec3 u = glm::cross(r, f);
  const double ty = std::tan(cam.fov_y * (M_PI / 180.0) / 2.0);
  const double tx = ty * static_cast<double>(cam.width) / static_cast<double>(cam.height);

  // docs/FORMAT.md "Camera": with supersampling k, the mean of the k^2 rays through (x + (i + 0.5)/k,
  // y + (j + 0.5)/k); k = 1 is the pixel centre.
  const int k = scene.render.supersampling;
  PHONGCL_CHECK(k >= 1 && k <= 16, "reference renderer: supersampling out of range");
  Image image(cam.width, cam.height);
  std::vector<double> pixel_error(static_cast<std::size_t>(cam.width) * cam.height, 0.0);
  std::atomic<long> evaluations{0}, unconverged{0};
  std::atomic<int> next_row{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto rows = [&]() {
    for (int y = next_row++; y < cam.height; y = next_row++) {
      for (int x = 0; x < cam.width; ++x) {
        dvec3 sum(0.0);
        ExactTally tally;
        for (int j = 0; j < k; ++j) {
          const double sy = 1.0 - 2.0 * (y + (j + 0.5) / k) / cam.height;
          for (int i = 0; i < k; ++i) {
            const double sx = 2.0 * (x + (i + 0.5) / k) / cam.width - 1.0;
            sum += shade_ray(ctx, glm::normalize(f + sx * tx * r + sy * ty * u), tally);
          }
        }
        const dvec3 c = sum / static_cast<double>(k * k);
        pixel_error[static_cast<std::size_t>(y) * cam.width + x] = tally.error / static_cast<double>(k * k);
        evaluations += tally.evaluations;
        unconverged += tally.unconverged;
        float* px = image.pixel(x, y);
        for (int k = 0; k < 3; ++k) px[k] = to_float(c[k]);
      }
    }
  };
  // An exception must not leave a std::thread (that would terminate): keep the first one and rethrow it here.
  auto worker = [&]() {
    try {
      rows();
    } catch (...) {
      std::lock_guard<std::mutex> lock(failure_mutex);
      if (!failure) failure = std::current_exception();
      next_row = cam.height;
    }
  };
  // Each pixel is computed on its own from the same inputs, so the thread count changes nothing but the time.
  int n = threads > 0 ? threads : static_cast<int>(std::thread::hardware_concurrency());
  n = std::clamp(n, 1, std::max(1, cam.height));
  if (n == 1) {
    worker();
  } else {
    std::vector<std::thread> pool;
    pool.reserve(n);
    for (int i = 0; i < n; ++i) pool.emplace_back(worker);
    for (auto& t : pool) t.join();
  }
  if (failure) std::rethrow_exception(failure);
  if (report) {
    *report = ExactReport{};
    double sum2 = 0.0;
    for (double e : pixel_error) {
      report->max_error = std::max(report->max_error, e);
      sum2 += e * e;
    }
    report->rms_error = std::sqrt(sum2 / static_cast<double>(pixel_error.size()));
    report->evaluations = evaluations;
    report->unconverged = unconverged;
    report->tolerance = options.tolerance;
  }
  return image;
}

}  // namespace phongcl
