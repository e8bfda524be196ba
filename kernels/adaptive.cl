/* Adaptive shadow rays (PHONGCL_ADAPTIVE, `phongcl render --adaptive TOL`; docs/SAMPLING.md "Adaptive sampling"):
   every sample is shaded; only the shadow rays adapt, and only for lights sampled on a k x k grid. Such a light's
   strata form cells of PCL_LATTICE_CELL x PCL_LATTICE_CELL (4 x 4; h x h cells, h = ceil(k / 4)). The host
   (host/render/adaptive_lights.cpp) packs, per light: the cells' probes (one sample per cell, at a dithered
   offset), 16 per chunk in Morton order of the cells; the border probes (every third stratum of the grid's border
   and its corners), in order along the border; then one chunk per cell with its other samples. Each lane's VALID
   field is 1 + q + 4096 (u + 4 v): q = 64 r + c its cell, (u, v) its stratum in the cell. Per shading point and
   light (lattice_lighting):
   1. every probe's ray is traced, and the cells of the probes that got through and of those that were blocked are
      marked in two bit lattices (rows of h bits; a probe behind the surface or outside the light's cone marks
      nothing);
   2. a cell next to a change is a lit one (marked through) with a dark (marked blocked) edge neighbour, or the
      other way round. The estimated error, were no other ray traced, is the mean unshadowed probe contribution
      times sqrt(s n) / 2: n the cells next to a change, s the samples per cell not traced, each taken as wrong
      with probability 1/4;
   3. the cells their probes left unmarked are traced, and, unless the estimate is below the tolerance, the cells
      next to a change; then, round by round, the untraced edge neighbours of a traced cell on each side where a
      ray of a stratum along that side disagreed with the cell's probes (the edge runs into them), until a round
      finds no new cell;
   4. every other cell takes its probes' verdict: a lit cell's samples are shaded without rays, a dark one's add
      nothing.
   A point in full light or full shadow traces the probes only; a penumbra point also the cells along its shadow
   edges. Sums are added in a fixed order, so the result does not depend on the local size. The lights not sampled
   on a grid are in one range (lattice 0) whose rays are all traced. */

#if PHONGCL_PACKETS
#define LANES_TO_ARRAY(v, a) vstore16((v), 0, (a))
#else
#define LANES_TO_ARRAY(v, a) ((a)[0] = (v))
#endif

/* A lane's cell q = 64 r + c from its VALID field 1 + q + 4096 (u + 4 v), (u, v) its stratum in the cell. */
inline uint cell_of(float tag) { return ((uint)tag - 1u) & 4095u; }
#if PHONGCL_PACKETS
#define LANE_INT(x) convert_int16(x)
#else
#define LANE_INT(x) ((int)(x))
#endif

/* Sets the bits of the lanes' cells (from their VALID fields) in rows `through` where mask `a` is set and in
   rows `blocked` where `b` is. */
inline void mark_cells(lanef valid, lanei a, lanei b, ulong* through, ulong* blocked) {
  float v[PCL_LANES];
  int ma[PCL_LANES], mb[PCL_LANES];
  LANES_TO_ARRAY(valid, v);
  LANES_TO_ARRAY(a, ma);
  LANES_TO_ARRAY(b, mb);
  for (uint l = 0; l < PCL_LANES; ++l) {
    if (v[l] == 0.0f) continue;
    const uint q = cell_of(v[l]);
    const ulong bit = 1ul << (q & 63u);
    if (ma[l] != 0) through[q >> 6] |= bit;
    if (mb[l] != 0) blocked[q >> 6] |= bit;
  }
}

/* Whether cell q (64 r + c) is set in rows `rows`. */
inline int cell_set(const ulong* rows, uint q) { return (int)((rows[q >> 6] >> (q & 63u)) & 1ul); }

/* Rows `out` = the cells of `in` and their 4 edge neighbours (rows of h bits, row_bits their mask). */
inline void dilate_cells(const ulong* in, ulong* out, uint h, ulong row_bits) {
  for (uint r = 0; r < h; ++r) {
    const ulong m = in[r] | (r > 0u ? in[r - 1u] : 0ul) | (r + 1u < h ? in[r + 1u] : 0ul);
    out[r] = (m | (in[r] << 1) | (in[r] >> 1)) & row_bits;
  }
}

#if PHONGCL_SHADOWS
/* Shades and traces one chunk's PCL_LANES lanes and adds the contributions of the lanes that get through (*lit) to
   the accumulators; *hidden: the active lanes that were blocked. Returns 0, and leaves *t, *lit and *hidden partly
   unset, when no lane can add anything (chunk_terms). */
