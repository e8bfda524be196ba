/* Direct lighting of docs/FORMAT.md "Shading" and "Lights": for each point-like light sample, the Phong (or
   Blinn) term kd*I*k/r^2 + ks*I*spec/r^2 with k = N.l, nothing where N.l <= 0, and a shadow ray when shadows are on;
   an anisotropic material's spec is that of "Anisotropic highlights" (anisotropy.cl). Used per pixel (flat, phong)
   and per vertex (gouraud).
   The samples come in chunks of PCL_PACKET (host/render/packed_scene.cpp: PCL_LF_* fields, structure of arrays)
   and are evaluated PCL_LANES at a time (lanes.h): 16 lanes with the 16 shadow rays traced as one packet in the
   production variant, one lane in the scalar one; the same code either way. Lane sums are added in a fixed order,
   so results do not depend on the local size. */

#define LF(f) LANE_LOAD(chunk + (f) * PCL_PACKET)

/* The spot factor of docs/FORMAT.md "spot" in half-angle form (docs/ROBUSTNESS.md "Cones"): with u = -l and
   the packed axis a (negated for a wide cone), q = |u - a|^2 is 2(1 - c) for a narrow cone and 2(1 + c) for a
   wide one, exact to float precision however close c is to 1 or -1, where c itself would round to +-1.
   m = sign (k - q) is then (c - cos cutoff) * 2, and t = m / w the smoothstep's argument; w <= 0: a step. */
inline lanef spot_factor(lanef m, lanef w) {
  lanef t = clamp(m / select(w, LANEF(1.0f), LANE_MASK(w <= 0.0f)), 0.0f, 1.0f);
  lanef smooth = t * t * (3.0f - 2.0f * t);
  lanef step = select(LANEF(0.0f), LANEF(1.0f), LANE_MASK(m >= 0.0f));
  return select(smooth, step, LANE_MASK(w <= 0.0f));
}

/* Blinn's max(0, N.H) with H = h / |h|, h = l + v (returned in hx, hy, hz), and 0 where l + v = 0
   (docs/FORMAT.md "Shading"). The Blinn model and anisotropic materials share it, so that an anisotropic material
   with shininess_u = shininess_v gives Blinn's bits. */
inline lanef blinn_cosine(float3 N, float3 V, lanef lx, lanef ly, lanef lz, lanef* hx, lanef* hy, lanef* hz) {
  *hx = lx + V.x;
  *hy = ly + V.y;
  *hz = lz + V.z;
  lanef hl = sqrt(*hx * *hx + *hy * *hy + *hz * *hz);
  lanef sp = fmax(0.0f, (N.x * *hx + N.y * *hy + N.z * *hz) / hl);
  return select(sp, LANEF(0.0f), LANE_MASK(hl == 0.0f));
}

/* x^e for the specular term: x in [0, 1] (up to rounding), e > 0 (docs/FORMAT.md "Materials": shininess > 0).
   exp2(e log2 x) instead of pow(x, e), which must also handle negative, infinite and NaN arguments and a result
   to 16 ulps: measured, it makes the shading without shadows 1.5x faster, and the pixels differ from pow's by at
   most 2 float ulps (1.2e-7 relative) on every example and conformance scene (docs/KERNELS.md "Cheaper shading").
   x = 0: log2 gives -inf, e (-inf) = -inf and exp2 gives 0, as pow does. */
inline lanef spec_power(lanef x, lanef e) { return exp2(e * log2(x)); }

/* The unshadowed terms of the samples in one chunk's PCL_LANES lanes from `chunk` at point p: each lane's
   contribution (without its shadow ray) and the direction to its light, and the lanes that add light if nothing
   blocks them (valid, in front of the surface, lit by the light's cone or face). */
typedef struct {
  lanef cr, cg, cb; /* the contributions, 0 in lanes that are not active */
  lanef lx, ly, lz; /* the unit direction to the light */
  lanei active;
} ChunkTerms;

/* Returns 0, and leaves *t partly unset, when no lane can add anything (every light behind the surface or invalid):
   the caller skips the chunk. */
