// The packet kernel's direct lighting (kernels/lighting.cl, docs/FORMAT.md "Shading", "Lights") written
// again in float C++ for the CPU peers of `phongcl bench` (bench/embree_peer.h): the same light chunks of 16, the
// same per-lane terms and culling, the same shadow packets (one origin per side of the surface, 16 lanes) and the
// same fixed-order lane sum. Visibility is a callback, so one routine both renders with Embree and lists the exact
// shadow rays the kernel traces. Not a reference (host/reference/ is): the peers compare speed on the same work.
#pragma once
#include <array>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <glm/glm.hpp>
#include <vector>

#include "render/packed_scene.h"

namespace phongcl {

// Up to 16 shadow rays from one origin (the kernel's RayPacket): lane i is live when bit i of `mask` is set; a
// hit needs 0 < t < tmax along o + t d (d unnormalised: light - o, or the unit direction for directional lights).
struct ShadowPacket {
  float o[3];
  std::uint32_t mask = 0;
  alignas(64) float dx[PCL_PACKET], dy[PCL_PACKET], dz[PCL_PACKET], tmax[PCL_PACKET];
};

// What the shade kernel knows at a point: P, the unit shading normal N and unit geometric normal Ng (facing the
// viewer), the unit view vector V, the shadow origins on each side of the surface, and the material; for an
// anisotropic one (kernels/shading_point.cl) the tangent frame T, B of N and shininess_v (shininess is then u's).
struct ShadingPoint {
  glm::vec3 P, N, Ng, V, origin_front, origin_back, kd, ks;
  float shininess = 1.0f;
  bool anisotropic = false;
  glm::vec3 T{0.0f}, B{0.0f};
  float shininess_v = 1.0f;
};

// kernels/anisotropy.cl anisotropic_frame and anisotropic_exponent, in the same float operations.
inline void anisotropic_frame(glm::vec3 a, glm::vec3 N, glm::vec3& T, glm::vec3& B) {
  const float an = a.x * N.x + a.y * N.y + a.z * N.z;
  const glm::vec3 t(a.x - an * N.x, a.y - an * N.y, a.z - an * N.z);
  const float len = std::sqrt(t.x * t.x + t.y * t.y + t.z * t.z);
  if (len > 1e-6f) {
    T = t / len;
    B = glm::cross(N, T);
  } else {
    T = B = glm::vec3(0.0f);
  }
}
inline float anisotropic_exponent(float t, float b, float su, float sv) {
  const float q = t * t + b * b;
  return su + (sv - su) * (q > 0.0f ? b * b / q : 0.5f);
}

// kernels/shading_point.cl: the material of object `object` at p (p.N set): ks, shininess and, in scenes with
// anisotropy, the tangent frame of N.
inline void set_material(ShadingPoint& p, const PackedScene& s, std::uint32_t object) {
  const PclObject& ob = s.objects[object];
  p.ks = {ob.ks[0], ob.ks[1], ob.ks[2]};
  p.shininess = ob.shininess;
  p.anisotropic = s.features.anisotropy && ob.anisotropic != 0;
  p.T = p.B = glm::vec3(0.0f);
  p.shininess_v = p.shininess;
  if (p.anisotropic) {
    const PclAnisotropy& an = s.anisotropy[object];
    p.shininess_v = an.shininess_v;
    anisotropic_frame({an.axis[0], an.axis[1], an.axis[2]}, p.N, p.T, p.B);
  }
}

// kernels/offset.cl, bit for bit: p moved along n by 2^-18 m, m the offset magnitude of the vertices it came from.
inline glm::vec3 offset_ray_origin(glm::vec3 p, glm::vec3 n, float m) {
  const float e = 0x1p-18f * m;
  return {p.x + e * n.x, p.y + e * n.y, p.z + e * n.z};
}

// Direct lighting at a point (ambient excluded), as kernels/lighting.cl's direct_lighting(). `occluded(packet)` returns the mask of
// the packet's lanes that are blocked; *shadow_rays counts the rays asked for.
template <class Occluded>
glm::vec3 cpu_direct_lighting(const PackedScene& s, const ShadingPoint& p, Occluded&& occluded,
                              std::uint64_t* shadow_rays) {
  const KernelFeatures& f = s.features;
  float acc_r[PCL_PACKET] = {}, acc_g[PCL_PACKET] = {}, acc_b[PCL_PACKET] = {};
  const bool has_specular = f.specular && (p.ks.x != 0.0f || p.ks.y != 0.0f || p.ks.z != 0.0f);
  float lx[PCL_PACKET], ly[PCL_PACKET], lz[PCL_PACKET], k[PCL_PACKET], scale[PCL_PACKET];
  for (std::uint32_t c = 0; c < s.light_chunks; ++c) {
    const float* chunk = &s.light_soa[static_cast<std::size_t>(c) * PCL_LF_COUNT * PCL_PACKET];
    auto lf = [&](int field, int i) { return chunk[field * PCL_PACKET + i]; };
    std::uint32_t active = 0, front = 0;
    for (int i = 0; i < PCL_PACKET; ++i) {
      const float dx = lf(PCL_LF_PX, i) - p.P.x, dy = lf(PCL_LF_PY, i) - p.P.y, dz = lf(PCL_LF_PZ, i) - p.P.z;
      const float r2 = dx * dx + dy * dy + dz * dz;
      const float r = std::sqrt(r2);
      const float ax = lf(PCL_LF_AX, i), ay = lf(PCL_LF_AY, i), az = lf(PCL_LF_AZ, i);
      const float kind = lf(PCL_LF_KIND, i);
      const bool directional = f.has_directional && kind == static_cast<float>(PCL_LIGHT_DIRECTIONAL);
      lx[i] = directional ? -ax : dx / r;
      ly[i] = directional ? -ay : dy / r;
      lz[i] = directional ? -az : dz / r;
      k[i] = p.N.x * lx[i] + p.N.y * ly[i] + p.N.z * lz[i];
      float sc = 1.0f;
      if (f.has_spot && kind == static_cast<float>(PCL_LIGHT_SPOT)) {  // the half-angle form of lighting.cl
        const float ex = lx[i] + ax, ey = ly[i] + ay, ez = lz[i] + az;
        const float m = lf(PCL_LF_CONE_SIGN, i) * (lf(PCL_LF_CONE_K, i) - (ex * ex + ey * ey + ez * ez));
        const float w = lf(PCL_LF_CONE_W, i);
        const float t = std::min(std::max(m / (w <= 0.0f ? 1.0f : w), 0.0f), 1.0f);
        sc = w <= 0.0f ? (m >= 0.0f ? 1.0f : 0.0f) : t * t * (3.0f - 2.0f * t);
      }
      if (f.has_emitter && kind == static_cast<float>(PCL_LIGHT_EMITTER)) {
        const float cl = -(ax * lx[i] + ay * ly[i] + az * lz[i]);
        sc = lf(PCL_LF_TWO_SIDED, i) != 0.0f ? std::fabs(cl) : cl;
      }
      const bool on = lf(PCL_LF_VALID, i) != 0.0f && k[i] > 0.0f && sc > 0.0f;
      scale[i] = lf(PCL_LF_INVERSE_SQUARE, i) != 0.0f ? sc / r2 : sc;
      active |= on ? 1u << i : 0u;
      front |= (p.Ng.x * lx[i] + p.Ng.y * ly[i] + p.Ng.z * lz[i]) >= 0.0f ? 1u << i : 0u;
    }
    if (active == 0) continue;
    if (f.shadows) {
      *shadow_rays += static_cast<std::uint32_t>(__builtin_popcount(active));
      const std::uint32_t sides[2] = {active & front, active & ~front};
      const glm::vec3 origins[2] = {p.origin_front, p.origin_back};
      for (int side = 0; side < 2; ++side) {
        if (sides[side] == 0) continue;
        ShadowPacket pk;
        pk.o[0] = origins[side].x;
        pk.o[1] = origins[side].y;
        pk.o[2] = origins[side].z;
        pk.mask = sides[side];
        for (int i = 0; i < PCL_PACKET; ++i) {
          const bool directional = f.has_directional && lf(PCL_LF_KIND, i) == static_cast<float>(PCL_LIGHT_DIRECTIONAL);
          pk.dx[i] = directional ? lx[i] : lf(PCL_LF_PX, i) - pk.o[0];
          pk.dy[i] = directional ? ly[i] : lf(PCL_LF_PY, i) - pk.o[1];
          pk.dz[i] = directional ? lz[i] : lf(PCL_LF_PZ, i) - pk.o[2];
          pk.tmax[i] = directional ? INFINITY : 1.0f - 1e-4f;
        }
        active &= ~occluded(pk);
      }
    }
    for (int i = 0; i < PCL_PACKET; ++i) {
      if (!(active & (1u << i))) continue;
      const float diffuse = k[i] * scale[i];
      float spec = 0.0f;
      if (has_specular) {
        float sp, e = p.shininess;
        if (p.anisotropic) {  // lighting.cl: Blinn's N.H, the exponent from the unnormalised h = l + v
          const float hx = lx[i] + p.V.x, hy = ly[i] + p.V.y, hz = lz[i] + p.V.z;
          const float hl = std::sqrt(hx * hx + hy * hy + hz * hz);
          sp = hl == 0.0f ? 0.0f : std::max(0.0f, (p.N.x * hx + p.N.y * hy + p.N.z * hz) / hl);
          e = anisotropic_exponent(p.T.x * hx + p.T.y * hy + p.T.z * hz, p.B.x * hx + p.B.y * hy + p.B.z * hz,
                                   p.shininess, p.shininess_v);
        } else if (f.blinn) {
          const float hx = lx[i] + p.V.x, hy = ly[i] + p.V.y, hz = lz[i] + p.V.z;
          const float hl = std::sqrt(hx * hx + hy * hy + hz * hz);
          sp = hl == 0.0f ? 0.0f : std::max(0.0f, (p.N.x * hx + p.N.y * hy + p.N.z * hz) / hl);
        } else {
          const float rx = 2.0f * k[i] * p.N.x - lx[i], ry = 2.0f * k[i] * p.N.y - ly[i],
                      rz = 2.0f * k[i] * p.N.z - lz[i];
          sp = std::max(0.0f, p.V.x * rx + p.V.y * ry + p.V.z * rz);
        }
        spec = std::exp2(e * std::log2(sp)) * scale[i];  // spec_power()
      }
      acc_r[i] += lf(PCL_LF_IR, i) * (p.kd.x * diffuse + p.ks.x * spec);
      acc_g[i] += lf(PCL_LF_IG, i) * (p.kd.y * diffuse + p.ks.y * spec);
      acc_b[i] += lf(PCL_LF_IB, i) * (p.kd.z * diffuse + p.ks.z * spec);
    }
  }
  // The kernel's fixed-order reduction: halves added pairwise, 16 -> 8 -> 4 -> 2 -> 1.
  for (int w = PCL_PACKET / 2; w >= 1; w /= 2)
    for (int i = 0; i < w; ++i) {
      acc_r[i] += acc_r[i + w];
      acc_g[i] += acc_g[i + w];
      acc_b[i] += acc_b[i + w];
    }
  return {acc_r[0], acc_g[0], acc_b[0]};
}

}  // namespace phongcl

