/* Any-hit traversal of a packet of shadow rays from one origin: 16 at once (one pixel's rays to 16 light samples)
   in float16 lanes for the production variant, or one (the scalar variant), the same code at either width
   (lanes.h). PoCL only vectorises across work-items when a kernel has no loop, so the SIMD lanes here are the 16
   rays of a packet instead (measured on PoCL 3.1). The rays of a packet leave one point towards a small light,
   so they are coherent and visit nearly the same nodes. Triangle test: the edge-function (Pluecker) form used by
   Embree's "pluecker" intersector, with vertices taken relative to the ray origin; an edge shared by two triangles
   gives exactly negated edge functions in both (the same subtraction, the same sum, the cross product is exactly
   antisymmetric), so a ray cannot slip between them: watertight. */

typedef struct {
  float3 o;          /* the one origin of every lane (the front or the back offset point of one shading point) */
  lanef dx, dy, dz;  /* unnormalised direction: light - origin, or the unit direction for directional lights */
  lanef ix, iy, iz;  /* safe_rcp(d): for the box tests only */
  lanef tmax;
} RayPacket;

/* 1 / d for the box tests, with |d| raised to at least 2^-90 (sign kept), as Embree's rcp_safe: a direction
   component of 0 gives a slab distance of +-2^90 |b - o| (or exactly 0 on the slab's plane) instead of inf or
   NaN, which keeps the test conservative without NaN-aware min and max (finite below 2^37 scene units). */
inline lanef safe_rcp(lanef d) {
  return 1.0f / select(d, copysign(LANEF(0x1p-90f), d), LANE_MASK(fabs(d) < 0x1p-90f));
}

/* Lanes of `alive` (masks: -1 true) that enter the box with 0 <= t <= tmax; the box's corners are given
   relative to the packet's origin (the same for every lane: computed once, broadcast). */
inline lanei packet_box_rel(const RayPacket* r, float3 lo, float3 hi, lanei alive) {
  /* The box test never sees a NaN (safe_rcp: no 0 * inf), so lane_min and lane_max agree with fmin and fmax. */
  lanef t0x = LANEF(lo.x) * r->ix, t1x = LANEF(hi.x) * r->ix;
  lanef t0y = LANEF(lo.y) * r->iy, t1y = LANEF(hi.y) * r->iy;
  lanef t0z = LANEF(lo.z) * r->iz, t1z = LANEF(hi.z) * r->iz;
  lanef enter = lane_max(lane_max(lane_min(t0x, t1x), lane_min(t0y, t1y)), lane_max(lane_min(t0z, t1z), LANEF(0.0f)));
  lanef leave = lane_min(lane_min(lane_max(t0x, t1x), lane_max(t0y, t1y)), lane_min(lane_max(t0z, t1z), r->tmax));
  /* Conservative by 2^-19 relative on both ends, as intersect_box(): rounding never culls a box the ray touches.
     enter >= 0, so enter (1 - 2^-19) is its lowered end; a negative leave culls either way (enter >= 0). */
  return alive & LANE_MASK(enter * (1.0f - 0x1p-19f) <= leave * (1.0f + 0x1p-19f));
}

inline lanei packet_box(const RayPacket* r, __global const PclBvhNode* n, lanei alive) {
  return packet_box_rel(r, vload3(0, n->bmin) - r->o, vload3(0, n->bmax) - r->o, alive);
}

/* Lanes of `alive` whose ray hits the triangle with 0 < t < tmax. Every lane shares the origin, so everything that
   depends on the vertices and the origin alone (the origin-relative vertices, the edges and edge sums, their cross
   products, the plane normal and its distance) is computed once per triangle; only the dot products with each
   lane's direction run in the lanes. The operations and their order are those of the per-lane form, so every lane's
   answer is bit for bit what it was with the origin in each lane (no contraction: FP_CONTRACT is off). */
inline lanei packet_triangle(const RayPacket* r, float4 a, float4 b, float4 c, lanei alive) {
  float3 v0 = a.xyz - r->o, v1 = b.xyz - r->o, v2 = c.xyz - r->o;
  /* Edges and edge sums; U, V, W are the edge functions dot(cross(e, s), d) of edges v2v0, v0v1, v1v2. */
  float3 e0 = v2 - v0, s0 = v2 + v0;
  float3 e1 = v0 - v1, s1 = v0 + v1;
  float3 e2 = v1 - v2, s2 = v1 + v2;
  float3 c0 = e0.yzx * s0.zxy - e0.zxy * s0.yzx;
  float3 c1 = e1.yzx * s1.zxy - e1.zxy * s1.yzx;
  float3 c2 = e2.yzx * s2.zxy - e2.zxy * s2.yzx;
  /* The plane first: t = T / den in (0, tmax), with the geometric normal Ng = e1 x e0 (unnormalised; the sign
     cancels). It rejects whole packets that leave the triangle's plane (a floor under its own shading points) before
     the three edge functions are computed; the answer is the same conjunction either way. */
  float3 ng = e1.yzx * e0.zxy - e1.zxy * e0.yzx;
  lanef den = ng.x * r->dx + ng.y * r->dy + ng.z * r->dz;
  float T = ng.x * v0.x + ng.y * v0.y + ng.z * v0.z;
  lanef sT = select(LANEF(T), LANEF(-T), LANE_MASK(den < 0.0f));
  lanef aden = fabs(den);
  alive &= LANE_MASK(den != 0.0f) & LANE_MASK(sT > 0.0f) & LANE_MASK(sT < r->tmax * aden);
  if (!LANE_ANY(alive)) return alive;
  lanef U = c0.x * r->dx + c0.y * r->dy + c0.z * r->dz;
  lanef V = c1.x * r->dx + c1.y * r->dy + c1.z * r->dz;
  lanef W = c2.x * r->dx + c2.y * r->dy + c2.z * r->dz;
  return alive & (LANE_MASK(fmin(fmin(U, V), W) >= 0.0f) | LANE_MASK(fmax(fmax(U, V), W) <= 0.0f));
}

