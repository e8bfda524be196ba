// Reads OBJ, OFF, PLY and STL meshes into a TriMesh (docs/FORMAT.md "Objects": polygons fan-triangulated from
// their first vertex, vertex colours and normals when the file has them) with phongcl's strict readers
// (mesh/mesh_readers.h). Missing, unreadable, malformed, truncated or face-less files throw InputError naming the
// file and the line or byte offset. OpenMesh types stay inside mesh/.
#pragma once
#include <filesystem>
#include <string>
#include <string_view>

#include "mesh/tri_mesh.h"

namespace phongcl {

TriMesh load_mesh(const std::filesystem::path& file);

// The same readers on bytes in memory (tests): format is "obj", "off", "ply" or "stl"; name is what messages call
// the file.
TriMesh parse_mesh(std::string_view bytes, const std::string& format, const std::filesystem::path& name);

}  // namespace phongcl
