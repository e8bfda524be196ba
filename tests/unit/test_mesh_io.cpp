// Tests of the mesh readers (docs/FORMAT.md "Objects", "Materials and vertex colours"): OFF, OBJ, PLY, STL; fan
// triangulation order; integer and float colours; file normals; hand-made files of known contents in every format
// and encoding; every data/ mesh reads to the same bits as OpenMesh (or the earlier OFF reader) gave; each class
// of malformed file is an InputError naming the file and the line (text) or byte offset (binary).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <cstring>
#include <fstream>
#include <limits>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "mesh/mesh_io.h"
#include "mesh/openmesh_reader.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;
using Tri = std::array<std::uint32_t, 3>;

// A per-process scratch folder: test files are written there, not into the source tree, and it is removed when the
// test program exits.
struct ScratchDir {
  fs::path path = fs::temp_directory_path() / ("phongcl_mesh_io_" + std::to_string(::getpid()));
  ScratchDir() { fs::create_directories(path); }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path, ignored);
  }
};
fs::path scratch() {
  static const ScratchDir dir;
  return dir.path;
}

fs::path write_file(const std::string& name, const std::string& text) {
  const fs::path p = scratch() / name;
  std::ofstream(p, std::ios::binary) << text;
  return p;
}

// The InputError message of load_mesh(file), or "" when it did not throw.
std::string load_error(const fs::path& file) {
  try {
    (void)load_mesh(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// Expects an InputError whose message starts with the file name, names `where` right after it ("line 4",
// "byte 96") when given, and contains `what`.
void expect_error_at(const fs::path& file, const std::string& what, const std::string& where) {
  const std::string msg = load_error(file);
  ASSERT_FALSE(msg.empty()) << file << " loaded without an error";
  EXPECT_EQ(msg.rfind(file.string(), 0), 0u) << msg;
  EXPECT_NE(msg.find(what), std::string::npos) << msg;
  if (!where.empty()) {
    EXPECT_EQ(msg.rfind(file.string() + ": " + where + ": ", 0), 0u) << msg;
  }
}
void expect_error(const fs::path& file, const std::string& what, int line = 0) {
  expect_error_at(file, what, line > 0 ? "line " + std::to_string(line) : "");
}

TEST(MeshIo, OffPolygonsFanFromTheirFirstVertex) {
  // A pentagon listed from vertex 2 and a quad listed from vertex 3: the fans must start at the listed first vertex
  // and keep the listed order (docs/FORMAT.md: "fan-triangulated from their first vertex").
  const auto f = write_file("fan.off",
                            "OFF\n6 2 0\n0 0 0\n1 0 0\n2 1 0\n1 2 0\n0 1 0\n-1 1 0\n"
                            "5 2 3 4 0 1\n4 3 1 0 5\n");
  const TriMesh m = load_mesh(f);
  const std::vector<Tri> want = {{2, 3, 4}, {2, 4, 0}, {2, 0, 1}, {3, 1, 0}, {3, 0, 5}};
  EXPECT_EQ(m.triangles, want);
  EXPECT_EQ(m.positions.size(), 6u);
  EXPECT_EQ(m.positions[2], glm::dvec3(2, 1, 0));
  EXPECT_TRUE(m.colors.empty());
  EXPECT_TRUE(m.normals.empty());
  // OpenMesh itself keeps the file's order (its face halfedge points to the first vertex): same triangles.
  EXPECT_EQ(read_mesh_openmesh(f).triangles, want);
}

TEST(MeshIo, ObjPolygonOrder) {
  const auto f = write_file("fan.obj", "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 3 4 5 1 2\n");
  const std::vector<Tri> want = {{2, 3, 4}, {2, 4, 0}, {2, 0, 1}};
  EXPECT_EQ(load_mesh(f).triangles, want);
  EXPECT_EQ(read_mesh_openmesh(f).triangles, want);
}

TEST(MeshIo, IntegerOffColoursAreDividedBy255) {
  // The contract's reference COFF: integer colours with alpha.
  const TriMesh m = load_mesh(PHONGCL_REFERENCE_DIR "/meshes/ccube.off");
  ASSERT_EQ(m.positions.size(), 8u);
  ASSERT_EQ(m.triangles.size(), 12u);
  ASSERT_EQ(m.colors.size(), 8u);
  EXPECT_EQ(m.colors[0], glm::dvec3(1.0, 40.0 / 255.0, 40.0 / 255.0));
  EXPECT_EQ(m.colors[7], glm::dvec3(120.0 / 255.0));
  EXPECT_EQ(m.triangles[0], (Tri{0, 3, 2}));
  // OpenMesh's own reading gives the same doubles.
  const TriMesh om = read_mesh_openmesh(PHONGCL_REFERENCE_DIR "/meshes/ccube.off");
  EXPECT_EQ(om.colors, m.colors);
  EXPECT_EQ(om.positions, m.positions);
  EXPECT_EQ(om.triangles, m.triangles);
}

TEST(MeshIo, FloatOffColoursAreUsedAsTheyAre) {
  // "0 0 0.5": OpenMesh would take it for an integer colour (it looks for a '.' in the first component only);
  // any non-integer component makes a float colour here. Values are float-rounded, as OpenMesh stores them, so
  // compare with float literals. Comments and an alpha value are accepted.
  const auto f = write_file("float.off",
                            "# a comment\nCOFF\n3 1 0\n0 0 0 0.25 0.5 1.0 # trailing comment\n"
                            "1 0 0   0 0 0.5\n0 1 0 0.1 2.5 0.3 0.9\n3 0 1 2\n");
  const TriMesh m = load_mesh(f);
  ASSERT_EQ(m.colors.size(), 3u);
  EXPECT_EQ(m.colors[0], glm::dvec3(0.25, 0.5, 1.0));
  EXPECT_EQ(m.colors[1], glm::dvec3(0.0, 0.0, 0.5));
  EXPECT_EQ(m.colors[2], glm::dvec3(double(0.1f), 2.5, double(0.3f)));
}

TEST(MeshIo, OffMixingIntegerAndFloatColoursIsAnError) {
  expect_error(write_file("mixed.off", "COFF\n3 1 0\n0 0 0 1 0 0\n1 0 0 0.5 0 0\n0 1 0 0 0 1\n3 0 1 2\n"),
               "mixes", 4);
}

TEST(MeshIo, OffIntegerColourOutOfRangeIsAnError) {
  expect_error(write_file("c256.off", "COFF\n3 1 0\n0 0 0 256 0 0\n1 0 0 0 0 0\n0 1 0 0 0 1\n3 0 1 2\n"),
               "outside 0..255", 3);
}

TEST(MeshIo, OffNormalsAndCountsOnTheKeywordLine) {
  const auto f = write_file("n.off", "NOFF 3 1 0\n0 0 0 0 0 1\n1 0 0 0 0 2\n0 1 0 0.6 0 0.8\n3 0 1 2\n");
  const TriMesh m = load_mesh(f);
  ASSERT_EQ(m.normals.size(), 3u);
  EXPECT_EQ(m.normals[1], glm::dvec3(0, 0, 2));  // stored as in the file; file_normals() renormalises
  EXPECT_EQ(m.normals[2], glm::dvec3(double(0.6f), 0, double(0.8f)));
}

TEST(MeshIo, OffDropsFacesOpenMeshDrops) {
  // A face with a repeated vertex and a two-vertex "face" are dropped (OpenMesh's importer does the same); face
  // colours after the indices are ignored.
  const auto f = write_file("drop.off", "OFF\n4 4 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n"
                                        "3 0 1 2 255 0 0\n3 1 1 2\n2 0 1\n3 1 3 2\n");
  const TriMesh m = load_mesh(f);
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {1, 3, 2}}));
}

