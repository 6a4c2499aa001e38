// `guideway run`: placeholder until its issue lands; says so and exits 2.
#include <iostream>

#include "commands.h"
#include "guideway/errors.h"

namespace guideway::cli {

CLI::App* add_run_command(CLI::App& app, Action& action) {
  auto* sub = app.add_subcommand("run", "(not available in this build)");
  action = [] {
    std::cerr << "error: 'guideway run' is not available in this build\n";
    return kExitUsage;
  };
  return sub;
}

}  // namespace guideway::cli
