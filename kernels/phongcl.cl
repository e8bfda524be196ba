/* The entry points of the wavefront (docs/KERNELS.md): primary_hits (camera rays, closest hit, hit buffer),
   gouraud_vertices (per-vertex lighting of gouraud objects), shade (per-pixel lighting and the final colour), plus
   the probes the device tests use (layout_probe, trace_rays). docs/FORMAT.md "Camera" (supersampling: the host
   launches primary_hits and shade once per sub-sample, PHONGCL_SUPERSAMPLING), "Shading", "Anisotropic
   highlights" (anisotropy.cl, PHONGCL_ANISOTROPY), "Lights". */
/* No contraction of a*b - c*d into fma anywhere: the watertight triangle tests rely on the edge function of a shared
   edge being computed bit-identically (exactly negated) from both triangles, and fma(a, b, -c*d) is not
   antisymmetric. Measured: with contraction, 286 of 194,149 rays aimed at edges of a planar grid slipped through. */
#pragma OPENCL FP_CONTRACT OFF
#include "shared/types.h"
#include "features.h"
#include "lanes.h"
#include "intersect.cl"
#include "traverse.cl"
#include "offset.cl"
#include "traverse_packet.cl"
#if PHONGCL_ANISOTROPY
#include "anisotropy.cl"
#endif
#include "shading_point.cl"
#include "lighting.cl"
#if PHONGCL_ADAPTIVE
#include "adaptive.cl"
#endif

#define PHONGCL_LANE_BITS \
  ((int16)(1, 2, 4, 8, 16, 32, 64, 128, 256, 512, 1024, 2048, 4096, 8192, 16384, 32768))

/* The light loop (lighting.cl): 16 samples per packet (PHONGCL_PACKETS=1) or one at a time (the scalar variant,
   kept for kernel experiments: `phongcl bench SCENE --variants packets,scalar`). */
#if PHONGCL_ADAPTIVE
/* With adaptive sampling (adaptive.cl) each light stops where its error estimate is below the tolerance;
   *samples counts the light samples visited. */
inline float3 light_point(const SceneRefs* s, ShadingPoint p, uint* shadow_rays, uint* samples) {
  return adaptive_lighting(s, &p, shadow_rays, samples);
}
#define LIGHT_COUNTS &rays, &samples
#else
inline float3 light_point(const SceneRefs* s, ShadingPoint p, uint* shadow_rays) {
  return direct_lighting(s, &p, shadow_rays);
}
#define LIGHT_COUNTS &rays
#endif

/* The scene as the light loop sees it (shading_point.cl), from the kernel arguments. */
#if PHONGCL_ADAPTIVE
#define SCENE_REFS {tri_verts, packet_nodes, light_soa, light_chunks, light_ranges, light_ranges_count, tolerance}
#else
#define SCENE_REFS {tri_verts, packet_nodes, light_soa, light_chunks}
#endif

/* The extra kernel arguments of adaptive sampling, after the others (cl_renderer.cpp binds them): the light ranges,
   their count, the tolerance and, for shade, the samples traced per pixel. */
#if PHONGCL_ADAPTIVE
#define ADAPTIVE_ARGS , __global const PclLightRange *light_ranges, uint light_ranges_count, float tolerance
#else
#define ADAPTIVE_ARGS
#endif

/* The camera ray of pixel (x, y) (docs/FORMAT.md "Camera"). */
inline float3 camera_direction(PclCamera cam, uint x, uint y) {
#if PHONGCL_SUPERSAMPLING
  /* Sub-sample (i, j) = (sub % k, sub / k) of the launch passes through (x + (i + 0.5)/k, y + (j + 0.5)/k), which is
     the centre of pixel (k x + i, k y + j) of the image k times as large: the pixel formula at k W x k H, exact up to
     the one rounding of its division. */
  uint k = cam.samples;
  float sx = 2.0f * ((float)(k * x + cam.sub % k) + 0.5f) / (float)(k * cam.width) - 1.0f;
  float sy = 1.0f - 2.0f * ((float)(k * y + cam.sub / k) + 0.5f) / (float)(k * cam.height);
#else
  float sx = 2.0f * ((float)x + 0.5f) / (float)cam.width - 1.0f;
  float sy = 1.0f - 2.0f * ((float)y + 0.5f) / (float)cam.height;
#endif
  float3 d = vload3(0, cam.forward) + sx * vload3(0, cam.right) + sy * vload3(0, cam.up);
  return normalize(d);
}

