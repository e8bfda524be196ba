// Tests of build_scene_geometry (docs/FORMAT.md "Objects", "transform", "Vertex normals", "Materials and vertex
// colours"): render vertices per fan, points through M, normals through the inverse transpose, mirrored winding,
// vertex colours or kd, object bookkeeping and statistics, errors naming the mesh file and the JSON path.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <unistd.h>

#include "core/error.h"
#include "mesh/scene_geometry.h"

namespace phongcl {
namespace {

namespace fs = std::filesystem;
using glm::dvec3;

const fs::path ccube = PHONGCL_REFERENCE_DIR "/meshes/ccube.off";  // [-1,1]^3, integer colours

Scene base_scene() {
  Scene s;
  Material plain;
  plain.name = "plain";
  plain.kd = {0.2, 0.4, 0.6};
  Material coloured = plain;
  coloured.name = "coloured";
  coloured.vertex_colors = true;
  s.materials = {plain, coloured};
  return s;
}

Object mesh_object(const fs::path& file, int material, std::size_t index) {
  Object o;
  o.json_path = "/objects/" + std::to_string(index);
  o.kind = ShapeKind::mesh;
  o.mesh = file;
  o.material = material;
  return o;
}

dvec3 geometric_normal(const SceneGeometry& g, std::size_t t) {
  const auto& tri = g.triangles[t];
  const dvec3 p0 = g.positions[tri[0]];
  return glm::normalize(glm::cross(g.positions[tri[1]] - p0, g.positions[tri[2]] - p0));
}

TEST(SceneGeometry, ColoursBookkeepingAndStatistics) {
  Scene s = base_scene();
  s.objects.push_back(mesh_object(ccube, 1, 0));  // vertex colours asked for and present
  s.objects.push_back(mesh_object(ccube, 0, 1));  // present but not asked for: kd
  s.objects[1].crease_angle = 60.0;               // a sharp cube: 24 fans, 12 creases, 8 split vertices
  const SceneGeometry g = build_scene_geometry(s);
  ASSERT_EQ(g.objects.size(), 2u);
  EXPECT_TRUE(g.objects[0].vertex_colors);
  EXPECT_FALSE(g.objects[1].vertex_colors);
  EXPECT_EQ(g.objects[0].first_triangle, 0u);
  EXPECT_EQ(g.objects[0].triangle_count, 12u);
  EXPECT_EQ(g.objects[1].first_triangle, 12u);
  EXPECT_EQ(g.objects[1].triangle_count, 12u);
  EXPECT_EQ(g.objects[1].material, 0);
  ASSERT_EQ(g.triangles.size(), 24u);
  ASSERT_EQ(g.triangle_object.size(), 24u);
  for (std::size_t t = 0; t < 24; ++t) EXPECT_EQ(g.triangle_object[t], t < 12 ? 0u : 1u);
  ASSERT_EQ(g.positions.size(), 8u + 24u);  // crease 180: one render vertex per mesh vertex; crease 60: 24
  EXPECT_EQ(g.normals.size(), g.positions.size());
  EXPECT_EQ(g.colors.size(), g.positions.size());
  EXPECT_EQ(g.crease_edges, 12u);
  EXPECT_EQ(g.vertices_split, 8u);
  // Object 0: fans are numbered by vertex, so render vertex 0 is ccube's vertex 0 (-1,-1,-1), colour 255 40 40.
  EXPECT_EQ(g.positions[0], dvec3(-1.0));
  EXPECT_EQ(g.colors[0], dvec3(1.0, 40.0 / 255.0, 40.0 / 255.0));
  for (std::size_t v = 8; v < g.colors.size(); ++v) EXPECT_EQ(g.colors[v], dvec3(0.2, 0.4, 0.6));
  // Triangles of object 1 only reference object 1's vertices.
  for (std::size_t t = 12; t < 24; ++t)
    for (const auto v : g.triangles[t]) EXPECT_GE(v, 8u);
  // The sharp cube's vertex normals equal its faces' geometric normals (ccube's faces point outward).
  for (std::size_t t = 12; t < 24; ++t)
    for (const auto v : g.triangles[t]) EXPECT_LT(glm::length(g.normals[v] - geometric_normal(g, t)), 1e-15);
}

TEST(SceneGeometry, TransformOfPointsAndNormals) {
  // Non-uniform scale (2, 1, 1), then rotate 90° about z, then translate (1, 2, 3). A vertex normal n goes through
  // the inverse transpose: n' ∝ Rz(90°) · (n.x / 2, n.y, n.z), renormalised. Checked on the sharp cube, whose
  // fans carry exactly the axis normals, so n' is again an axis direction and matches the transformed face.
  Scene s = base_scene();
  s.objects.push_back(mesh_object(ccube, 0, 0));
  s.objects[0].crease_angle = 45.0;
  s.objects[0].transform.scale = {2, 1, 1};
  s.objects[0].transform.rotate = {0, 0, 90};
  s.objects[0].transform.translate = {1, 2, 3};
  const SceneGeometry g = build_scene_geometry(s);
  ASSERT_EQ(g.positions.size(), 24u);
  for (std::size_t v = 0; v < g.positions.size(); ++v) {
    // The world box is [1-1, 1+1] x [2-2, 2+2] x [3-1, 3+1]: (x, y, z) -> (1 - y, 2 + 2x, 3 + z).
    const dvec3 p = g.positions[v];
    EXPECT_NEAR(std::fabs(p.x - 1.0), 1.0, 1e-14);
    EXPECT_NEAR(std::fabs(p.y - 2.0), 2.0, 1e-14);
    EXPECT_NEAR(std::fabs(p.z - 3.0), 1.0, 1e-14);
    EXPECT_NEAR(glm::length(g.normals[v]), 1.0, 1e-15);
  }
  for (std::size_t t = 0; t < g.triangles.size(); ++t)
    for (const auto v : g.triangles[t]) EXPECT_LT(glm::length(g.normals[v] - geometric_normal(g, t)), 1e-14);
}

TEST(SceneGeometry, MirroringReversesTheWinding) {
  // scale (-1, 1, 1): det(M) < 0. The vertex normals (inverse transpose) still point out of the mirrored cube, and
  // the triangles' winding is reversed so that the geometric normal agrees with them.
  for (const bool mirror : {false, true}) {
    Scene s = base_scene();
    s.objects.push_back(mesh_object(ccube, 0, 0));
    s.objects[0].crease_angle = 10.0;
    s.objects[0].transform.scale = {mirror ? -1.0 : 1.0, 1.0, 1.0};
    const SceneGeometry g = build_scene_geometry(s);
    for (std::size_t t = 0; t < g.triangles.size(); ++t) {
      const dvec3 ng = geometric_normal(g, t);
      const auto& tri = g.triangles[t];
      const dvec3 centroid = (g.positions[tri[0]] + g.positions[tri[1]] + g.positions[tri[2]]) / 3.0;
      EXPECT_GT(glm::dot(ng, centroid), 0.0) << "mirror " << mirror << " triangle " << t;  // outward
      for (const auto v : tri) EXPECT_LT(glm::length(g.normals[v] - ng), 1e-15);
    }
  }
}

TEST(SceneGeometry, ZeroNormalStaysZero) {
  // A mesh of one collinear triangle: every fan is all-degenerate, its normal exactly zero, also after a scale.
  const fs::path f = fs::temp_directory_path() / ("phongcl_sg_line_" + std::to_string(::getpid()) + ".off");
  std::ofstream(f) << "OFF\n3 1 0\n0 0 0\n1 1 1\n2 2 2\n3 0 1 2\n";
  Scene s = base_scene();
  s.objects.push_back(mesh_object(f, 0, 0));
  s.objects[0].transform.scale = {3, 0.5, 7};
  const SceneGeometry g = build_scene_geometry(s);
  ASSERT_EQ(g.normals.size(), 3u);
  for (const auto& n : g.normals) EXPECT_EQ(n, dvec3(0.0));
  fs::remove(f);
}

TEST(SceneGeometry, BuiltInShapeWithExactNormals) {
  // normals "file" on a built-in box: the exact per-face normals (docs/FORMAT.md), so each triangle's vertex
  // normals equal its geometric normal; a sphere's are radial.
  Scene s = base_scene();
  Object box;
  box.json_path = "/objects/0";
  box.kind = ShapeKind::box;
  box.min = {-1, -2, -3};
  box.max = {1, 2, 3};
  box.normals = NormalWeighting::file;
  Object sphere;
  sphere.json_path = "/objects/1";
  sphere.kind = ShapeKind::sphere;
  sphere.center = {5, 0, 0};
  sphere.radius = 2;
  sphere.subdivisions = 1;
  sphere.normals = NormalWeighting::file;
  s.objects = {box, sphere};
  const SceneGeometry g = build_scene_geometry(s);
  ASSERT_EQ(g.objects.size(), 2u);
  EXPECT_EQ(g.objects[0].triangle_count, 12u);
  for (std::size_t t = 0; t < 12; ++t)
    for (const auto v : g.triangles[t]) EXPECT_LT(glm::length(g.normals[v] - geometric_normal(g, t)), 1e-15);
  for (std::size_t t = 12; t < g.triangles.size(); ++t)
    for (const auto v : g.triangles[t])
      EXPECT_LT(glm::length(g.normals[v] - glm::normalize(g.positions[v] - dvec3(5, 0, 0))), 1e-14);
}

TEST(SceneGeometry, ErrorsNameTheMeshAndTheJsonPath) {
  Scene s = base_scene();
  const fs::path missing = fs::temp_directory_path() / "phongcl_no_such_mesh.off";
  s.objects.push_back(mesh_object(missing, 0, 3));
  try {
    (void)build_scene_geometry(s);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(missing.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("/objects/3/mesh"), std::string::npos) << msg;
  }
  // normals "file" on a mesh without normals.
  s.objects[0] = mesh_object(ccube, 0, 2);
  s.objects[0].normals = NormalWeighting::file;
  try {
    (void)build_scene_geometry(s);
    ADD_FAILURE() << "no error";
  } catch (const InputError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find(ccube.string()), std::string::npos) << msg;
    EXPECT_NE(msg.find("/objects/2/normals"), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace phongcl