inline int chunk_terms(const ShadingPoint* p, __global const float* chunk, int has_specular, ChunkTerms* t) {
  const float3 P = p->P, N = p->N, V = p->V, kd = p->kd, ks = p->ks;
  const float shininess = p->shininess;
  lanef kind = LF(PCL_LF_KIND);
  lanef dx = LF(PCL_LF_PX) - P.x, dy = LF(PCL_LF_PY) - P.y, dz = LF(PCL_LF_PZ) - P.z;
  lanef r2 = dx * dx + dy * dy + dz * dz;
  lanef r = sqrt(r2);
  lanef ax = LF(PCL_LF_AX), ay = LF(PCL_LF_AY), az = LF(PCL_LF_AZ);
#if PHONGCL_HAS_DIRECTIONAL
  lanei directional = LANE_MASK(kind == LANEF((float)PCL_LIGHT_DIRECTIONAL));
  lanef lx = select(dx / r, -ax, directional), ly = select(dy / r, -ay, directional),
        lz = select(dz / r, -az, directional);
#else
  lanef lx = dx / r, ly = dy / r, lz = dz / r;
#endif
  lanef k = N.x * lx + N.y * ly + N.z * lz;
  lanei active = LANE_MASK(LF(PCL_LF_VALID) != 0.0f) & LANE_MASK(k > 0.0f);
  if (!LANE_ANY(active)) return 0;
  lanef scale = LANEF(1.0f);
#if PHONGCL_HAS_SPOT
  {
    /* q = |u - a|^2 with u = -l (spot_factor) */
    lanef ex = lx + ax, ey = ly + ay, ez = lz + az;
    lanef m = LF(PCL_LF_CONE_SIGN) * (LF(PCL_LF_CONE_K) - (ex * ex + ey * ey + ez * ez));
    scale = select(scale, spot_factor(m, LF(PCL_LF_CONE_W)), LANE_MASK(kind == LANEF((float)PCL_LIGHT_SPOT)));
  }
#endif
#if PHONGCL_HAS_EMITTER
  {
    lanef cl = -(ax * lx + ay * ly + az * lz); /* axis . (-l) */
    lanef ce = select(cl, fabs(cl), LANE_MASK(LF(PCL_LF_TWO_SIDED) != 0.0f));
    scale = select(scale, ce, LANE_MASK(kind == LANEF((float)PCL_LIGHT_EMITTER)));
  }
#endif
  active &= LANE_MASK(scale > 0.0f);
  scale = select(scale, scale / r2, LANE_MASK(LF(PCL_LF_INVERSE_SQUARE) != 0.0f));
  lanef diffuse = k * scale;
  lanef spec = LANEF(0.0f);
#if PHONGCL_SPECULAR
  if (has_specular) {
#if PHONGCL_ANISOTROPY
    if (p->anisotropic) {
      /* docs/FORMAT.md "Anisotropic highlights", for either specular model: Blinn's N.H raised to the exponent
         of t = H.T, b = H.B (anisotropy.cl), here from the unnormalised h = l + v (the exponent's ratio does
         not depend on the length). */
      lanef hx, hy, hz;
      lanef sp = blinn_cosine(N, V, lx, ly, lz, &hx, &hy, &hz);
      const float3 T = p->T, B = p->B;
      lanef t = T.x * hx + T.y * hy + T.z * hz, b = B.x * hx + B.y * hy + B.z * hz;
      spec = spec_power(sp, anisotropic_exponent(t, b, shininess, p->shininess_v)) * scale;
    } else
#endif
    {
#if PHONGCL_BLINN
      lanef hx, hy, hz;
      lanef sp = blinn_cosine(N, V, lx, ly, lz, &hx, &hy, &hz);
#else
      lanef rx = 2.0f * k * N.x - lx, ry = 2.0f * k * N.y - ly, rz = 2.0f * k * N.z - lz;
      lanef sp = fmax(0.0f, V.x * rx + V.y * ry + V.z * rz);
#endif
      spec = spec_power(sp, LANEF(shininess)) * scale;
    }
  }
#endif
  lanef zero = LANEF(0.0f);
  t->cr = select(zero, LF(PCL_LF_IR) * (kd.x * diffuse + ks.x * spec), active);
  t->cg = select(zero, LF(PCL_LF_IG) * (kd.y * diffuse + ks.y * spec), active);
  t->cb = select(zero, LF(PCL_LF_IB) * (kd.z * diffuse + ks.z * spec), active);
  t->lx = lx;
  t->ly = ly;
  t->lz = lz;
  t->active = active;
  return 1;
}

#if PHONGCL_SHADOWS
/* The lanes of `trace` (a subset of t->active) whose shadow ray is blocked; the rays traced are added to *rays.
   Each lane starts on the side of the surface its light is on; the lanes of each side form one packet with one
   origin (packet_triangle's shared-origin form), so a chunk whose lights straddle the plane of Ng traces two
   packets. */
