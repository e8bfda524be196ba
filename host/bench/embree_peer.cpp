// The Embree 3 peers of `phongcl bench` (bench/embree_peer.h).
#include "bench/embree_peer.h"

#include "core/error.h"

#ifndef PHONGCL_HAVE_EMBREE

namespace phongcl {
bool embree_available() {
  return false;
}
EmbreeRender embree_render(const PackedScene&, int) {
  throw UsageError("--peer embree-render: this phongcl was built without Embree (install libembree-dev, rebuild)");
}
ShadowRayTiming embree_shadow_rays(ClRenderer&, const PackedScene&, const std::vector<PclHit>&, int) {
  throw UsageError("--peer embree: this phongcl was built without Embree (install libembree-dev, rebuild)");
}
}  // namespace phongcl

#else

#include <embree3/rtcore.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstring>
#include <thread>

#include "bench/cpu_lighting.h"

namespace phongcl {
namespace {

using Clock = std::chrono::steady_clock;
double seconds_since(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// One Embree device and scene of the packed triangles (BVH leaf order, so primID is the kernel's triangle index).
class EmbreeScene {
 public:
  EmbreeScene(const PackedScene& s, int threads) {
    device_ = rtcNewDevice(("threads=" + std::to_string(threads)).c_str());
    if (!device_)
      throw DeviceError("Embree: rtcNewDevice failed (error " + std::to_string(rtcGetDeviceError(nullptr)) + ")");
    scene_ = rtcNewScene(device_);
    const std::size_t n = s.tri_verts.size() / 3;
    RTCGeometry g = rtcNewGeometry(device_, RTC_GEOMETRY_TYPE_TRIANGLE);
    auto* v = static_cast<float*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_VERTEX, 0, RTC_FORMAT_FLOAT3, 3 * sizeof(float), 3 * n));
    auto* idx = static_cast<unsigned*>(
        rtcSetNewGeometryBuffer(g, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3, 3 * sizeof(unsigned), n));
    for (std::size_t i = 0; i < 3 * n; ++i) {
      for (int k = 0; k < 3; ++k) v[3 * i + k] = s.tri_verts[i][k];
      idx[i] = static_cast<unsigned>(i);
    }
    rtcCommitGeometry(g);
    rtcAttachGeometry(scene_, g);
    rtcReleaseGeometry(g);
  }
  ~EmbreeScene() {
    rtcReleaseScene(scene_);
    rtcReleaseDevice(device_);
  }
  EmbreeScene(const EmbreeScene&) = delete;
  EmbreeScene& operator=(const EmbreeScene&) = delete;

  void commit() {
    rtcCommitScene(scene_);
    if (rtcGetDeviceError(device_) != RTC_ERROR_NONE) throw DeviceError("Embree: rtcCommitScene failed");
  }
  RTCScene get() const { return scene_; }

