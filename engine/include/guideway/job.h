// Job files (YAML, format version 1) and their expansion into cases. See docs/job-files.md and
// schemas/job.schema.json; the contract is in the README's "Job files" section.
//
// A job is `fixed` parameters plus an ordered list of sweep blocks: `grid` (one dimension per key,
// cartesian product), `zip` (equal-length lists advanced together: one dimension `zip<N>`) and
// `list` (explicit list of cases: one dimension `list<N>`). Blocks combine as a cartesian product
// in file order; the first dimension varies slowest (C order, as in the cube).
#pragma once

#include <cstddef>
#include <filesystem>
#include <stdexcept>
#include <string>
#include <vector>

#include "guideway/params.h"
#include "guideway/study.h"

namespace guideway {

// One problem found in a job file, located at file:line:column (1-based) and naming the key.
struct JobDiagnostic {
  std::string file;
  int line = 0;
  int column = 0;
  std::string key;      // dotted path, e.g. "sweep[0].grid.Vc"
  std::string message;  // what was expected and what was found
  std::string to_string() const;  // "file:line:column: key: message"
};

// All problems of a job file, reported together before any case runs.
class JobError : public std::runtime_error {
 public:
  explicit JobError(std::vector<JobDiagnostic> diagnostics);
  const std::vector<JobDiagnostic>& diagnostics() const { return diagnostics_; }

 private:
  std::vector<JobDiagnostic> diagnostics_;
};

// One dimension of the cube.
struct SweepDim {
  std::string name;                 // grid key, or "zip1", "list1", ...
  std::vector<std::string> members; // grid: {name}; zip/list: the member keys
  // values[member][index], canonical (SI / nondimensional / text).
  std::vector<std::vector<ParamValue>> values;
  std::size_t size() const { return values.empty() ? 0 : values.front().size(); }
};

// Limits on the work a job may ask for (hardening issue 12, item 4), checked before any case
// runs. Defaults suit a 24 GB machine; `--max-cases` and `--max-memory` raise them.
struct JobLimits {
  std::size_t max_cases = 10'000'000;
  double max_memory = 16e9;  // bytes, estimated (JobEstimate)
};

// Upper bound of what a job holds while it runs and in its cube: cases times the per-case state
// (outputs, journal record, case id, histories), from the largest k, modes, harmonics,
// steps_per_span, La and Lp of the sweep; and a rough single-core time.
struct JobEstimate {
  double bytes_per_case = 0;
  double bytes = 0;
  double seconds_per_case = 0;  // one core, from the reference partial case (README)
  double seconds = 0;
};

struct Job {
  std::string path;       // as given
  std::string name;       // names the default output results/<name>.h5
  std::string study;      // response | design
  std::string solver;     // partial | coupled | auto
  std::string yaml_text;  // the job text itself (provenance)
  std::string sha256;     // hex SHA-256 of yaml_text
  std::string units;      // job-level `units:` ("si", "us", or "" when not given): bare numbers
                          // (si) and the display units of plan, status and cube attributes
  ParamSet fixed;
  std::vector<SweepDim> dims;
  std::vector<std::string> outputs;  // requested outputs (empty = all of the study)
  bool histories = false;            // outputs lists "histories"

  std::size_t case_count() const;
  std::vector<std::size_t> shape() const;
  std::vector<std::size_t> unravel(std::size_t flat) const;  // C order
  CaseSpec case_spec(std::size_t flat) const;                // fixed + this case's values
  // Hash of the completed canonical parameters, study and solver: identical for the same
  // physical case however the job spells it (units, key order, defaults written out or not).
  std::string case_id(std::size_t flat) const;
};

// Parses and validates a job file; throws JobError listing every problem, or an IoError
// (exit code 3) if the file cannot be read.
// The job file must be a regular file of at most kMaxJobFileBytes; a YAML document whose
// aliases would expand to more than kMaxYamlNodes nodes is refused before it is expanded.
// `bare` = BareNumbers::SI reads bare dimensional numbers as SI (the command line's --units si);
// the job's own `units: si` does the same.
inline constexpr std::size_t kMaxJobFileBytes = 8u << 20;
inline constexpr std::size_t kMaxYamlNodes = 2'000'000;
Job load_job(const std::filesystem::path& path, const JobLimits& limits = {},
             BareNumbers bare = BareNumbers::Reject);
Job parse_job(const std::string& yaml_text, const std::string& file_label,
              const JobLimits& limits = {}, BareNumbers bare = BareNumbers::Reject);

// Estimated memory and time of a job (see JobEstimate).
JobEstimate estimate_job(const Job& job);

// "1.2 GB", "350 MB", "4 kB".
std::string format_bytes(double bytes);

// Case id of a completed spec (see Job::case_id).
std::string case_id_of(const CaseSpec& spec);

}  // namespace guideway