TEST(MeshIo, ObjNormalsAndFloatColours) {
  const auto f = write_file("nc.obj", "v 0 0 0 1 0.5 0\nv 1 0 0 0 1 0\nv 1 1 0 0 0 1\nv 0 1 0 1 1 1\n"
                                      "vn 0 0 1\nvn 0 1 0\nf 1//1 2//1 3//2 4//2\n");
  const TriMesh m = load_mesh(f);
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {0, 2, 3}}));
  ASSERT_EQ(m.colors.size(), 4u);
  EXPECT_EQ(m.colors[0], glm::dvec3(1, 0.5, 0));  // OBJ colours are floats: as they are
  ASSERT_EQ(m.normals.size(), 4u);
  EXPECT_EQ(m.normals[0], glm::dvec3(0, 0, 1));
  EXPECT_EQ(m.normals[3], glm::dvec3(0, 1, 0));
}

TEST(MeshIo, ObjWithoutColoursOrNormalsStoresNone) {
  const TriMesh m = load_mesh(write_file("plain.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"));
  EXPECT_TRUE(m.colors.empty());
  EXPECT_TRUE(m.normals.empty());
}

const char* ply_header(const char* colour_type) {
  static std::string h;
  h = std::string("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                  "property float nx\nproperty float ny\nproperty float nz\n") +
      "property " + colour_type + " red\nproperty " + colour_type + " green\nproperty " + colour_type +
      " blue\nproperty " + colour_type + " alpha\n" +
      "element face 1\nproperty list uchar int vertex_indices\nend_header\n";
  return h.c_str();
}

TEST(MeshIo, PlyByteColoursAndNormals) {
  const auto f = write_file("c.ply", std::string(ply_header("uchar")) +
                                         "0 0 0 0 0 1 255 128 0 255\n1 0 0 0 0 1 0 255 0 255\n"
                                         "0 1 0 0 1 0 0 0 255 10\n3 0 1 2\n");
  const TriMesh m = load_mesh(f);
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}}));
  ASSERT_EQ(m.colors.size(), 3u);
  EXPECT_EQ(m.colors[0], glm::dvec3(1.0, 128.0 / 255.0, 0.0));
  ASSERT_EQ(m.normals.size(), 3u);
  EXPECT_EQ(m.normals[2], glm::dvec3(0, 1, 0));
}

TEST(MeshIo, PlyFloatColoursAreUsedAsTheyAre) {
  // docs/FORMAT.md "Materials and vertex colours": float colours are used as they are (OpenMesh 9's PLY reader
  // truncated them to bytes, int(255 c), which lost up to 1/255); negative or non-finite ones are errors.
  const auto f = write_file("f.ply", std::string(ply_header("float")) +
                                         "0 0 0 0 0 1 0.25 0.5 0.75 1\n1 0 0 0 0 1 0 1 0 1\n"
                                         "0 1 0 0 0 1 0.1 0.2 1.5 1\n3 0 1 2\n");
  const TriMesh m = load_mesh(f);
  ASSERT_EQ(m.colors.size(), 3u);
  EXPECT_EQ(m.colors[0], glm::dvec3(0.25, 0.5, 0.75));
  EXPECT_EQ(m.colors[1], glm::dvec3(0.0, 1.0, 0.0));
  EXPECT_EQ(m.colors[2], glm::dvec3(double(0.1f), double(0.2f), 1.5));
  const auto g = write_file("g.ply", std::string(ply_header("float")) +
                                         "0 0 0 0 0 1 0.25 -0.5 0.75 1\n1 0 0 0 0 1 0 1 0 1\n"
                                         "0 1 0 0 0 1 0.1 0.2 0.3 1\n3 0 1 2\n");
  EXPECT_THROW(load_mesh(g), InputError);
}