 private:
  RTCDevice device_ = nullptr;
  RTCScene scene_ = nullptr;
};

// Runs fn(thread, begin, end) over [0, n) in blocks handed out dynamically to `threads` threads.
template <class F>
void parallel_blocks(std::size_t n, std::size_t block, int threads, F&& fn) {
  std::atomic<std::size_t> next{0};
  auto worker = [&](int t) {
    for (;;) {
      const std::size_t b = next.fetch_add(block);
      if (b >= n) return;
      fn(t, b, std::min(n, b + block));
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(worker, t);
  worker(0);
  for (auto& th : pool) th.join();
}

RTCIntersectContext coherent_context() {
  RTCIntersectContext ctx;
  rtcInitIntersectContext(&ctx);
  ctx.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  return ctx;
}

void fill_ray16(const ShadowPacket& pk, RTCRay16& r, int* valid) {
  for (int i = 0; i < PCL_PACKET; ++i) {
    r.org_x[i] = pk.o[0];
    r.org_y[i] = pk.o[1];
    r.org_z[i] = pk.o[2];
    r.tnear[i] = 0.0f;
    r.dir_x[i] = pk.dx[i];
    r.dir_y[i] = pk.dy[i];
    r.dir_z[i] = pk.dz[i];
    r.time[i] = 0.0f;
    r.tfar[i] = pk.tmax[i];
    r.mask[i] = ~0u;
    r.id[i] = static_cast<unsigned>(i);
    r.flags[i] = 0;
    valid[i] = (pk.mask >> i) & 1u ? -1 : 0;
  }
}

// Embree marks an occluded ray by setting tfar to -inf.
std::uint32_t blocked_mask16(const RTCRay16& r, std::uint32_t mask) {
  std::uint32_t m = 0;
  for (int i = 0; i < PCL_PACKET; ++i)
    if (((mask >> i) & 1u) && r.tfar[i] == -INFINITY) m |= 1u << i;
  return m;
}

std::uint32_t occluded16(RTCScene scene, const ShadowPacket& pk) {
  alignas(64) RTCRay16 r;
  alignas(64) int valid[PCL_PACKET];
  fill_ray16(pk, r, valid);
  RTCIntersectContext ctx = coherent_context();
  rtcOccluded16(valid, scene, &ctx, &r);
  return blocked_mask16(r, pk.mask);
}

// The shade kernel's camera ray for sub-sample `sub` (j k + i; 0 without supersampling) of pixel (x, y)
// (kernels/phongcl.cl camera_direction: the pixel (k x + i, k y + j) of the image k times as large).
glm::vec3 camera_direction(const PclCamera& c, std::uint32_t x, std::uint32_t y, std::uint32_t sub) {
  const std::uint32_t k = c.samples;
  const float sx = 2.0f * (static_cast<float>(k * x + sub % k) + 0.5f) / static_cast<float>(k * c.width) - 1.0f;
  const float sy = 1.0f - 2.0f * (static_cast<float>(k * y + sub / k) + 0.5f) / static_cast<float>(k * c.height);
  return unit(load3(c.forward) + sx * load3(c.right) + sy * load3(c.up));
}

float max_abs(const glm::vec3& v) { return std::max({std::fabs(v.x), std::fabs(v.y), std::fabs(v.z)}); }

// The primary_hits kernel's hit record from an Embree closest hit.
PclHit hit_record(const PackedScene& s, const RTCRayHit& rh) {
  PclHit h{};
  if (rh.hit.geomID == RTC_INVALID_GEOMETRY_ID) return h;  // position[3] == 0: a miss
  const std::uint32_t tri = rh.hit.primID;
  const glm::vec3 v0(s.tri_verts[3 * tri]), v1(s.tri_verts[3 * tri + 1]), v2(s.tri_verts[3 * tri + 2]);
  const glm::vec3 b(1.0f - rh.hit.u - rh.hit.v, rh.hit.u, rh.hit.v);
  const glm::vec3 P = b.x * v0 + b.y * v1 + b.z * v2;
  glm::vec3 Ng = unit(glm::cross(v1 - v0, v2 - v0));
  const glm::vec3 V = unit(load3(s.camera.eye) - P);
  const bool back = glm::dot(Ng, V) < 0.0f;
  if (back) Ng = -Ng;
  const PclTriangle& t = s.triangles[tri];
  glm::vec3 N = Ng;
  if (s.features.phong_shading && s.objects[t.object].shading == PCL_SHADING_PHONG) {
    glm::vec3 n =
        b.x * glm::vec3(s.normals[t.v[0]]) + b.y * glm::vec3(s.normals[t.v[1]]) + b.z * glm::vec3(s.normals[t.v[2]]);
    const float n2 = glm::dot(n, n);
    if (n2 > 0.0f && std::isfinite(n2)) N = back ? -(n / std::sqrt(n2)) : n / std::sqrt(n2);
  }
  for (int k = 0; k < 3; ++k) {
    h.position[k] = P[k];
    h.normal[k] = N[k];
    h.geometric[k] = Ng[k];
    h.geometric[3] = std::max({max_abs(v0), max_abs(v1), max_abs(v2)});  // the offset magnitude (offset.cl)
    h.bary[k] = b[k];
  }
  h.position[3] = 1.0f;
  h.bary[3] = back ? 1.0f : 0.0f;
  h.triangle = tri;
  h.object = t.object;
  return h;
}

}  // namespace

bool embree_available() {
  return true;
}

EmbreeRender embree_render(const PackedScene& s, int threads) {
  EmbreeScene es(s, threads);
  EmbreeRender out;
  const auto t0 = Clock::now();
  es.commit();
  out.commit_seconds = seconds_since(t0);
  const RTCScene scene = es.get();
  std::vector<std::uint64_t> rays(threads, 0);
  auto occluded = [scene](const ShadowPacket& pk) { return occluded16(scene, pk); };

  std::vector<glm::vec4> gouraud(2 * s.gouraud_vertices.size());
  parallel_blocks(s.gouraud_vertices.size(), 64, threads, [&](int t, std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i) {
      const auto g = cpu_gouraud_vertex(s, i, occluded, &rays[t]);
      gouraud[2 * i] = g[0];
      gouraud[2 * i + 1] = g[1];
    }
  });

  const std::uint32_t W = s.camera.width, H = s.camera.height, tile = 8;
  const std::uint32_t subsamples = s.features.supersampling ? s.camera.samples * s.camera.samples : 1;
  const std::uint32_t tiles_x = (W + tile - 1) / tile, tiles_y = (H + tile - 1) / tile;
  out.image = Image(static_cast<int>(W), static_cast<int>(H));
  parallel_blocks(static_cast<std::size_t>(tiles_x) * tiles_y, 1, threads, [&](int t, std::size_t b, std::size_t) {
    const std::uint32_t tx = static_cast<std::uint32_t>(b % tiles_x) * tile,
                        ty = static_cast<std::uint32_t>(b / tiles_x) * tile;
    for (std::uint32_t y = ty; y < std::min(H, ty + tile); ++y)
      for (std::uint32_t x = tx; x < std::min(W, tx + tile); ++x) {
        // Supersampling as the kernels do it: the sub-samples summed in order j k + i, then divided by k^2.
        glm::vec3 sum(0.0f);
        for (std::uint32_t sub = 0; sub < subsamples; ++sub) {
          RTCRayHit rh{};
          const glm::vec3 d = camera_direction(s.camera, x, y, sub);
          rh.ray.org_x = s.camera.eye[0];
          rh.ray.org_y = s.camera.eye[1];
          rh.ray.org_z = s.camera.eye[2];
          rh.ray.dir_x = d.x;
          rh.ray.dir_y = d.y;
          rh.ray.dir_z = d.z;
          rh.ray.tnear = 0.0f;
          rh.ray.tfar = INFINITY;
          rh.ray.mask = ~0u;
          rh.hit.geomID = RTC_INVALID_GEOMETRY_ID;
          RTCIntersectContext ctx;
          rtcInitIntersectContext(&ctx);
          rtcIntersect1(scene, &ctx, &rh);
          sum += cpu_shade(s, hit_record(s, rh), gouraud, occluded, &rays[t]);
        }
        const glm::vec3 c = subsamples > 1 ? sum / static_cast<float>(subsamples) : sum;
        for (int k = 0; k < 3; ++k)
          out.image.pixel(static_cast<int>(x), static_cast<int>(y))[k] = std::isfinite(c[k]) ? c[k] : 0.0f;
      }
  });
  out.seconds = seconds_since(t0);
  out.primary_rays = static_cast<std::uint64_t>(W) * H * subsamples;
  for (auto r : rays) out.shadow_rays += r;
  return out;
}

ShadowRayTiming embree_shadow_rays(ClRenderer& renderer, const PackedScene& s, const std::vector<PclHit>& hits,
                                   int threads) {
  EmbreeScene es(s, threads);
  es.commit();
  const RTCScene scene = es.get();
  ShadowRayTiming r;
  std::uint64_t counted = 0;

  // The gouraud stage's vertex rays first (and the zero-normal markers the shade stage reads), then the rays of
  // each chunk of rows, as the kernels trace them.
  std::vector<glm::vec4> gouraud(2 * s.gouraud_vertices.size());
  std::vector<ShadowPacket> packets;
  auto record = [&packets](const ShadowPacket& pk) {
    packets.push_back(pk);
    return 0u;
  };
  for (std::size_t i = 0; i < s.gouraud_vertices.size(); ++i) {
    const auto g = cpu_gouraud_vertex(s, i, record, &counted);
    gouraud[2 * i] = g[0];
    gouraud[2 * i + 1] = g[1];
  }
  const std::size_t W = s.camera.width, H = s.camera.height;
  // About 1.3 KB per packet in flight (the packets, the kernel's copy, Embree's rays): chunks of ~256 MB.
  const std::size_t per_row = std::max<std::size_t>(1, W * 2 * std::max<std::uint32_t>(1, s.light_chunks) * 1300);
  const std::size_t chunk_rows = std::max<std::size_t>(1, (std::size_t(256) << 20) / per_row);
  std::vector<std::vector<ShadowPacket> > per_thread(threads);

  for (std::size_t row0 = 0; row0 < H; row0 += chunk_rows) {
    const std::size_t rows = std::min(chunk_rows, H - row0);
    // Generation (untimed): each thread lists the packets of a contiguous run of pixels, joined in pixel order.
    const std::size_t n_pix = rows * W, per = (n_pix + threads - 1) / threads;
    std::vector<std::uint64_t> counts(threads, 0);
    std::vector<std::thread> pool;
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        per_thread[t].clear();
        auto rec = [&](const ShadowPacket& pk) {
          per_thread[t].push_back(pk);
          return 0u;
        };
        for (std::size_t i = t * per; i < std::min(n_pix, (t + 1) * per); ++i)
          cpu_shade(s, hits[row0 * W + i], gouraud, rec, &counts[t]);
      });
    for (auto& th : pool) th.join();
    for (int t = 0; t < threads; ++t) {
      packets.insert(packets.end(), per_thread[t].begin(), per_thread[t].end());
      counted += counts[t];
    }
    const std::size_t n = packets.size();

