// Parsing and checking of the options the subcommands share. Every message names the one option and echoes the
// value the user gave ("--width -5: expected 1 ... 16384"), as a UsageError (exit code 2).
#pragma once
#include <CLI/CLI.hpp>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "scene/scene.h"

namespace phongcl {

// Pixels of the full-size image to render: x, y, width, height (`--crop X,Y,W,H`).
struct CropWindow {
  int x = 0, y = 0, width = 0, height = 0;
};

// The options of `render` that change the scene or the launch, as given on the command line.
struct SceneOptions {
  int width = 0, height = 0;
  long long samples = 0;
  std::string sampling;
  double scale = 1.0;
  std::string crop;
  bool width_given = false, height_given = false, samples_given = false, scale_given = false;
};

// Registers --width, --height, --samples, --sampling on sub (the same words and checks for every subcommand).
void add_size_options(CLI::App& sub, SceneOptions& o);
void add_sampling_options(CLI::App& sub, SceneOptions& o);
// Copies CLI11's counts into the *_given flags (call after parsing).
void note_given(const CLI::App& sub, SceneOptions& o);

// Checks every value (UsageError naming the option and its value) and returns the overrides; the scale is not
// applied here (it needs the scene's size: apply_scale).
SceneOverrides scene_overrides(const SceneOptions& o);
// --scale F: width and height times F, rounded, at least 1 (after --width/--height; the framing is unchanged
// because the camera's fov_y is vertical and the aspect ratio is kept up to rounding).
void apply_scale(Scene& scene, double scale);
void check_scale(double scale);

Sampling parse_sampling(const std::string& text, const std::string& option = "--sampling");
// "WxH": each at least 1, their product at most `limit` (the device's CL_DEVICE_MAX_WORK_GROUP_SIZE).
void parse_local_size(const std::string& text, int& x, int& y, std::size_t limit = 4096);
CropWindow parse_crop(const std::string& text);
// Checks the window against the full image size.
void check_crop(const CropWindow& crop, int image_width, int image_height);

// `--adaptive TOL` (render, and each item of sweep's list): a finite number >= 0, the tolerance of adaptive light
// sampling (docs/SAMPLING.md "Adaptive sampling").
double parse_tolerance(const std::string& text, const std::string& option = "--adaptive");

// "a,b,c" into items, each parsed by `one`; UsageError on an empty list.
std::vector<std::string> split_list(const std::string& text, const std::string& option);
std::uint32_t parse_count(const std::string& text, const std::string& option, long long lo, long long hi);

// A value outside lo ... hi: UsageError "OPTION VALUE: expected lo ... hi".
void check_range(const std::string& option, long long value, long long lo, long long hi);

// "warning: ..." on stderr (an option that does nothing, input that is partly ignored). The run goes on.
void warn(const std::string& message);

}  // namespace phongcl