inline int traced_chunk(const SceneRefs* s, const ShadingPoint* p, __global const float* chunk, int has_specular,
                        lanef* acc_r, lanef* acc_g, lanef* acc_b, uint* rays, ChunkTerms* t, lanei* lit,
                        lanei* hidden) {
  const lanef zero = LANEF(0.0f);
  if (!chunk_terms(p, chunk, has_specular, t)) return 0;
  *hidden = chunk_blocked(s, p, chunk, t, t->active, rays);
  *lit = t->active & ~*hidden;
  *acc_r += select(zero, t->cr, *lit);
  *acc_g += select(zero, t->cg, *lit);
  *acc_b += select(zero, t->cb, *lit);
  return 1;
}

/* The lighting of one lattice range at point p, added to the accumulators. */
inline void lattice_lighting(const SceneRefs* s, const ShadingPoint* p, PclLightRange range, int has_specular,
                             lanef* acc_r, lanef* acc_g, lanef* acc_b, uint* rays, uint* traced) {
  const uint per_chunk = PCL_PACKET / PCL_LANES;
  const uint h = min(range.lattice, (uint)PCL_LATTICE_MAX);
  const ulong row_bits = h == 64u ? ~0ul : (1ul << h) - 1ul;
  __global const float* base = s->light_soa + range.first * (PCL_LF_COUNT * PCL_PACKET);
  ulong through[PCL_LATTICE_MAX], blocked[PCL_LATTICE_MAX], todo[PCL_LATTICE_MAX], done[PCL_LATTICE_MAX],
      surprise[PCL_LATTICE_MAX]; /* surprise: the cells the edges run into, traced next round (and scratch) */
  for (uint r = 0; r < h; ++r) through[r] = blocked[r] = done[r] = 0ul;
  /* 1. The probes: the cells', then the border's. */
  const uint probe_chunks = (range.probes + PCL_PACKET - 1u) / PCL_PACKET;
  const uint border_chunks = (range.border + PCL_PACKET - 1u) / PCL_PACKET;
  float probe_sum = 0.0f; /* their unshadowed contributions, mean of the channels */
  uint probes = 0;        /* probes traced */
  for (uint c = 0; c < probe_chunks + border_chunks; ++c)
    for (uint g = 0; g < per_chunk; ++g) {
      __global const float* chunk = base + c * (PCL_LF_COUNT * PCL_PACKET) + g * PCL_LANES;
      const lanef valid = LANE_LOAD(chunk + PCL_LF_VALID * PCL_PACKET);
      *traced += count_lanes(LANE_MASK(valid != 0.0f));
      ChunkTerms t;
      lanei lit, hidden;
      if (!traced_chunk(s, p, chunk, has_specular, acc_r, acc_g, acc_b, rays, &t, &lit, &hidden)) continue;
      probe_sum += lane_sum(t.cr + t.cg + t.cb) * (1.0f / 3.0f);
      probes += count_lanes(t.active);
      mark_cells(valid, lit, t.active & hidden, through, blocked);
    }
  /* 2. The cells next to a visibility change: a lit cell (its probe got through) with a dark edge neighbour (its
     probe was blocked), or the other way round. */
  dilate_cells(through, todo, h, row_bits);
  dilate_cells(blocked, surprise, h, row_bits);
  uint next_to_change = 0;
  for (uint r = 0; r < h; ++r) {
    todo[r] = (through[r] & surprise[r]) | (blocked[r] & todo[r]);
    next_to_change += (uint)popcount(todo[r]);
  }
  const float per_cell = (float)(range.samples - range.probes - range.border) / (float)(h * h); /* untraced */
  const float err =
      probes == 0u ? 0.0f : probe_sum / (float)probes * sqrt(per_cell * (float)next_to_change) * 0.5f;
  const int follow = next_to_change != 0u && !(err < s->tolerance);
  /* 3. Trace the cells whose probe marks nothing and, unless below the tolerance, those next to a change; then,
     round by round, the untraced edge neighbours of a traced cell on the sides where a ray of a stratum along that
     side disagreed with the cell's probe (the edge runs into them), until no new cell is found. */
  for (uint r = 0; r < h; ++r) todo[r] = (~(through[r] | blocked[r]) & row_bits) | (follow ? todo[r] : 0ul);
  for (;;) {
    ulong pending = 0ul;
    for (uint r = 0; r < h; ++r) {
      surprise[r] = 0ul;
      pending |= todo[r];
    }
    if (pending == 0ul) break;
    for (uint c = probe_chunks + border_chunks; c < range.chunks; ++c) {
      __global const float* cell_chunk = base + c * (PCL_LF_COUNT * PCL_PACKET);
      const uint q = cell_of(cell_chunk[PCL_LF_VALID * PCL_PACKET]); /* lane 0 is always a sample */
      if (!cell_set(todo, q)) continue;
      const int verdict = cell_set(through, q) && !cell_set(blocked, q);
      lanei sides = LANEI(0); /* per lane: the sides of the cell its stratum touches where its ray disagreed */
      for (uint g = 0; g < per_chunk; ++g) {
        __global const float* chunk = cell_chunk + g * PCL_LANES;
        const lanef tag = LANE_LOAD(chunk + PCL_LF_VALID * PCL_PACKET);
        *traced += count_lanes(LANE_MASK(tag != 0.0f));
        ChunkTerms t;
        lanei lit, hidden;
        if (!traced_chunk(s, p, chunk, has_specular, acc_r, acc_g, acc_b, rays, &t, &lit, &hidden)) continue;
        const lanei disagrees = verdict ? (t.active & hidden) : lit;
        const lanei at = (LANE_INT(tag) - 1) >> 12, u = at & 3, v = at >> 2;
        sides |= disagrees & ((LANE_MASK(u == 0) & 1) | (LANE_MASK(u == PCL_LATTICE_CELL - 1) & 2) |
                              (LANE_MASK(v == 0) & 4) | (LANE_MASK(v == PCL_LATTICE_CELL - 1) & 8));
      }
      const int side = or_lanes(sides);
      if (side == 0 || !follow) continue;
      /* The edge reaches the neighbours on those sides: trace them next. */
      const uint r = q >> 6, col = q & 63u;
      if ((side & 1) && col > 0u) surprise[r] |= 1ul << (col - 1u);
      if ((side & 2) && col + 1u < h) surprise[r] |= 1ul << (col + 1u);
      if ((side & 4) && r > 0u) surprise[r - 1u] |= 1ul << col;
      if ((side & 8) && r + 1u < h) surprise[r + 1u] |= 1ul << col;
    }
    for (uint r = 0; r < h; ++r) {
      done[r] |= todo[r];
      todo[r] = surprise[r] & ~done[r];
    }
  }
  /* 4. Every other cell takes its probe's verdict: lit ones are shaded without rays, dark ones add nothing. */
  for (uint c = probe_chunks + border_chunks; c < range.chunks; ++c) {
    __global const float* cell_chunk = base + c * (PCL_LF_COUNT * PCL_PACKET);
    const uint q = cell_of(cell_chunk[PCL_LF_VALID * PCL_PACKET]);
    if (cell_set(done, q) || !cell_set(through, q) || cell_set(blocked, q)) continue;
    for (uint g = 0; g < per_chunk; ++g) {
      __global const float* chunk = cell_chunk + g * PCL_LANES;
      ChunkTerms t;
      if (!chunk_terms(p, chunk, has_specular, &t)) continue;
      *acc_r += t.cr;
      *acc_g += t.cg;
      *acc_b += t.cb;
    }
  }
}
#endif

