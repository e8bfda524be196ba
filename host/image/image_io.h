// Image output and input through OpenImageIO (docs/FORMAT.md "Output"): 8-bit formats (PNG, JPEG, ...) store
// round(255 * srgb(clamp(v, 0, 1))); EXR and TIFF store linear 32-bit floats; HDR stores RGBE. Writes go to a
// temporary name in the same folder and are renamed, so a failure leaves no output file.
#pragma once
#include <filesystem>

#include "image/image.h"

namespace phongcl {

void write_image(const Image& image, const std::filesystem::path& file);  // InputError on failure
// The same writer into `target` as it is (no temporary, no rename), choosing the format by `file`'s extension and
// naming `file` in messages: for callers that stage several outputs and rename them together (app/output_files.h).
void write_image_as(const Image& image, const std::filesystem::path& target, const std::filesystem::path& file);
// Whether OIIO has a writer for `file`'s extension that can store an RGB image; InputError naming `file` if not.
// Touches no file, so it runs before any work is done.
void check_image_format(const std::filesystem::path& file);
Image read_image(const std::filesystem::path& file);                      // linear RGB; 8-bit inputs decoded from sRGB
float srgb_encode(float linear);  // the contract's srgb(), no clamp

}  // namespace phongcl