TEST(MeshIo, StlMergesVerticesAndStoresNoColoursOrNormals) {
  // OpenMesh sets garbage colour/normal flags for STL (measured with OpenMesh 9): neither may be reported.
  const auto f = write_file("t.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                     "vertex 0 1 0\nendloop\nendfacet\nfacet normal 0 0 1\nouter loop\n"
                                     "vertex 1 0 0\nvertex 1 1 0\nvertex 0 1 0\nendloop\nendfacet\nendsolid t\n");
  const TriMesh m = load_mesh(f);
  EXPECT_EQ(m.positions.size(), 4u);
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {1, 3, 2}}));
  EXPECT_TRUE(m.colors.empty());
  EXPECT_TRUE(m.normals.empty());
  const TriMesh pig = load_mesh(PHONGCL_DATA_DIR "/cgal/pig.stl");
  EXPECT_GT(pig.triangles.size(), 1000u);
  EXPECT_TRUE(pig.colors.empty());
  EXPECT_TRUE(pig.normals.empty());
}

TEST(MeshIo, CgalFilesWithComments) {
  // OpenMesh alone loads these with zero faces or not at all.
  const TriMesh poly = load_mesh(PHONGCL_DATA_DIR "/cgal/cube_poly.off");  // 2 triangles + 5 quads, "# facets"
  EXPECT_EQ(poly.triangles.size(), 2u + 5u * 2u);
  const TriMesh shuffled = load_mesh(PHONGCL_DATA_DIR "/cgal/cube-shuffled.off");  // a 12-line comment block
  EXPECT_EQ(shuffled.triangles.size(), 12u);
  const TriMesh colours = load_mesh(PHONGCL_DATA_DIR "/cgal/mesh_with_colors.off");  // float colours, "#red"
  ASSERT_EQ(colours.colors.size(), 8u);
  EXPECT_EQ(colours.colors[0], glm::dvec3(double(0.9f), 0, 0));
  EXPECT_EQ(colours.colors[1], glm::dvec3(0, 0, double(0.9f)));
}

// ---- errors ----------------------------------------------------------------------------------------------------

TEST(MeshIoErrors, MissingFileAndFolder) {
  expect_error(scratch() / "no_such_mesh.off", "no such file");
  expect_error(scratch() / "no_such_mesh.obj", "no such file");
  fs::create_directories(scratch() / "folder.off");
  expect_error(scratch() / "folder.off", "folder");
}

TEST(MeshIoErrors, UnsupportedExtension) { expect_error(write_file("m.xyz", "1 2 3\n"), "unsupported mesh format"); }

TEST(MeshIoErrors, GarbageFiles) {
  const std::string junk = std::string("\x01\x7f\xfe garbage \x00\x13 nonsense\n", 24) + "more junk\n";
  expect_error(write_file("junk.off", junk), "not an OFF file", 1);
  for (const char* name : {"junk.ply", "junk.stl", "junk.obj"}) {
    const std::string msg = load_error(write_file(name, junk));
    ASSERT_FALSE(msg.empty()) << name;
    EXPECT_NE(msg.find(name), std::string::npos) << msg;
  }
}

TEST(MeshIoErrors, TruncatedOff) {
  // OpenMesh returns true with phantom faces here; we name the line where the file ends.
  expect_error(write_file("trunc_v.off", "OFF\n4 2 0\n0.000 0.000 0.000\n1.000 0 0\n0 1\n"), "ends early", 5);
  expect_error(write_file("short_v.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1\n"), "more than the file's 26 bytes", 2);
  expect_error(write_file("trunc_f.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1 0\n1 1 0\n3 0 1 2\n3 1 3\n"),
               "ends early", 8);
  expect_error(write_file("trunc_h.off", "OFF\n"), "counts");
}

