// The scene model's behaviour: object transforms (docs/FORMAT.md "Objects", `transform`), command-line overrides
// (--width, --samples, ...) and the enumerations' names, from the format's table of spellings (scene/spellings.h).
#include "scene/scene.h"

#include <cmath>
#include <string>

#include "core/error.h"
#include "scene/spellings.h"

namespace phongcl {
namespace {

// cos and sin of an angle in degrees. Multiples of 90 degrees are exact, so that a box rotated by 90 degrees stays
// axis-aligned bit for bit instead of picking up cos(pi/2) = 6e-17; elsewhere the plain library functions.
void cos_sin_degrees(double degrees, double& c, double& s) {
  const double quarter = degrees / 90.0;
  if (quarter == std::floor(quarter) && std::abs(quarter) < 1e15) {
    const long long q = static_cast<long long>(quarter);
    switch (((q % 4) + 4) % 4) {
      case 0: c = 1.0; s = 0.0; return;
      case 1: c = 0.0; s = 1.0; return;
      case 2: c = -1.0; s = 0.0; return;
      default: c = 0.0; s = -1.0; return;
    }
  }
  const double radians = degrees * (M_PI / 180.0);
  c = std::cos(radians);
  s = std::sin(radians);
}

// R = Rz(c) * Ry(b) * Rx(a): rotations about the fixed world x, then y, then z axis, each counter-clockwise seen
// from the positive axis (right-handed), so Rz(90) takes +x to +y. GLM matrices are column-major: m[col][row].
glm::dmat3 rotation(const dvec3& rotate) {
  double ca, sa, cb, sb, cc, sc;
  cos_sin_degrees(rotate.x, ca, sa);
  cos_sin_degrees(rotate.y, cb, sb);
  cos_sin_degrees(rotate.z, cc, sc);
  glm::dmat3 rx(1.0), ry(1.0), rz(1.0);
  rx[1][1] = ca; rx[2][1] = -sa; rx[1][2] = sa; rx[2][2] = ca;   // y' = ca y - sa z, z' = sa y + ca z
  ry[0][0] = cb; ry[2][0] = sb; ry[0][2] = -sb; ry[2][2] = cb;   // x' = cb x + sb z, z' = -sb x + cb z
  rz[0][0] = cc; rz[1][0] = -sc; rz[0][1] = sc; rz[1][1] = cc;   // x' = cc x - sc y, y' = sc x + cc y
  return rz * ry * rx;
}

}  // namespace

glm::dmat4 Transform::matrix() const {
  // M = T * R * S: the 3x3 part is R * diag(scale), the last column the translation.
  const glm::dmat3 r = rotation(rotate);
  glm::dmat4 m(1.0);
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) m[col][row] = r[col][row] * scale[col];
  m[3] = glm::dvec4(translate, 1.0);
  return m;
}

glm::dmat3 Transform::normal_matrix() const {
  // (R S)^-T = R^-T S^-T = R * diag(1 / scale) since R is orthonormal: exact, no general 3x3 inversion.
  const glm::dmat3 r = rotation(rotate);
  glm::dmat3 n;
  for (int col = 0; col < 3; ++col)
    for (int row = 0; row < 3; ++row) n[col][row] = r[col][row] / scale[col];
  return n;
}

bool Transform::mirrors() const {
  // det(M) = det(R) * sx * sy * sz with det(R) = 1: the sign is the parity of the negative scale components
  // (counted rather than multiplied, so tiny scales cannot underflow to a zero determinant).
  const int negative = (scale.x < 0.0) + (scale.y < 0.0) + (scale.z < 0.0);
  return negative % 2 == 1;
}

bool Scene::has_sampled_lights() const {
  for (const Light& light : lights)
    if (light.type == LightType::area || light.type == LightType::volume) return true;
  return false;
}

void apply_overrides(Scene& scene, const SceneOverrides& overrides) {
  // The same ranges as the scene format's keys (docs/FORMAT.md "Keys"); 0 means "keep".
  constexpr int max_size = 16384;
  constexpr std::uint32_t max_samples = 16777216;
  if (overrides.width < 0 || overrides.width > max_size)
    throw UsageError("--width must be 1 .. 16384, got " + std::to_string(overrides.width));
  if (overrides.height < 0 || overrides.height > max_size)
    throw UsageError("--height must be 1 .. 16384, got " + std::to_string(overrides.height));
  if (overrides.samples > max_samples)
    throw UsageError("--samples must be 1 .. 16777216, got " + std::to_string(overrides.samples));
  if (overrides.width > 0) scene.camera.width = overrides.width;
  if (overrides.height > 0) scene.camera.height = overrides.height;
  for (Light& light : scene.lights) {
    if (light.type != LightType::area && light.type != LightType::volume) continue;
    if (overrides.samples > 0) light.samples = overrides.samples;
    if (overrides.has_sampling) light.sampling = overrides.sampling;
  }
}

const char* to_string(Shading shading) { return spelling_of(shading_spellings, shading); }
const char* to_string(NormalWeighting weighting) { return spelling_of(normal_weighting_spellings, weighting); }
const char* to_string(Sampling sampling) { return spelling_of(sampling_spellings, sampling); }
const char* to_string(LightType type) { return spelling_of(light_type_spellings, type); }
const char* to_string(SpecularModel model) { return spelling_of(specular_model_spellings, model); }

}  // namespace phongcl
