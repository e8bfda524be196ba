// An indexed triangle mesh in object space, double precision: what the mesh reader and the built-in shapes
// produce (docs/FORMAT.md "Objects") and what the normal weightings consume.
#pragma once
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <glm/glm.hpp>

namespace phongcl {

struct TriMesh {
  std::vector<glm::dvec3> positions;
  std::vector<std::array<std::uint32_t, 3>> triangles;  // vertex order of the source face kept
  std::vector<glm::dvec3> colors;   // empty, or one linear colour per vertex (integer colours already / 255)
  std::vector<glm::dvec3> normals;  // empty, or one normal per vertex as stored in the file ("file" normals)
  // What the reader accepted but ignored (e.g. an OBJ's mtllib), one message each naming the file and line; the
  // caller decides where they go (the CLI prints them to stderr as warnings).
  std::vector<std::string> warnings;
};

}  // namespace phongcl