inline float3 tri_vertex(__global const float4* v, uint i) { return v[i].xyz; }

/* Ray-cast every pixel: closest hit through the BVH, then the hit record of docs/FORMAT.md "Shading": P from the
   barycentrics, Ng, back-face flip, the shading normal (flat: Ng, phong: normalised interpolation). */
/* Rows [row0, row0 + rows) of the image; hits are indexed from row0 (one band of the image at a time). */
__kernel void primary_hits(PclCamera cam, uint row0, __global const PclBvhNode* nodes, __global const float4* tri_verts,
                           __global const PclTriangle* tris, __global const PclObject* objects,
                           __global const float4* vnormals, __global PclHit* hits) {
  uint x = get_global_id(0), y = get_global_id(1) + row0;
  if (x >= cam.width || y >= cam.height) return;
  uint pixel = (y - row0) * cam.width + x; /* within the band */
  float3 eye = vload3(0, cam.eye);
  float3 d = camera_direction(cam, x, y);
  HitInfo h;
  __global PclHit* out = &hits[pixel];
  if (!trace_closest(nodes, tri_verts, eye, d, INFINITY, &h)) {
    out->position[3] = 0.0f;
    return;
  }
  float3 v0 = tri_verts[3 * h.triangle].xyz, v1 = tri_verts[3 * h.triangle + 1].xyz,
         v2 = tri_verts[3 * h.triangle + 2].xyz;
  float3 P = h.bary.x * v0 + h.bary.y * v1 + h.bary.z * v2;
  float3 Ng = normalize(cross(v1 - v0, v2 - v0));
  float3 V = normalize(eye - P);
  int back = dot(Ng, V) < 0.0f;
  if (back) Ng = -Ng;
  PclTriangle t = tris[h.triangle];
  float3 N = Ng;
#if PHONGCL_PHONG_SHADING
  if (objects[t.object].shading == PCL_SHADING_PHONG) {
    float3 n = h.bary.x * vnormals[t.v[0]].xyz + h.bary.y * vnormals[t.v[1]].xyz + h.bary.z * vnormals[t.v[2]].xyz;
    float n2 = dot(n, n);
    if (n2 > 0.0f && isfinite(n2)) {
      n = n / sqrt(n2);
      N = back ? -n : n;
    }
  }
#endif
  vstore4((float4)(P, 1.0f), 0, out->position);
  vstore4((float4)(N, 0.0f), 0, out->normal);
  /* w: the magnitude the shadow-ray offset scales with (offset.cl). */
  vstore4((float4)(Ng, fmax(fmax(max_abs3(v0), max_abs3(v1)), max_abs3(v2))), 0, out->geometric);
  vstore4((float4)(h.bary, back ? 1.0f : 0.0f), 0, out->bary);
  out->triangle = h.triangle;
  out->object = t.object;
}

/* Gouraud: the lighting (shadows included, ambient excluded) at each vertex of a gouraud object, for the front
   (vertex normal) and the back (negated normal, for back-face hits): out[2i], out[2i + 1]. A zero vertex normal
   stores w = -1 there: the shade kernel then lights that vertex with the hit face's geometric normal. */
__kernel void gouraud_vertices(float4 eye4, __global const uint* vertex_list, uint vertex_count,
                               __global const float4* vpos, __global const float4* vnormals,
                               __global const float4* vcolors, __global const uint* vertex_object,
                               __global const PclObject* objects, __global const PclAnisotropy* anisotropy,
                               __global const PacketNode* packet_nodes, __global const float4* tri_verts,
                               __global const float* light_soa, uint light_chunks, __global float4* out,
                               __global uint* shadow_counts ADAPTIVE_ARGS) {
  uint i = get_global_id(0);
  if (i >= vertex_count) return;
  uint v = vertex_list[i];
  SceneRefs s = SCENE_REFS;
  float4 P4 = vpos[v];
  float3 P = P4.xyz; /* w: the offset magnitude of the vertex's fan (offset.cl) */
  float3 n = vnormals[v].xyz;
  uint object = vertex_object[i];
  __global const PclObject* ob = &objects[object];
  float3 kd = vload3(0, ob->kd);
#if PHONGCL_VERTEX_COLORS
  if (ob->vertex_colors) kd = vcolors[v].xyz;
#endif
  float3 V = normalize(eye4.xyz - P);
  uint rays = 0;
#if PHONGCL_ADAPTIVE
  uint samples = 0; /* not reported for vertices */
#endif
  if (!(dot(n, n) > 0.0f)) {
    out[2 * i] = (float4)(0.0f, 0.0f, 0.0f, -1.0f);
    out[2 * i + 1] = (float4)(0.0f, 0.0f, 0.0f, -1.0f);
  } else {
    float3 of = offset_ray_origin(P, n, P4.w), ob_ = offset_ray_origin(P, -n, P4.w);
    /* Vertex rays start at the vertex, offset along the (possibly negated) vertex normal. */
    float3 front = light_point(&s, shading_point(P, n, n, V, of, of, kd, ob, anisotropy, object), LIGHT_COUNTS);
    float3 back = light_point(&s, shading_point(P, -n, -n, V, ob_, ob_, kd, ob, anisotropy, object), LIGHT_COUNTS);
    out[2 * i] = (float4)(front, 0.0f);
    out[2 * i + 1] = (float4)(back, 0.0f);
  }
  shadow_counts[i] = rays;
}

