/* The lane width of the light loop and of the shadow-ray traversal (lighting.cl, traverse_packet.cl): one code
   for both kernel variants, so that `phongcl bench --variants packets,scalar` compares packetisation and nothing
   else (the same triangle test, the same tree, the same per-sample terms).
   - PHONGCL_PACKETS=1, the production variant: 16 lanes, one light sample per float16 lane, the 16 shadow rays of
     a chunk traced as one packet. PoCL vectorises across work-items only when a kernel has no loop, so the SIMD
     lanes must be written out (measured on PoCL 3.1: about 5 GFLOP/s per core for a loop body against
     about 80 with explicit float16 arithmetic).
   - PHONGCL_PACKETS=0: 1 lane, every light sample on its own, through the same functions instantiated on float.
   Masks are 0 or -1 (all bits) in both: a scalar comparison gives 1, so LANE_MASK() negates it, where a vector
   comparison already gives -1 per lane; every mask that is ANDed with lane bits or counted must come from it. */
#ifndef PHONGCL_LANES_H
#define PHONGCL_LANES_H

#if PHONGCL_PACKETS
#define PCL_LANES 16
typedef float16 lanef;
typedef int16 lanei;
#define LANEF(x) ((float16)(x))
#define LANEI(x) ((int16)(x))
#define LANE_MASK(c) (c)
#define LANE_ANY(m) any(m)
#define LANE_LOAD(p) vload16(0, (p))
/* OR of the lanes of a mask of 0 / small bit values: one horizontal reduction answers several any() at once. */
inline int or_lanes(int16 m) {
  int8 h8 = m.lo | m.hi;
  int4 h4 = h8.lo | h8.hi;
  int2 h2 = h4.lo | h4.hi;
  return h2.x | h2.y;
}
/* Number of true lanes of a mask. */
inline uint count_lanes(int16 m) {
  int8 a = m.lo + m.hi;
  int4 b = a.lo + a.hi;
  int2 c = b.lo + b.hi;
  return (uint)(-(c.x + c.y));
}
/* The lanes' sum in a fixed order (a tree), so that results do not depend on the local size. */
inline float lane_sum(float16 v) {
  float8 v8 = v.lo + v.hi;
  float4 v4 = v8.lo + v8.hi;
  float2 v2 = v4.lo + v4.hi;
  return v2.x + v2.y;
}
#else
#define PCL_LANES 1
typedef float lanef;
typedef int lanei;
#define LANEF(x) ((float)(x))
#define LANEI(x) ((int)(x))
#define LANE_MASK(c) (-(int)(c))
#define LANE_ANY(m) ((m) != 0)
#define LANE_LOAD(p) (*(p))
inline int or_lanes(int m) { return m; }
inline uint count_lanes(int m) { return m != 0 ? 1u : 0u; }
inline float lane_sum(float v) { return v; }
#endif

/* min and max as a compare and a select: one vminps / vmaxps each on x86, where fmin/fmax (NaN-aware: the other
   operand wins) take three instructions. Only for operands that are never NaN. */
inline lanef lane_min(lanef a, lanef b) { return select(b, a, LANE_MASK(a < b)); }
inline lanef lane_max(lanef a, lanef b) { return select(b, a, LANE_MASK(a > b)); }

#endif
