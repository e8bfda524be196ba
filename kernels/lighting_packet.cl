/* Direct lighting over light samples 16 at a time (SCENE_FORMAT.md "Shading", "Lights"): the same terms as
   lighting.cl's scalar loop, evaluated in float16 lanes, one lane per light sample, with the 16 shadow rays traced
   as one packet (traverse_packet.cl). Lane sums are added in a fixed order, so results do not depend on the local
   size. */

#define LF(f) vload16(0, chunk + (f) * PCL_PACKET)

/* Number of true lanes (-1) of a mask. */
inline uint count_lanes(int16 m) {
  int8 a = m.lo + m.hi;
  int4 b = a.lo + a.hi;
  int2 c = b.lo + b.hi;
  return (uint)(-(c.x + c.y));
}

/* spot_factor() (lighting.cl) of 16 lanes: m = 2 (c - cos cutoff) from the half-angle form, w the ramp width. */
inline float16 spot_factor16(float16 m, float16 w) {
  float16 t = clamp(m / select(w, (float16)(1.0f), w <= 0.0f), 0.0f, 1.0f);
  float16 smooth = t * t * (3.0f - 2.0f * t);
  float16 step = select((float16)(0.0f), (float16)(1.0f), m >= 0.0f);
  return select(smooth, step, w <= 0.0f);
}

/* Blinn's max(0, N.H) of 16 lanes with H = h / |h|, h = l + v (returned in hx, hy, hz), and 0 where l + v = 0
   (SCENE_FORMAT.md "Shading"). The Blinn model and anisotropic materials share it, so that an anisotropic material
   with shininess_u = shininess_v gives Blinn's bits. */
inline float16 blinn_cosine16(float3 N, float3 V, float16 lx, float16 ly, float16 lz, float16* hx, float16* hy,
                              float16* hz) {
  *hx = lx + V.x;
  *hy = ly + V.y;
  *hz = lz + V.z;
  float16 hl = sqrt(*hx * *hx + *hy * *hy + *hz * *hz);
  float16 sp = fmax(0.0f, (N.x * *hx + N.y * *hy + N.z * *hz) / hl);
  return select(sp, (float16)(0.0f), hl == 0.0f);
}