namespace phongcl {

inline glm::vec3 load3(const float* v) {
  return {v[0], v[1], v[2]};
}
inline glm::vec3 unit(glm::vec3 v) {
  return v / std::sqrt(glm::dot(v, v));
}

// The gouraud_vertices kernel for gouraud vertex i: the lighting of the front (vertex normal) and back (negated)
// sides, or w = -1 in both for a zero vertex normal.
template <class Occluded>
std::array<glm::vec4, 2> cpu_gouraud_vertex(const PackedScene& s, std::size_t i, Occluded&& occluded,
                                            std::uint64_t* shadow_rays) {
  const std::uint32_t v = s.gouraud_vertices[i];
  const std::uint32_t object = s.gouraud_vertex_object[i];
  const PclObject& ob = s.objects[object];
  const glm::vec3 P(s.positions[v]), n(s.normals[v]);
  const float m = s.positions[v].w;
  if (!(glm::dot(n, n) > 0.0f)) return {glm::vec4(0, 0, 0, -1), glm::vec4(0, 0, 0, -1)};
  ShadingPoint p;
  p.P = P;
  p.V = unit(load3(s.camera.eye) - P);
  p.kd = (s.features.vertex_colors && ob.vertex_colors) ? glm::vec3(s.colors[v]) : load3(ob.kd);
  p.N = p.Ng = n;
  set_material(p, s, object);
  p.origin_front = p.origin_back = offset_ray_origin(P, n, m);
  const glm::vec3 front = cpu_direct_lighting(s, p, occluded, shadow_rays);
  p.N = p.Ng = -n;
  set_material(p, s, object);
  p.origin_front = p.origin_back = offset_ray_origin(P, -n, m);
  const glm::vec3 back = cpu_direct_lighting(s, p, occluded, shadow_rays);
  return {glm::vec4(front, 0.0f), glm::vec4(back, 0.0f)};
}

// The shade kernel for one primary hit: background on a miss, else ambient plus direct lighting (per pixel, or
// from the gouraud vertex results, 2 per gouraud vertex).
template <class Occluded>
glm::vec3 cpu_shade(const PackedScene& s, const PclHit& h, const std::vector<glm::vec4>& gouraud_light,
                    Occluded&& occluded, std::uint64_t* shadow_rays) {
  if (h.position[3] == 0.0f) return glm::vec3(s.background);
  const PclObject& ob = s.objects[h.object];
  const PclTriangle& t = s.triangles[h.triangle];
  const glm::vec3 b = load3(h.bary), eye = load3(s.camera.eye);
  const bool back = h.bary[3] != 0.0f;
  ShadingPoint p;
  p.P = load3(h.position);
  p.N = load3(h.normal);
  p.Ng = load3(h.geometric);
  glm::vec3 ka = load3(ob.ka);
  p.kd = load3(ob.kd);
  set_material(p, s, h.object);
  const bool colours = s.features.vertex_colors && ob.vertex_colors;
  if (colours) {
    p.kd = b.x * glm::vec3(s.colors[t.v[0]]) + b.y * glm::vec3(s.colors[t.v[1]]) + b.z * glm::vec3(s.colors[t.v[2]]);
    ka = p.kd;
  }
  glm::vec3 c(0.0f);
  if (s.features.gouraud && ob.shading == PCL_SHADING_GOURAUD) {
    for (int k = 0; k < 3; ++k) {
      const std::uint32_t v = t.v[k];
      const glm::vec4 g = gouraud_light[2 * s.gouraud_slot[v] + (back ? 1 : 0)];
      glm::vec3 lk(g);
      if (g.w < 0.0f) {  // zero vertex normal: lit with the hit face's geometric normal
        ShadingPoint pv = p;
        pv.P = glm::vec3(s.positions[v]);
        pv.N = p.Ng;
        set_material(pv, s, h.object);
        pv.V = unit(eye - pv.P);
        if (colours) pv.kd = glm::vec3(s.colors[v]);
        pv.origin_front = pv.origin_back = offset_ray_origin(pv.P, p.Ng, s.positions[v].w);
        lk = cpu_direct_lighting(s, pv, occluded, shadow_rays);
      }
      c += b[k] * lk;
    }
  } else {
    p.V = unit(eye - p.P);
    p.origin_front = offset_ray_origin(p.P, p.Ng, h.geometric[3]);
    p.origin_back = offset_ray_origin(p.P, -p.Ng, h.geometric[3]);
    c = cpu_direct_lighting(s, p, occluded, shadow_rays);
  }
  return c + ka * glm::vec3(s.ambient);
}

}  // namespace phongcl