TEST(MeshIoErrors, BadNumbersInOff) {
  // OpenMesh returns true with zero faces for these.
  expect_error(write_file("bad_x.off", "OFF\n3 1 0\n0 0 0\n1 0x1 0\n0 1 0\n3 0 1 2\n"), "bad coordinate", 4);
  expect_error(write_file("nan.off", "OFF\n3 1 0\n0 0 0\n1 nan 0\n0 1 0\n3 0 1 2\n"), "not a finite", 4);
  expect_error(write_file("huge.off", "OFF\n3 1 0\n0 0 0\n1 1e39 0\n0 1 0\n3 0 1 2\n"), "float range", 4);
  expect_error(write_file("bad_n.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\nthree 0 1 2\n"), "vertex count", 6);
  expect_error(write_file("bad_i.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1.0 2\n"), "bad vertex index", 6);
  expect_error(write_file("range.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), "out of range", 6);
  expect_error(write_file("neg.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), "out of range", 6);
  expect_error(write_file("count.off", "OFF\n-3 1 0\n"), "bad vertex count", 2);
  expect_error(write_file("words.off", "OFF\n3 1 0 7\n"), "counts", 2);
  // A header claiming a billion vertices in a tiny file fails at the counts, before anything is reserved.
  expect_error(write_file("claim.off", "OFF\n1000000000 1 0\n0 0 0\n"), "more than the file's 25 bytes", 2);
}

TEST(MeshIoErrors, MeshWithNoFace) {
  expect_error(write_file("nofaces.off", "OFF\n3 0 0\n0 0 0\n1 0 0\n0 1 0\n"), "no face");
  expect_error(write_file("onlydropped.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 0 1\n"), "no face");
  expect_error(write_file("nofaces.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\n"), "no face");
  expect_error(write_file("empty.obj", ""), "");
  expect_error(write_file("empty.off", ""), "empty OFF");
}

// ---- all CGAL meshes -------------------------------------------------------------------------------------------

// Every CGAL OFF file loads. Where OpenMesh reads a file correctly, phongcl's OFF reader gives exactly OpenMesh's
// positions, triangles and colours. OpenMesh misreads files with comments and quint_tris.off (face colours such as
// ".7 0 0" after the indices, read as the next face's vertex count): those are skipped. For files with complex
// edges (tet-shuffled.off: inconsistently oriented faces) OpenMesh appends copies of vertices; only the file's
// own vertices are compared, and the triangles after mapping the copies back.
TEST(MeshIo, CgalOffFilesLoadAndAgreeWithOpenMesh) {
  std::size_t files = 0, compared = 0;
  for (const auto& entry : fs::directory_iterator(PHONGCL_DATA_DIR "/cgal")) {
    if (entry.path().extension() != ".off") continue;
    ++files;
    SCOPED_TRACE(entry.path().string());
    if (entry.path().filename() == "prim.off") {
      // Its header declares 7 faces and its body holds 8: the counts disagree, an error since the strict readers
      // (OpenMesh and the earlier reader dropped the eighth face, a triangle of three vertices of its own).
      expect_error(entry.path(), "after the last of the 7 faces the header declares", 24);
      continue;
    }
    TriMesh m;
    ASSERT_NO_THROW(m = load_mesh(entry.path()));
    EXPECT_FALSE(m.triangles.empty());
    std::ifstream in(entry.path());
    const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    if (text.find('#') != std::string::npos || entry.path().filename() == "quint_tris.off") continue;
    const TriMesh om = read_mesh_openmesh(entry.path());
    ++compared;
    ASSERT_GE(om.positions.size(), m.positions.size());
    EXPECT_TRUE(std::equal(m.positions.begin(), m.positions.end(), om.positions.begin()));
    EXPECT_EQ(om.triangles, m.triangles);
    if (!m.colors.empty()) {
      EXPECT_TRUE(std::equal(m.colors.begin(), m.colors.end(), om.colors.begin()));
    } else {
      EXPECT_TRUE(om.colors.empty());
    }
  }
  EXPECT_GE(files, 130u);
  EXPECT_GE(compared, 120u);
}

// Every OBJ, PLY and STL file of data/ (CGAL's and phongcl's own) reads to the same positions, triangles, normals
// and colours as OpenMesh 9 gives them (the reader before the strict ones), or fails with both (b9.ply: no face).
// The one difference by design: PLY float colours are used as they are, where OpenMesh truncated them to bytes, so
// colours agree within that truncation (1/255).
TEST(MeshIo, DataObjPlyStlFilesAgreeWithOpenMeshBitForBit) {
  std::size_t compared = 0;
  for (const auto& entry : fs::recursive_directory_iterator(PHONGCL_DATA_DIR)) {
    const auto ext = entry.path().extension();
    if (ext != ".obj" && ext != ".ply" && ext != ".stl") continue;
    SCOPED_TRACE(entry.path().string());
    std::string om_error;
    TriMesh om;
    try {
      om = read_mesh_openmesh(entry.path());
    } catch (const InputError& e) {
      om_error = e.what();
    }
    if (!om_error.empty()) {
      EXPECT_NE(load_error(entry.path()), "") << "OpenMesh refuses it: " << om_error;
      continue;
    }
    const TriMesh m = load_mesh(entry.path());
    ++compared;
    EXPECT_EQ(m.positions, om.positions);
    EXPECT_EQ(m.triangles, om.triangles);
    EXPECT_EQ(m.normals, om.normals);
    ASSERT_EQ(m.colors.size(), om.colors.size());
    for (std::size_t i = 0; i < m.colors.size(); ++i)
      for (int a = 0; a < 3; ++a) {
        EXPECT_GT(m.colors[i][a] - om.colors[i][a], -1e-6) << i;  // truncation lowers (up to float rounding)
        EXPECT_LT(m.colors[i][a] - om.colors[i][a], 1.0 / 255.0 + 1e-12) << i;
      }
  }
  EXPECT_GE(compared, 7u);  // pig.stl, sphere.stl, sphere.ply, colored_tetra.ply, bipyramid, hexagon_fan, prism
}


// ---- hand-made files of known contents, every format and encoding ---------------------------------------------

// Little- or big-endian bytes of scalars, for binary PLY and STL.
struct Bytes {
  std::string data;
  bool big = false;
  template <class T>
  Bytes& put(T v) {
    char b[sizeof(T)];
    std::memcpy(b, &v, sizeof(T));
    if (big) std::reverse(b, b + sizeof(T));
    data.append(b, sizeof(T));
    return *this;
  }
};

// A unit square of two triangles in the z = 0 plane: vertex 3 is (1, 1, 0.1f), so float rounding shows.
std::string square_ply_body(bool big, bool doubles) {
  Bytes b;
  b.big = big;
  const double p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.1}};
  const unsigned char c[4][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}, {10, 20, 30}};
  for (int v = 0; v < 4; ++v) {
    for (int a = 0; a < 3; ++a) doubles ? (void)b.put(p[v][a]) : (void)b.put(static_cast<float>(p[v][a]));
    for (int a = 0; a < 3; ++a) b.put(static_cast<float>(a == 2 ? 1 : 0));
    for (int a = 0; a < 3; ++a) b.put(c[v][a]);
  }
  b.put<unsigned char>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  b.put<unsigned char>(3).put<std::int32_t>(1).put<std::int32_t>(3).put<std::int32_t>(2);
  return b.data;
}
std::string square_ply_header(const char* format, const char* coord_type) {
  const std::string t = coord_type;
  return std::string("ply\nformat ") + format + " 1.0\ncomment phongcl test\nelement vertex 4\nproperty " + t +
         " x\nproperty " + t + " y\nproperty " + t + " z\nproperty float nx\nproperty float ny\nproperty float nz\n"
         "property uchar red\nproperty uchar green\nproperty uchar blue\nelement face 2\n"
         "property list uchar int vertex_indices\nend_header\n";
}
void expect_square(const TriMesh& m) {
  EXPECT_EQ(m.positions, (std::vector<glm::dvec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, double(0.1f)}}));
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {1, 3, 2}}));
  EXPECT_EQ(m.normals, std::vector<glm::dvec3>(4, glm::dvec3(0, 0, 1)));
  ASSERT_EQ(m.colors.size(), 4u);
  EXPECT_EQ(m.colors[0], glm::dvec3(1, 0, 0));
  EXPECT_EQ(m.colors[3], glm::dvec3(10, 20, 30) / 255.0);
}

