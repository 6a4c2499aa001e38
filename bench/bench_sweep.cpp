// Throughput of the sweep runner (sweep.h) on cheap partially coupled cases with -j1 and -j2, and
// the cost of storage: journal appends and cube assembly as fractions of the run's wall time.
// A second benchmark runs a trivial case function, so its time is the runner's overhead per case.
// Run: build/guideway_bench --benchmark_filter=Sweep --benchmark_repetitions=3
#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>
#include <sstream>

#include "guideway/job.h"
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

std::filesystem::path scratch(const char* tag) {
  auto dir = std::filesystem::temp_directory_path() /
             ("guideway-bench-" + std::string(tag) + "-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir;
}

void run_bench(benchmark::State& state, const CaseFunction& fn, const char* tag) {
  const Job job = parse_job(kJob, "bench.yaml");
  const auto dir = scratch(tag);
  std::ostringstream log;
  SweepOptions o;
  o.output = dir / "bench.h5";
  o.jobs = static_cast<int>(state.range(0));
  o.fresh = true;
  o.quiet = true;
  o.log = &log;
  o.catalogue = outputs_for(job.study);
  double run = 0, journal = 0, cube = 0;
  std::size_t cases = 0;
  for (auto _ : state) {
    const SweepSummary s = run_sweep(job, o, fn);
    run += s.run_seconds;
    journal += s.journal_seconds;
    cube += s.cube_seconds;
    cases += s.computed;
  }
  state.counters["cases_per_s"] = benchmark::Counter(static_cast<double>(cases) / run);
  state.counters["journal_frac"] = journal / (run + cube);
  state.counters["cube_frac"] = cube / (run + cube);
  state.counters["us_per_case"] = 1e6 * (run + cube) / static_cast<double>(cases);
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

BENCHMARK(BM_SweepPartial)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_SweepOverhead)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime();