/* The shade kernel's output of one pixel. With supersampling, launch `cam.sub` of the band adds its sub-sample to
   the sum of the launches before it (the box filter of docs/FORMAT.md "Camera"): the k^2 sub-samples are added in
   launch order, sub = j k + i, the same for every run and local size; the host divides the sum by k^2. */
inline void store_pixel(PclCamera cam, __global float4* image, uint pixel, float3 c) {
#if PHONGCL_SUPERSAMPLING
  if (cam.sub != 0u) c += image[pixel].xyz;
#endif
  image[pixel] = (float4)(c, 0.0f);
}

/* Final colour of each pixel in the band of rows from row0 (buffers indexed within the band): background on a miss,
   else ka*ambient plus the direct lighting (per pixel, or interpolated from the gouraud vertex results). */
__kernel void shade(PclCamera cam, uint row0, __global const PclHit* hits, __global const PclTriangle* tris,
                    __global const PclObject* objects, __global const PclAnisotropy* anisotropy,
                    __global const float4* vpos, __global const float4* vnormals,
                    __global const float4* vcolors, __global const PacketNode* packet_nodes,
                    __global const float4* tri_verts, __global const float* light_soa, uint light_chunks,
                    __global const uint* gouraud_slot, __global const float4* gouraud_light,
                    float4 ambient, float4 background, __global float4* image, __global uint* shadow_counts
                    ADAPTIVE_ARGS
#if PHONGCL_ADAPTIVE
                    , __global uint* sample_counts
#endif
                    ) {
  uint x = get_global_id(0), y = get_global_id(1) + row0;
  if (x >= cam.width || y >= cam.height) return;
  uint pixel = (y - row0) * cam.width + x; /* hits, image and counts hold one band */
  __global const PclHit* h = &hits[pixel];
  uint rays = 0;
#if PHONGCL_ADAPTIVE
  uint samples = 0;
#endif
  if (h->position[3] == 0.0f) {
    store_pixel(cam, image, pixel, background.xyz);
    shadow_counts[pixel] = 0;
#if PHONGCL_ADAPTIVE
    sample_counts[pixel] = 0;
#endif
    return;
  }
  SceneRefs s = SCENE_REFS;
  float3 P = vload3(0, h->position);
  float3 N = vload3(0, h->normal);
  float4 Ng4 = vload4(0, h->geometric);
  float3 Ng = Ng4.xyz;
  float4 b4 = vload4(0, h->bary);
  float3 b = b4.xyz;
  int back = b4.w != 0.0f;
  uint object = h->object;
  __global const PclObject* ob = &objects[object];
  PclTriangle t = tris[h->triangle];
  float3 ka = vload3(0, ob->ka);
  float3 kd = vload3(0, ob->kd);
#if PHONGCL_VERTEX_COLORS
  if (ob->vertex_colors) {
    kd = b.x * vcolors[t.v[0]].xyz + b.y * vcolors[t.v[1]].xyz + b.z * vcolors[t.v[2]].xyz;
    ka = kd;
  }
#endif
  float3 eye = vload3(0, cam.eye);
  float3 c;
#if PHONGCL_GOURAUD
  if (ob->shading == PCL_SHADING_GOURAUD) {
    c = (float3)(0.0f);
    float bw[3] = {b.x, b.y, b.z};
    for (int k = 0; k < 3; ++k) {
      uint v = t.v[k];
      float4 g = gouraud_light[2 * gouraud_slot[v] + (back ? 1 : 0)];
      float3 Lk = g.xyz;
      if (g.w < 0.0f) {
        /* Zero vertex normal: light the vertex with the hit face's geometric normal (docs/FORMAT.md). */
        float4 Pv4 = vpos[v];
        float3 Pv = Pv4.xyz;
        float3 kdv = kd;
#if PHONGCL_VERTEX_COLORS
        if (ob->vertex_colors) kdv = vcolors[v].xyz;
#endif
        float3 o = offset_ray_origin(Pv, Ng, Pv4.w);
        Lk = light_point(&s, shading_point(Pv, Ng, Ng, normalize(eye - Pv), o, o, kdv, ob, anisotropy, object),
                         LIGHT_COUNTS);
      }
      c += bw[k] * Lk;
    }
  } else
#endif
  {
    float3 V = normalize(eye - P);
    float3 of = offset_ray_origin(P, Ng, Ng4.w), obk = offset_ray_origin(P, -Ng, Ng4.w);
    c = light_point(&s, shading_point(P, N, Ng, V, of, obk, kd, ob, anisotropy, object), LIGHT_COUNTS);
  }
  c += ka * ambient.xyz;
  /* No pixel is ever NaN or infinite: a non-finite value (overflowing input) is flagged by the host count. */
  store_pixel(cam, image, pixel, c);
  shadow_counts[pixel] = rays;
#if PHONGCL_ADAPTIVE
  sample_counts[pixel] = samples;
#endif
}

