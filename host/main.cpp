// phongcl CLI: the subcommands render, info, diff, devices, normals, bench and sweep (app/commands.h), help and
// --version. main() registers the subcommands, parses the arguments, runs the one given, and is the one place that
// catches errors and maps them to exit codes (core/error.h).
#include <CLI/CLI.hpp>

#include <cstdio>
#include <iostream>

#include "app/commands.h"
#include "core/error.h"
#include "core/interrupt.h"
#include "core/version.h"
#include "mpi/mpi_session.h"

namespace phongcl {
namespace {

int run(int argc, char** argv) {
  CLI::App app{"phongcl: an OpenCL Phong renderer (scene format docs/FORMAT.md, version 1)", "phongcl"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("phongcl ") + version_string() + " (commit " + git_commit() + ")",
                       "print the version and the git commit it was built from");
  Invocation inv;
  for (int i = 0; i < argc; ++i) inv.command_line += (i ? " " : "") + std::string(argv[i]);

  CommandAction action;
  for (auto add : {add_render_command, add_info_command, add_diff_command, add_devices_command, add_normals_command,
                   add_bench_command, add_sweep_command})
    add(app, action);

  if (argc >= 2 && argv[1][0] != '-') {
    const std::string word = argv[1];
    if (word == "help") {
      std::cout << app.help();
      return exit_ok;
    }
    if (const auto msg = unknown_subcommand_message(app, word)) {
      std::cerr << *msg << "\n";
      return exit_usage;
    }
  }
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return exit_usage;
  }
  return action ? action(inv) : static_cast<int>(exit_usage);
}

}  // namespace
}  // namespace phongcl

int main(int argc, char** argv) {
  phongcl::install_interrupt_handler();
  phongcl::MpiSession mpi(argc, argv);
  try {
    return phongcl::run(argc, argv);
  } catch (const phongcl::Error& e) {
    return phongcl::report_failure(e, e.exit_code());
  } catch (const std::exception& e) {
    return phongcl::report_failure(e, phongcl::exit_internal, "internal error: ");
  }
}
