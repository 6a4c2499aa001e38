// The result cube: one HDF5 file per job (or per shard), laid out as contract.md "Result cube"
// and docs/cube-format.md, readable by h5py, xarray (engine="h5netcdf") and ncdump.
//
//   /<param>         1-D dimension scale per grid key, SI values, `units` (text keys: vlen strings)
//   /zip<N>, /list<N> 1-D dimension scale 0..n-1; each member a 1-D coordinate on it, with `units`
//   /harmonic, /span  trailing dimension scales 1..n (n = max over cases and outputs), when used
//   /car              car number 1..n (trains, issue 13): per-car outputs have a `car` dimension
//                     after the sweep's, before their own trailing one (attribute guideway_per_car)
//   /<output>         float64 [sweep dims..., (harmonic|span)], NaN where not computed or padded,
//                     `units`, `long_name`
//   /status           uint8 [sweep dims], 0 pending 1 done 2 failed (`flag_values`, `flag_meanings`)
//   /case_id, /error, /solver_used   vlen strings [sweep dims]
//   /histories/<name> float64 [sweep dims..., sample] with /histories/sample 0..m-1 (when asked)
//   /<fixed key>      scalar coordinate per fixed parameter (SI value, `units`, `long_name`)
//   /guideway/journal_records  the cases' journal records (resume from the cube alone)
//   Integer quantities (k, modes, harmonics, iterations, converged, limiting_harmonic, verdicts)
//   are int64, with _FillValue -1 where a cell has no value.
//   root attributes   Conventions="CF-1.8", title, history, guideway_format=1, engine_version, git_commit, job_sha256, job_yaml, created
//                     (ISO 8601 UTC), study, solver, job_name; shard parts add shard ("I/N").
//
// A cube is written to OUT.h5.tmp-<pid> (created exclusively), sealed (hdf5.h "Whole-file
// seal") and rename(2)d into place, so a reader never sees a half written file and never parses
// a damaged one. The in-memory Cube is the single source both `run` and `merge` write from, which
// is what makes a merged cube identical, dataset by dataset, to a single-machine run.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <unordered_map>
#include <vector>

#include "guideway/journal.h"
#include "guideway/study.h"

namespace guideway {

struct Job;
struct Plan;

struct CubeCoordinate {
  std::string name;
  std::string units;  // "" for text values
  bool text = false;
  std::vector<double> numbers;
  std::vector<std::string> texts;
  bool operator==(const CubeCoordinate&) const = default;
};

struct CubeDim {
  std::string name;
  std::size_t size = 0;
  bool indexed = false;  // zip/list: the scale holds 0..n-1 and `coords` are its members
  std::vector<CubeCoordinate> coords;  // grid: exactly one, named like the dimension
  bool operator==(const CubeDim&) const = default;
};

enum class TrailingDim { None, Harmonic, Span, Sample, Station, Support };

struct CubeVariable {
  std::string name;
  std::string units;
  std::string long_name;
  TrailingDim trailing = TrailingDim::None;
  std::vector<double> data;  // cells x trailing length, C order (x car first when per_car)
  // A per-car output (jobs with a train, OutputInfo::per_car): cells x car x trailing.
  bool per_car = false;
};

struct Cube {
  std::vector<CubeDim> dims;
  // The job's fixed parameters as CF scalar coordinates (`/<key>`, listed in every variable's
  // `coordinates`), except a key that is also an output's or a dimension's name.
  std::vector<CubeCoordinate> fixed;
  std::size_t harmonic = 0;  // trailing lengths; 0 = no such dimension
  std::size_t span = 0;
  std::size_t sample = 0;
  std::size_t station = 0;  // stations along the unit (x_station gives their positions)
  std::size_t support = 0;  // supports 0..k
  std::size_t car = 0;      // cars of the longest train (0: no car dimension)
  std::vector<CubeVariable> outputs;
  std::vector<CubeVariable> histories;
  std::vector<std::uint8_t> status;  // per cell
  std::vector<std::string> case_id;
  std::vector<std::string> error;
  std::vector<std::string> solver_used;
  // Root attributes (strings); guideway_format is written as an integer.
  std::map<std::string, std::string> attrs;
  // The journal records (Journal::encode bytes) of the cube's cases, latest per id, in plan
  // order: `/guideway/journal_records`, from which a cube alone is resumed or extended.
  std::string journal_records;

