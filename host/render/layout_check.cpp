// Host-side static checks of the struct layout shared with the kernels (kernels/shared/types.h, the one header of
// structs shared by host and kernels). The device side is checked by the layout_probe kernel in the device tests.
#include <cstddef>

#include "kernels/shared/types.h"
#include "render/layout_check.h"

namespace phongcl {
static_assert(sizeof(PclBvhNode) == 32 && offsetof(PclBvhNode, first) == 12 && offsetof(PclBvhNode, bmax) == 16 &&
              offsetof(PclBvhNode, count) == 28);
static_assert(sizeof(PclTriangle) == 16 && offsetof(PclTriangle, object) == 12);
static_assert(sizeof(PclLightRange) == 32 && offsetof(PclLightRange, lattice) == 12 &&
              offsetof(PclLightRange, probes) == 16 && offsetof(PclLightRange, border) == 20);
static_assert(PCL_LATTICE_CELL * PCL_LATTICE_CELL - 1 <= PCL_PACKET, "a cell's samples besides its probe fill one chunk");
static_assert(sizeof(PclObject) == 64 && offsetof(PclObject, shininess) == 48 &&
              offsetof(PclObject, vertex_colors) == 56);
static_assert(sizeof(PclLight) == 64 && offsetof(PclLight, axis) == 32 && offsetof(PclLight, cone_k) == 48 &&
              offsetof(PclLight, flags) == 60);
static_assert(sizeof(PclAnisotropy) == 16 && offsetof(PclAnisotropy, shininess_v) == 12);
static_assert(offsetof(PclObject, anisotropic) == 60);
static_assert(sizeof(PclCamera) == 80 && offsetof(PclCamera, width) == 64 && offsetof(PclCamera, samples) == 72 &&
              offsetof(PclCamera, sub) == 76);
static_assert(sizeof(PclHit) == 80 && offsetof(PclHit, triangle) == 64 && offsetof(PclHit, object) == 68);
static_assert(sizeof(PclBvh4Node) == 128 && offsetof(PclBvh4Node, bmax_x) == 48 &&
              offsetof(PclBvh4Node, child) == 96 && offsetof(PclBvh4Node, count) == 112);

std::vector<unsigned> expected_layout() {
  return {sizeof(PclBvhNode),           sizeof(PclTriangle),          sizeof(PclObject),
          sizeof(PclLight),             sizeof(PclCamera),            sizeof(PclHit),
          offsetof(PclBvhNode, count),  offsetof(PclObject, shininess), offsetof(PclObject, vertex_colors),
          offsetof(PclLight, cone_k),   offsetof(PclLight, flags),  offsetof(PclCamera, width),
          offsetof(PclHit, triangle),   offsetof(PclHit, object),     offsetof(PclBvhNode, bmax),
          offsetof(PclLight, axis),     sizeof(PclBvh4Node),          offsetof(PclBvh4Node, bmax_x),
          offsetof(PclBvh4Node, child), offsetof(PclBvh4Node, count), sizeof(PclAnisotropy),
          offsetof(PclAnisotropy, shininess_v), offsetof(PclObject, anisotropic), offsetof(PclCamera, samples),
          offsetof(PclCamera, sub)};
}
}  // namespace phongcl