/* The same as direct_lighting() (lighting.cl), lights as PCL_LF_* chunks, shadow rays through the packet BVH. */
inline float3 direct_lighting_packet(const SceneRefs* s, const ShadingPoint* p, uint* shadow_rays) {
  const float3 P = p->P, N = p->N, Ng = p->Ng, V = p->V, origin_front = p->origin_front,
               origin_back = p->origin_back, kd = p->kd, ks = p->ks;
  const float shininess = p->shininess;
  __global const PacketNode* nodes = s->packet_nodes;
  __global const float4* tri_verts = s->tri_verts;
  __global const float* light_soa = s->light_soa;
  const uint chunks = s->light_chunks;
  float16 acc_r = (float16)(0.0f), acc_g = (float16)(0.0f), acc_b = (float16)(0.0f);
  uint rays = 0;
  /* Materials without a specular term (a matte floor) skip the 16-lane pow(): it is most of the shading cost. */
  const int has_specular = ks.x != 0.0f || ks.y != 0.0f || ks.z != 0.0f;
  for (uint c = 0; c < chunks; ++c) {
    __global const float* chunk = light_soa + c * (PCL_LF_COUNT * PCL_PACKET);
    float16 kind = LF(PCL_LF_KIND);
    float16 dx = LF(PCL_LF_PX) - P.x, dy = LF(PCL_LF_PY) - P.y, dz = LF(PCL_LF_PZ) - P.z;
    float16 r2 = dx * dx + dy * dy + dz * dz;
    float16 r = sqrt(r2);
    float16 ax = LF(PCL_LF_AX), ay = LF(PCL_LF_AY), az = LF(PCL_LF_AZ);
#if PHONGCL_HAS_DIRECTIONAL
    int16 directional = kind == (float16)((float)PCL_LIGHT_DIRECTIONAL);
    float16 lx = select(dx / r, -ax, directional), ly = select(dy / r, -ay, directional),
            lz = select(dz / r, -az, directional);
#else
    float16 lx = dx / r, ly = dy / r, lz = dz / r;
#endif
    float16 k = N.x * lx + N.y * ly + N.z * lz;
    int16 active = (LF(PCL_LF_VALID) != 0.0f) & (k > 0.0f);
    if (!any(active)) continue;
    float16 scale = (float16)(1.0f);
#if PHONGCL_HAS_SPOT
    {
      /* q = |u - a|^2 with u = -l (lighting.cl's spot_factor) */
      float16 ex = lx + ax, ey = ly + ay, ez = lz + az;
      float16 m = LF(PCL_LF_CONE_SIGN) * (LF(PCL_LF_CONE_K) - (ex * ex + ey * ey + ez * ez));
      scale = select(scale, spot_factor16(m, LF(PCL_LF_CONE_W)), kind == (float16)((float)PCL_LIGHT_SPOT));
    }
#endif
#if PHONGCL_HAS_EMITTER
    {
      float16 cl = -(ax * lx + ay * ly + az * lz); /* axis . (-l) */
      float16 ce = select(cl, fabs(cl), LF(PCL_LF_TWO_SIDED) != 0.0f);
      scale = select(scale, ce, kind == (float16)((float)PCL_LIGHT_EMITTER));
    }
#endif
    active &= scale > 0.0f;
    scale = select(scale, scale / r2, LF(PCL_LF_INVERSE_SQUARE) != 0.0f);
#if PHONGCL_SHADOWS
    if (any(active)) {
      /* Each lane starts on the side of the surface its light is on; the lanes of each side form one packet with
         one origin (packet_triangle's shared-origin form), so a chunk whose lights straddle the plane of Ng traces
         two packets. */
      int16 front = (Ng.x * lx + Ng.y * ly + Ng.z * lz) >= 0.0f;
      rays += count_lanes(active);
      int16 sides[2] = {active & front, active & ~front};
      float3 origins[2] = {origin_front, origin_back};
      for (int side = 0; side < 2; ++side) {
        if (!any(sides[side])) continue;
        RayPacket pk;
        pk.o = origins[side];
        /* The segment origin -> light (t in (0, 1 - 1e-4): hits closer to the light than 1e-4 r are ignored), or
           the unit direction to infinity for directional lights. */
        pk.dx = LF(PCL_LF_PX) - pk.o.x;
        pk.dy = LF(PCL_LF_PY) - pk.o.y;
        pk.dz = LF(PCL_LF_PZ) - pk.o.z;
        pk.tmax = (float16)(1.0f - 1e-4f);
#if PHONGCL_HAS_DIRECTIONAL
        pk.dx = select(pk.dx, lx, directional);
        pk.dy = select(pk.dy, ly, directional);
        pk.dz = select(pk.dz, lz, directional);
        pk.tmax = select(pk.tmax, (float16)(INFINITY), directional);
#endif
        pk.ix = safe_rcp(pk.dx);
        pk.iy = safe_rcp(pk.dy);
        pk.iz = safe_rcp(pk.dz);
        active &= ~packet_occluded(nodes, tri_verts, &pk, sides[side]);
      }
    }
#endif
    float16 diffuse = k * scale;
    float16 spec = (float16)(0.0f);
#if PHONGCL_SPECULAR
    if (has_specular) {
#if PHONGCL_ANISOTROPY
      if (p->anisotropic) {
        /* SCENE_FORMAT.md "Anisotropic highlights", for either specular model: Blinn's N.H raised to the exponent
           of t = H.T, b = H.B (anisotropy.cl), here from the unnormalised h = l + v (the exponent's ratio does
           not depend on the length). */
        float16 hx, hy, hz;
        float16 sp = blinn_cosine16(N, V, lx, ly, lz, &hx, &hy, &hz);
        const float3 T = p->T, B = p->B;
        float16 t = T.x * hx + T.y * hy + T.z * hz, b = B.x * hx + B.y * hy + B.z * hz;
        spec = pow(sp, anisotropic_exponent16(t, b, shininess, p->shininess_v)) * scale;
      } else
#endif
      {
#if PHONGCL_BLINN
        float16 hx, hy, hz;
        float16 sp = blinn_cosine16(N, V, lx, ly, lz, &hx, &hy, &hz);
#else
        float16 rx = 2.0f * k * N.x - lx, ry = 2.0f * k * N.y - ly, rz = 2.0f * k * N.z - lz;
        float16 sp = fmax(0.0f, V.x * rx + V.y * ry + V.z * rz);
#endif
        spec = pow(sp, (float16)(shininess)) * scale;
      }
    }
#endif
    float16 zero = (float16)(0.0f);
    acc_r += select(zero, LF(PCL_LF_IR) * (kd.x * diffuse + ks.x * spec), active);
    acc_g += select(zero, LF(PCL_LF_IG) * (kd.y * diffuse + ks.y * spec), active);
    acc_b += select(zero, LF(PCL_LF_IB) * (kd.z * diffuse + ks.z * spec), active);
  }
  *shadow_rays += rays;
  /* Fixed-order reduction of the 16 lanes. */
  float8 r8 = acc_r.lo + acc_r.hi, g8 = acc_g.lo + acc_g.hi, b8 = acc_b.lo + acc_b.hi;
  float4 r4 = r8.lo + r8.hi, g4 = g8.lo + g8.hi, b4 = b8.lo + b8.hi;
  float2 r2_ = r4.lo + r4.hi, g2 = g4.lo + g4.hi, b2 = b4.lo + b4.hi;
  return (float3)(r2_.x + r2_.y, g2.x + g2.y, b2.x + b2.y);
}
#undef LF
