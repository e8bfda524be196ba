/* The one header of structs shared by host C++ and OpenCL C. Only 4-byte scalars, explicit padding to 16-byte
   multiples; sizes and offsets are checked by static_assert on the host (host/render/layout_check.cpp) and by a
   probe kernel on the device (tests/device/test_device_layout.cpp). */
#ifndef PHONGCL_SHARED_TYPES_H
#define PHONGCL_SHARED_TYPES_H

#ifdef __OPENCL_VERSION__
typedef uint pcl_uint;
#else
#include <cstdint>
typedef std::uint32_t pcl_uint;
#endif

/* BVH node: inner when count == 0 (children at first, first + 1), else a leaf of count triangles from first. */
typedef struct {
  float bmin[3];
  pcl_uint first;
  float bmax[3];
  pcl_uint count;
} PclBvhNode; /* 32 bytes */

/* 4-wide BVH node of the packet traversal (host/bvh/bvh4.h collapses the binary tree into it): the boxes of up to
   four children as structure of arrays, so one float4 operation handles a coordinate of all four. child[k] is an
   inner node's index (count[k] == 0), the first triangle of a leaf (count[k] > 0 triangles), or nothing
   (count[k] == PCL_BVH4_EMPTY; used slots come first). */
typedef struct {
  float bmin_x[4], bmin_y[4], bmin_z[4];
  float bmax_x[4], bmax_y[4], bmax_z[4];
  pcl_uint child[4];
  pcl_uint count[4];
} PclBvh4Node; /* 128 bytes */

#define PCL_BVH4_EMPTY 0xffffffffu

/* Per-triangle shading data, in BVH leaf order: render-vertex indices and the object. */
typedef struct {
  pcl_uint v[3];
  pcl_uint object;
} PclTriangle; /* 16 bytes */

/* Per-object material and shading (material flattened into the object). */
typedef struct {
  float ka[4];
  float kd[4];
  float ks[4];
  float shininess;        /* the exponent; for an anisotropic material its shininess_u */
  pcl_uint shading;       /* PCL_SHADING_* */
  pcl_uint vertex_colors; /* 1: the vertex colour replaces ka and kd */
  pcl_uint anisotropic;   /* 1: the material has `anisotropy` (read only with PHONGCL_ANISOTROPY; PclAnisotropy) */
} PclObject; /* 64 bytes */

/* The anisotropic highlight of an object (docs/FORMAT.md "Anisotropic highlights"), in a buffer indexed like the
   objects that only scenes with anisotropic materials get (zero for the others). */
typedef struct {
  float axis[3];     /* a = normalize(M3 axis): the object's axis in world space, a unit direction */
  float shininess_v; /* the exponent across the axis (shininess_u is PclObject.shininess) */
} PclAnisotropy; /* 16 bytes */

#define PCL_SHADING_FLAT 0u
#define PCL_SHADING_GOURAUD 1u
#define PCL_SHADING_PHONG 2u

/* A point-like light sample (host: lights/light_samples.h). */
typedef struct {
  float position[4];  /* xyz */
  float intensity[4]; /* rgb */
  float axis[4];      /* spot: cone direction (negated for a wide cone); directional: direction of travel;
                         emitter: unit normal */
  float cone_k;       /* spot: the cone in half-angle form (host/render/packed_scene.cpp, docs/ROBUSTNESS.md):
                         2(1 - cos cutoff), or 2(1 + cos cutoff) for a wide cone (cutoff > 90) */
  float cone_w;       /* spot: 2(cos(cutoff - soft_edge) - cos cutoff), the soft ramp's width; 0: a hard edge */
  pcl_uint kind;  /* PCL_LIGHT_* */
  pcl_uint flags; /* PCL_LIGHT_FLAG_* */
} PclLight; /* 64 bytes */

