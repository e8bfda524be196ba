/* Shadow-ray origins off the surface (docs/ROBUSTNESS.md "Offsets"): P moves along the unit normal n by
   PHONGCL_OFFSET times the largest camera-relative coordinate magnitude m of the vertices P was computed from (the
   hit triangle's three, or a vertex's whole fan for gouraud; the host puts it in the w of the vertex positions and
   primary_hits in PclHit.geometric[3]). P's rounding error is a few float ulps of m, so 2^-18 m (32 to 64 ulps of m)
   clears it, as the integer-ulp offset of Waechter and Binder 2019 (Ray Tracing Gems, ch. 6) does per coordinate;
   being proportional to m and not to a power of two, it scales with the scene, and camera-relative coordinates
   make it independent of where the scene is. Measured (docs/ROBUSTNESS.md): 2^-23 m leaves acne on a sphere lit
   at 2 degrees; 2^-16 m moves contact shadows enough to disagree with the independent renderings of the format's
   conformance scenes on 1.4 % of one image's pixels. */

#define PHONGCL_OFFSET 0x1p-18f

inline float3 offset_ray_origin(float3 p, float3 n, float m) { return p + (PHONGCL_OFFSET * m) * n; }

/* max(|x|, |y|, |z|) */
inline float max_abs3(float3 v) { return fmax(fmax(fabs(v.x), fabs(v.y)), fabs(v.z)); }
