// Shared helpers of the device tests (device_support.h).
#include "device_support.h"

#include <gtest/gtest.h>

#include "image/image_compare.h"
#include "image/image_io.h"

namespace phongcl::test {

ClRenderer& device() {
  static ClRenderer renderer;  // throws DeviceError when no platform exists: the test fails with that message
  return renderer;
}

Image render_device(const PreparedScene& scene, const LaunchOptions& options, RenderStats* stats) {
  RenderStats local;
  return device().render(scene.packed, options, stats ? *stats : local);
}

PreparedScene load_scene(const std::filesystem::path& file, int width, int height) {
  SceneOverrides ov;
  ov.width = width;
  ov.height = height;
  return prepare_scene(file, ov);
}

std::filesystem::path data_dir() { return PHONGCL_DATA_DIR; }
std::filesystem::path reference_dir() { return PHONGCL_REFERENCE_DIR; }
std::filesystem::path artifact_dir() {
  auto d = std::filesystem::current_path() / "test-artifacts";
  std::filesystem::create_directories(d);
  return d;
}

void save_failure_images(const std::string& name, const Image& out, const Image& ref) {
  const auto d = artifact_dir();
  write_image(out, d / (name + ".out.exr"));
  write_image(ref, d / (name + ".ref.exr"));
  write_image(out, d / (name + ".out.png"));
  write_image(ref, d / (name + ".ref.png"));
  write_image(difference_image(out, ref, 1000.0), d / (name + ".diff.png"));
  std::printf("wrote %s.{out,ref,diff}.* to %s\n", name.c_str(), d.c_str());
}

}  // namespace phongcl::test
