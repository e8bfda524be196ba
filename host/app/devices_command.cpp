// `phongcl devices`: every OpenCL platform and device, one line each.
#include <iostream>

#include "app/commands.h"
#include "cl/cl_renderer.h"
#include "core/error.h"

namespace phongcl {

CLI::App* add_devices_command(CLI::App& app, CommandAction& action) {
  CLI::App* sub = app.add_subcommand("devices", "list OpenCL platforms and devices");
  sub->callback([&action]() {
    action = [](const Invocation&) {
      std::cout << list_devices();
      return static_cast<int>(exit_ok);
    };
  });
  return sub;
}

}  // namespace phongcl
