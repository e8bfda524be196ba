// The "phongcl normals" subcommand (docs/NORMALS.md): registers its options with CLI11 and sets `action`
// to the function main() runs when the subcommand was given.
#pragma once
#include <functional>

#include <CLI/CLI.hpp>

namespace phongcl {

// Adds "normals" to app. After app.parse(), if the subcommand was given, action holds its body (returning an exit
// code; errors are thrown as core/error.h types). Call once, before parsing.
CLI::App* add_normals_command(CLI::App& app, std::function<int()>& action);

}  // namespace phongcl
