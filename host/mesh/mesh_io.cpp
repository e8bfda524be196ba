// Mesh files into TriMesh (docs/FORMAT.md "Objects": OBJ, OFF, PLY, STL; polygons fan-triangulated from their
// first vertex, a triangle keeping its face's vertex order; "Materials and vertex colours": integer colours / 255,
// float colours as they are, alpha ignored; a mesh with no face is an error).
//
// load_mesh() reads the file and hands its bytes to phongcl's strict reader for the format (mesh/mesh_readers.h:
// OBJ, OFF, PLY, STL, one file each; each rejects malformed input naming the line or byte). The plain OpenMesh 9
// path the readers replaced is mesh/openmesh_reader.cpp.
#include "mesh/mesh_io.h"

#include <fstream>
#include <sstream>
#include <string>
#include <string_view>

#include "core/error.h"
#include "mesh/mesh_readers.h"
#include "mesh/mesh_text.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw InputError(file.string() + ": " + what);
}

std::string read_whole_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open the mesh: not readable");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(file, "read error");
  return std::move(ss).str();
}

std::string format_of(const fs::path& file) {
  const std::string ext = mesh_text::lower_extension(file);
  if (ext != ".off" && ext != ".obj" && ext != ".ply" && ext != ".stl")
    fail(file, "unsupported mesh format '" + file.extension().string() + "' (OBJ, OFF, PLY or STL)");
  return ext.substr(1);
}

}  // namespace

TriMesh parse_mesh(std::string_view bytes, const std::string& format, const fs::path& name) {
  const mesh_text::Source src{bytes, name};
  if (format == "obj") return read_obj(src);
  if (format == "ply") return read_ply(src);
  if (format == "stl") return read_stl(src);
  if (format == "off") return read_off(src);
  fail(name, "unsupported mesh format '" + format + "' (obj, off, ply or stl)");
}

TriMesh load_mesh(const fs::path& file) {
  mesh_text::check_readable(file);
  const std::string format = format_of(file);
  return parse_mesh(read_whole_file(file), format, file);
}

}  // namespace phongcl
