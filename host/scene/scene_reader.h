// Reads a scene file of docs/FORMAT.md version 1 into the Scene model, validating every key: unknown keys, wrong
// types and out-of-range values throw InputError naming the file and the JSON path ("scene.json: /objects/1/shading:
// expected one of flat, gouraud, phong").
#pragma once
#include <filesystem>
#include <string>

#include "scene/scene.h"

namespace phongcl {

Scene read_scene(const std::filesystem::path& file);
// base_dir resolves relative paths; label names the source in messages.
Scene parse_scene(const std::string& json_text, const std::filesystem::path& base_dir, const std::string& label);

}  // namespace phongcl
