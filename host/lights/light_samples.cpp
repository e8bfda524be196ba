// Expands every light of a scene into point samples: docs/FORMAT.md "Lights" (point, directional, spot, area,
// volume) with the maps of "Sampling patterns" (rect, disk, triangle, mesh, box volume, sphere volume).
#include "lights/light_samples.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>

#include "core/error.h"
#include "lights/emitter_mesh.h"
#include "lights/sampling.h"

namespace phongcl {

namespace {

// The shape of one area emitter triangle in world space.
struct EmitterTriangle {
  glm::dvec3 p0, p1, p2;
  glm::dvec3 normal;  // n_L, unit
};

// Triangle map of docs/FORMAT.md: b0 = 1 - sqrt(s.x), b1 = s.y sqrt(s.x) (uniform by area; Shirley & Chiu 1997,
// Turk 1990).
glm::dvec3 map_to_triangle(const EmitterTriangle& t, const glm::dvec2& s) {
  const double r = std::sqrt(s.x);
  const double b0 = 1.0 - r;
  const double b1 = s.y * r;
  return b0 * t.p0 + b1 * t.p1 + (1.0 - b0 - b1) * t.p2;
}

void add_emitter_sample(ExpandedLights& out, std::uint32_t light, const Light& l, const glm::dvec3& position,
                        const glm::dvec3& normal, double weight) {
  LightSample s;
  s.kind = SampleKind::emitter;
  s.position = position;
  s.intensity = l.radiance * weight;  // L_e * A / M; the cosine factor is applied per shading point
  s.axis = normal;
  s.inverse_square = true;
  s.two_sided = l.two_sided;
  s.light = light;
  out.samples.push_back(s);
}

std::uint32_t expand_area(ExpandedLights& out, std::uint32_t index, const Light& l, SplitMix64& rng,
                          const std::filesystem::path& scene_file) {
  switch (l.shape) {
    case LightShape::rect: {
      const glm::dvec3 c = glm::cross(l.u, l.v);
      const double area = glm::length(c);
      PHONGCL_CHECK(area > 0.0, "rect light with zero area passed the reader");
      const glm::dvec3 n = c / area;
      const std::vector<glm::dvec2> s = sample_square(l.sampling, l.samples, rng);
      const double w = area / static_cast<double>(s.size());
      for (const glm::dvec2& p : s) add_emitter_sample(out, index, l, l.corner + p.x * l.u + p.y * l.v, n, w);
      return static_cast<std::uint32_t>(s.size());
    }
    case LightShape::disk: {
      const double len = glm::length(l.normal);
      PHONGCL_CHECK(len > 0.0 && l.radius > 0.0, "degenerate disk light passed the reader");
      const glm::dvec3 n = l.normal / len;
      const DiskFrame frame = disk_frame(n);
      const std::vector<glm::dvec2> s = sample_square(l.sampling, l.samples, rng);
      const double w = std::numbers::pi * l.radius * l.radius / static_cast<double>(s.size());
      for (const glm::dvec2& p : s) {
        const glm::dvec2 d = concentric_disk(p);
        add_emitter_sample(out, index, l, l.center + l.radius * (d.x * frame.t + d.y * frame.b), n, w);
      }
      return static_cast<std::uint32_t>(s.size());
    }
    case LightShape::triangle: {
      const glm::dvec3 c = glm::cross(l.p1 - l.p0, l.p2 - l.p0);
      const double twice_area = glm::length(c);
      PHONGCL_CHECK(twice_area > 0.0, "triangle light with zero area passed the reader");
      const EmitterTriangle t{l.p0, l.p1, l.p2, c / twice_area};
      const std::vector<glm::dvec2> s = sample_square(l.sampling, l.samples, rng);
      const double w = 0.5 * twice_area / static_cast<double>(s.size());
      for (const glm::dvec2& p : s) add_emitter_sample(out, index, l, map_to_triangle(t, p), t.normal, w);
      return static_cast<std::uint32_t>(s.size());
    }
    case LightShape::mesh: {
      const EmitterMesh mesh = load_emitter_mesh(l, scene_file);
      const std::vector<std::uint32_t> shares = emitter_shares(mesh.areas, mesh.total_area, l.samples);
      const std::size_t first = out.samples.size();
      if (l.sampling == Sampling::grid || l.sampling == Sampling::stratified) {
        // Each triangle gets its own 2D pattern for its share; one generator runs on across the triangles.
        for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
          if (shares[f] == 0) continue;
          const EmitterTriangle t{mesh.triangles[f][0], mesh.triangles[f][1], mesh.triangles[f][2],
                                  mesh.normals[f]};
          for (const glm::dvec2& p : sample_square(l.sampling, shares[f], rng))
            add_emitter_sample(out, index, l, map_to_triangle(t, p), t.normal, 0.0);
        }
      } else {
        // One sequence of N points dealt out in face order, n_t to each triangle.
        const std::vector<glm::dvec2> s = sample_square(l.sampling, l.samples, rng);
        std::size_t next = 0;
        for (std::size_t f = 0; f < mesh.triangles.size(); ++f) {
          const EmitterTriangle t{mesh.triangles[f][0], mesh.triangles[f][1], mesh.triangles[f][2],
                                  mesh.normals[f]};
          for (std::uint32_t k = 0; k < shares[f]; ++k)
            add_emitter_sample(out, index, l, map_to_triangle(t, s[next++]), t.normal, 0.0);
        }
        PHONGCL_CHECK(next == s.size(), "mesh emitter shares do not add up to the sample count");
      }
      // Every point has weight A/M, M only known now (grid and stratified: the sum of k_t^2).
      const std::size_t m = out.samples.size() - first;
      PHONGCL_CHECK(m >= 1, "mesh emitter produced no sample");
      const double w = mesh.total_area / static_cast<double>(m);
      for (std::size_t i = first; i < out.samples.size(); ++i) out.samples[i].intensity = l.radiance * w;
      return static_cast<std::uint32_t>(m);
    }
    default:
      PHONGCL_CHECK(false, "area light with a non-area shape passed the reader");
  }
  return 0;
}

std::uint32_t expand_volume(ExpandedLights& out, std::uint32_t index, const Light& l, SplitMix64& rng) {
  std::vector<glm::dvec3> points;
  if (l.shape == LightShape::box) {
    points = sample_cube(l.sampling, l.samples, rng);
    for (glm::dvec3& p : points) p = l.min + (l.max - l.min) * p;
  } else {
    PHONGCL_CHECK(l.shape == LightShape::sphere, "volume light with a non-volume shape passed the reader");
    points = sample_ball(l.sampling, l.samples, rng);
    for (glm::dvec3& p : points) p = l.center + l.radius * p;
  }
  // A stratified sphere can keep no point at all (k = 1 and the one draw falls outside the ball): the light then
  // has M = 0 samples and contributes nothing, rather than dividing by zero.
  if (points.empty()) return 0;
  const glm::dvec3 intensity = l.intensity / static_cast<double>(points.size());
  for (const glm::dvec3& p : points) {
    LightSample s;
    s.kind = SampleKind::point;
    s.position = p;
    s.intensity = intensity;
    s.inverse_square = true;
    s.light = index;
    out.samples.push_back(s);
  }
  return static_cast<std::uint32_t>(points.size());
}

}  // namespace

