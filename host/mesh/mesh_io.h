// Reads OBJ, OFF, PLY and STL meshes with OpenMesh into a TriMesh (SCENE_FORMAT.md "Objects": polygons
// fan-triangulated from their first vertex, vertex colours and normals when the file has them). OpenMesh types
// stay inside mesh/. Missing, unreadable, truncated or face-less files throw InputError naming the file.
#pragma once
#include <filesystem>

#include "mesh/tri_mesh.h"

namespace phongcl {

TriMesh load_mesh(const std::filesystem::path& file);

}  // namespace phongcl