#define PCL_LIGHT_POINT 0u
#define PCL_LIGHT_SPOT 1u
#define PCL_LIGHT_DIRECTIONAL 2u
#define PCL_LIGHT_EMITTER 3u
#define PCL_LIGHT_FLAG_INVERSE_SQUARE 1u
#define PCL_LIGHT_FLAG_TWO_SIDED 2u
#define PCL_LIGHT_FLAG_WIDE_CONE 4u /* spot: cone_k and axis are of the wide form */

/* Light samples for the packet kernels, structure of arrays in chunks of 16: chunk c, field f is the 16 floats at
   (c * PCL_LF_COUNT + f) * 16. Kinds and flags are stored as small whole floats; padding lanes have valid = 0. */
#define PCL_LF_PX 0
#define PCL_LF_PY 1
#define PCL_LF_PZ 2
#define PCL_LF_IR 3
#define PCL_LF_IG 4
#define PCL_LF_IB 5
#define PCL_LF_AX 6
#define PCL_LF_AY 7
#define PCL_LF_AZ 8
#define PCL_LF_CONE_K 9
#define PCL_LF_CONE_W 10
#define PCL_LF_KIND 11
#define PCL_LF_INVERSE_SQUARE 12
#define PCL_LF_TWO_SIDED 13
#define PCL_LF_VALID 14
#define PCL_LF_CONE_SIGN 15 /* spot: 1, or -1 for a wide cone */
#define PCL_LF_COUNT 16
#define PCL_PACKET 16

/* With PHONGCL_ADAPTIVE (docs/SAMPLING.md "Adaptive sampling"): the chunks of one light sampled on a grid, or of
   every other light together, in the order the light loop visits them (host/render/adaptive_lights.cpp). */
typedef struct {
  pcl_uint first;   /* first chunk */
  pcl_uint chunks;  /* number of chunks */
  pcl_uint samples; /* valid lanes in them: the light's M */
  pcl_uint lattice; /* h, the side of the light's lattice of cells (h x h cells of PCL_LATTICE_CELL^2 strata;
                       at most PCL_LATTICE_MAX); 0: every ray is traced (the lights not sampled on a grid) */
  pcl_uint probes;  /* the cells' probes, in the first ceil(probes / 16) chunks */
  pcl_uint border;  /* the border probes, in the next ceil(border / 16) chunks */
  pcl_uint pad[2];
} PclLightRange;    /* 32 bytes */
#define PCL_LATTICE_MAX 64
#define PCL_LATTICE_CELL 4 /* a cell: 4 x 4 strata, its probe and one chunk of the other 15 */

/* The camera of docs/FORMAT.md "Camera", precomputed on the host. Kernels work in camera-relative coordinates
   (docs/ROBUSTNESS.md): every position they get is world position - eye, rounded to float after the subtraction,
   so the eye is (0, 0, 0) in renders. */
typedef struct {
  float eye[4];
  float forward[4]; /* f */
  float right[4];   /* r * t_x */
  float up[4];      /* u' * t_y */
  pcl_uint width;
  pcl_uint height;
  pcl_uint samples; /* render.supersampling k: k x k camera rays per pixel (1: one ray) */
  pcl_uint sub;     /* the sub-sample a launch traces, j k + i (docs/FORMAT.md "Camera"; read only with
                       PHONGCL_SUPERSAMPLING) */
} PclCamera; /* 80 bytes */

/* Primary hit record, one per pixel (the wavefront's hit buffer). */
typedef struct {
  float position[4]; /* xyz: hit point from barycentrics (camera-relative); w: 1 hit, 0 miss */
  float normal[4];   /* shading normal, facing the viewer */
  float geometric[4];/* xyz: unit geometric normal, facing the viewer; w: the shadow-ray offset magnitude
                        (kernels/offset.cl) */
  float bary[4];     /* b0, b1, b2, w: 1 for a back-face hit */
  pcl_uint triangle; /* index in BVH order */
  pcl_uint object;
  pcl_uint pad[2];
} PclHit; /* 80 bytes */

#endif