DiskFrame disk_frame(const glm::dvec3& n) {
  const glm::dvec3 w = std::abs(n.x) < 0.9 ? glm::dvec3(1.0, 0.0, 0.0) : glm::dvec3(0.0, 1.0, 0.0);
  DiskFrame f;
  f.t = glm::normalize(glm::cross(w, n));
  f.b = glm::cross(n, f.t);
  return f;
}

// Shirley & Chiu, "A low distortion map between disk and square", JGT 2(3), 1997, in the form the contract fixes.
glm::dvec2 concentric_disk(const glm::dvec2& s) {
  const glm::dvec2 a = 2.0 * s - 1.0;
  if (a.x == 0.0 && a.y == 0.0) return glm::dvec2(0.0);
  constexpr double quarter_pi = std::numbers::pi / 4.0;
  double rho, theta;
  if (std::abs(a.x) > std::abs(a.y)) {
    rho = a.x;
    theta = quarter_pi * (a.y / a.x);
  } else {
    rho = a.y;  // a.y != 0 here: |a.y| >= |a.x| and not both zero
    theta = std::numbers::pi / 2.0 - quarter_pi * (a.x / a.y);
  }
  return rho * glm::dvec2(std::cos(theta), std::sin(theta));
}

std::vector<std::uint32_t> emitter_shares(const std::vector<double>& areas, double total_area, std::uint32_t n) {
  PHONGCL_CHECK(total_area > 0.0, "emitter shares need a positive total area");
  std::vector<std::uint32_t> shares(areas.size(), 0);
  std::vector<double> fraction(areas.size(), 0.0);
  std::uint64_t assigned = 0;
  for (std::size_t t = 0; t < areas.size(); ++t) {
    const double exact = static_cast<double>(n) * areas[t] / total_area;
    const double whole = std::floor(exact);
    shares[t] = static_cast<std::uint32_t>(whole);
    fraction[t] = exact - whole;
    assigned += shares[t];
  }
  // Largest fractional parts first, ties to the lower face index (stable order of indices).
  std::vector<std::size_t> order(areas.size());
  std::iota(order.begin(), order.end(), std::size_t{0});
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return fraction[a] > fraction[b]; });
  for (std::size_t r = 0; assigned < n && r < order.size(); ++r, ++assigned) ++shares[order[r]];
  // Rounding in N*A_t/A can, in principle, make the floors overshoot N by one: take it back from the smallest
  // fractional parts (highest face index among ties) so the shares always add up to N exactly.
  for (std::size_t r = order.size(); assigned > n && r > 0; --r)
    if (shares[order[r - 1]] > 0) {
      --shares[order[r - 1]];
      --assigned;
    }
  PHONGCL_CHECK(assigned == n, "emitter shares do not add up to the sample count");
  return shares;
}

