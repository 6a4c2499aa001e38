// guideway: design elevated guideways for high-speed vehicles. Entry point: builds the command
// line, runs the chosen subcommand, and maps every typed error to its exit code (errors.h).
#include <iostream>
#include <string>
#include <iterator>
#include <vector>

#include "commands.h"
#include "guideway/errors.h"
#include "guideway/job.h"
#include "guideway/params.h"
#include "guideway/version.h"

namespace {

struct Registration {
  CLI::App* (*add)(CLI::App&, guideway::cli::Action&);
};

}  // namespace

int main(int argc, char** argv) {
  using namespace guideway;
  CLI::App app{
      "guideway: vehicle-guideway dynamics and span design for elevated guideways.\n"
      "Simulates two-pad vehicles over k-span continuous guideways (partially and fully coupled\n"
      "models of the 1970s MIT/DOT report), sizes spans to a ride-comfort specification, and runs\n"
      "parameter sweeps into HDF5 result cubes.\n\n"
      "Start with:  guideway case --help   (one case from the command line)\n"
      "             guideway run --help    (a sweep from a YAML job file)",
      "guideway"};
  app.require_subcommand(0, 1);
  app.set_version_flag("--version", std::string("guideway ") + engine_version() + " (git " +
                                        git_commit() + ")");

  std::vector<CLI::App*> subs;
  const Registration registrations[] = {
      {cli::add_case_command},   {cli::add_run_command},    {cli::add_plan_command},
      {cli::add_validate_command}, {cli::add_status_command}, {cli::add_merge_command},
      {cli::add_table_command},  {cli::add_slurm_command},  {cli::add_schema_command},
      {cli::add_export_command}};
  // One action per registration: a fixed count went stale when `export` was added (SIGSEGV at start).
  std::vector<cli::Action> actions(std::size(registrations));
  std::size_t i = 0;
  for (const auto& r : registrations) subs.push_back(r.add(app, actions[i++]));

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? kExitOk : kExitUsage;
  }
  if (app.get_subcommands().empty()) {
    // No command is a usage error (exit 2), with the help that says what to type.
    std::cerr << app.help();
    return kExitUsage;
  }
  try {
    for (std::size_t j = 0; j < subs.size(); ++j) {
      if (subs[j] != nullptr && subs[j]->parsed() && actions[j]) return actions[j]();
    }
    std::cout << app.help();
    return kExitUsage;
  } catch (const JobError& e) {
    for (const auto& d : e.diagnostics()) std::cerr << d.to_string() << "\n";
    return kExitUsage;
  } catch (const ParamError& e) {
    std::cerr << "error: " << e.key() << ": " << e.what() << "\n";
    return kExitUsage;
  } catch (const UsageError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitUsage;
  } catch (const IoError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return kExitIo;
  } catch (const std::exception& e) {
    std::cerr << "internal error: " << e.what() << "\n";
    return kExitIo;
  }
}
