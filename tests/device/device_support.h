// Shared helpers of the device tests: one ClRenderer on PoCL for the whole test binary (no OpenCL platform: the
// constructor throws and every device test fails loudly, never skips), and small scene helpers.
#pragma once
#include <filesystem>
#include <string>

#include "cl/cl_renderer.h"
#include "image/image.h"
#include "render/prepared_scene.h"

namespace phongcl::test {

ClRenderer& device();

// Renders with the kernels; stats optional.
Image render_device(const PreparedScene& scene, const LaunchOptions& options = {}, RenderStats* stats = nullptr);

// A scene of data/scenes/ (or any path), at a reduced size when width/height > 0.
PreparedScene load_scene(const std::filesystem::path& file, int width = 0, int height = 0);

std::filesystem::path data_dir();
// tests/data/reference: the conformance scenes, their images and pixel tables (CGAL meshes linked from data/cgal).
std::filesystem::path reference_dir();
std::filesystem::path artifact_dir();  // build/test-artifacts: images written when a test fails

// Writes out/ref/diff images named after the test, for a failing image comparison.
void save_failure_images(const std::string& name, const Image& out, const Image& ref);

}  // namespace phongcl::test
