/* What the light loops read (lighting.cl, lighting_packet.cl): the scene's buffers, and the point being lit. */

/* The scene as the light loops see it: the binary BVH and the light list of the scalar loop, the packet BVH
   (PacketNode: 4-wide or binary, traverse_packet.cl) and the light chunks of the packet loop. Buffers the kernel
   variant does not read are placeholders. */
typedef struct {
  __global const PclBvhNode* nodes;
  __global const float4* tri_verts;
  __global const PclLight* lights;
  uint light_count;
  __global const PacketNode* packet_nodes;
  __global const float* light_soa;
  uint light_chunks;
} SceneRefs;

/* A point being lit (SCENE_FORMAT.md "Shading"), world space: P, the unit shading normal N and the unit geometric
   normal Ng (both facing the viewer; Ng decides the side of a light), the unit view vector V, the shadow-ray
   origins on each side of the surface (front: the side Ng points to), and the material's kd, ks and shininess. */
typedef struct {
  float3 P, N, Ng, V, origin_front, origin_back, kd, ks;
  float shininess;
} ShadingPoint;

inline ShadingPoint shading_point(float3 P, float3 N, float3 Ng, float3 V, float3 origin_front, float3 origin_back,
                                  float3 kd, float3 ks, float shininess) {
  ShadingPoint p = {P, N, Ng, V, origin_front, origin_back, kd, ks, shininess};
  return p;
}
