/* Any-hit traversal of 16 shadow rays at once (one pixel's rays to 16 light samples), with explicit float16
   arithmetic: PoCL only vectorises across work-items when a kernel has no loop, so the SIMD lanes here are the 16
   rays of a packet instead (DESIGN.md platform facts). The rays of a packet leave one point towards a small light,
   so they are coherent and visit nearly the same nodes. Triangle test: the edge-function (Pluecker) form used by
   Embree's "pluecker" intersector, with vertices taken relative to the ray origin; an edge shared by two triangles
   gives exactly negated edge functions in both (the same subtraction, the same sum, the cross product is exactly
   antisymmetric), so a ray cannot slip between them: watertight. */

typedef struct {
  float16 ox, oy, oz;  /* per-lane origin (front or back offset point) */
  float16 dx, dy, dz;  /* unnormalised direction: light - origin, or the unit direction for directional lights */
  float16 ix, iy, iz;  /* 1 / d */
  float16 tmax;
} RayPacket;

/* Lanes of `alive` (int16 masks: -1 true) that enter the box with 0 <= t <= tmax. */
inline int16 packet_box(const RayPacket* r, __global const PclBvhNode* n, int16 alive) {
  float16 t0x = ((float16)(n->bmin[0]) - r->ox) * r->ix, t1x = ((float16)(n->bmax[0]) - r->ox) * r->ix;
  float16 t0y = ((float16)(n->bmin[1]) - r->oy) * r->iy, t1y = ((float16)(n->bmax[1]) - r->oy) * r->iy;
  float16 t0z = ((float16)(n->bmin[2]) - r->oz) * r->iz, t1z = ((float16)(n->bmax[2]) - r->oz) * r->iz;
  float16 enter = fmax(fmax(fmin(t0x, t1x), fmin(t0y, t1y)), fmax(fmin(t0z, t1z), (float16)(0.0f)));
  float16 leave = fmin(fmin(fmax(t0x, t1x), fmax(t0y, t1y)), fmin(fmax(t0z, t1z), r->tmax));
  /* Conservative by 2^-19 relative on both ends, as intersect_box(): rounding never culls a box the ray touches. */
  return alive & (enter - fabs(enter) * 0x1p-19f <= leave + fabs(leave) * 0x1p-19f);
}

/* Lanes of `alive` whose ray hits the triangle with 0 < t < tmax. */
inline int16 packet_triangle(const RayPacket* r, float4 a, float4 b, float4 c, int16 alive) {
  float16 v0x = (float16)(a.x) - r->ox, v0y = (float16)(a.y) - r->oy, v0z = (float16)(a.z) - r->oz;
  float16 v1x = (float16)(b.x) - r->ox, v1y = (float16)(b.y) - r->oy, v1z = (float16)(b.z) - r->oz;
  float16 v2x = (float16)(c.x) - r->ox, v2y = (float16)(c.y) - r->oy, v2z = (float16)(c.z) - r->oz;
  /* Edges and edge sums; U, V, W are the edge functions dot(cross(e, s), d) of edges v2v0, v0v1, v1v2. */
  float16 e0x = v2x - v0x, e0y = v2y - v0y, e0z = v2z - v0z, s0x = v2x + v0x, s0y = v2y + v0y, s0z = v2z + v0z;
  float16 e1x = v0x - v1x, e1y = v0y - v1y, e1z = v0z - v1z, s1x = v0x + v1x, s1y = v0y + v1y, s1z = v0z + v1z;
  float16 e2x = v1x - v2x, e2y = v1y - v2y, e2z = v1z - v2z, s2x = v1x + v2x, s2y = v1y + v2y, s2z = v1z + v2z;
  float16 U = (e0y * s0z - e0z * s0y) * r->dx + (e0z * s0x - e0x * s0z) * r->dy + (e0x * s0y - e0y * s0x) * r->dz;
  float16 V = (e1y * s1z - e1z * s1y) * r->dx + (e1z * s1x - e1x * s1z) * r->dy + (e1x * s1y - e1y * s1x) * r->dz;
  float16 W = (e2y * s2z - e2z * s2y) * r->dx + (e2z * s2x - e2x * s2z) * r->dy + (e2x * s2y - e2y * s2x) * r->dz;
  int16 inside = (fmin(fmin(U, V), W) >= 0.0f) | (fmax(fmax(U, V), W) <= 0.0f);
  alive &= inside;
  if (!any(alive)) return alive;
  /* Plane distance with the geometric normal Ng = e1 x e0 (unnormalised; the sign cancels in T / den). */
  float16 nx = e1y * e0z - e1z * e0y, ny = e1z * e0x - e1x * e0z, nz = e1x * e0y - e1y * e0x;
  float16 den = nx * r->dx + ny * r->dy + nz * r->dz;
  float16 T = nx * v0x + ny * v0y + nz * v0z;
  float16 sT = select(T, -T, den < 0.0f);
  float16 aden = fabs(den);
  return alive & (den != 0.0f) & (sT > 0.0f) & (sT < r->tmax * aden);
}

/* Lanes of `alive` whose segment is blocked. */
inline int16 packet_occluded(__global const PclBvhNode* nodes, __global const float4* tri_verts,
                             const RayPacket* r, int16 alive) {
  int16 blocked = (int16)(0);
  uint stack[PHONGCL_STACK_SIZE];
  int sp = 0;
  uint node = 0;
  if (!any(packet_box(r, &nodes[0], alive))) return blocked;
  for (;;) {
    __global const PclBvhNode* n = &nodes[node];
    if (n->count > 0u) {
      uint end = n->first + n->count;
      for (uint i = n->first; i < end; ++i) {
        int16 h = packet_triangle(r, tri_verts[3 * i], tri_verts[3 * i + 1], tri_verts[3 * i + 2], alive);
        blocked |= h;
        alive &= ~h;
      }
      if (!any(alive)) return blocked;
    } else {
      uint c0 = n->first, c1 = n->first + 1u;
      int h0 = any(packet_box(r, &nodes[c0], alive));
      int h1 = any(packet_box(r, &nodes[c1], alive));
      if (h0 && h1) { stack[sp++] = c1; node = c0; continue; }
      if (h0) { node = c0; continue; }
      if (h1) { node = c1; continue; }
    }
    if (sp == 0) break;
    node = stack[--sp];
  }
  return blocked;
}
