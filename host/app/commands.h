// The subcommands of the phongcl binary. Each registers its options on the CLI11 app the same way: add_X_command
// adds the subcommand and, when it is the one given, its callback sets `action` to the body that main() runs after
// parsing (returning an exit code; every error is thrown as a core/error.h type and caught in main() alone).
#pragma once
#include <CLI/CLI.hpp>
#include <functional>
#include <optional>
#include <string>

namespace phongcl {

struct Invocation {
  std::string command_line;  // argv joined by spaces (--stats "command")
};
using CommandAction = std::function<int(const Invocation&)>;

CLI::App* add_render_command(CLI::App& app, CommandAction& action);   // app/render_command.cpp
CLI::App* add_info_command(CLI::App& app, CommandAction& action);     // app/info_command.cpp
CLI::App* add_diff_command(CLI::App& app, CommandAction& action);     // app/diff_command.cpp
CLI::App* add_devices_command(CLI::App& app, CommandAction& action);  // app/devices_command.cpp
CLI::App* add_bench_command(CLI::App& app, CommandAction& action);    // app/bench_command.cpp
CLI::App* add_sweep_command(CLI::App& app, CommandAction& action);    // app/sweep_command.cpp
CLI::App* add_normals_command(CLI::App& app, CommandAction& action);  // normals/normals_command.cpp

// The message for a first word that names no subcommand (nullopt when it names one): the word, the nearest
// subcommand when one is close, and the list (app/subcommand_suggestion.cpp).
std::optional<std::string> unknown_subcommand_message(const CLI::App& app, const std::string& word);

}  // namespace phongcl
