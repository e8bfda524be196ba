// Computes the kernel specialisation of a scene (render/kernel_features.h).
#include "render/kernel_features.h"

namespace phongcl {

std::vector<std::string> KernelFeatures::defines() const {
  auto d = [](const char* name, bool v) { return std::string(name) + (v ? "=1" : "=0"); };
  return {d("PHONGCL_SHADOWS", shadows),         d("PHONGCL_BLINN", blinn),
          d("PHONGCL_HAS_POINT", has_point),     d("PHONGCL_HAS_SPOT", has_spot),
          d("PHONGCL_HAS_DIRECTIONAL", has_directional), d("PHONGCL_HAS_EMITTER", has_emitter),
          d("PHONGCL_VERTEX_COLORS", vertex_colors),     d("PHONGCL_GOURAUD", gouraud),
          d("PHONGCL_PHONG_SHADING", phong_shading),     d("PHONGCL_SPECULAR", specular),
          d("PHONGCL_PACKETS", packets),         d("PHONGCL_BVH4", bvh4),
          d("PHONGCL_ANISOTROPY", anisotropy),   d("PHONGCL_SUPERSAMPLING", supersampling),
          d("PHONGCL_ADAPTIVE", adaptive)};
}

std::string KernelFeatures::build_options() const {
  std::string s;
  for (const auto& d : defines()) s += "-D " + d + " ";
  return s;
}

KernelFeatures scene_features(const Scene& scene, const SceneGeometry& geometry, const ExpandedLights& lights) {
  KernelFeatures f;
  f.shadows = scene.render.shadows;
  f.blinn = scene.render.specular_model == SpecularModel::blinn;
  f.supersampling = scene.render.supersampling > 1;
  for (const auto& s : lights.samples) {
    switch (s.kind) {
      case SampleKind::point: f.has_point = true; break;
      case SampleKind::spot: f.has_spot = true; break;
      case SampleKind::directional: f.has_directional = true; break;
      case SampleKind::emitter: f.has_emitter = true; break;
    }
  }
  for (const auto& o : geometry.objects) {
    if (o.triangle_count == 0) continue;
    f.vertex_colors |= o.vertex_colors;
    f.gouraud |= o.shading == Shading::gouraud;
    f.phong_shading |= o.shading == Shading::phong;
    const Material& m = scene.materials.at(o.material);
    const bool specular = m.ks.x != 0.0 || m.ks.y != 0.0 || m.ks.z != 0.0;
    f.specular |= specular;
    // Without ks the anisotropic exponent multiplies nothing: such a scene needs no anisotropy code.
    f.anisotropy |= specular && m.anisotropic;
  }
  return f;
}

}  // namespace phongcl
