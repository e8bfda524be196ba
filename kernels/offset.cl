/* Shadow-ray origins off the surface: Waechter and Binder 2019, "A Fast and Robust Method for Avoiding
   Self-Intersection" (Ray Tracing Gems, chapter 6): move p along n by a fixed number of float ulps (integer
   offset of the bit pattern), or by a fixed distance near the origin where ulps vanish. */

#define PHONGCL_ORIGIN (1.0f / 32.0f)
#define PHONGCL_FLOAT_SCALE (1.0f / 65536.0f)
#define PHONGCL_INT_SCALE 256.0f

inline float offset_component(float p, float n) {
  int of = (int)(PHONGCL_INT_SCALE * n);
  float pi = as_float(as_int(p) + ((p < 0.0f) ? -of : of));
  return (fabs(p) < PHONGCL_ORIGIN) ? p + PHONGCL_FLOAT_SCALE * n : pi;
}

inline float3 offset_ray_origin(float3 p, float3 n) {
  return (float3)(offset_component(p.x, n.x), offset_component(p.y, n.y), offset_component(p.z, n.z));
}