    // The shipping packet kernel on the same packets.
    std::vector<glm::vec4> origins(n), lanes(n * PCL_PACKET);
    for (std::size_t p = 0; p < n; ++p) {
      float m;
      std::memcpy(&m, &packets[p].mask, 4);
      origins[p] = glm::vec4(packets[p].o[0], packets[p].o[1], packets[p].o[2], m);
      for (int i = 0; i < PCL_PACKET; ++i)
        lanes[p * PCL_PACKET + i] = glm::vec4(packets[p].dx[i], packets[p].dy[i], packets[p].dz[i], packets[p].tmax[i]);
    }
    const PacketTrace kt = renderer.occluded_packets(s, origins, lanes);
    r.kernel_seconds += kt.seconds;

    // rtcOccluded16, one packet per call, blocks of 256 packets filled untimed and traced timed; each thread sums
    // its own time, and the chunk takes the busiest thread.
    std::vector<std::uint32_t> b16(n), b1m(n, 0);
    std::vector<double> busy(threads, 0.0);
    constexpr std::size_t block = 256;
    std::vector<std::vector<RTCRay16> > ray_blocks(threads, std::vector<RTCRay16>(block));
    struct alignas(64) Valid {  // Embree reads the valid masks of a packet call as aligned vectors
      int lane[PCL_PACKET];
    };
    std::vector<std::vector<Valid> > valid_blocks(threads, std::vector<Valid>(block));
    parallel_blocks(n, block, threads, [&](int t, std::size_t b, std::size_t e) {
      RTCRay16* ray = ray_blocks[t].data();
      auto* valid = valid_blocks[t].data();
      for (std::size_t p = b; p < e; ++p) fill_ray16(packets[p], ray[p - b], valid[p - b].lane);
      RTCIntersectContext ctx = coherent_context();
      const auto t0 = Clock::now();
      for (std::size_t p = b; p < e; ++p) rtcOccluded16(valid[p - b].lane, scene, &ctx, &ray[p - b]);
      busy[t] += seconds_since(t0);
      for (std::size_t p = b; p < e; ++p) b16[p] = blocked_mask16(ray[p - b], packets[p].mask);
    });
    r.embree16_seconds += *std::max_element(busy.begin(), busy.end());

