// Mesh files into TriMesh (docs/FORMAT.md "Objects": OBJ, OFF, PLY, STL; polygons fan-triangulated from their
// first vertex, a triangle keeping its face's vertex order; "Materials and vertex colours": integer colours / 255,
// float colours as they are, alpha ignored; a mesh with no face is an error).
//
// load_mesh() reads the file and hands its bytes to phongcl's strict reader for the format (mesh/mesh_readers.h:
// OBJ, OFF, PLY, STL; each rejects malformed input naming the line or byte). read_mesh_openmesh below is the plain
// OpenMesh 9 path the readers replaced, kept for the tests that compare them (OpenMesh::IO::read_mesh into a
// PolyMesh with double points, so that polygons keep their vertex order).
#include "mesh/mesh_io.h"

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#include <OpenMesh/Core/IO/MeshIO.hh>
#include <OpenMesh/Core/Mesh/PolyMesh_ArrayKernelT.hh>

#include "core/error.h"
#include "mesh/mesh_readers.h"
#include "mesh/mesh_text.h"
#include "mesh/openmesh_reader.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void fail(const fs::path& file, const std::string& what) {
  throw InputError(file.string() + ": " + what);
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

// A missing file, a folder or an unreadable file: OpenMesh would return false without saying why.
void check_readable(const fs::path& file) {
  std::error_code ec;
  const auto st = fs::status(file, ec);
  if (ec || !fs::exists(st)) fail(file, "cannot open the mesh: no such file");
  if (fs::is_directory(st)) fail(file, "cannot open the mesh: it is a folder");
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open the mesh: not readable");
}

std::string read_whole_file(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) fail(file, "cannot open the mesh: not readable");
  std::ostringstream ss;
  ss << in.rdbuf();
  if (in.bad()) fail(file, "read error");
  return std::move(ss).str();
}

// Fan triangulation from the first vertex: (v0, v1, v2), (v0, v2, v3), ... keeps the face's orientation.
void append_fan(TriMesh& mesh, const std::uint32_t* face, std::size_t n) {
  for (std::size_t k = 1; k + 1 < n; ++k) mesh.triangles.push_back({face[0], face[k], face[k + 1]});
}

// ----------------------------------------------------------------------------------------------------------------
// OpenMesh path.

struct OmTraits : OpenMesh::DefaultTraits {
  using Point = OpenMesh::Vec3d;
  using Normal = OpenMesh::Vec3d;
  using Color = OpenMesh::Vec3d;  // colours arrive unscaled: bytes as 0..255, floats as they are
  VertexAttributes(OpenMesh::Attributes::Status);
  FaceAttributes(OpenMesh::Attributes::Status);
};
using OmMesh = OpenMesh::PolyMesh_ArrayKernelT<OmTraits>;

bool finite(const OpenMesh::Vec3d& v) { return std::isfinite(v[0]) && std::isfinite(v[1]) && std::isfinite(v[2]); }

}  // namespace

