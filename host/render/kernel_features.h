// The scene-wide kernel specialisation (a scene compiles only the features it uses): which features a scene
// uses, as -D PHONGCL_X=0|1 defines. Per-object data (material, shading mode) stays data.
#pragma once
#include <string>
#include <vector>

#include "lights/light_samples.h"
#include "mesh/scene_geometry.h"
#include "scene/scene.h"

namespace phongcl {

struct KernelFeatures {
  bool shadows = true;
  bool blinn = false;
  bool has_point = false, has_spot = false, has_directional = false, has_emitter = false;
  bool vertex_colors = false;  // some object uses vertex colours
  bool gouraud = false;        // some object is gouraud-shaded
  bool phong_shading = false;  // some object is phong-shaded (needs interpolated normals)
  bool specular = false;       // some object's material has ks != 0
  bool anisotropy = false;     // some object's material has `anisotropy` and ks != 0 (its highlight is seen)
  bool supersampling = false;  // render.supersampling > 1: k x k sub-sample launches per band, summed
  bool packets = true;         // kernel variant: 16-light packets (1) or the scalar light loop (0)
  bool bvh4 = true;            // kernel variant: packets traverse the 4-wide BVH (1) or the binary one (0)
  bool adaptive = false;       // `render --adaptive TOL`: shadow rays only where visibility may change
                               // (docs/SAMPLING.md "Adaptive sampling"; set by make_adaptive, never by a scene)

  std::vector<std::string> defines() const;  // "PHONGCL_SHADOWS=1", ...
  std::string build_options() const;         // "-D PHONGCL_SHADOWS=1 ..."
};

KernelFeatures scene_features(const Scene& scene, const SceneGeometry& geometry, const ExpandedLights& lights);

}  // namespace phongcl