/* The direct lighting at point p (shading_point.cl); *shadow_rays counts the rays traced, *samples the light
   samples whose ray was traced or, behind the surface, would have been (valid lanes of the chunks traced). */
inline float3 adaptive_lighting(const SceneRefs* s, const ShadingPoint* p, uint* shadow_rays, uint* samples) {
  const uint per_chunk = PCL_PACKET / PCL_LANES;
  const int has_specular = has_specular_term(p);
  lanef acc_r = LANEF(0.0f), acc_g = LANEF(0.0f), acc_b = LANEF(0.0f);
  uint rays = 0, traced = 0;
  for (uint light = 0; light < s->light_ranges_count; ++light) {
    const PclLightRange range = s->light_ranges[light];
#if PHONGCL_SHADOWS
    if (range.lattice != 0u) {
      lattice_lighting(s, p, range, has_specular, &acc_r, &acc_g, &acc_b, &rays, &traced);
      continue;
    }
#endif
    for (uint c = 0; c < range.chunks; ++c)
      for (uint g = 0; g < per_chunk; ++g) {
        __global const float* chunk =
            s->light_soa + (range.first + c) * (PCL_LF_COUNT * PCL_PACKET) + g * PCL_LANES;
        traced += count_lanes(LANE_MASK(LANE_LOAD(chunk + PCL_LF_VALID * PCL_PACKET) != 0.0f));
        lanef cr, cg, cb;
        if (!chunk_lighting(s, p, chunk, has_specular, &cr, &cg, &cb, &rays)) continue;
        acc_r += cr;
        acc_g += cg;
        acc_b += cb;
      }
  }
  *shadow_rays += rays;
  *samples += traced;
  return (float3)(lane_sum(acc_r), lane_sum(acc_g), lane_sum(acc_b));
}