TriMesh read_mesh_openmesh(const fs::path& file) {
  check_readable(file);
  const std::string ext = lower(file.extension().string());
  OmMesh om;
  om.request_vertex_colors();
  om.request_vertex_normals();
  // Both the request above and these flags are needed for OpenMesh to read colours and normals (DESIGN.md).
  OpenMesh::IO::Options opts = OpenMesh::IO::Options::VertexColor | OpenMesh::IO::Options::VertexNormal;
  if (!OpenMesh::IO::read_mesh(om, file.string(), opts))
    fail(file, "OpenMesh cannot read it as a " + ext.substr(ext.empty() ? 0 : 1) + " mesh (wrong format or corrupt)");

  TriMesh mesh;
  const std::size_t nv = om.n_vertices();
  mesh.positions.resize(nv);
  for (const auto v : om.vertices()) {
    const auto& p = om.point(v);
    if (!finite(p)) fail(file, "vertex " + std::to_string(v.idx()) + " has a non-finite coordinate");
    mesh.positions[static_cast<std::size_t>(v.idx())] = {p[0], p[1], p[2]};
  }

  // A face that would make a complex (non-manifold) edge is added by OpenMesh's importer on fresh copies of its
  // vertices, marked fixed_nonmanifold, which carry the position but neither colour nor normal. Map each copy back
  // to the first unmarked vertex at exactly the same position: the file's own vertex (STL identifies vertices by
  // position anyway). Where two file vertices share a position the first is taken.
  std::vector<std::uint32_t> original(nv);
  bool any_copy = false;
  for (std::size_t i = 0; i < nv; ++i) {
    original[i] = static_cast<std::uint32_t>(i);
    any_copy = any_copy || om.status(OmMesh::VertexHandle(static_cast<int>(i))).fixed_nonmanifold();
  }
  if (any_copy) {
    std::map<std::array<double, 3>, std::uint32_t> first_at;
    for (std::size_t i = 0; i < nv; ++i) {
      if (om.status(OmMesh::VertexHandle(static_cast<int>(i))).fixed_nonmanifold()) continue;
      const auto& p = mesh.positions[i];
      first_at.emplace(std::array<double, 3>{p.x, p.y, p.z}, static_cast<std::uint32_t>(i));
    }
    for (std::size_t i = 0; i < nv; ++i) {
      if (!om.status(OmMesh::VertexHandle(static_cast<int>(i))).fixed_nonmanifold()) continue;
      const auto& p = mesh.positions[i];
      if (const auto it = first_at.find({p.x, p.y, p.z}); it != first_at.end()) original[i] = it->second;
    }
  }

  std::vector<std::uint32_t> face, mapped;
  for (const auto f : om.faces()) {
    // The face's halfedge points to the face's first vertex as listed in the file (PolyConnectivity::add_face sets
    // it to the halfedge v[n-1] -> v[0]) and the face-vertex circulator starts there: checked in the tests.
    face.clear();
    for (const auto v : om.fv_range(f)) face.push_back(static_cast<std::uint32_t>(v.idx()));
    mapped.clear();
    for (const auto v : face) mapped.push_back(original[v]);
    bool distinct = true;
    for (std::size_t a = 0; distinct && a < mapped.size(); ++a)
      for (std::size_t b = a + 1; distinct && b < mapped.size(); ++b) distinct = mapped[a] != mapped[b];
    append_fan(mesh, distinct ? mapped.data() : face.data(), face.size());
  }

  // STL leaves the colour and normal flags set with garbage (DESIGN.md): it stores neither per vertex.
  const bool stl = ext == ".stl" || ext == ".stla" || ext == ".stlb";
  if (!stl && opts.vertex_has_color()) {
    // OpenMesh hands colours over unscaled. OBJ colours are floats ("v x y z r g b") and OpenMesh passes them as
    // they are without setting ColorFloat; PLY colours always arrive as bytes (OpenMesh 9's PLY reader converts
    // float colours to bytes by truncating 255·c: a loss of up to 1/255 we cannot undo); OFF sets ColorFloat.
    const bool as_is = ext == ".obj" || (ext == ".off" && opts.color_is_float());
    const double divisor = as_is ? 1.0 : 255.0;  // a division, as the OFF reader does: the same doubles
    mesh.colors.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const auto& c = om.color(OmMesh::VertexHandle(static_cast<int>(original[i])));
      if (!finite(c) || c[0] < 0 || c[1] < 0 || c[2] < 0)
        fail(file, "vertex " + std::to_string(i) + " has a colour that is not a non-negative finite number");
      mesh.colors[i] = glm::dvec3(c[0], c[1], c[2]) / divisor;
    }
  }
  if (!stl && opts.vertex_has_normal()) {
    mesh.normals.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const auto& n = om.normal(OmMesh::VertexHandle(static_cast<int>(original[i])));
      if (!finite(n)) fail(file, "vertex " + std::to_string(i) + " has a non-finite normal");
      mesh.normals[i] = {n[0], n[1], n[2]};
    }
  }
  if (mesh.triangles.empty()) fail(file, "the mesh has no face");
  return mesh;
}

namespace {

std::string format_of(const fs::path& file) {
  const std::string ext = lower(file.extension().string());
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
  check_readable(file);
  const std::string format = format_of(file);
  return parse_mesh(read_whole_file(file), format, file);
}

}  // namespace phongcl