ExpandedLights expand_lights(const Scene& scene) {
  ExpandedLights out;
  out.samples_used.reserve(scene.lights.size());
  for (std::size_t li = 0; li < scene.lights.size(); ++li) {
    const Light& l = scene.lights[li];
    const auto index = static_cast<std::uint32_t>(li);
    LightSample s;
    s.light = index;
    std::uint32_t used = 1;
    switch (l.type) {
      case LightType::point:
        s.kind = SampleKind::point;
        s.position = l.position;
        s.intensity = l.intensity;
        s.inverse_square = l.inverse_square;
        out.samples.push_back(s);
        break;
      case LightType::directional:
        s.kind = SampleKind::directional;
        s.intensity = l.intensity;
        s.axis = glm::normalize(l.direction);
        s.inverse_square = false;
        out.samples.push_back(s);
        break;
      case LightType::spot: {
        s.kind = SampleKind::spot;
        s.position = l.position;
        s.intensity = l.intensity;
        s.axis = glm::normalize(l.direction);
        s.inverse_square = true;
        const double to_rad = std::numbers::pi / 180.0;
        s.cos_cutoff = std::cos(l.cutoff * to_rad);
        // soft_edge 0 gives cos_inner == cos_cutoff exactly: the renderer's hard-edge case.
        s.cos_inner = std::cos((l.cutoff - l.soft_edge) * to_rad);
        out.samples.push_back(s);
        break;
      }
      case LightType::area: {
        SplitMix64 rng = light_generator(l.seed, index);
        used = expand_area(out, index, l, rng, scene.file);
        break;
      }
      case LightType::volume: {
        SplitMix64 rng = light_generator(l.seed, index);
        used = expand_volume(out, index, l, rng);
        break;
      }
    }
    out.samples_used.push_back(used);
    const bool square_grid = l.type == LightType::area && l.shape != LightShape::mesh &&
                             (l.sampling == Sampling::grid || l.sampling == Sampling::stratified);
    const auto k = static_cast<std::uint32_t>(std::lround(std::sqrt(static_cast<double>(used))));
    out.grid_k.push_back(square_grid && k * k == used ? k : 0u);
  }
  return out;
}

}  // namespace phongcl