  std::size_t cells() const { return status.size(); }
  std::vector<std::size_t> shape() const;
  std::size_t trailing_length(TrailingDim t) const;
  // Values per cell of a variable: its trailing length, times the cars when per-car.
  std::size_t cell_length(const CubeVariable& v) const {
    return trailing_length(v.trailing) * (v.per_car ? car : 1);
  }
};

// Builds a cube from finished records in any order: each record fills the cells of its case id
// (latest record wins), trailing dimensions grow to the longest case. The runner adds the
// journal's earlier records, then each result as the writer journals it, so a finished run
// needs no second pass over the journal. Holds the cube (and only the cube) in memory.
class CubeBuilder {
 public:
  CubeBuilder(const Job& job, const Plan& plan, const std::vector<OutputInfo>& catalogue);
  void add(const CaseRecord& record);
  void add(const Journal::RecordView& record);
  void add_journal(const Journal& journal);  // the latest record of every id, in file order
  Cube finish(const Journal& journal);       // adds the provenance attributes; once

 private:
  template <class Outputs, class Histories>
  void fill(std::string_view case_id, CaseStatus status, std::string_view solver_used,
            std::string_view error, Outputs&& outputs, Histories&& histories);
  void grow(TrailingDim t, std::size_t needed);
  void restride(CubeVariable& v, std::size_t old_t, std::size_t new_t);
  void restride_cars(CubeVariable& v, std::size_t old_cars, std::size_t new_cars);
  void grow_cars(std::size_t needed);
  CubeVariable& history(std::string_view name);

  const Job* job_;
  const Plan* plan_;
  Cube cube_;
  std::size_t cells_ = 0;
  std::unordered_map<std::string, std::size_t, StringKeyHash, std::equal_to<>> output_index_;
  std::unordered_map<std::string, std::size_t, StringKeyHash, std::equal_to<>> first_cell_;
  std::vector<std::size_t> next_cell_;
  std::map<std::string, CubeVariable, std::less<>> histories_;  // sorted by name
};

// Assembles the cube of `plan` from the journal, in plan order. Cells outside the plan's shard,
// or not yet in the journal, are pending (NaN). Only `job.outputs` when given (else every
// catalogue output that any case produced, plus every catalogue output of the study).
Cube assemble_cube(const Job& job, const Plan& plan, const Journal& journal,
                   const std::vector<OutputInfo>& catalogue);

// Output safety (docs/running-sweeps.md "Output safety"): `run`, `merge` and `export` write only
// to a path that is absent or holds a cube of the same job (`job_name`). Anything else is a
// UsageError naming the path, what it is, and `--force` (a directory or a device is refused even
// with --force). `command` prefixes the message ("run", "merge", "export"). `writing` names what
// is written when it is not a cube ("a CSV table of job 'x'"): then even a cube of the same job
// is refused without --force.
void check_output_target(const std::filesystem::path& output, const std::string& job_name,
                         bool force, const std::string& command, const std::string& writing = "");
// "" when absent; else what the path holds ("a directory", "not an HDF5 file", "a cube of job
// 'x'", ...); `same_job` when it is a cube of `job_name`.
std::string describe_existing_output(const std::filesystem::path& path, const std::string& job_name,
                                     bool& same_job);

// The current time in ISO 8601 UTC ("2026-01-31T12:00:00Z"), as the root attribute `created`.
std::string iso8601_utc_now();

// Writes atomically (temporary OUT.tmp-<pid>, created exclusively, then rename).
void write_cube(const Cube& cube, const std::filesystem::path& path);
// Reads and verifies a cube (every dataset's digest and Fletcher-32 checksum); damage is an
// IoError naming the file and the dataset.
Cube read_cube(const std::filesystem::path& path);

// Counts of a cube's cells (a shard part counts only its own cells).
struct CubeCounts {
  std::size_t done = 0, failed = 0, pending = 0;
};
CubeCounts count_cells(const Cube& cube);

struct MergeReport {
  std::vector<std::string> missing;     // case ids pending in every part
  std::vector<std::string> duplicated;  // case ids finished in more than one part (first kept)
};
// Combines parts of one job (same job_sha256, same dimensions): a cell comes from the first part
// that finished it. Parts of different jobs are a UsageError naming both files.
Cube merge_cubes(const std::vector<Cube>& parts, const std::vector<std::string>& part_names,
                 MergeReport& report);

}  // namespace guideway
