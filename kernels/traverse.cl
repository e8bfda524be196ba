/* Scalar BVH traversal (host/bvh/bvh.h builds the tree): the closest hit of primary rays, with the watertight test
   of intersect.cl, which also holds at vertices (a camera ray through a vertex must not leave a hole). One
   stack-based loop with a closest or any epilogue; the any-hit form serves the trace_rays test hook, while shadow
   rays, in both kernel variants, go through traverse_packet.cl. */

#define PHONGCL_STACK_SIZE 64

typedef struct {
  float t;
  uint triangle;
  float3 bary;
} HitInfo;

/* One traversal for both queries. any_hit (a constant at every call site, so each caller gets its own inlined copy):
   the first triangle hit with 0 < t < tmax ends it, children in tree order; otherwise the closest hit is kept
   (near child first), ties (a ray through a shared edge or vertex) going to the lowest triangle index, so that the
   result does not depend on the traversal order: the closest hit is the least (t, index). */
inline int trace(__global const PclBvhNode* nodes, __global const float4* tri_verts, float3 o, float3 d, float tmax,
                 const int any_hit, HitInfo* hit) {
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
        if (any_hit) {
          if (intersect_triangle(&r, tri_verts[3 * i], tri_verts[3 * i + 1], tri_verts[3 * i + 2], 0.0f, tmax, &t,
                                 &b))
            return 1;
          continue;
        }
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
        int swap = !any_hit && e1 < e0;
        stack[sp++] = swap ? c0 : c1;
        node = swap ? c1 : c0;
        continue;
      }
      if (e0 != INFINITY) { node = c0; continue; }
      if (e1 != INFINITY) { node = c1; continue; }
    }
    if (sp == 0) break;
    node = stack[--sp];
  }
  return found;
}

inline int trace_closest(__global const PclBvhNode* nodes, __global const float4* tri_verts, float3 o, float3 d,
                         float tmax, HitInfo* hit) {
  return trace(nodes, tri_verts, o, d, tmax, 0, hit);
}

/* 1 when any triangle is hit with tmin < t < tmax along o + t d (d need not be unit). */
inline int trace_any(__global const PclBvhNode* nodes, __global const float4* tri_verts, float3 o, float3 d,
                     float tmax) {
  HitInfo unused;
  return trace(nodes, tri_verts, o, d, tmax, 1, &unused);
}
