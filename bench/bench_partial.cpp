// Cost of one partially coupled case (issue 2's target: k = 3, 3 modes, La 0.5, Lp 0.3, Vc 0.66,
// 6 harmonics, <= 250 us median on one core), and how it grows with modes and with k.
// Run: build/release/guideway_bench --benchmark_filter=Partial --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "guideway/beam_modes.h"
#include "guideway/constant_force.h"

namespace {

guideway::PartialProblem reference_case(int k, int modes) {
  guideway::PartialProblem p;
  p.k = k;
  p.modes = modes;
  p.Vc = 0.66;
  p.La = 0.5;
  p.Lp = 0.3;
  p.harmonics = 2 * k;
  p.Omega = 1.6667;
  p.M = 0.2;
  return p;
}

// Everything a sweep pays per case: modes (eigenvalues, normalisation) and the solve.
void BM_PartialCase(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const int modes = static_cast<int>(state.range(1));
  const guideway::PartialProblem p = reference_case(k, modes);
  for (auto _ : state) benchmark::DoNotOptimize(guideway::solve_partial(p));
  // Result check (scripts/bench-check.sh): largest relative deviation of Ym, Mtm and the peak
  // accelerations from the converged reference (the same case at 4x finer steps).
  auto fine = p;
  fine.steps_per_span = 4 * p.steps_per_span;
  const auto a = guideway::solve_partial(p), b = guideway::solve_partial(fine);
  double err = 0;
  for (auto [x, y] : {std::pair{a.Ym, b.Ym}, {a.Mtm, b.Mtm}, {a.peak_accel_front, b.peak_accel_front},
                      {a.peak_accel_rear, b.peak_accel_rear}})
    err = std::max(err, std::abs(x - y) / std::abs(y));
  state.counters["ref_rel_err"] = err;
}
BENCHMARK(BM_PartialCase)
    ->ArgNames({"k", "modes"})
    ->Args({3, 3})->Args({3, 6})->Args({3, 9})
    ->Args({1, 1})->Args({2, 2})->Args({4, 4})->Args({5, 5})->Args({6, 6})->Args({7, 7})
    ->Args({8, 8})->Args({9, 9})
    ->Unit(benchmark::kMicrosecond);

// The solve alone, with the geometry (modes) built once, as a sweep over speeds reuses it.
void BM_PartialSolveOnly(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  const guideway::PartialProblem p = reference_case(k, k);
  const guideway::BeamModes modes(k, k);
  for (auto _ : state) benchmark::DoNotOptimize(guideway::solve_partial(modes, p));
}
BENCHMARK(BM_PartialSolveOnly)->Arg(3)->Unit(benchmark::kMicrosecond);

// Building the modes alone.
void BM_BeamModes(benchmark::State& state) {
  const int k = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(guideway::BeamModes(k, k));
}
BENCHMARK(BM_BeamModes)->Arg(1)->Arg(3)->Arg(9)->Unit(benchmark::kMicrosecond);

}  // namespace

namespace {
// Issue 10: the reference case with the field along the unit (envelopes at 20 stations a span,
// support reactions) and the free vibration after the vehicle; target <= 1.5 x BM_PartialCase/3/3
// of commit 290b5d4 (callgrind 2.33 M instructions a case). The quasi-static response (phi_dyn)
// and the deck acceleration are parts of their own (modal_field.h FieldParts), computed only when
// one of their outputs is asked: BM_PartialCaseWithFullField has them all (a job without an
// output list).
void BM_PartialCaseWithField(benchmark::State& state) {
  guideway::PartialProblem p = reference_case(3, 3);
  p.field = true;
  p.field_parts.quasi_static = false;
  p.field_parts.deck_accel = false;
  for (auto _ : state) benchmark::DoNotOptimize(guideway::solve_partial(p));
}
BENCHMARK(BM_PartialCaseWithField)->Unit(benchmark::kMicrosecond);

void BM_PartialCaseWithFullField(benchmark::State& state) {
  guideway::PartialProblem p = reference_case(3, 3);
  p.field = true;
  for (auto _ : state) benchmark::DoNotOptimize(guideway::solve_partial(p));
}
BENCHMARK(BM_PartialCaseWithFullField)->Unit(benchmark::kMicrosecond);
}  // namespace