TEST(MeshIo, PlyAsciiAndBinaryOfKnownContents) {
  // The same square in ASCII, binary little- and big-endian, float and double coordinates (a double is stored as
  // the float it rounds to, as OpenMesh did); OpenMesh reads each to the same bits.
  const std::string ascii = square_ply_header("ascii", "float") +
                            "0 0 0 0 0 1 255 0 0\n1 0 0 0 0 1 0 255 0\n0 1 0 0 0 1 0 0 255\n1 1 0.1 0 0 1 10 20 30\n"
                            "3 0 1 2\n3 1 3 2\n";
  const fs::path files[] = {
      write_file("sq_ascii.ply", ascii),
      write_file("sq_le.ply", square_ply_header("binary_little_endian", "float") + square_ply_body(false, false)),
      write_file("sq_be.ply", square_ply_header("binary_big_endian", "float") + square_ply_body(true, false)),
      write_file("sq_le_double.ply",
                 square_ply_header("binary_little_endian", "double") + square_ply_body(false, true)),
      write_file("sq_be_double.ply", square_ply_header("binary_big_endian", "double") + square_ply_body(true, true))};
  for (const auto& f : files) {
    SCOPED_TRACE(f.string());
    const TriMesh m = load_mesh(f);
    expect_square(m);
    const TriMesh om = read_mesh_openmesh(f);
    EXPECT_EQ(om.positions, m.positions);
    EXPECT_EQ(om.triangles, m.triangles);
    EXPECT_EQ(om.normals, m.normals);
    EXPECT_EQ(om.colors, m.colors);
  }
}

std::string binary_stl(const std::vector<std::array<float, 9>>& tris, std::uint32_t announced = UINT32_MAX) {
  Bytes b;
  b.data = std::string(80, ' ');
  b.data.replace(0, 14, "binary phongcl");
  b.put<std::uint32_t>(announced == UINT32_MAX ? static_cast<std::uint32_t>(tris.size()) : announced);
  for (const auto& t : tris) {
    for (int a = 0; a < 3; ++a) b.put(0.0f);
    for (const float x : t) b.put(x);
    b.put<std::uint16_t>(0);
  }
  return b.data;
}

TEST(MeshIo, StlAsciiAndBinaryOfKnownContents) {
  // Two triangles sharing an edge: four vertices numbered in order of first appearance, -0 merged with 0 (as
  // OpenMesh's vertex map does), a degenerate triangle (a vertex twice) dropped. OpenMesh reads both alike.
  const std::vector<std::array<float, 9>> tris = {
      {0, 0, 0, 1, 0, 0, 0, 1, 0}, {1, 0, 0, 1, 1, 0.1f, -0.0f, 1, 0}, {0, 0, 0, 1, 0, 0, 0, 0, 0}};
  const auto bin = write_file("two.stl", binary_stl(tris));
  const auto ascii = write_file("two_ascii.stl",
                                "solid two\n facet normal 0 0 1\n  outer loop\n   vertex 0 0 0\n   vertex 1 0 0\n"
                                "   vertex 0 1 0\n  endloop\n endfacet\n FACET NORMAL 0 0 1\n  OUTER LOOP\n"
                                "   VERTEX 1 0 0\n   VERTEX 1 1 0.1\n   VERTEX -0 1 0\n  ENDLOOP\n ENDFACET\n"
                                " facet normal 0 0 0\n outer loop vertex 0 0 0 vertex 1 0 0 vertex 0 0 0 endloop\n"
                                " endfacet\nendsolid two\n");
  for (const auto& f : {bin, ascii}) {
    SCOPED_TRACE(f.string());
    const TriMesh m = load_mesh(f);
    EXPECT_EQ(m.positions, (std::vector<glm::dvec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, double(0.1f)}}));
    EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {1, 3, 2}}));
    EXPECT_TRUE(m.normals.empty());
    EXPECT_TRUE(m.colors.empty());
    const TriMesh om = read_mesh_openmesh(f);
    EXPECT_EQ(om.positions, m.positions);
    EXPECT_EQ(om.triangles, m.triangles);
  }
}

