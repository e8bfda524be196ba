// The built-in shapes of docs/FORMAT.md "Objects": quad, icosphere, box as indexed meshes with shared vertices, in
// object space (before the object's transform), and their exact normals for normals: "file".
#pragma once
#include "mesh/tri_mesh.h"
#include "mesh/vertex_normals.h"
#include "scene/scene.h"

namespace phongcl {

TriMesh make_quad(const glm::dvec3& corner, const glm::dvec3& u, const glm::dvec3& v);
TriMesh make_icosphere(const glm::dvec3& center, double radius, int subdivisions);
TriMesh make_box(const glm::dvec3& min, const glm::dvec3& max);

// The mesh of a built-in shape object (object.kind != mesh).
TriMesh make_shape(const Object& object);
// "file" normals of a built-in shape: u x v for a quad, radial for a sphere, per face for a box.
CornerNormals exact_shape_normals(const Object& object, const TriMesh& mesh);

}  // namespace phongcl
