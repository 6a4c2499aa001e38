// `guideway slurm JOB.yaml --tasks N`: writes a bash script that submits the job to Slurm as a job
// array of N shards (`guideway run JOB --shard I/N`, one part file each) and then a merge job that
// waits for the whole array (`--dependency=afterok:<array id>`) and combines the parts into one cube
// (`guideway merge`). See docs/scale-out.md.
//
// Which shards go into the array: a shard is complete when its part (journal, else cube) already
// holds a finished (done or failed) record for every case the shard owns; the array lists only the
// shards that are not. Regenerating the script after a failed or timed-out array therefore
// resubmits just the rest, and each resubmitted shard resumes from its journal. When every shard is
// complete the script submits the merge alone.
#include <algorithm>
#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "commands.h"
#include "guideway/cube.h"
#include "guideway/errors.h"
#include "guideway/job.h"
#include "guideway/journal.h"
#include "guideway/sweep.h"

// After the guideway headers: <signal.h> (via <sys/wait.h>) defines a macro `si_value`.
#include <sys/wait.h>
#include <unistd.h>

namespace guideway::cli {

namespace {

namespace fs = std::filesystem;

struct SlurmArgs {
  std::string job;
  std::size_t tasks = 0;
  int cpus_per_task = 2;
  std::string partition;
  std::string time;
  std::string output;
  std::string script;
  std::string guideway;
  std::vector<std::string> sbatch_options;
  std::size_t max_running = 0;
  bool submit = false;
};

// Single-quotes `text` for bash: 'it'\''s'.
std::string shell_quote(const std::string& text) {
  std::string out = "'";
  for (char c : text) {
    if (c == '\'') out += "'\\''";
    else out += c;
  }
  return out + "'";
}

// "1-3,5,7-8" from sorted shard numbers.
std::string array_spec(const std::vector<std::size_t>& shards) {
  std::ostringstream out;
  for (std::size_t i = 0; i < shards.size();) {
    std::size_t j = i;
    while (j + 1 < shards.size() && shards[j + 1] == shards[j] + 1) ++j;
    if (i > 0) out << ",";
    out << shards[i];
    if (j > i) out << "-" << shards[j];
    i = j + 1;
  }
  return out.str();
}

// OUT.h5 -> OUT.part-I-of-N.h5 in the same directory (the default of `run --shard` when OUT is the
// default results/<name>.h5).
fs::path part_path(const fs::path& output, std::size_t index, std::size_t count) {
  return output.parent_path() / (output.stem().string() + ".part-" + std::to_string(index) +
                                 "-of-" + std::to_string(count) + output.extension().string());
}

std::string part_prefix(const fs::path& output) {
  return (output.parent_path() / (output.stem().string() + ".part-")).string();
}

// True when the part of shard I/N already holds a finished (done or failed) case for every cell the
// shard owns: from its journal when present (what `run` resumes from), else from its cube. A part
// of another job (different job_sha256) or of another sharding is not complete.
bool shard_complete(const Job& job, std::size_t index, std::size_t count, const fs::path& part) {
  Shard shard;
  shard.index = index;
  shard.count = count;
  std::error_code ec;
  const fs::path jp = journal_path_for(part);
  if (fs::exists(jp, ec)) {
    const auto journal = Journal::open_read(jp);
    if (journal->header().job_sha256 != job.sha256) return false;
    const Plan plan = make_plan(job, shard);
    for (std::size_t i = 0; i < plan.ids.size(); ++i)
      if (shard.owns(i) && journal->find(plan.ids[i]) == nullptr) return false;
    return true;
  }
  if (!fs::exists(part, ec)) return false;
  const Cube cube = read_cube(part);
  const auto sha = cube.attrs.find("job_sha256");
  const auto part_shard = cube.attrs.find("shard");
  if (sha == cube.attrs.end() || sha->second != job.sha256) return false;
  const std::string expected = std::to_string(index) + "/" + std::to_string(count);
  if (count > 1 && (part_shard == cube.attrs.end() || part_shard->second != expected)) return false;
  if (cube.cells() != job.case_count()) return false;
  return count_cells(cube).pending == 0;
}

fs::path this_executable() {
  std::error_code ec;
  fs::path self = fs::read_symlink("/proc/self/exe", ec);
  if (ec || self.empty())
    throw UsageError("cannot find the path of this guideway binary (/proc/self/exe): give --guideway PATH");
  return self;
}

// Every string that goes into the script is single-quoted where the shell reads it; a control
// character (a newline above all) could still end a comment or a heredoc line, so it is refused.
void check_script_text(const std::string& what, const std::string& value) {
  auto escaped = [](const std::string& v) {  // the message stays on one line
    std::string out;
    for (unsigned char c : v) {
      if (c == '\n') out += "\\n";
      else if (c == '\t') out += "\\t";
      else if (c == '\r') out += "\\r";
      else if (c < 0x20 || c == 0x7F) {
        char buf[8];
        std::snprintf(buf, sizeof buf, "\\x%02X", c);
        out += buf;
      } else out += static_cast<char>(c);
    }
    return out;
  };
  for (unsigned char c : value)
    if (c < 0x20 || c == 0x7F)
      throw UsageError(what + " \"" + escaped(value) + "\"" +
                       ": contains a control character (newline, tab, ...), which cannot go "
                       "safely into a Slurm script; rename it");
}

void check_sbatch_value(const std::string& option, const std::string& value, const std::regex& ok,
                        const std::string& expected) {
  if (!value.empty() && !std::regex_match(value, ok))
    throw UsageError(option + " " + shell_quote(value) + ": expected " + expected);
}

struct ScriptInputs {
  fs::path guideway, job, workdir, output, logdir;
  std::string name;
  std::size_t tasks = 0, max_running = 0;
  int cpus = 1;
  std::string partition, time;
  std::vector<std::string> sbatch_options;
  std::vector<std::size_t> pending;  // shards to submit
  std::string command_line;
};

// The #SBATCH lines of both jobs (validated tokens only; names and paths go on the sbatch command
// line, shell-quoted, so spaces in them are safe).
void sbatch_header(std::ostream& out, const ScriptInputs& in, int cpus) {
  out << "#!/bin/bash\n";
  out << "#SBATCH --ntasks=1\n";
  out << "#SBATCH --cpus-per-task=" << cpus << "\n";
  if (!in.partition.empty()) out << "#SBATCH --partition=" << in.partition << "\n";
  if (!in.time.empty()) out << "#SBATCH --time=" << in.time << "\n";
  for (const auto& o : in.sbatch_options) out << "#SBATCH " << o << "\n";
}

// sbatch options naming the job, its directory and its log file.
std::string sbatch_placement(const ScriptInputs& in, const std::string& job_name,
                             const std::string& log_pattern) {
  return " --job-name=" + shell_quote(job_name) + " \\\n    --chdir=" +
         shell_quote(in.workdir.string()) + " \\\n    --output=" +
         shell_quote((in.logdir / log_pattern).string());
}

std::string make_script(const ScriptInputs& in) {
  const std::string n = std::to_string(in.tasks);
  const std::string gw = shell_quote(in.guideway.string());
  std::ostringstream s;
  s << "#!/bin/bash\n";
  if (in.pending.empty())
    s << "# Submits the merge of guideway job '" << in.name << "' (" << in.tasks
      << " shard parts) to Slurm.\n";
  else
    s << "# Submits guideway job '" << in.name << "' to Slurm: a job array of " << in.tasks
      << " shards (guideway run --shard I/" << n << "),\n"
      << "# then a merge job that starts when every array task has succeeded (afterok).\n";
  s
    << "# Generated " << iso8601_utc_now() << " by: " << in.command_line << "\n"
    << "#   job:      " << in.job.string() << "\n"
    << "#   parts:    " << part_prefix(in.output) << "I-of-" << n << in.output.extension().string()
    << "\n"
    << "#   merged:   " << in.output.string() << "\n"
    << "#   logs:     " << in.logdir.string() << "\n";
  if (in.pending.empty()) {
    s << "# Every shard was complete when this script was generated: only the merge is submitted.\n";
  } else {
    s << "# Shards not yet complete when generated: " << array_spec(in.pending) << " (of 1-" << n
      << ").\n"
      << "# After a failure, regenerate this script: it then lists only the unfinished shards, and\n"
      << "# each of them resumes from its journal.\n";
  }
  s << "# Run it with bash (it prints the Slurm job ids); sbatch must be on PATH.\n"
    << "set -euo pipefail\n"
    << "mkdir -p " << shell_quote(in.logdir.string()) << " "
    << shell_quote(in.output.parent_path().string()) << "\n\n";

  std::string dependency;
  if (!in.pending.empty()) {
    std::string spec = array_spec(in.pending);
    if (in.max_running > 0) spec += "%" + std::to_string(in.max_running);
    s << "array_id=$(sbatch --parsable --array=" << spec
      << sbatch_placement(in, "gw-" + in.name, in.name + "-shard-%a-of-" + n + "-%A.out")
      << " <<'GUIDEWAY_SHARDS'\n";
    sbatch_header(s, in, in.cpus);
    s << "# One shard of " << n << " per array task. Exit 1 (some cases failed) is a result, not an\n"
      << "# error: the failures are recorded in the part and the merge still runs.\n"
      << "rc=0\n"
      << gw << " run " << shell_quote(in.job.string()) << " --shard \"$SLURM_ARRAY_TASK_ID/" << n
      << "\" -j " << in.cpus << " --quiet \\\n    -o "
      << shell_quote(part_prefix(in.output)) << "\"$SLURM_ARRAY_TASK_ID\"" 
      << shell_quote("-of-" + n + in.output.extension().string()) << " || rc=$?\n"
      << "if [ \"$rc\" -eq 1 ]; then\n"
      << "  echo \"guideway slurm: shard $SLURM_ARRAY_TASK_ID/" << n
      << " finished with failed cases (recorded in its part)\"\n"
      << "  rc=0\n"
      << "fi\n"
      << "exit \"$rc\"\n"
      << "GUIDEWAY_SHARDS\n"
      << ")\n"
      << "array_id=${array_id%%;*}\n"
      << "echo \"guideway slurm: shard array job $array_id (shards " << array_spec(in.pending)
      << " of " << n << ")\"\n\n";
    dependency = " --dependency=afterok:\"$array_id\" --kill-on-invalid-dep=yes";
  }
  s << "merge_id=$(sbatch --parsable" << dependency
    << sbatch_placement(in, "gw-" + in.name + "-merge", in.name + "-merge-%j.out")
    << " <<'GUIDEWAY_MERGE'\n";
  sbatch_header(s, in, 1);
  s << "exec " << gw << " merge";
  for (std::size_t i = 1; i <= in.tasks; ++i)
    s << " \\\n    " << shell_quote(part_path(in.output, i, in.tasks).string());
  s << " \\\n    -o " << shell_quote(in.output.string()) << "\n"
    << "GUIDEWAY_MERGE\n"
    << ")\n"
    << "merge_id=${merge_id%%;*}\n"
    << "echo \"guideway slurm: merge job $merge_id -> \"" << shell_quote(in.output.string()) << "\n";
  return s.str();
}

int run_script(const fs::path& script) {
  std::cout.flush();
  const pid_t pid = ::fork();
  if (pid < 0) throw IoError(std::string("cannot start bash: ") + std::strerror(errno));
  if (pid == 0) {
    const std::string path = script.string();
    ::execl("/bin/bash", "bash", path.c_str(), static_cast<char*>(nullptr));
    std::cerr << "error: cannot run /bin/bash: " << std::strerror(errno) << "\n";
    ::_exit(127);
  }
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0) {
    if (errno != EINTR) throw IoError(std::string("waiting for bash: ") + std::strerror(errno));
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return kExitOk;
  std::cerr << "error: submitting " << script.string() << " failed ("
            << (WIFEXITED(status) ? "exit " + std::to_string(WEXITSTATUS(status))
                                  : std::string("killed by a signal"))
            << "); is sbatch on PATH and the cluster reachable?\n";
  return kExitIo;
}

// The command that generated a script, for its header comment.
std::string command_line(const SlurmArgs& a) {
  std::string out = "guideway slurm " + shell_quote(a.job) + " --tasks " + std::to_string(a.tasks) +
                    " --cpus-per-task " + std::to_string(a.cpus_per_task);
  if (!a.partition.empty()) out += " --partition " + shell_quote(a.partition);
  if (!a.time.empty()) out += " --time " + shell_quote(a.time);
  if (!a.output.empty()) out += " -o " + shell_quote(a.output);
  if (!a.script.empty()) out += " --script " + shell_quote(a.script);
  if (!a.guideway.empty()) out += " --guideway " + shell_quote(a.guideway);
  for (const auto& o : a.sbatch_options) out += " --sbatch-option=" + shell_quote(o);
  if (a.max_running > 0) out += " --max-running " + std::to_string(a.max_running);
  if (a.submit) out += " --submit";
  return out;
}

int slurm(const SlurmArgs& args) {
  const Job job = load_job(args.job);  // a bad job is a JobError: exit 2 before anything is written
  const std::size_t cases = job.case_count();
  if (args.tasks > cases)
    throw UsageError("--tasks " + std::to_string(args.tasks) + " is more than the job's " +
                     std::to_string(cases) + " cases: every shard needs at least one case");
  check_sbatch_value("--partition", args.partition, std::regex("[A-Za-z0-9_.,-]+"),
                     "partition name(s): letters, digits, _ . , -");
  check_sbatch_value("--time", args.time, std::regex("[0-9:-]+|UNLIMITED|INFINITE|infinite"),
                     "a Slurm time limit such as 30, 2:00:00 or 1-12:00:00");
  for (const auto& o : args.sbatch_options)
    if (o.rfind("--", 0) != 0 ||
        std::any_of(o.begin(), o.end(), [](unsigned char c) { return c < 0x20 || c == 0x7F; }))
      throw UsageError("--sbatch-option " + shell_quote(o.substr(0, o.find_first_of("\n\r"))) +
                       ": expected one long sbatch option such as --mem=4G or --account=proj");

  ScriptInputs in;
  in.guideway = args.guideway.empty() ? this_executable() : fs::absolute(args.guideway);
  in.job = fs::weakly_canonical(fs::absolute(args.job));
  in.workdir = fs::current_path();
  in.output = fs::absolute(args.output.empty() ? fs::path("results") / (job.name + ".h5")
                                               : fs::path(args.output))
                  .lexically_normal();
  in.logdir = in.output.parent_path() / "slurm-logs";
  in.name = job.name;
  in.tasks = args.tasks;
  in.max_running = args.max_running;
  in.cpus = args.cpus_per_task;
  in.partition = args.partition;
  in.time = args.time;
  in.sbatch_options = args.sbatch_options;
  for (std::size_t i = 1; i <= args.tasks; ++i)
    if (!shard_complete(job, i, args.tasks, part_path(in.output, i, args.tasks)))
      in.pending.push_back(i);
  in.command_line = command_line(args);
  check_script_text("the guideway binary path", in.guideway.string());
  check_script_text("the job path", in.job.string());
  check_script_text("the working directory", in.workdir.string());
  check_script_text("the output path (-o)", in.output.string());
  check_script_text("the command line", in.command_line);

  const std::string text = make_script(in);
  fs::path script = args.script;
  if (script.empty() && args.submit)
    script = in.output.parent_path() / (in.output.stem().string() + ".slurm.sh");
  if (script.empty()) {
    std::cout << text;
  } else {
    std::error_code ec;
    if (!script.parent_path().empty()) fs::create_directories(script.parent_path(), ec);
    std::ofstream f(script, std::ios::binary | std::ios::trunc);
    f << text;
    f.close();
    if (!f) throw IoError("cannot write " + script.string());
    fs::permissions(script, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add, ec);
    std::cerr << "guideway slurm: " << in.pending.size() << " of " << in.tasks
              << " shards to run; script " << script.string() << "\n";
  }
  if (!args.submit) return kExitOk;
  return run_script(fs::absolute(script));
}

}  // namespace

CLI::App* add_slurm_command(CLI::App& app, Action& action) {
  auto args = std::make_shared<SlurmArgs>();
  auto* sub = app.add_subcommand(
      "slurm",
      "Write (and optionally submit) a Slurm job array running a job in N shards, plus a merge job.");
  sub->footer(
      "The script submits a job array of the shards that are not yet complete, each array task\n"
      "running  guideway run JOB --shard $SLURM_ARRAY_TASK_ID/N -j C --quiet  into its own part\n"
      "(OUT.part-I-of-N.h5), then  guideway merge  of all N parts into OUT.h5 with\n"
      "--dependency=afterok:<array job id>. Paths in the script are absolute; jobs run in the\n"
      "current directory; Slurm logs go to <OUT dir>/slurm-logs/. A shard is complete when its\n"
      "part already holds every case it owns: regenerate after failures to resubmit only the rest.\n\n"
      "Example:\n"
      "  guideway slurm sweeps/fig-3-1.yaml --tasks 8 --cpus-per-task 4 --partition debug \\\n"
      "      --time 1:00:00 --script fig-3-1.slurm.sh\n"
      "  bash fig-3-1.slurm.sh                      # or add --submit to do both\n"
      "  guideway status results/fig-3-1.h5         # once the merge job has run\n\n"
      "Without Slurm: see docs/scale-out.md (GNU parallel, shell loops, several machines).");
  sub->add_option("job", args->job, "job file (YAML)")->required();
  sub->add_option("--tasks", args->tasks, "number of shards N (array tasks 1..N)")
      ->required()
      ->check(CLI::PositiveNumber);
  sub->add_option("--cpus-per-task", args->cpus_per_task,
                  "CPUs per array task, also each shard's -j (default 2)")
      ->check(CLI::PositiveNumber);
  sub->add_option("--partition", args->partition, "Slurm partition (default: the cluster's)");
  sub->add_option("--time", args->time, "time limit per task, e.g. 30 or 2:00:00");
  sub->add_option("-o,--output", args->output, "merged cube (default results/<name>.h5)");
  sub->add_option("--script", args->script,
                  "write the script here (default stdout; with --submit <OUT>.slurm.sh)");
  sub->add_option("--guideway", args->guideway,
                  "guideway binary the tasks run (default this one), e.g. on a shared filesystem");
  sub->add_option("--sbatch-option", args->sbatch_options,
                  "extra #SBATCH line for both jobs, e.g. --sbatch-option=--mem=4G (repeatable)")
      ->allow_extra_args(false);
  sub->add_option("--max-running", args->max_running,
                  "at most this many array tasks at once (--array=...%M)");
  sub->add_flag("--submit", args->submit, "run the script now (needs sbatch on PATH)");
  action = [args] { return slurm(*args); };
  return sub;
}

}  // namespace guideway::cli
