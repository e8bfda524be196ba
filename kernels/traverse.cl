/* BVH traversal (host/bvh/bvh.h builds the tree): closest hit for primary rays, any hit with early exit for shadow
   rays. Stack-based; near child first for closest hit. */

#define PHONGCL_STACK_SIZE 64

typedef struct {
  float t;
  uint triangle;
  float3 bary;
} HitInfo;

inline int trace_closest(__global const PclBvhNode* nodes, __global const float4* tri_verts, float3 o, float3 d,
                         float tmax, HitInfo* hit) {
  RayPre r = ray_precompute(o, d);
  uint stack[PHONGCL_STACK_SIZE];
  int sp = 0;
  uint node = 0;
  int found = 0;
  float best = tmax;
  if (intersect_box(&r, &nodes[0], 0.0f, best) == INFINITY) return 0;
  for (;;) {
    __global const PclBvhNode* n = &nodes[node];
    if (n->count > 0u) {
      uint first = n->first, end = n->first + n->count;
      for (uint i = first; i < end; ++i) {
        float t;
        float3 b;
        /* Ties (a ray through a shared edge or vertex) go to the lowest triangle index, so that the result does
           not depend on the traversal order: the closest hit is the least (t, index). */
        /* The test's own bound is loosened (its scaled comparison can reject t == best by rounding); the
           (t, index) order is then decided on t itself. */
        if (intersect_triangle(&r, tri_verts[3 * i], tri_verts[3 * i + 1], tri_verts[3 * i + 2], 0.0f,
                               best * 1.0000005f, &t, &b) &&
            (t < best || (t == best && (!found || i < hit->triangle)))) {
          best = t;
          found = 1;
          hit->t = t;
          hit->triangle = i;
          hit->bary = b;
        }
      }
    } else {
      uint c0 = n->first, c1 = n->first + 1u;
      float e0 = intersect_box(&r, &nodes[c0], 0.0f, best);
      float e1 = intersect_box(&r, &nodes[c1], 0.0f, best);
      if (e0 != INFINITY && e1 != INFINITY) {
        uint near_c = (e1 < e0) ? c1 : c0, far_c = (e1 < e0) ? c0 : c1;
        stack[sp++] = far_c;
        node = near_c;
        continue;
      }
      if (e0 != INFINITY) { node = c0; continue; }
      if (e1 != INFINITY) { node = c1; continue; }
    }
    /* pop, skipping nodes that the current best has made unreachable is not needed for correctness */
    if (sp == 0) break;
    node = stack[--sp];
  }
  return found;
}

/* 1 when any triangle is hit with tmin < t < tmax along o + t d (d need not be unit). */
inline int trace_any(__global const PclBvhNode* nodes, __global const float4* tri_verts, float3 o, float3 d,
                     float tmax) {
  RayPre r = ray_precompute(o, d);
  uint stack[PHONGCL_STACK_SIZE];
  int sp = 0;
  uint node = 0;
  if (intersect_box(&r, &nodes[0], 0.0f, tmax) == INFINITY) return 0;
  for (;;) {
    __global const PclBvhNode* n = &nodes[node];
    if (n->count > 0u) {
      uint first = n->first, end = n->first + n->count;
      for (uint i = first; i < end; ++i) {
        float t;
        float3 b;
        if (intersect_triangle(&r, tri_verts[3 * i], tri_verts[3 * i + 1], tri_verts[3 * i + 2], 0.0f, tmax, &t,
                               &b))
          return 1;
      }
    } else {
      uint c0 = n->first, c1 = n->first + 1u;
      int h0 = intersect_box(&r, &nodes[c0], 0.0f, tmax) != INFINITY;
      int h1 = intersect_box(&r, &nodes[c1], 0.0f, tmax) != INFINITY;
      if (h0 && h1) { stack[sp++] = c1; node = c0; continue; }
      if (h0) { node = c0; continue; }
      if (h1) { node = c1; continue; }
    }
    if (sp == 0) break;
    node = stack[--sp];
  }
  return 0;
}