/* Lanes of `alive` whose segment is blocked: binary BVH (PHONGCL_BVH4=0, the bench variant packets-bvh2). */
inline lanei packet_occluded_bvh2(__global const PclBvhNode* nodes, __global const float4* tri_verts,
                                  const RayPacket* r, lanei alive) {
  lanei blocked = LANEI(0);
  uint stack[PHONGCL_STACK_SIZE];
  int sp = 0;
  uint node = 0;
  if (!LANE_ANY(packet_box(r, &nodes[0], alive))) return blocked;
  for (;;) {
    __global const PclBvhNode* n = &nodes[node];
    if (n->count > 0u) {
      uint end = n->first + n->count;
      for (uint i = n->first; i < end; ++i) {
        lanei h = packet_triangle(r, tri_verts[3 * i], tri_verts[3 * i + 1], tri_verts[3 * i + 2], alive);
        blocked |= h;
        alive &= ~h;
      }
      if (!LANE_ANY(alive)) return blocked;
    } else {
      uint c0 = n->first, c1 = n->first + 1u;
      /* Both children's any() from one reduction: bit 0 child c0, bit 1 child c1. */
      int h = or_lanes((packet_box(r, &nodes[c0], alive) & 1) | (packet_box(r, &nodes[c1], alive) & 2));
      int h0 = h & 1, h1 = h & 2;
      if (h0 && h1) { stack[sp++] = c1; node = c0; continue; }
      if (h0) { node = c0; continue; }
      if (h1) { node = c1; continue; }
    }
    if (sp == 0) break;
    node = stack[--sp];
  }
  return blocked;
}


/* Lanes of `alive` whose segment is blocked: 4-wide BVH (host/bvh/bvh4.h). The four children's corners relative
   to the origin are float4 operations; each child's box is then tested for the packet's lanes, and one reduction gives
   all four answers. Hit children are pushed last to first, so they are visited in the tree's order. Stack entries:
   an inner node's index, or PCL_BVH4_LEAF_BIT | (count - 1) << 27 | first triangle for a leaf (host checks that
   first < 2^27 and count <= 16). */
#define PCL_BVH4_LEAF_BIT 0x80000000u
#define PHONGCL_STACK4_SIZE (3 * PHONGCL_STACK_SIZE + 4)

inline lanei packet_occluded_bvh4(__global const PclBvh4Node* nodes, __global const float4* tri_verts,
                                  const RayPacket* r, lanei alive) {
  lanei blocked = LANEI(0);
  uint stack[PHONGCL_STACK4_SIZE];
  int sp = 0;
  stack[sp++] = 0u;
  while (sp > 0) {
    uint e = stack[--sp];
    if (e & PCL_BVH4_LEAF_BIT) {
      uint first = e & 0x7ffffffu, end = first + ((e >> 27) & 15u) + 1u;
      for (uint i = first; i < end; ++i) {
        lanei h = packet_triangle(r, tri_verts[3 * i], tri_verts[3 * i + 1], tri_verts[3 * i + 2], alive);
        blocked |= h;
        alive &= ~h;
      }
      if (!LANE_ANY(alive)) return blocked;
      continue;
    }
    __global const PclBvh4Node* n = &nodes[e];
    float4 lx = vload4(0, n->bmin_x) - r->o.x, ly = vload4(0, n->bmin_y) - r->o.y, lz = vload4(0, n->bmin_z) - r->o.z;
    float4 hx = vload4(0, n->bmax_x) - r->o.x, hy = vload4(0, n->bmax_y) - r->o.y, hz = vload4(0, n->bmax_z) - r->o.z;
    uint4 count = vload4(0, n->count);
    lanei m = LANEI(0);
    if (count.s0 != PCL_BVH4_EMPTY) /* empty only in a tree without triangles */
      m = packet_box_rel(r, (float3)(lx.s0, ly.s0, lz.s0), (float3)(hx.s0, hy.s0, hz.s0), alive) & 1;
    if (count.s1 != PCL_BVH4_EMPTY)
      m |= packet_box_rel(r, (float3)(lx.s1, ly.s1, lz.s1), (float3)(hx.s1, hy.s1, hz.s1), alive) & 2;
    if (count.s2 != PCL_BVH4_EMPTY)
      m |= packet_box_rel(r, (float3)(lx.s2, ly.s2, lz.s2), (float3)(hx.s2, hy.s2, hz.s2), alive) & 4;
    if (count.s3 != PCL_BVH4_EMPTY)
      m |= packet_box_rel(r, (float3)(lx.s3, ly.s3, lz.s3), (float3)(hx.s3, hy.s3, hz.s3), alive) & 8;
    int bits = or_lanes(m);
    if (bits == 0) continue;
    uint4 child = vload4(0, n->child);
    uint4 entry = select(child, PCL_BVH4_LEAF_BIT | ((count - 1u) << 27) | child, count != 0u);
    if (bits & 8) stack[sp++] = entry.s3;
    if (bits & 4) stack[sp++] = entry.s2;
    if (bits & 2) stack[sp++] = entry.s1;
    if (bits & 1) stack[sp++] = entry.s0;
  }
  return blocked;
}

/* The traversal the packet kernels use, and its node type. */
#if PHONGCL_BVH4
typedef PclBvh4Node PacketNode;
#define packet_occluded packet_occluded_bvh4
#else
typedef PclBvhNode PacketNode;
#define packet_occluded packet_occluded_bvh2
#endif
