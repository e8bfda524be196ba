// Kernel source assembly (docs/KERNELS.md): the entry file's text with every
// #include "x" inlined from the embedded table (or from --kernel-dir on disk, through the same code), each file
// wrapped in #line directives so that build errors name the real file and line.
#pragma once
#include <filesystem>
#include <optional>
#include <string>

namespace phongcl {

// kernel_dir: read the files from this folder instead of the embedded copies.
std::string assemble_kernel_source(const std::string& entry,
                                   const std::optional<std::filesystem::path>& kernel_dir = std::nullopt);

}  // namespace phongcl
