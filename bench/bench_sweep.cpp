// Throughput of the sweep runner (sweep.h) with -j1 and -j2, and the cost of storage: journal
// appends plus cube filling and writing, as fractions of the whole run (planning included).
// Issue 5's targets are for a 100,000-case partially coupled sweep: -j2 at >= 1.8x the
// throughput of -j1, storage <= 5 % of the run, a resume of the finished sweep to "nothing to
// do" in <= 2 s. A small 400-case sweep and a trivial case function (the runner's own cost per
// case) are measured too.
// Run: build/release/guideway_bench --benchmark_filter=Sweep --benchmark_repetitions=3
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <sstream>

#include "guideway/job.h"
#include "guideway/journal.h"
#include "guideway/study.h"
#include "guideway/sweep.h"

namespace {

using namespace guideway;

// 2 x 100 x 2 = 400 cheap cases of the partially coupled model.
const char* kJob = R"(guideway: 1
name: bench-sweep
study: response
solver: partial
fixed:
  La: 0.0
  Lp: 0.0
  harmonics: 4
sweep:
  - grid:
      k: [1, 2]
      Vc: {linspace: [0.05, 2.5, 100]}
  - zip:
      xi_m: [0.0, 0.02]
      M: [0.0, 0.1]
)";

// 2 x 50 x 1000 = 100,000 partially coupled cases (two-pad vehicle, default resolution).
const char* kJob100k = R"(guideway: 1
name: bench-sweep-100k
study: response
solver: partial
fixed:
  La: 0.5
  Lp: 0.3
  Omega: 1.7
  M: 0.2
sweep:
  - grid:
      k: [1, 2]
      xi_m: {linspace: [0, 0.1, 50]}
      Vc: {linspace: [0.05, 2.5, 1000]}
)";

// 100 x 1000 = 100,000 cases of issue 2's reference configuration (k = 3, 3 modes, La 0.5,
// Lp 0.3, 6 harmonics), over span damping and Vc.
const char* kJob100kReference = R"(guideway: 1
name: bench-sweep-100k-k3
study: response
solver: partial
fixed:
  k: 3
  La: 0.5
  Lp: 0.3
  Omega: 1.7
  M: 0.2
sweep:
  - grid:
      xi_m: {linspace: [0, 0.1, 100]}
      Vc: {linspace: [0.05, 2.5, 1000]}
)";

std::filesystem::path scratch(const char* tag) {
  auto dir = std::filesystem::temp_directory_path() /
             ("guideway-bench-" + std::string(tag) + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

// Largest relative deviation between the journal's stored outputs and a direct call of `fn`, over
// nine cases spread through the sweep (1 if a sampled case is missing from the journal).
double stored_vs_direct(const Job& job, const std::filesystem::path& output, const CaseFunction& fn) {
  const auto journal = Journal::open_read(output.string() + ".journal");
  const std::size_t n = job.case_count();
  double err = 0;
  for (std::size_t i = 0; i < 9; ++i) {
    const std::size_t flat = i * (n - 1) / 8;
    const Journal::Entry* e = journal->find(job.case_id(flat));
    if (e == nullptr) return 1.0;
    const CaseRecord stored = journal->read_at(e->offset);
    const CaseResult direct = fn(job.case_spec(flat));
    for (const auto& [name, values] : direct.outputs) {
      const auto it = stored.outputs.find(name);
      if (it == stored.outputs.end() || it->second.size() != values.size()) return 1.0;
      for (std::size_t j = 0; j < values.size(); ++j) {
        const double a = it->second[j], b = values[j];
        if (std::isnan(a) && std::isnan(b)) continue;
        err = std::max(err, std::abs(a - b) / std::max(std::abs(b), 1e-300));
      }
    }
  }
  return err;
}

void run_bench(benchmark::State& state, const CaseFunction& fn, const char* tag,
               const char* job_text = kJob) {
  const Job job = parse_job(job_text, "bench.yaml");
  const auto dir = scratch(tag);
  std::ostringstream log;
  SweepOptions o;
  o.output = dir / "bench.h5";
  o.jobs = static_cast<int>(state.range(0));
  o.fresh = true;
  o.quiet = true;
  o.log = &log;
  o.catalogue = outputs_for(job.study);
  double total = 0, journal = 0, encode = 0, cube = 0;
  std::size_t cases = 0, incomplete = 0;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    const SweepSummary s = run_sweep(job, o, fn);
    incomplete += s.planned - s.done;
    total += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    journal += s.journal_seconds;  // appends and cube filling, in the writer
    encode += s.encode_seconds;    // encoding records, in the workers
    cube += s.cube_seconds;        // writing the cube file
    cases += s.computed;
  }
  // Whole runs: planning (case ids), computing, journal, cube.
  state.counters["cases_per_s"] = benchmark::Counter(static_cast<double>(cases) / total);
  // Storage as a share of all the CPU time the run had (wall time x workers): encoding, appending
  // and filling the cube, and writing it.
  state.counters["storage_frac"] = (journal + encode + cube) / (total * static_cast<double>(o.jobs));
  state.counters["us_per_case"] = 1e6 * total / static_cast<double>(cases);
  // Result check (scripts/bench-check.sh): every planned case done, and the stored outputs of
  // sampled cases equal to the case function called directly (largest relative deviation).
  state.counters["incomplete"] = static_cast<double>(incomplete);
  state.counters["ref_rel_err"] = stored_vs_direct(job, o.output, fn);
  std::filesystem::remove_all(dir);
}

void BM_Sweep100k(benchmark::State& state) { run_bench(state, run_case, "100k", kJob100k); }
void BM_Sweep100kReference(benchmark::State& state) {
  run_bench(state, run_case, "100k-k3", kJob100kReference);
}

// A second run of a finished 100,000-case sweep: plan, read the journal, nothing to do.
void BM_SweepResume100k(benchmark::State& state) {
  const Job job = parse_job(kJob100k, "bench.yaml");
  const auto dir = scratch("resume");
  std::ostringstream log;
  SweepOptions o;
  o.output = dir / "bench.h5";
  o.jobs = static_cast<int>(state.range(0));
  o.quiet = true;
  o.log = &log;
  o.catalogue = outputs_for(job.study);
  run_sweep(job, o, run_case);
  for (auto _ : state) {
    const SweepSummary s = run_sweep(job, o, run_case);
    if (s.computed != 0) state.SkipWithError("the resume computed cases");
  }
  std::filesystem::remove_all(dir);
}

void BM_SweepPartial(benchmark::State& state) { run_bench(state, run_case, "partial"); }

// The runner alone: a case that returns typical outputs without computing them.
CaseResult trivial_case(const CaseSpec&) {
  CaseResult r;
  r.status = CaseStatus::Done;
  r.solver_used = "partial";
  for (const auto& info : outputs_for("response"))
    r.outputs[info.name] = std::vector<double>(info.trailing == Trailing::None ? 1 : 8, 0.5);
  return r;
}

void BM_SweepOverhead(benchmark::State& state) { run_bench(state, trivial_case, "overhead"); }

}  // namespace

BENCHMARK(BM_Sweep100k)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_Sweep100kReference)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_SweepResume100k)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond)->UseRealTime();
BENCHMARK(BM_SweepPartial)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SweepOverhead)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
