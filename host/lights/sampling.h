// The sampling patterns of docs/FORMAT.md "Sampling patterns": SplitMix64, grid, stratified, random, Halton and
// Owen-scrambled Sobol point sets in [0,1)^2 and [0,1)^3, exactly as the contract fixes them.
#pragma once
#include <cstdint>
#include <vector>

#include <glm/glm.hpp>

#include "scene/scene.h"

namespace phongcl {

// SplitMix64 (Steele, Lea, Flood 2014), as in docs/FORMAT.md.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t state) : state_(state) {}
  std::uint64_t next();
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }  // u()
 private:
  std::uint64_t state_;
};

// The generator of light number `light_index` (0-based) of a scene: state = the (L+1)-th output of SplitMix64(seed).
SplitMix64 light_generator(std::uint64_t seed, std::uint32_t light_index);

// 2D points for emitters (N requested; M returned may differ for grid/stratified).
std::vector<glm::dvec2> sample_square(Sampling pattern, std::uint32_t n, SplitMix64& rng);
// 3D points in the unit cube (box volumes).
std::vector<glm::dvec3> sample_cube(Sampling pattern, std::uint32_t n, SplitMix64& rng);
// Points in the unit ball, centred at 0 (sphere volumes): lattice for grid/stratified, mapped sequences otherwise.
std::vector<glm::dvec3> sample_ball(Sampling pattern, std::uint32_t n, SplitMix64& rng);

double radical_inverse(std::uint32_t base, std::uint64_t n);      // Phi_b(n), unscrambled
std::uint32_t sobol_unscrambled(std::uint32_t dimension, std::uint32_t index);  // dimension 0, 1, 2
std::uint32_t owen_scramble(std::uint32_t x, std::uint32_t seed);  // Burley 2020 hash-based scramble

}  // namespace phongcl
