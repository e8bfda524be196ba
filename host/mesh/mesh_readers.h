// phongcl's strict mesh readers, one per format (docs/FORMAT.md "Objects"): each reads the whole file from memory,
// rejects whatever is malformed with an InputError naming the file and the line (text) or byte offset (binary),
// and gives the same TriMesh OpenMesh 9 gave for every well-formed file of data/ (tests/unit/test_mesh_io.cpp).
// load_mesh() and parse_mesh() (mesh/mesh_io.h) choose among them by extension.
#pragma once
#include "mesh/mesh_text.h"
#include "mesh/tri_mesh.h"

namespace phongcl {

TriMesh read_off(const mesh_text::Source& src);  // ASCII and binary (Geomview's big-endian "OFF BINARY")
TriMesh read_obj(const mesh_text::Source& src);
TriMesh read_ply(const mesh_text::Source& src);  // ASCII, binary little- and big-endian
TriMesh read_stl(const mesh_text::Source& src);  // ASCII and binary

}  // namespace phongcl
