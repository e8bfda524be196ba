// The plain OpenMesh 9 read path of the mesh module (SCENE_FORMAT.md "Objects"), exposed so that tests can check
// phongcl's own ASCII OFF reader against it. No OpenMesh type appears here; load_mesh() (mesh/mesh_io.h) is the
// entry point everything else uses.
#pragma once
#include <filesystem>

#include "mesh/tri_mesh.h"

namespace phongcl {

// Reads any format OpenMesh knows (chosen by the extension) with OpenMesh::IO::read_mesh into a PolyMesh with
// double points, fan-triangulates from each face's first vertex and converts colours (bytes / 255) and normals.
// OBJ, PLY, STL and binary OFF go through here; ASCII OFF too when called directly (OpenMesh then reads it with
// its own quirks: no comments, float colours only when the first component has a '.'). Throws InputError.
TriMesh read_mesh_openmesh(const std::filesystem::path& file);

}  // namespace phongcl
