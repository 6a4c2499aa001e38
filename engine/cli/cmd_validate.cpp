// `guideway validate JOB.yaml`: reads and checks a job file without running anything. Prints
// "JOB.yaml: ok (N cases in D dimensions)", or every problem as "file:line:column: key: message"
// (main.cpp prints a JobError's diagnostics) with exit code 2; an unreadable file is exit 3.
#include <iostream>
#include <string>

#include "commands.h"
#include "guideway/errors.h"
#include "guideway/job.h"

namespace guideway::cli {

CLI::App* add_validate_command(CLI::App& app, Action& action) {
  auto* sub = app.add_subcommand("validate", "Check a job file; errors name file:line:column and the key");
  sub->footer(
      "Reads JOB.yaml, checks every key, value, unit and rule (docs/job-files.md), expands the\n"
      "sweep and completes every case, without running any. Every problem is reported, one line\n"
      "each, as FILE:LINE:COLUMN: KEY: what was expected.\n\n"
      "A bare number for a dimensional key is an error unless the job says units: si (or --units si).\n"
      "Jobs beyond --max-cases (default 10^7) or --max-memory (default 16 GB, estimated) are refused.\n\n"
      "Exit codes: 0 valid, 2 problems found, 3 the file cannot be read.\n\n"
      "Example:\n"
      "  $ guideway validate sweeps/fig-3-1.yaml\n"
      "  sweeps/fig-3-1.yaml: ok (476 cases in 3 dimensions)\n"
      "  $ guideway validate tests/data/jobs/bad-unknown-key.yaml      # exits 2\n"
      "  tests/data/jobs/bad-unknown-key.yaml:7:3: fixed.spn_length: unknown parameter \"spn_length\"; "
      "did you mean \"span_length\"?");
  auto path = std::make_shared<std::string>();
  auto opts = std::make_shared<JobOptions>();
  sub->add_option("JOB", *path, "job file (YAML)")->required();
  add_job_options(sub, *opts, false);
  action = [path, opts] {
    const Job job = load_job(*path, opts->limits(), opts->bare());
    const std::size_t n = job.case_count();
    const std::size_t d = job.dims.size();
    std::cout << *path << ": ok (" << n << (n == 1 ? " case" : " cases") << " in " << d
              << (d == 1 ? " dimension" : " dimensions") << ")\n";
    return kExitOk;
  };
  return sub;
}

}  // namespace guideway::cli