    // rtcOccluded1M: each thread's share of the chunk as one stream of single rays (Morton-ordered per pixel).
    std::fill(busy.begin(), busy.end(), 0.0);
    const std::size_t share = (n + threads - 1) / threads;
    pool.clear();
    for (int t = 0; t < threads; ++t)
      pool.emplace_back([&, t] {
        const std::size_t b = t * share, e = std::min(n, (t + 1) * share);
        if (b >= e) return;
        std::vector<RTCRay> rays;
        std::vector<std::pair<std::size_t, int> > lane_of;
        for (std::size_t p = b; p < e; ++p)
          for (int i = 0; i < PCL_PACKET; ++i) {
            if (!((packets[p].mask >> i) & 1u)) continue;
            RTCRay ray{};
            ray.org_x = packets[p].o[0];
            ray.org_y = packets[p].o[1];
            ray.org_z = packets[p].o[2];
            ray.dir_x = packets[p].dx[i];
            ray.dir_y = packets[p].dy[i];
            ray.dir_z = packets[p].dz[i];
            ray.tnear = 0.0f;
            ray.tfar = packets[p].tmax[i];
            ray.mask = ~0u;
            rays.push_back(ray);
            lane_of.emplace_back(p, i);
          }
        RTCIntersectContext ctx = coherent_context();
        const auto t0 = Clock::now();
        rtcOccluded1M(scene, &ctx, rays.data(), static_cast<unsigned>(rays.size()), sizeof(RTCRay));
        busy[t] = seconds_since(t0);
        for (std::size_t k = 0; k < rays.size(); ++k)
          if (rays[k].tfar == -INFINITY) b1m[lane_of[k].first] |= 1u << lane_of[k].second;
      });
    for (auto& th : pool) th.join();
    r.embree1m_seconds += *std::max_element(busy.begin(), busy.end());

    for (std::size_t p = 0; p < n; ++p) {
      r.rays += static_cast<std::uint32_t>(__builtin_popcount(packets[p].mask));
      r.blocked += static_cast<std::uint32_t>(__builtin_popcount(kt.blocked[p]));
      r.disagree16 += static_cast<std::uint32_t>(__builtin_popcount(kt.blocked[p] ^ b16[p]));
      r.disagree1m += static_cast<std::uint32_t>(__builtin_popcount(kt.blocked[p] ^ b1m[p]));
    }
    r.packets += n;
    packets.clear();
  }
  PHONGCL_CHECK(counted == r.rays, "embree_shadow_rays: packet lanes and counted rays disagree");
  return r;
}

}  // namespace phongcl

#endif