TEST(MeshIo, ObjNegativeIndicesRepeatedCornersAndIgnoredStatements) {
  // Negative indices count back from the last vertex read so far; a repeated corner is removed from its face (as
  // OpenMesh does); o, g, s, usemtl, mtllib, vt and l statements are accepted and carry nothing.
  const auto f = write_file("neg.obj", "mtllib none.mtl\no thing\ng part\ns off\nv 0 0 0\nv 1 0 0\nv 0 1 0\n"
                                       "vt 0 0\nvt 1 0 0\nusemtl red\nf -3/1 -2/2 -1/1\nv 1 1 0\nf 2 4 4 3 # dup\n"
                                       "l 1 2\n");
  const TriMesh m = load_mesh(f);
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {1, 3, 2}}));
  EXPECT_EQ(read_mesh_openmesh(f).triangles, m.triangles);
}

// Geomview's binary OFF (big-endian): the square with normals and RGBA float colours, a quad face with a colour
// of 3 components and a triangle without.
std::string binary_off(std::int32_t announced_faces = 2, std::int32_t last_index = 2) {
  Bytes b;
  b.big = true;
  b.data = "# binary\nCNOFF BINARY\n";
  b.put<std::int32_t>(4).put<std::int32_t>(announced_faces).put<std::int32_t>(0);
  const float p[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0.1f}};
  for (const auto& v : p) {
    for (const float x : v) b.put(x);
    b.put(0.0f).put(0.0f).put(1.0f);                 // normal
    b.put(0.25f).put(0.5f).put(v[0]).put(1.0f);      // colour r g b a
  }
  b.put<std::int32_t>(3).put<std::int32_t>(0).put<std::int32_t>(1).put<std::int32_t>(2);
  b.put<std::int32_t>(3).put(0.5f).put(0.5f).put(0.5f);
  b.put<std::int32_t>(3).put<std::int32_t>(1).put<std::int32_t>(3).put<std::int32_t>(last_index);
  b.put<std::int32_t>(0);
  return b.data;
}

TEST(MeshIo, BinaryOffOfKnownContents) {
  // OpenMesh 9 reads binary OFF little-endian without the face colour count: it finds no face in such a file.
  const TriMesh m = load_mesh(write_file("square_bin.off", binary_off()));
  EXPECT_EQ(m.positions, (std::vector<glm::dvec3>{{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, double(0.1f)}}));
  EXPECT_EQ(m.triangles, (std::vector<Tri>{{0, 1, 2}, {1, 3, 2}}));
  EXPECT_EQ(m.normals, std::vector<glm::dvec3>(4, glm::dvec3(0, 0, 1)));
  ASSERT_EQ(m.colors.size(), 4u);
  EXPECT_EQ(m.colors[1], glm::dvec3(0.25, 0.5, 1.0));
}

// ---- malformed files: each class is an InputError naming the file and the line or byte -------------------------

const char* tri_obj = "v 0 0 0\nv 1 0 0\nv 0 1 0\n";

TEST(MeshIoMalformed, ObjBadIndices) {
  expect_error(write_file("zero.obj", std::string(tri_obj) + "f 0 1 2\n"), "index 0", 4);
  expect_error(write_file("past.obj", std::string(tri_obj) + "f 1 2 4\n"), "out of range", 4);
  expect_error(write_file("negpast.obj", std::string(tri_obj) + "f -4 1 2\n"), "out of range", 4);
  expect_error(write_file("vn.obj", std::string(tri_obj) + "vn 0 0 1\nf 1//1 2//2 3//1\n"), "normal index 2", 5);
  expect_error(write_file("vt.obj", std::string(tri_obj) + "f 1/1 2/1 3/1\n"), "texture coordinate index", 4);
  expect_error(write_file("word.obj", std::string(tri_obj) + "f 1 2 x\n"), "bad face corner 'x'", 4);
  expect_error(write_file("slashes.obj", std::string(tri_obj) + "f 1/1/1/1 2 3\n"), "bad face corner", 4);
  expect_error(write_file("two.obj", std::string(tri_obj) + "f 1 2\n"), "at least three", 4);
}

