// Tests of the mesh reader (SCENE_FORMAT.md "Objects", "Materials and vertex colours"): OFF, OBJ, PLY, STL; fan
// triangulation order; integer and float colours; file normals; every error names the file (and the line for OFF).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <algorithm>
#include <fstream>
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

// Expects an InputError whose message starts with the file name and contains `what` (and ":line:" when line > 0).
void expect_error(const fs::path& file, const std::string& what, int line = 0) {
  const std::string msg = load_error(file);
  ASSERT_FALSE(msg.empty()) << file << " loaded without an error";
  EXPECT_EQ(msg.rfind(file.string(), 0), 0u) << msg;
  EXPECT_NE(msg.find(what), std::string::npos) << msg;
  if (line > 0) {
    EXPECT_NE(msg.find(file.string() + ":" + std::to_string(line) + ":"), std::string::npos) << msg;
  }
}

TEST(MeshIo, OffPolygonsFanFromTheirFirstVertex) {
  // A pentagon listed from vertex 2 and a quad listed from vertex 3: the fans must start at the listed first vertex
  // and keep the listed order (SCENE_FORMAT.md: "fan-triangulated from their first vertex").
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

TEST(MeshIo, ObjPolygonOrderThroughOpenMesh) {
  const auto f = write_file("fan.obj", "v 0 0 0\nv 1 0 0\nv 2 1 0\nv 1 2 0\nv 0 1 0\nf 3 4 5 1 2\n");
  const std::vector<Tri> want = {{2, 3, 4}, {2, 4, 0}, {2, 0, 1}};
  EXPECT_EQ(load_mesh(f).triangles, want);
}

TEST(MeshIo, IntegerOffColoursAreDividedBy255) {
  // The contract's reference COFF: integer colours with alpha.
  const TriMesh m = load_mesh(PHONGCL_SHARED_DIR "/reference/meshes/ccube.off");
  ASSERT_EQ(m.positions.size(), 8u);
  ASSERT_EQ(m.triangles.size(), 12u);
  ASSERT_EQ(m.colors.size(), 8u);
  EXPECT_EQ(m.colors[0], glm::dvec3(1.0, 40.0 / 255.0, 40.0 / 255.0));
  EXPECT_EQ(m.colors[7], glm::dvec3(120.0 / 255.0));
  EXPECT_EQ(m.triangles[0], (Tri{0, 3, 2}));
  // OpenMesh's own reading gives the same doubles.
  const TriMesh om = read_mesh_openmesh(PHONGCL_SHARED_DIR "/reference/meshes/ccube.off");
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

TEST(MeshIo, PlyFloatColoursArriveQuantisedByOpenMesh) {
  // OpenMesh 9's PLY reader turns float colours into bytes (floor(255 c)): a known loss of at most 1/255, which
  // this test pins down so that a change in OpenMesh is noticed.
  const auto f = write_file("f.ply", std::string(ply_header("float")) +
                                         "0 0 0 0 0 1 0.25 0.5 0.75 1\n1 0 0 0 0 1 0 1 0 1\n"
                                         "0 1 0 0 0 1 0.1 0.2 0.3 1\n3 0 1 2\n");
  const TriMesh m = load_mesh(f);
  ASSERT_EQ(m.colors.size(), 3u);
  EXPECT_EQ(m.colors[0], glm::dvec3(63.0, 127.0, 191.0) / 255.0);
  EXPECT_EQ(m.colors[1], glm::dvec3(0.0, 1.0, 0.0));
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(m.colors[2][a], 0.1 * (a + 1), 1.0 / 255.0);
}

TEST(MeshIo, StlMergesVerticesAndStoresNoColoursOrNormals) {
  // OpenMesh sets garbage colour/normal flags for STL (DESIGN.md): neither may be reported.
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
  expect_error(write_file("trunc_v.off", "OFF\n4 2 0\n0 0 0\n1 0 0\n0 1\n"), "ends early", 5);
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
  // A header claiming a billion vertices in a tiny file fails at the end of the file, without a huge allocation.
  expect_error(write_file("claim.off", "OFF\n1000000000 1 0\n0 0 0\n"), "ends early");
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

}  // namespace
}  // namespace phongcl
