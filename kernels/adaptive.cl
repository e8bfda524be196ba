/* Adaptive light sampling (PHONGCL_ADAPTIVE, `phongcl render --adaptive TOL`; docs/SAMPLING.md "Adaptive
   sampling"). The host packs each light's samples into chunks of PCL_PACKET of its own (16 samples consecutive in
   Morton order, as without the option) and puts the chunks in a spread order (host/render/adaptive_lights.cpp):
   every prefix of 4^j chunks covers the light like a Sobol net. Per shading point and light the loop visits the
   chunks in that order, one packet each (chunk_lighting, lighting.cl). After m valid samples of the light's M the
   estimate is (M / m) times the sum of their contributions. At n = min_chunks chunks, then 2 n, 4 n, ..., the error
   of that estimate is taken as that of a sum of n independent chunks, (M / m) sqrt(n var(c)), var(c) the sample
   variance of the visited chunks' sums (mean of the channels). The light stops there when the error is below the
   tolerance and, at the first test, only where every sample seen so far added light or none did (no shadow edge,
   horizon or cone edge crossing the light) and the highlight seen is below the tolerance too (a glossy lobe can be
   narrower than the light); otherwise it goes on, up to every chunk, where M / m = 1 exactly. A point in full light
   or full shadow with smooth shading stops at min_chunks; a penumbra point refines. Sums are added in a fixed
   order, so the result does not depend on the local size. */

/* The direct lighting at point p (shading_point.cl); *shadow_rays counts the rays traced, *samples the light
   samples visited (valid lanes of the chunks visited). */
inline float3 adaptive_lighting(const SceneRefs* s, const ShadingPoint* p, uint* shadow_rays, uint* samples) {
  __global const float* light_soa = s->light_soa;
  const uint per_chunk = PCL_PACKET / PCL_LANES;
  const int has_specular = has_specular_term(p);
  const uint min_chunks = max(2u, s->min_chunks);
  float3 total = (float3)(0.0f);
  uint rays = 0, visited = 0;
  for (uint light = 0; light < s->light_ranges_count; ++light) {
    const PclLightRange range = s->light_ranges[light];
    if (range.chunks == 0u || range.samples == 0u) continue;
    lanef acc_r = LANEF(0.0f), acc_g = LANEF(0.0f), acc_b = LANEF(0.0f);
    float sum = 0.0f, sum2 = 0.0f; /* of the visited chunks' contributions (each the sum of its lanes) */
    uint next = min_chunks, seen = 0, lit = 0;
    float specular = 0.0f;
    for (uint c = 0; c < range.chunks; ++c) {
      __global const float* chunk_base = light_soa + (range.first + c) * (PCL_LF_COUNT * PCL_PACKET);
      float chunk_sum = 0.0f;
      for (uint g = 0; g < per_chunk; ++g) {
        __global const float* chunk = chunk_base + g * PCL_LANES;
        seen += count_lanes(LANE_MASK(LANE_LOAD(chunk + PCL_LF_VALID * PCL_PACKET) != 0.0f));
        lanef cr, cg, cb;
        if (!chunk_lighting(s, p, chunk, has_specular, &cr, &cg, &cb, &rays, &lit, &specular)) continue;
        acc_r += cr;
        acc_g += cg;
        acc_b += cb;
        chunk_sum += lane_sum(cr + cg + cb);
      }
      chunk_sum *= 1.0f / 3.0f; /* mean of the channels */
      sum += chunk_sum;
      sum2 += chunk_sum * chunk_sum;
      if (c + 1u == next) {
        if (next < range.chunks && range.exact == 0u) {
          const float n = (float)(c + 1u);
          const float var = fmax(0.0f, (sum2 - sum * sum / n) / (n - 1.0f));
          const float err = ((float)range.samples / (float)seen) * sqrt(n * var);
          const int uniform = lit == 0u || lit == seen;
          const float spec = ((float)range.samples / (float)seen) * specular * (1.0f / 3.0f);
          if (err < s->tolerance && ((uniform && spec < s->tolerance) || next > min_chunks)) break;
        }
        next *= 2u;
      }
    }
    visited += seen;
    /* seen > 0: a range holds only chunks with at least one valid lane. seen == samples after every chunk. */
    const float scale = (float)range.samples / (float)seen;
    total += (float3)(lane_sum(acc_r), lane_sum(acc_g), lane_sum(acc_b)) * scale;
  }
  *shadow_rays += rays;
  *samples += visited;
  return total;
}
