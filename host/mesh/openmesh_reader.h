// The plain OpenMesh 9 read path (docs/FORMAT.md "Objects") that phongcl's strict readers replaced, kept so that
// tests can check the strict readers against it. No OpenMesh type appears here; load_mesh() (mesh/mesh_io.h) is the
// entry point everything else uses.
#pragma once
#include <filesystem>

#include "mesh/tri_mesh.h"

namespace phongcl {

// Reads any format OpenMesh knows (chosen by the extension) with OpenMesh::IO::read_mesh into a PolyMesh with
// double points, fan-triangulates from each face's first vertex and converts colours (bytes / 255) and normals.
// Used by the tests only; OpenMesh reads ASCII OFF with its own quirks (no comments, float colours only when the
// first component has a '.') and binary OFF little-endian without face colour counts. Throws InputError.
TriMesh read_mesh_openmesh(const std::filesystem::path& file);

}  // namespace phongcl
