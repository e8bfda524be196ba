// The shared option parsers and checks of the subcommands (app/command_options.h).
#include "app/command_options.h"

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>

#include "core/error.h"

namespace phongcl {
namespace {
constexpr int max_size = 16384;              // docs/FORMAT.md "Keys": camera width and height
constexpr long long max_samples = 16777216;  // and a light's samples

std::string format_double(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

// A whole decimal integer (optional sign) and nothing else.
std::optional<long long> parse_integer(const std::string& s) {
  if (s.empty()) return std::nullopt;
  char* end = nullptr;
  errno = 0;
  const long long v = std::strtoll(s.c_str(), &end, 10);
  if (*end || errno == ERANGE) return std::nullopt;
  return v;
}
}  // namespace

void warn(const std::string& message) {
  std::fprintf(stderr, "warning: %s\n", message.c_str());
}

void check_range(const std::string& option, long long value, long long lo, long long hi) {
  if (value < lo || value > hi)
    throw UsageError(option + " " + std::to_string(value) + ": expected " + std::to_string(lo) + " ... " +
                     std::to_string(hi));
}

void add_size_options(CLI::App& sub, SceneOptions& o) {
  sub.add_option("--width", o.width, "override the camera width (1 ... 16384)");
  sub.add_option("--height", o.height, "override the camera height (1 ... 16384)");
}

void add_sampling_options(CLI::App& sub, SceneOptions& o) {
  sub.add_option("--samples", o.samples, "override the sample count of every area and volume light");
  sub.add_option("--sampling", o.sampling, "override the pattern: grid, stratified, random, halton, sobol");
}

void note_given(const CLI::App& sub, SceneOptions& o) {
  const auto given = [&](const char* name) {
    try {
      return sub.count(name) > 0;
    } catch (const CLI::OptionNotFound&) {
      return false;
    }
  };
  o.width_given = given("--width");
  o.height_given = given("--height");
  o.samples_given = given("--samples");
  o.scale_given = given("--scale");
}

SceneOverrides scene_overrides(const SceneOptions& o) {
  SceneOverrides ov;
  // 0 means "keep the scene's value" inside SceneOverrides, so a given 0 is checked here.
  if (o.width_given || o.width != 0) check_range("--width", o.width, 1, max_size);
  if (o.height_given || o.height != 0) check_range("--height", o.height, 1, max_size);
  if (o.samples_given || o.samples != 0) check_range("--samples", o.samples, 1, max_samples);
  ov.width = o.width;
  ov.height = o.height;
  ov.samples = static_cast<std::uint32_t>(o.samples);
  if (!o.sampling.empty()) {
    ov.has_sampling = true;
    ov.sampling = parse_sampling(o.sampling);
  }
  check_scale(o.scale);
  return ov;
}

void check_scale(double scale) {
  if (!(scale > 0.0 && scale <= 1.0))
    throw UsageError("--scale " + format_double(scale) + ": expected a fraction 0 < F <= 1");
}

void apply_scale(Scene& scene, double scale) {
  if (scale == 1.0) return;
  const auto scaled = [&](int n) { return std::max(1, static_cast<int>(std::lround(n * scale))); };
  scene.camera.width = scaled(scene.camera.width);
  scene.camera.height = scaled(scene.camera.height);
}

Sampling parse_sampling(const std::string& s, const std::string& option) {
  for (Sampling p : {Sampling::grid, Sampling::stratified, Sampling::random, Sampling::halton, Sampling::sobol})
    if (s == to_string(p)) return p;
  throw UsageError(option + " " + s + ": expected grid, stratified, random, halton or sobol");
}

void parse_local_size(const std::string& s, int& x, int& y, std::size_t limit) {
  const std::size_t at = s.find('x');
  const auto fail = [&](const std::string& why) { throw UsageError("--local-size " + s + ": " + why); };
  if (at == std::string::npos) fail("expected WxH, e.g. 8x8");
  const auto w = parse_integer(s.substr(0, at)), h = parse_integer(s.substr(at + 1));
  if (!w || !h) fail("expected WxH with whole numbers, e.g. 8x8");
  if (*w < 1 || *h < 1) fail("each side must be at least 1");
  if (*w > 4096 || *h > 4096 || static_cast<std::size_t>(*w * *h) > limit)
    fail("too large: " + std::to_string(*w * *h) + " work-items in a group, the device's limit is " +
         std::to_string(limit));
  x = static_cast<int>(*w);
  y = static_cast<int>(*h);
}

CropWindow parse_crop(const std::string& s) {
  std::vector<long long> v;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto n = parse_integer(item);
    if (!n) throw UsageError("--crop " + s + ": expected X,Y,W,H in whole pixels, e.g. 0,0,64,64");
    v.push_back(*n);
  }
  if (v.size() != 4) throw UsageError("--crop " + s + ": expected four numbers X,Y,W,H");
  if (v[0] < 0 || v[1] < 0) throw UsageError("--crop " + s + ": X and Y must be at least 0");
  if (v[2] < 1 || v[3] < 1) throw UsageError("--crop " + s + ": W and H must be at least 1");
  if (v[0] + v[2] > max_size || v[1] + v[3] > max_size) throw UsageError("--crop " + s + ": beyond 16384 pixels");
  return CropWindow{static_cast<int>(v[0]), static_cast<int>(v[1]), static_cast<int>(v[2]), static_cast<int>(v[3])};
}

void check_crop(const CropWindow& c, int w, int h) {
  if (c.x + c.width > w || c.y + c.height > h)
    throw UsageError("--crop " + std::to_string(c.x) + "," + std::to_string(c.y) + "," + std::to_string(c.width) + "," +
                     std::to_string(c.height) + ": the window leaves the " + std::to_string(w) + "x" +
                     std::to_string(h) + " image");
}

double parse_tolerance(const std::string& s, const std::string& option) {
  const auto fail = [&](const std::string& why) {
    throw UsageError(
        option + " " + s + ": " + why +
        " (the estimated error below which the cells along a shadow edge are not traced, in linear radiance, e.g. "
        "1e-3; 0: follow every edge)");
  };
  if (s.empty()) fail("expected a number");
  char* end = nullptr;
  errno = 0;
  const double v = std::strtod(s.c_str(), &end);
  if (*end || end == s.c_str()) fail("expected a number");
  if (!std::isfinite(v) || errno == ERANGE) fail("expected a finite number");
  if (v < 0.0) fail("expected a tolerance >= 0");
  return v;
}

std::vector<std::string> split_list(const std::string& text, const std::string& option) {
  std::vector<std::string> out;
  std::stringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) out.push_back(item);
  if (out.empty()) throw UsageError(option + ": empty list");
  return out;
}

std::uint32_t parse_count(const std::string& s, const std::string& option, long long lo, long long hi) {
  const auto v = parse_integer(s);
  if (!v)
    throw UsageError(option + " " + s + ": expected a whole number " + std::to_string(lo) + " ... " +
                     std::to_string(hi));
  check_range(option, *v, lo, hi);
  return static_cast<std::uint32_t>(*v);
}

}  // namespace phongcl
