// The OpenMesh peer of the normal-weighting comparison (docs/NORMALS.md): OpenMesh's own update_face_normals() +
// update_vertex_normals() (the unweighted mean of unit face normals), timed like phongcl's schemes, and phongcl's
// weightings written on OpenMesh's halfedge structure (a circulator-based cross-check of the fast path's
// topology). OpenMesh types stay in openmesh_peer.cpp.
#pragma once
#include <cstddef>
#include <vector>

#include <glm/glm.hpp>

#include "mesh/tri_mesh.h"
#include "scene/scene.h"

namespace phongcl {

struct PeerRun {
  std::vector<glm::dvec3> normals;  // per vertex, as OpenMesh leaves them (a rejected or isolated vertex: whatever
                                    // OpenMesh computes, possibly NaN or zero)
  std::size_t faces_rejected = 0;   // faces OpenMesh's add_face refused (complex edges or vertices)
  std::vector<double> seconds;      // one per repeat: update_face_normals() + update_vertex_normals()
  bool bit_identical = true;        // every repeat gave the same bits
};

// Builds an OpenMesh TriMesh with double points (not timed), then runs the two updates `repeat` times.
PeerRun openmesh_vertex_normals(const TriMesh& mesh, int repeat);

// phongcl's weighting (the shared face kernel, corner by corner) summed per vertex with OpenMesh's outgoing-halfedge
// circulator, then normalised (zero stays zero). Faces OpenMesh refuses are missing, so compare on clean meshes.
std::vector<glm::dvec3> openmesh_weighted_normals(const TriMesh& mesh, NormalWeighting weighting);

}  // namespace phongcl