inline lanei chunk_blocked(const SceneRefs* s, const ShadingPoint* p, __global const float* chunk,
                           const ChunkTerms* t, lanei trace, uint* rays) {
  lanei blocked = LANEI(0);
  if (!LANE_ANY(trace)) return blocked;
  const float3 Ng = p->Ng;
  const lanei front = LANE_MASK((Ng.x * t->lx + Ng.y * t->ly + Ng.z * t->lz) >= 0.0f);
  *rays += count_lanes(trace);
  lanei sides[2] = {trace & front, trace & ~front};
  float3 origins[2] = {p->origin_front, p->origin_back};
#if PHONGCL_HAS_DIRECTIONAL
  const lanei directional = LANE_MASK(LF(PCL_LF_KIND) == LANEF((float)PCL_LIGHT_DIRECTIONAL));
#endif
  for (int side = 0; side < 2; ++side) {
    if (!LANE_ANY(sides[side])) continue;
    RayPacket pk;
    pk.o = origins[side];
    /* The segment origin -> light (t in (0, 1 - 1e-4): hits closer to the light than 1e-4 r are ignored), or the
       unit direction to infinity for directional lights. */
    pk.dx = LF(PCL_LF_PX) - pk.o.x;
    pk.dy = LF(PCL_LF_PY) - pk.o.y;
    pk.dz = LF(PCL_LF_PZ) - pk.o.z;
    pk.tmax = LANEF(1.0f - 1e-4f);
#if PHONGCL_HAS_DIRECTIONAL
    pk.dx = select(pk.dx, t->lx, directional);
    pk.dy = select(pk.dy, t->ly, directional);
    pk.dz = select(pk.dz, t->lz, directional);
    pk.tmax = select(pk.tmax, LANEF(INFINITY), directional);
#endif
    pk.ix = safe_rcp(pk.dx);
    pk.iy = safe_rcp(pk.dy);
    pk.iz = safe_rcp(pk.dz);
    blocked |= packet_occluded(s->packet_nodes, s->tri_verts, &pk, sides[side]);
  }
  return blocked;
}
#endif

/* The lighting of the samples in one chunk's PCL_LANES lanes: each lane's contribution in *cr, *cg, *cb (0 in lanes
   that add nothing, blocked ones included), the rays traced added to *rays. Returns 0, and leaves *cr, *cg, *cb
   unset, when no lane can add anything: the caller skips the chunk. */
inline int chunk_lighting(const SceneRefs* s, const ShadingPoint* p, __global const float* chunk, int has_specular,
                          lanef* cr, lanef* cg, lanef* cb, uint* rays) {
  ChunkTerms t;
  if (!chunk_terms(p, chunk, has_specular, &t)) return 0;
  lanef zero = LANEF(0.0f);
#if PHONGCL_SHADOWS
  const lanei lit = t.active & ~chunk_blocked(s, p, chunk, &t, t.active, rays);
  *cr = select(zero, t.cr, lit);
  *cg = select(zero, t.cg, lit);
  *cb = select(zero, t.cb, lit);
#else
  *cr = t.cr;
  *cg = t.cg;
  *cb = t.cb;
#endif
  return 1;
}

/* Materials without a specular term (a matte floor) skip spec_power(): it is most of the shading cost. */
inline int has_specular_term(const ShadingPoint* p) { return p->ks.x != 0.0f || p->ks.y != 0.0f || p->ks.z != 0.0f; }

/* The direct lighting at point p (shading_point.cl) from every sample of every light; *shadow_rays counts the rays
   traced. */
inline float3 direct_lighting(const SceneRefs* s, const ShadingPoint* p, uint* shadow_rays) {
  __global const float* light_soa = s->light_soa;
  /* PCL_LANES-wide groups of lanes of every chunk (one group per chunk in the production variant). */
  const uint per_chunk = PCL_PACKET / PCL_LANES;
  const uint groups = s->light_chunks * per_chunk;
  lanef acc_r = LANEF(0.0f), acc_g = LANEF(0.0f), acc_b = LANEF(0.0f);
  uint rays = 0;
  const int has_specular = has_specular_term(p);
  for (uint g = 0; g < groups; ++g) {
    __global const float* chunk =
        light_soa + (g / per_chunk) * (PCL_LF_COUNT * PCL_PACKET) + (g % per_chunk) * PCL_LANES;
    lanef cr, cg, cb;
    if (!chunk_lighting(s, p, chunk, has_specular, &cr, &cg, &cb, &rays)) continue;
    acc_r += cr;
    acc_g += cg;
    acc_b += cb;
  }
  *shadow_rays += rays;
  return (float3)(lane_sum(acc_r), lane_sum(acc_g), lane_sum(acc_b));
}
#undef LF