/* Device-side check of the shared struct layout: writes sizeof and field offsets (compared with the host's). */
__kernel void layout_probe(__global uint* out) {
  if (get_global_id(0) != 0) return;
  out[0] = sizeof(PclBvhNode);
  out[1] = sizeof(PclTriangle);
  out[2] = sizeof(PclObject);
  out[3] = sizeof(PclLight);
  out[4] = sizeof(PclCamera);
  out[5] = sizeof(PclHit);
  out[6] = __builtin_offsetof(PclBvhNode, count);
  out[7] = __builtin_offsetof(PclObject, shininess);
  out[8] = __builtin_offsetof(PclObject, vertex_colors);
  out[9] = __builtin_offsetof(PclLight, cone_k);
  out[10] = __builtin_offsetof(PclLight, flags);
  out[11] = __builtin_offsetof(PclCamera, width);
  out[12] = __builtin_offsetof(PclHit, triangle);
  out[13] = __builtin_offsetof(PclHit, object);
  out[14] = __builtin_offsetof(PclBvhNode, bmax);
  out[15] = __builtin_offsetof(PclLight, axis);
  out[16] = sizeof(PclBvh4Node);
  out[17] = __builtin_offsetof(PclBvh4Node, bmax_x);
  out[18] = __builtin_offsetof(PclBvh4Node, child);
  out[19] = __builtin_offsetof(PclBvh4Node, count);
  out[20] = sizeof(PclAnisotropy);
  out[21] = __builtin_offsetof(PclAnisotropy, shininess_v);
  out[22] = __builtin_offsetof(PclObject, anisotropic);
  out[23] = __builtin_offsetof(PclCamera, samples);
  out[24] = __builtin_offsetof(PclCamera, sub);
}

/* Device test hook: closest and any hit for a batch of rays (origin xyz + tmax in w, direction xyz). */
__kernel void trace_rays(__global const PclBvhNode* nodes, __global const float4* tri_verts,
                         __global const float4* origins, __global const float4* dirs, uint count,
                         __global float4* closest, __global uint* any) {
  uint i = get_global_id(0);
  if (i >= count) return;
  float3 o = origins[i].xyz, d = dirs[i].xyz;
  float tmax = origins[i].w;
  HitInfo h;
  if (trace_closest(nodes, tri_verts, o, d, tmax, &h))
    closest[i] = (float4)(h.t, as_float(h.triangle), h.bary.y, h.bary.z);
  else
    closest[i] = (float4)(-1.0f, as_float(0xffffffffu), 0.0f, 0.0f);
  any[i] = (uint)trace_any(nodes, tri_verts, o, d, tmax);
}