TEST(MeshIoMalformed, ObjNonFiniteOrUnparsableNumbers) {
  expect_error(write_file("nan.obj", "v nan 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), "bad coordinate 'nan'", 1);
  expect_error(write_file("inf.obj", "v 0 0 0\nv inf 0 0\nv 0 1 0\nf 1 2 3\n"), "not a finite float", 2);
  expect_error(write_file("big.obj", "v 0 0 0\nv 1 0 0\nv 0 1e39 0\nf 1 2 3\n"), "not a finite float", 3);
  expect_error(write_file("1x.obj", "v 0 0 0\nv 1x 0 0\nv 0 1 0\nf 1 2 3\n"), "bad coordinate '1x'", 2);
  expect_error(write_file("vn_nan.obj", std::string(tri_obj) + "vn 0 nan 1\nf 1 2 3\n"), "bad number", 4);
  expect_error(write_file("count.obj", "v 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n"), "found 2 value(s)", 1);
  expect_error(write_file("negcol.obj", "v 0 0 0 1 -1 0\nv 1 0 0 1 1 1\nv 0 1 0 1 1 1\nf 1 2 3\n"),
               "negative colour", 1);
  expect_error(write_file("mixcol.obj", "v 0 0 0 1 1 1\nv 1 0 0\nv 0 1 0 1 1 1\nf 1 2 3\n"), "line 2 has none", 3);
  expect_error(write_file("mixcol2.obj", "v 0 0 0 1 1 1\nv 1 0 0\nf 1 2 1\n"), "has no colour", 2);
}

TEST(MeshIoMalformed, ObjTrailingGarbage) {
  expect_error(write_file("garbage.obj", std::string(tri_obj) + "f 1 2 3\nhello world\n"),
               "unknown OBJ statement 'hello'", 5);
  expect_error(write_file("binary.obj", std::string(tri_obj) + "f 1 2 3\n\x01\x02\x03\n"), "unknown OBJ", 5);
}

const std::string tri_ply_header = "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                                   "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                                   "end_header\n";  // 9 lines

TEST(MeshIoMalformed, PlyTruncated) {
  // Cut in the middle of the vertex list: ASCII names the line after the last, binary the byte where it ends.
  expect_error(write_file("trunc.ply", tri_ply_header + "0.0 0.0 0.0\n1.0 0.0 0.0\n"), "ends early: expected vertex 2",
               12);
  // So short that the count cannot fit: that is found at the header's element line, before anything is reserved.
  expect_error(write_file("short.ply", tri_ply_header + "0 0 0\n1 0 0\n"), "announces 3 vertex elements", 3);
  expect_error(write_file("trunc_line.ply", tri_ply_header + "0 0 0\n1 0 0\n0 1\n3 0 1 2\n"), "too few values", 12);
  std::string bin = square_ply_header("binary_little_endian", "float") + square_ply_body(false, false);
  const std::size_t header = square_ply_header("binary_little_endian", "float").size();
  // Binary records of fixed size: a cut inside the vertex list is found at the list's start (the 4 vertices of 27
  // bytes the header announces do not fit); a cut inside a face's index list where that list begins.
  const std::string whole = bin;
  bin.resize(header + 27 + 30);
  expect_error_at(write_file("trunc_le.ply", bin), "announces 4 vertex elements of at least 27 bytes",
                  "byte " + std::to_string(header));
  bin = whole.substr(0, whole.size() - 2);
  expect_error_at(write_file("trunc_face_le.ply", bin), "list vertex_indices of 3 values runs past the end",
                  "byte " + std::to_string(whole.size() - 13));
}

TEST(MeshIoMalformed, PlyFaceIndexPastTheLastVertex) {
  expect_error(write_file("past.ply", tri_ply_header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 3\n"), "vertex index 3 out of range",
               13);
  expect_error(write_file("negidx.ply", tri_ply_header + "0 0 0\n1 0 0\n0 1 0\n3 0 -1 2\n"), "out of range", 13);
  std::string bin = square_ply_header("binary_little_endian", "float") + square_ply_body(false, false);
  const std::size_t last_index = bin.size() - 4;
  bin[last_index] = 4;  // the second face's last index: 2 -> 4
  expect_error_at(write_file("past_le.ply", bin), "vertex index 4 out of range", "byte " + std::to_string(last_index));
}

TEST(MeshIoMalformed, PlyNonFiniteOrUnparsableNumbers) {
  expect_error(write_file("nan.ply", tri_ply_header + "0 0 0\nnan 0 0\n0 1 0\n3 0 1 2\n"), "bad x 'nan'", 11);
  expect_error(write_file("1x.ply", tri_ply_header + "0 0 0\n1 0 0\n0 1x 0\n3 0 1 2\n"), "bad y '1x'", 12);
  expect_error(write_file("idx.ply", tri_ply_header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2.0\n"), "bad vertex_indices", 13);
  std::string bin = square_ply_header("binary_big_endian", "float") + square_ply_body(true, false);
  const std::size_t y1 = square_ply_header("binary_big_endian", "float").size() + 27 + 4;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  Bytes be;
  be.big = true;
  be.put(nan);
  bin.replace(y1, 4, be.data);
  expect_error_at(write_file("nan_be.ply", bin), "y is not a finite float", "byte " + std::to_string(y1));
  expect_error(write_file("col.ply", ply_header("uchar") + std::string("0 0 0 0 0 1 256 0 0 255\n1 0 0 0 0 1 0 0 0 0\n"
                                                                       "0 1 0 0 0 1 0 0 0 0\n3 0 1 2\n")),
               "not an integer of its type", 17);
  expect_error(write_file("fcol.ply", ply_header("float") + std::string("0 0 0 0 0 1 -1.5 0 0 1\n1 0 0 0 0 1 0 0 0 0\n"
                                                                        "0 1 0 0 0 1 0 0 0 0\n3 0 1 2\n")),
               "not a finite value >= 0", 17);
}

TEST(MeshIoMalformed, PlyCountsDisagreeWithTheBody) {
  // More faces in the body than the header declares; a vertex line with a value too many; binary bytes left over.
  expect_error(write_file("extra.ply", tri_ply_header + "0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"),
               "after the last element the header declares", 14);
  expect_error(write_file("wide.ply", tri_ply_header + "0 0 0\n1 0 0 7\n0 1 0\n3 0 1 2\n"), "one too many", 11);
  expect_error(write_file("list.ply", tri_ply_header + "0 0 0\n1 0 0\n0 1 0\n4 0 1 2\n"), "too few values", 13);
  const std::string bin = square_ply_header("binary_little_endian", "float") + square_ply_body(false, false);
  expect_error_at(write_file("extra_le.ply", bin + "xy"), "2 byte(s) after the last element",
                  "byte " + std::to_string(bin.size()));
}

TEST(MeshIoMalformed, PlyHeaderAnnouncesMoreThanTheFileHolds) {
  // Fails at the header's count, before anything is reserved for two billion vertices.
  const std::string huge = "ply\nformat binary_little_endian 1.0\nelement vertex 2000000000\nproperty float x\n"
                           "property float y\nproperty float z\nend_header\n";
  expect_error_at(write_file("huge_le.ply", huge + std::string(24, '\0')), "announces 2000000000 vertex elements",
                  "byte " + std::to_string(huge.size()));
  const std::string huge_ascii = "ply\nformat ascii 1.0\nelement vertex 2000000000\nproperty float x\n"
                                 "property float y\nproperty float z\nend_header\n0 0 0\n";
  expect_error(write_file("huge.ply", huge_ascii), "announces 2000000000 vertex elements", 3);
}

TEST(MeshIoMalformed, PlyBadHeaders) {
  expect_error(write_file("nofmt.ply", "ply\nelement vertex 1\n"), "before the format line", 2);
  expect_error(write_file("fmt.ply", "ply\nformat binary 1.0\n"), "unknown PLY format", 2);
  expect_error(write_file("kw.ply", "ply\nformat ascii 1.0\nelemnt vertex 3\n"), "unknown PLY header keyword", 3);
  expect_error(write_file("noend.ply", "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n"),
               "no end_header", 0);
  expect_error(write_file("noz.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\nproperty float y\n"
                                     "end_header\n0 0\n"),
               "needs properties x, y and z", 3);
  expect_error(write_file("type.ply", "ply\nformat ascii 1.0\nelement vertex 1\nproperty flaot x\n"),
               "unknown property type", 4);
  expect_error(write_file("order.ply", "ply\nformat ascii 1.0\nelement face 1\nproperty list uchar int vertex_indices\n"
                                       "element vertex 3\nproperty float x\nproperty float y\nproperty float z\n"
                                       "end_header\n"),
               "comes before the vertex element", 3);
}

const std::string tri_stl = "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\nvertex 0 1 0\n"
                            "endloop\nendfacet\n";  // 8 lines

TEST(MeshIoMalformed, StlAsciiCutOffInsideAFacet) {
  expect_error(write_file("cut.stl", tri_stl + "facet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0"),
               "ends early: expected a vertex coordinate", 12);
  expect_error(write_file("noend.stl", tri_stl), "ends early: expected 'facet' or 'endsolid'", 9);
}

TEST(MeshIoMalformed, StlAsciiBadStructureNumbersAndGarbage) {
  expect_error(write_file("nan.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 nan 0\n"), "bad a vertex", 4);
  expect_error(write_file("1x.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 1x\n"), "'1x'", 4);
  expect_error(write_file("four.stl", "solid t\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 0\n"
                                      "vertex 0 1 0\nvertex 1 1 0\nendloop\nendfacet\nendsolid\n"),
               "expected 'endloop', found 'vertex'", 7);
  expect_error(write_file("garbage.stl", tri_stl + "endsolid t\ntrailing garbage\n"), "expected 'solid'", 10);
}

TEST(MeshIoMalformed, StlBinaryNonFiniteAndSizeMismatch) {
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  // Triangle 1's second vertex y: byte 84 + 50 + 12 + 12 + 4.
  expect_error_at(write_file("nan_b.stl", binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, nan, 0, 0, 1, 0}})),
                  "not a finite float", "byte 162");
  expect_error_at(write_file("inf_b.stl", binary_stl({{inf, 0, 0, 1, 0, 0, 0, 1, 0}})), "not a finite float",
                  "byte 96");
  // The header announces 100 triangles, the file holds one: truncated (or trailing bytes: one triangle announced,
  // two held).
  expect_error_at(write_file("short_b.stl", binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}}, 100)), "announces 100 triangles",
                  "byte 80");
  expect_error_at(write_file("long_b.stl", binary_stl({{0, 0, 0, 1, 0, 0, 0, 1, 0}, {0, 0, 0, 1, 0, 0, 0, 1, 0}}, 1)),
                  "announces 1 triangles", "byte 80");
  expect_error(write_file("tiny.stl", "abc"), "not an STL file");
}

