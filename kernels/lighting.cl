/* Direct lighting of SCENE_FORMAT.md "Shading" and "Lights": for each point-like light sample, the Phong (or
   Blinn) term kd*I*k/r^2 + ks*I*spec/r^2 with k = N.l, nothing where N.l <= 0, and a shadow ray when shadows are on;
   an anisotropic material's spec is that of "Anisotropic highlights" (anisotropy.cl).
   One light sample at a time: the scalar kernel variant (PHONGCL_PACKETS=0, for kernel experiments); production
   renders use lighting_packet.cl. Used per pixel (flat, phong) and per vertex (gouraud). */

/* The spot factor of SCENE_FORMAT.md "spot" in half-angle form (docs/ROBUSTNESS.md "Cones"): with u = -l and
   the packed axis a (negated for a wide cone), q = |u - a|^2 is 2(1 - c) for a narrow cone and 2(1 + c) for a
   wide one, exact to float precision however close c is to 1 or -1, where c itself would round to +-1.
   m = sign (k - q) is then (c - cos cutoff) * 2, and t = m / w the smoothstep's argument; w == 0: a step. */
inline float spot_factor(float m, float w) {
  if (!(w > 0.0f)) return (m >= 0.0f) ? 1.0f : 0.0f;
  float t = clamp(m / w, 0.0f, 1.0f);
  return t * t * (3.0f - 2.0f * t);
}

/* The direct lighting at point p (shading_point.cl); *shadow_rays counts the rays traced. */
inline float3 direct_lighting(const SceneRefs* s, const ShadingPoint* p, uint* shadow_rays) {
  const float3 P = p->P, N = p->N, Ng = p->Ng, V = p->V, origin_front = p->origin_front,
               origin_back = p->origin_back, kd = p->kd, ks = p->ks;
  const float shininess = p->shininess;
  float3 acc = (float3)(0.0f);
  for (uint i = 0; i < s->light_count; ++i) {
    __global const PclLight* L = &s->lights[i];
    uint kind = L->kind;
    float3 I = vload3(0, L->intensity);
    float3 l;
    float r2 = 1.0f;
    float3 lp = vload3(0, L->position);
#if PHONGCL_HAS_DIRECTIONAL
    if (kind == PCL_LIGHT_DIRECTIONAL) {
      l = -vload3(0, L->axis);
    } else
#endif
    {
      float3 d = lp - P;
      r2 = dot(d, d);
      l = d / sqrt(r2);
    }
    float k = dot(N, l);
    if (!(k > 0.0f)) continue;
#if PHONGCL_HAS_SPOT
    if (kind == PCL_LIGHT_SPOT) {
      float3 e = l + vload3(0, L->axis); /* -(u - a) */
      float m = dot(e, e);
      m = (L->flags & PCL_LIGHT_FLAG_WIDE_CONE) ? m - L->cone_k : L->cone_k - m;
      float f = spot_factor(m, L->cone_w);
      if (f == 0.0f) continue;
      I *= f;
    }
#endif
#if PHONGCL_HAS_EMITTER
    if (kind == PCL_LIGHT_EMITTER) {
      float c = dot(vload3(0, L->axis), -l);
      c = (L->flags & PCL_LIGHT_FLAG_TWO_SIDED) ? fabs(c) : c;
      if (!(c > 0.0f)) continue;
      I *= c;
    }
#endif
    if (L->flags & PCL_LIGHT_FLAG_INVERSE_SQUARE) I /= r2;
#if PHONGCL_SHADOWS
    {
      float3 o = (dot(Ng, l) >= 0.0f) ? origin_front : origin_back;
      ++*shadow_rays;
#if PHONGCL_HAS_DIRECTIONAL
      if (kind == PCL_LIGHT_DIRECTIONAL) {
        if (trace_any(s->nodes, s->tri_verts, o, l, INFINITY)) continue;
      } else
#endif
      {
        /* The segment o -> light; hits closer to the light than 1e-4 r are ignored. */
        if (trace_any(s->nodes, s->tri_verts, o, lp - o, 1.0f - 1e-4f)) continue;
      }
    }
#endif
    float3 c = kd * k;
#if PHONGCL_SPECULAR
#if PHONGCL_ANISOTROPY
    if (p->anisotropic) {
      /* SCENE_FORMAT.md "Anisotropic highlights", for either specular model: Blinn's N.H (H = 0 where l + v = 0, so
         spec = 0) raised to the exponent of t = H.T, b = H.B (anisotropy.cl). */
      float3 H = normalize(l + V);
      float sp = fmax(0.0f, dot(N, H));
      c += ks * pow(sp, anisotropic_exponent(dot(H, p->T), dot(H, p->B), shininess, p->shininess_v));
    } else
#endif
    {
#if PHONGCL_BLINN
      float3 H = normalize(l + V);
      float sp = fmax(0.0f, dot(N, H));
#else
      float3 R = 2.0f * k * N - l;
      float sp = fmax(0.0f, dot(V, R));
#endif
      c += ks * pow(sp, shininess);
    }
#endif
    acc += I * c;
  }
  return acc;
}
