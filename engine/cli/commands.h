// Subcommands of the `guideway` CLI. Each file cmd_<name>.cpp registers one subcommand on the
// app and returns the action to run when it is selected; main.cpp maps exceptions to exit codes
// in one place (errors.h).
#pragma once

#include <functional>
#include <memory>
#include <string>
#include <CLI/CLI.hpp>

#include "guideway/job.h"

namespace guideway::cli {

// Options every command that reads a job shares: the work limits (--max-cases, --max-memory)
// and --units si (bare numbers are SI). Filled by add_job_options, read by job_limits().
struct JobOptions {
  std::size_t max_cases = JobLimits{}.max_cases;
  std::string max_memory;  // "32 GB", "3e10"; empty: the default
  std::string units;       // "", "si" or "us"
  JobLimits limits() const;
  BareNumbers bare() const { return units == "si" ? BareNumbers::SI : BareNumbers::Reject; }
};
// `with_us`: --units also takes us (display), as for case and plan.
void add_job_options(CLI::App* sub, JobOptions& options, bool with_us);
// "32 GB", "500MB", "2e10" (bytes) -> bytes; a UsageError otherwise.
double parse_bytes(const std::string& text);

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
CLI::App* add_schema_command(CLI::App& app, Action& action);  // hidden: the catalogue as JSON
CLI::App* add_export_command(CLI::App& app, Action& action);

}  // namespace guideway::cli
