// Packs a prepared scene into kernel buffers (render/packed_scene.h).
#include "render/packed_scene.h"

#include <algorithm>
#include <cmath>

#include "bvh/bvh4.h"
#include "core/error.h"

namespace phongcl {
namespace {

void store3(float* dst, const glm::dvec3& v) {
  dst[0] = static_cast<float>(v.x);
  dst[1] = static_cast<float>(v.y);
  dst[2] = static_cast<float>(v.z);
}
glm::vec4 to_vec4(const glm::dvec3& v) { return glm::vec4(glm::vec3(v), 0.0f); }
// A world position relative to the origin, rounded to float after the subtraction.
glm::vec3 relative(const glm::dvec3& p, const glm::dvec3& origin) { return glm::vec3(p - origin); }
float max_abs(const glm::vec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }
double max_abs(const glm::dvec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

// Spreads the low 10 bits of v to every third bit (Morton code helper).
std::uint32_t spread_bits(std::uint32_t v) {
  v &= 0x3ffu;
  v = (v | (v << 16)) & 0x030000ffu;
  v = (v | (v << 8)) & 0x0300f00fu;
  v = (v | (v << 4)) & 0x030c30c3u;
  v = (v | (v << 2)) & 0x09249249u;
  return v;
}

}  // namespace

std::vector<std::uint32_t> packet_order(const ExpandedLights& lights) {
  // The samples of each light, in Morton order of their positions within that light's bounds: the 16 samples of a
  // packet then lie close together, so its 16 shadow rays are coherent and visit nearly the same BVH nodes. The
  // order changes only the order of the per-pixel sum, not which samples are used.
  const auto& s = lights.samples;
  std::vector<std::uint32_t> order(s.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  std::size_t begin = 0;
  while (begin < s.size()) {
    std::size_t end = begin;
    glm::dvec3 lo(1e300), hi(-1e300);
    while (end < s.size() && s[end].light == s[begin].light) {
      lo = glm::min(lo, s[end].position);
      hi = glm::max(hi, s[end].position);
      ++end;
    }
    std::vector<std::pair<std::uint32_t, std::uint32_t>> keyed;
    for (std::size_t i = begin; i < end; ++i) {
      std::uint32_t code = 0;
      for (int k = 0; k < 3; ++k) {
        const double extent = hi[k] - lo[k];
        const double u = extent > 0 ? (s[i].position[k] - lo[k]) / extent : 0.0;
        code |= spread_bits(static_cast<std::uint32_t>(std::min(1023.0, std::max(0.0, u * 1023.0)))) << k;
      }
      keyed.emplace_back(code, static_cast<std::uint32_t>(i));
    }
    std::stable_sort(keyed.begin(), keyed.end(),
                     [](const auto& a, const auto& b) { return a.first < b.first; });
    for (std::size_t i = begin; i < end; ++i) order[i] = keyed[i - begin].second;
    begin = end;
  }
  return order;
}

void store_light_lane(std::vector<float>& soa, std::size_t slot, const PclLight& l) {
  PHONGCL_CHECK((slot / PCL_PACKET + 1) * PCL_LF_COUNT * PCL_PACKET <= soa.size(), "store_light_lane: no such chunk");
  float* chunk = &soa[(slot / PCL_PACKET) * PCL_LF_COUNT * PCL_PACKET];
  auto set = [&](int field, float v) { chunk[field * PCL_PACKET + slot % PCL_PACKET] = v; };
  for (int k = 0; k < 3; ++k) {
    set(PCL_LF_PX + k, l.position[k]);
    set(PCL_LF_IR + k, l.intensity[k]);
    set(PCL_LF_AX + k, l.axis[k]);
  }
  set(PCL_LF_CONE_K, l.cone_k);
  set(PCL_LF_CONE_W, l.cone_w);
  set(PCL_LF_CONE_SIGN, (l.flags & PCL_LIGHT_FLAG_WIDE_CONE) ? -1.0f : 1.0f);
  set(PCL_LF_KIND, static_cast<float>(l.kind));
  set(PCL_LF_INVERSE_SQUARE, (l.flags & PCL_LIGHT_FLAG_INVERSE_SQUARE) ? 1.0f : 0.0f);
  set(PCL_LF_TWO_SIDED, (l.flags & PCL_LIGHT_FLAG_TWO_SIDED) ? 1.0f : 0.0f);
  set(PCL_LF_VALID, 1.0f);
}

PclCamera pack_camera(const Camera& c, const glm::dvec3& origin) {
  const glm::dvec3 f = glm::normalize(c.target - c.eye);
  const glm::dvec3 r = glm::normalize(glm::cross(f, c.up));
  const glm::dvec3 u = glm::cross(r, f);
  const double ty = std::tan(glm::radians(c.fov_y) / 2.0);
  const double tx = ty * c.width / c.height;
  PclCamera cam{};
  store3(cam.eye, c.eye - origin);
  store3(cam.forward, f);
  store3(cam.right, r * tx);
  store3(cam.up, u * ty);
  cam.width = static_cast<pcl_uint>(c.width);
  cam.height = static_cast<pcl_uint>(c.height);
  cam.samples = 1;
  cam.sub = 0;
  return cam;
}

std::vector<std::array<glm::vec3, 3>> float_triangles(const SceneGeometry& g, const glm::dvec3& origin) {
  std::vector<std::array<glm::vec3, 3>> out(g.triangles.size());
  for (std::size_t i = 0; i < g.triangles.size(); ++i)
    for (int k = 0; k < 3; ++k) out[i][k] = relative(g.positions[g.triangles[i][k]], origin);
  return out;
}

PackedScene pack_scene(const Scene& scene, const SceneGeometry& g, const ExpandedLights& lights, const Bvh& bvh) {
  PackedScene p;
  p.origin = kernel_origin(scene);
  p.camera = pack_camera(scene.camera, p.origin);
  p.camera.samples = static_cast<pcl_uint>(scene.render.supersampling);
  p.features = scene_features(scene, g, lights);
  p.nodes = bvh.nodes;
  if (p.features.shadows) {
    p.nodes4 = collapse_bvh4(bvh);
    // The packet traversal's leaf stack entries hold the first triangle in 27 bits (kernels/traverse_packet.cl).
    if (g.triangles.size() >= (std::size_t(1) << 27))
      throw InputError("scene has " + std::to_string(g.triangles.size()) +
                       " triangles; the packet kernels take at most 2^27 - 1");
  }
  PHONGCL_CHECK(bvh.triangle_order.size() == g.triangles.size(), "BVH does not cover every triangle");

  p.tri_verts.resize(g.triangles.size() * 3);
  p.triangles.resize(g.triangles.size());
  for (std::size_t i = 0; i < bvh.triangle_order.size(); ++i) {
    const std::uint32_t src = bvh.triangle_order[i];
    const auto& t = g.triangles[src];
    for (int k = 0; k < 3; ++k) p.tri_verts[3 * i + k] = glm::vec4(relative(g.positions[t[k]], p.origin), 0.0f);
    p.triangles[i] = PclTriangle{{t[0], t[1], t[2]}, g.triangle_object[src]};
  }

  PHONGCL_CHECK(g.objects.size() == scene.objects.size(), "pack_scene: one ObjectInfo per scene object");
  for (std::size_t oi = 0; oi < g.objects.size(); ++oi) {
    const ObjectInfo& o = g.objects[oi];
    const Material& m = scene.materials.at(o.material);
    PclObject po{};
    store3(po.ka, m.ka);
    store3(po.kd, m.kd);
    store3(po.ks, m.ks);
    po.shininess = static_cast<float>(m.anisotropic ? m.anisotropy.shininess_u : m.shininess);
    po.shading = o.shading == Shading::flat ? PCL_SHADING_FLAT
                 : o.shading == Shading::gouraud ? PCL_SHADING_GOURAUD : PCL_SHADING_PHONG;
    po.vertex_colors = o.vertex_colors ? 1u : 0u;
    po.anisotropic = m.anisotropic ? 1u : 0u;
    p.objects.push_back(po);
    if (p.features.anisotropy) {
      // docs/FORMAT.md "Anisotropic highlights": a = normalize(M3 axis), M3 the 3x3 part of the object's transform
      // applied as to a direction (not the normals' inverse transpose), in double, then rounded.
      PclAnisotropy pa{};
      if (m.anisotropic) {
        // Scaled to a largest component of 1 before and after M3, so that no scale in the format's range can
        // underflow or overflow the vector before it is normalised.
        const glm::dvec3 axis = m.anisotropy.axis / max_abs(m.anisotropy.axis);
        const glm::dvec3 a = glm::dmat3(scene.objects[oi].transform.matrix()) * axis;
        store3(pa.axis, glm::normalize(a / max_abs(a)));
        pa.shininess_v = static_cast<float>(m.anisotropy.shininess_v);
      }
      p.anisotropy.push_back(pa);
    }
  }

  // Positions with, in w, the largest coordinate magnitude over the vertex's fan (its triangles' vertices): the
  // shadow-ray offset of gouraud's vertex rays scales with it (kernels/offset.cl).
  p.positions.reserve(g.positions.size());
  std::vector<float> own(g.positions.size());
  for (std::size_t i = 0; i < g.positions.size(); ++i) {
    const glm::vec3 r = relative(g.positions[i], p.origin);
    own[i] = max_abs(r);
    p.positions.emplace_back(r, own[i]);
  }
  for (const auto& t : g.triangles) {
    const float m = std::max({own[t[0]], own[t[1]], own[t[2]]});
    for (std::uint32_t v : t) p.positions[v].w = std::max(p.positions[v].w, m);
  }
  if (p.features.phong_shading || p.features.gouraud) {
    p.normals.reserve(g.normals.size());
    for (const auto& n : g.normals) p.normals.push_back(to_vec4(n));
  }
  if (p.features.vertex_colors) {
    p.colors.reserve(g.colors.size());
    for (const auto& c : g.colors) p.colors.push_back(to_vec4(c));
  }

  if (p.features.gouraud) {
    p.gouraud_slot.assign(g.positions.size(), ~0u);
    for (std::size_t oi = 0; oi < g.objects.size(); ++oi) {
      const ObjectInfo& o = g.objects[oi];
      if (o.shading != Shading::gouraud) continue;
      for (std::uint32_t t = o.first_triangle; t < o.first_triangle + o.triangle_count; ++t)
        for (std::uint32_t v : g.triangles[t])
          if (p.gouraud_slot[v] == ~0u) {
            p.gouraud_slot[v] = static_cast<std::uint32_t>(p.gouraud_vertices.size());
            p.gouraud_vertices.push_back(v);
            p.gouraud_vertex_object.push_back(static_cast<std::uint32_t>(oi));
          }
    }
  }

  p.lights.reserve(lights.samples.size());
  for (std::uint32_t index : packet_order(lights)) {
    const LightSample& s = lights.samples[index];
    PclLight l{};
    store3(l.position, s.kind == SampleKind::directional ? s.position : s.position - p.origin);
    store3(l.intensity, s.intensity);
    store3(l.axis, s.axis);
    l.kind = static_cast<pcl_uint>(s.kind);
    l.flags = (s.inverse_square ? PCL_LIGHT_FLAG_INVERSE_SQUARE : 0u) | (s.two_sided ? PCL_LIGHT_FLAG_TWO_SIDED : 0u);
    if (s.kind == SampleKind::spot) {
      // The cone in half-angle form (kernels/lighting.cl spot_factor, docs/ROBUSTNESS.md): c >= cos(cutoff) is
      // |u - a|^2 <= 2(1 - cos cutoff) for a narrow cone, |u + a|^2 >= 2(1 + cos cutoff) for a wide one; the
      // constants come from the double cosines, where 1 -+ cos keeps 8 digits even at 0.01 or 179.99 degrees.
      const bool wide = s.cos_cutoff < 0.0;
      l.cone_k = static_cast<float>(wide ? 2.0 * (1.0 + s.cos_cutoff) : 2.0 * (1.0 - s.cos_cutoff));
      l.cone_w = static_cast<float>(2.0 * (s.cos_inner - s.cos_cutoff));
      if (wide) {
        store3(l.axis, -s.axis);
        l.flags |= PCL_LIGHT_FLAG_WIDE_CONE;
      }
    }
    p.lights.push_back(l);
  }
  p.light_chunks = static_cast<std::uint32_t>((p.lights.size() + PCL_PACKET - 1) / PCL_PACKET);
  p.light_soa.assign(static_cast<std::size_t>(p.light_chunks) * PCL_LF_COUNT * PCL_PACKET, 0.0f);
  for (std::size_t i = 0; i < p.lights.size(); ++i) store_light_lane(p.light_soa, i, p.lights[i]);
  p.ambient = to_vec4(scene.render.ambient);
  p.background = to_vec4(scene.render.background);
  return p;
}

}  // namespace phongcl
