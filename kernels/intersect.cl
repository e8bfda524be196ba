/* Ray/box and ray/triangle tests. Triangles: the watertight test of Woop, Benthin and Wald 2013 ("Watertight
   Ray/Triangle Intersection", JCGT 2(1)), with the double-precision fallback for edge-on cases. Boxes: the slab
   test made conservative in the spirit of Ize 2013 ("Robust BVH Ray Traversal", JCGT 2(2)). */

/* Per-ray constants of the watertight test: the axis permutation (kz the dominant axis of d) and the shear. */
typedef struct {
  float4 org;    /* ray origin, w = 0 */
  uint4 perm;    /* (kx, ky, kz, 3) for shuffle() */
  float3 shear;  /* Sx, Sy, Sz */
  float3 inv_dir;
} RayPre;

inline RayPre ray_precompute(float3 o, float3 d) {
  RayPre r;
  float3 a = fabs(d);
  uint kz = (a.x >= a.y) ? ((a.x >= a.z) ? 0u : 2u) : ((a.y >= a.z) ? 1u : 2u);
  uint kx = kz + 1u; if (kx == 3u) kx = 0u;
  uint ky = kx + 1u; if (ky == 3u) ky = 0u;
  float dz = (kz == 0u) ? d.x : ((kz == 1u) ? d.y : d.z);
  if (dz < 0.0f) { uint t = kx; kx = ky; ky = t; } /* keep the winding */
  float4 d4 = (float4)(d, 0.0f);
  uint4 perm = (uint4)(kx, ky, kz, 3u);
  float4 dp = shuffle(d4, perm);
  r.org = (float4)(o, 0.0f);
  r.perm = perm;
  r.shear = (float3)(dp.x / dp.z, dp.y / dp.z, 1.0f / dp.z);
  r.inv_dir = (float3)(1.0f) / d;
  return r;
}

/* Returns 1 and sets *t, *bary (weights of v0, v1, v2) on a hit with tmin < t < tmax. */
inline int intersect_triangle(const RayPre* r, float4 v0, float4 v1, float4 v2, float tmin, float tmax,
                              float* t_out, float3* bary) {
  float4 A4 = shuffle(v0 - r->org, r->perm);
  float4 B4 = shuffle(v1 - r->org, r->perm);
  float4 C4 = shuffle(v2 - r->org, r->perm);
  float Sx = r->shear.x, Sy = r->shear.y, Sz = r->shear.z;
  float Ax = A4.x - Sx * A4.z, Ay = A4.y - Sy * A4.z;
  float Bx = B4.x - Sx * B4.z, By = B4.y - Sy * B4.z;
  float Cx = C4.x - Sx * C4.z, Cy = C4.y - Sy * C4.z;
  float U = Cx * By - Cy * Bx;
  float V = Ax * Cy - Ay * Cx;
  float W = Bx * Ay - By * Ax;
#ifdef cl_khr_fp64
  if (U == 0.0f || V == 0.0f || W == 0.0f) {
    /* Edge-on in float: decide in double so that neighbouring triangles agree (Woop et al. section 4). */
    U = (float)((double)Cx * (double)By - (double)Cy * (double)Bx);
    V = (float)((double)Ax * (double)Cy - (double)Ay * (double)Cx);
    W = (float)((double)Bx * (double)Ay - (double)By * (double)Ax);
  }
#endif
  if ((U < 0.0f || V < 0.0f || W < 0.0f) && (U > 0.0f || V > 0.0f || W > 0.0f)) return 0;
  float det = U + V + W;
  if (det == 0.0f) return 0;
  float Az = Sz * A4.z, Bz = Sz * B4.z, Cz = Sz * C4.z;
  float T = U * Az + V * Bz + W * Cz;
  float adet = fabs(det);
  float sT = (det < 0.0f) ? -T : T;
  if (sT <= tmin * adet || sT >= tmax * adet) return 0;
  float rcp = 1.0f / det;
  *t_out = T * rcp;
  *bary = (float3)(U * rcp, V * rcp, W * rcp);
  return 1;
}

/* Slab test; returns the entry distance (or INFINITY for a miss). tmax scaled by 1 + 2 gamma(3) (Ize 2013). */
inline float intersect_box(const RayPre* r, __global const PclBvhNode* node, float tmin, float tmax) {
  float3 bmin = vload3(0, node->bmin);
  float3 bmax = vload3(0, node->bmax);
  float3 o = r->org.xyz;
  float3 t0 = (bmin - o) * r->inv_dir;
  float3 t1 = (bmax - o) * r->inv_dir;
  float3 tn = fmin(t0, t1), tf = fmax(t0, t1);
  float enter = fmax(fmax(tn.x, tn.y), fmax(tn.z, tmin));
  float leave = fmin(fmin(tf.x, tf.y), fmin(tf.z, tmax));
  /* Conservative by 2^-19 relative (~16 ulps) on both ends: a triangle hit exactly at a box corner (a ray through a
     vertex) must never lose its leaf to rounding, or the closest hit would depend on the tree (the test of
     1 + 2 gamma(3) alone, Ize 2013, missed such hits in tests/device/test_device_bvh.cpp). */
  return (enter - fabs(enter) * 0x1p-19f <= leave + fabs(leave) * 0x1p-19f) ? enter : INFINITY;
}
