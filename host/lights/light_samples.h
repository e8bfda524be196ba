// Lights expanded to point samples (docs/FORMAT.md "Lights" and "Sampling patterns"): every area and volume light
// becomes the M point lights its pattern gives; point, spot and directional lights pass through as one sample each.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace phongcl {

enum class SampleKind : std::uint32_t {
  point = 0,        // isotropic point: point lights and volume samples
  spot = 1,         // point with a cone factor
  directional = 2,  // no position; light travels along `axis`
  emitter = 3,      // area-light sample: intensity times max(0, n_L . (-l)), or |n_L . l| when two_sided
};

struct LightSample {
  SampleKind kind = SampleKind::point;
  glm::dvec3 position{0.0};   // point, spot, emitter
  glm::dvec3 intensity{0.0};  // I (point, spot, directional, volume: intensity / M); emitter: L_e * A / M
  glm::dvec3 axis{0.0};       // spot: unit cone direction d; directional: unit direction of travel
                              // (l = -axis); emitter: unit emitter normal n_L
  bool inverse_square = true; // false for falloff "none" and directional lights
  bool two_sided = false;     // emitter
  double cos_cutoff = -1.0;   // spot: cos(cutoff)
  double cos_inner = -1.0;    // spot: cos(cutoff - soft_edge)
  std::uint32_t light = 0;    // index into Scene::lights
};

struct ExpandedLights {
  std::vector<LightSample> samples;          // in light order, each light's samples in pattern order
  std::vector<std::uint32_t> samples_used;   // per Scene::lights entry: M
  // Per Scene::lights entry: k where its samples are a k x k grid of cells of the unit square, sample j k + i in
  // cell (i, j) (grid and stratified rect, disk and triangle lights); else 0.
  std::vector<std::uint32_t> grid_k;
};

ExpandedLights expand_lights(const Scene& scene);

}  // namespace phongcl
