// Subcommands of the `guideway` CLI. Each file cmd_<name>.cpp registers one subcommand on the
// app and returns the action to run when it is selected; main.cpp maps exceptions to exit codes
// in one place (errors.h).
#pragma once

#include <functional>
#include <CLI/CLI.hpp>

namespace guideway::cli {

using Action = std::function<int()>;

// Each returns the subcommand it created; `action` is set to what runs when it is chosen.
CLI::App* add_case_command(CLI::App& app, Action& action);
CLI::App* add_run_command(CLI::App& app, Action& action);
CLI::App* add_plan_command(CLI::App& app, Action& action);
CLI::App* add_validate_command(CLI::App& app, Action& action);
CLI::App* add_status_command(CLI::App& app, Action& action);
CLI::App* add_merge_command(CLI::App& app, Action& action);
CLI::App* add_table_command(CLI::App& app, Action& action);
CLI::App* add_slurm_command(CLI::App& app, Action& action);
CLI::App* add_export_command(CLI::App& app, Action& action);

}  // namespace guideway::cli