/* Device test hook: the same closest and any hit by a loop over every triangle (the BVH's brute-force twin). */
__kernel void trace_rays_brute(__global const float4* tri_verts, uint tri_count, __global const float4* origins,
                               __global const float4* dirs, uint count, __global float4* closest,
                               __global uint* any) {
  uint i = get_global_id(0);
  if (i >= count) return;
  float3 o = origins[i].xyz, d = dirs[i].xyz;
  float tmax = origins[i].w;
  RayPre r = ray_precompute(o, d);
  float best = tmax;
  uint best_tri = 0xffffffffu;
  int hit_any = 0;
  for (uint k = 0; k < tri_count; ++k) {
    float t;
    float3 b;
    if (intersect_triangle(&r, tri_verts[3 * k], tri_verts[3 * k + 1], tri_verts[3 * k + 2], 0.0f, tmax, &t, &b)) {
      hit_any = 1;
      if (t < best || best_tri == 0xffffffffu) {
        best = t;
        best_tri = k;
      }
    }
  }
  closest[i] = best_tri == 0xffffffffu ? (float4)(-1.0f, as_float(best_tri), 0.0f, 0.0f)
                                       : (float4)(best, as_float(best_tri), 0.0f, 0.0f);
  any[i] = (uint)hit_any;
}

/* Test and bench hooks: shadow packets given by the host (bench/cpu_lighting.h's ShadowPacket). Packet p:
   origins[p] (xyz; w: the live-lane mask, as the bits of a uint), lanes[16 p + i] = (d, tmax) of lane i. The
   kernels trace it PCL_LANES lanes at a time, as the light loop does: one group of 16, or 16 single rays. */
inline RayPacket host_packet(__global const float4* origins, __global const float4* lanes, uint p, uint j,
                             lanei* alive) {
  float4 o = origins[p];
  RayPacket pk;
  pk.o = o.xyz;
#if PHONGCL_PACKETS
  __global const float* l = (__global const float*)(lanes + 16 * p);
  float16 a = vload16(0, l), b = vload16(1, l), c = vload16(2, l), d = vload16(3, l);
  pk.dx = (float16)(a.s048c, b.s048c, c.s048c, d.s048c);
  pk.dy = (float16)(a.s159d, b.s159d, c.s159d, d.s159d);
  pk.dz = (float16)(a.s26ae, b.s26ae, c.s26ae, d.s26ae);
  pk.tmax = (float16)(a.s37bf, b.s37bf, c.s37bf, d.s37bf);
  *alive = ((int16)(as_int(o.w)) & PHONGCL_LANE_BITS) != 0;
#else
  float4 l = lanes[16 * p + j];
  pk.dx = l.x;
  pk.dy = l.y;
  pk.dz = l.z;
  pk.tmax = l.w;
  *alive = LANE_MASK((as_uint(o.w) >> j) & 1u);
#endif
  pk.ix = safe_rcp(pk.dx);
  pk.iy = safe_rcp(pk.dy);
  pk.iz = safe_rcp(pk.dz);
  return pk;
}

/* The bits (1 << lane) of the true lanes of a mask of the lanes [j, j + PCL_LANES). */
inline uint lane_bits(lanei m, uint j) {
#if PHONGCL_PACKETS
  return (uint)or_lanes(m & PHONGCL_LANE_BITS);
#else
  return m != 0 ? 1u << j : 0u;
#endif
}

/* blocked[p]: the mask of packet p's lanes that the shipping BVH any-hit traversal finds blocked. */
__kernel void occluded_packets(__global const PacketNode* nodes, __global const float4* tri_verts,
                               __global const float4* origins, __global const float4* lanes, uint count,
                               __global uint* blocked) {
  uint p = get_global_id(0);
  if (p >= count) return;
  uint out = 0;
  for (uint j = 0; j < 16u; j += PCL_LANES) {
    lanei alive;
    RayPacket pk = host_packet(origins, lanes, p, j, &alive);
    out |= lane_bits(packet_occluded(nodes, tri_verts, &pk, alive), j);
  }
  blocked[p] = out;
}

/* The same by a loop over every triangle with the shipping packet triangle test (the traversal's brute force). */
__kernel void occluded_packets_brute(__global const float4* tri_verts, uint tri_count, __global const float4* origins,
                                     __global const float4* lanes, uint count, __global uint* blocked) {
  uint p = get_global_id(0);
  if (p >= count) return;
  uint out = 0;
  for (uint j = 0; j < 16u; j += PCL_LANES) {
    lanei alive;
    RayPacket pk = host_packet(origins, lanes, p, j, &alive);
    lanei hit = LANEI(0);
    for (uint k = 0; k < tri_count; ++k)
      hit |= packet_triangle(&pk, tri_verts[3 * k], tri_verts[3 * k + 1], tri_verts[3 * k + 2], alive);
    out |= lane_bits(hit, j);
  }
  blocked[p] = out;
}
