/* The scene-wide specialisation (host/render/kernel_features.h): every PHONGCL_* feature
   define must be given a value 0 or 1 by the host (host/render/kernel_features.cpp); a missing one is an error. */
#ifndef PHONGCL_FEATURES_H
#define PHONGCL_FEATURES_H

#if !defined(PHONGCL_SHADOWS) || !defined(PHONGCL_BLINN) || !defined(PHONGCL_HAS_POINT) || \
    !defined(PHONGCL_HAS_SPOT) || !defined(PHONGCL_HAS_DIRECTIONAL) || !defined(PHONGCL_HAS_EMITTER) || \
    !defined(PHONGCL_VERTEX_COLORS) || !defined(PHONGCL_GOURAUD) || !defined(PHONGCL_PHONG_SHADING) || \
    !defined(PHONGCL_SPECULAR) || !defined(PHONGCL_PACKETS) || !defined(PHONGCL_BVH4) || \
    !defined(PHONGCL_ANISOTROPY) || !defined(PHONGCL_SUPERSAMPLING) || \
    !defined(PHONGCL_ADAPTIVE)
#error "phongcl: a PHONGCL_* feature define is missing (host/render/kernel_features.cpp gives them all)"
#endif

#endif
