// What `render --error-target` chose (app/error_target.h), reported by --stats: per area and volume light, the count
// it uses instead of the scene's, and the error predicted from the pilot.
#pragma once
#include <cstdint>
#include <string>
#include <vector>

namespace phongcl {

struct LightCount {
  std::uint32_t light = 0;  // index into Scene::lights
  std::string json_path;
  std::string sampling;
  std::uint32_t scene_samples = 0, chosen = 0;
  double slope = 0.0;           // the fitted d log(RMSE) / d log(N) on the pilot
  double predicted_rmse = 0.0;  // the light's error at the chosen count, from the pilot
};

struct ErrorTargetPlan {
  double target = 0.0;
  std::vector<LightCount> lights;
  double predicted_rmse = 0.0;  // sqrt of the sum of the lights' squares
  double pilot_seconds = 0.0;
  int pilot_width = 0, pilot_height = 0;
  int pilot_renders = 0;
};

}  // namespace phongcl
