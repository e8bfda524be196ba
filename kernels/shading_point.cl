/* What the light loop reads (lighting.cl): the scene's buffers, and the point being lit. */

/* The scene as the light loop sees it: the shadow rays' BVH (PacketNode: 4-wide or binary, traverse_packet.cl),
   the triangles, and the light samples in chunks of PCL_PACKET (with PHONGCL_ADAPTIVE, also each light's range of
   chunks). */
typedef struct {
  __global const float4* tri_verts;
  __global const PacketNode* packet_nodes;
  __global const float* light_soa;
  uint light_chunks;
#if PHONGCL_ADAPTIVE
  /* adaptive.cl: the chunk ranges of the lights and the tolerance (docs/SAMPLING.md "Adaptive sampling") */
  __global const PclLightRange* light_ranges;
  uint light_ranges_count;
  float tolerance;
#endif
} SceneRefs;

/* A point being lit (docs/FORMAT.md "Shading"), world space: P, the unit shading normal N and the unit geometric
   normal Ng (both facing the viewer; Ng decides the side of a light), the unit view vector V, the shadow-ray
   origins on each side of the surface (front: the side Ng points to), and the material's kd, ks and shininess.
   With PHONGCL_ANISOTROPY, an anisotropic material (PclObject.anisotropic) also has the tangent frame T, B of N
   (anisotropy.cl; zero where the axis is along N) and shininess_v; shininess is then its shininess_u. */
typedef struct {
  float3 P, N, Ng, V, origin_front, origin_back, kd, ks;
  float shininess;
#if PHONGCL_ANISOTROPY
  float3 T, B;
  float shininess_v;
  int anisotropic;
#endif
} ShadingPoint;

/* The point lit with the material of object `object` (ob = &objects[object]; kd is passed on its own because vertex
   colours replace it). `anisotropy` is the per-object PclAnisotropy buffer, read only for anisotropic materials. */
inline ShadingPoint shading_point(float3 P, float3 N, float3 Ng, float3 V, float3 origin_front, float3 origin_back,
                                  float3 kd, __global const PclObject* ob,
                                  __global const PclAnisotropy* anisotropy, uint object) {
  ShadingPoint p;
  p.P = P;
  p.N = N;
  p.Ng = Ng;
  p.V = V;
  p.origin_front = origin_front;
  p.origin_back = origin_back;
  p.kd = kd;
  p.ks = vload3(0, ob->ks);
  p.shininess = ob->shininess;
#if PHONGCL_ANISOTROPY
  /* docs/FORMAT.md "Anisotropic highlights": T follows this point's N (the vertex normal for gouraud). */
  p.anisotropic = ob->anisotropic != 0u;
  p.shininess_v = p.shininess;
  p.T = p.B = (float3)(0.0f);
  if (p.anisotropic) {
    __global const PclAnisotropy* an = &anisotropy[object];
    p.shininess_v = an->shininess_v;
    anisotropic_frame(vload3(0, an->axis), N, &p.T, &p.B);
  }
#endif
  return p;
}