TEST(MeshIoMalformed, BinaryOff) {
  const std::string good = binary_off();
  const std::size_t body = std::string("# binary\nCNOFF BINARY\n").size();
  // A face index past the last vertex (the second face's third index, 8 bytes before the end).
  expect_error_at(write_file("bin_range.off", binary_off(2, 4)), "vertex index 4 out of range",
                  "byte " + std::to_string(good.size() - 8));
  // Truncated inside the last face; one face more than announced; more than the file holds; a NaN coordinate.
  expect_error_at(write_file("bin_trunc.off", good.substr(0, good.size() - 6)), "ends early: a face of 3 vertices",
                  "byte " + std::to_string(good.size() - 20));
  expect_error_at(write_file("bin_extra.off", binary_off(1)), "after the last of the 1 faces",
                  "byte " + std::to_string(good.size() - 20));
  expect_error_at(write_file("bin_claim.off", binary_off(100000000)), "more than the", "byte " + std::to_string(body));
  std::string nan = good;
  nan.replace(body + 12 + 40 + 4, 4, std::string("\x7f\xc0\x00\x00", 4));  // vertex 1's y
  expect_error_at(write_file("bin_nan.off", nan), "not a finite float", "byte " + std::to_string(body + 12 + 44));
}

TEST(MeshIoMalformed, OffCountsDisagreeWithTheBody) {
  // More faces than the header declares (CGAL's prim.off has this shape), and plain trailing garbage.
  expect_error(write_file("extra.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n3 0 2 1\n"),
               "after the last of the 1 faces the header declares", 7);
  expect_error(write_file("garbage.off", "OFF\n3 1 0\n0 0 0\n1 0 0\n0 1 0\n3 0 1 2\n\ngarbage\n"), "'garbage'", 8);
}

// The same readers from bytes in memory name the given label.
TEST(MeshIoMalformed, ParseMeshFromBytesNamesItsLabel) {
  try {
    (void)parse_mesh("v 0 0 0\nf 1 1 2\n", "obj", "in-memory.obj");
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("in-memory.obj: line 2: ", 0), 0u) << e.what();
  }
  EXPECT_THROW((void)parse_mesh("", "xyz", "m.xyz"), InputError);
}

}  // namespace
}  // namespace phongcl
