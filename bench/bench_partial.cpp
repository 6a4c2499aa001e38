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

namespace {
// Issue 10: the cost of the deck acceleration against the mode cutoff (modes_up_to as a multiple
// of f*: with f* = 3 Hz, 10 f* is the codes' 30 Hz), the reference case with and
// without the field (envelopes, reactions, deck acceleration, phi_dyn); counter: modes used.
void BM_PartialDeckAccelCutoff(benchmark::State& state) {
  const double cutoff = static_cast<double>(state.range(0));
  guideway::PartialProblem p = reference_case(3, guideway::modes_for_cutoff(3, cutoff, 150));
  // field 0: none; 1: every part; 2: envelopes and reactions only (no deck acceleration, no
  // phi_dyn): the deck acceleration's cost is field 1 less field 2.
  p.field = state.range(1) != 0;
  p.field_parts.quasi_static = p.field_parts.deck_accel = state.range(1) != 2;
  for (auto _ : state) benchmark::DoNotOptimize(guideway::solve_partial(p));
  state.counters["modes"] = p.modes;
}
BENCHMARK(BM_PartialDeckAccelCutoff)
    ->ArgNames({"cutoff_fstar", "field"})
    ->Args({2, 0})->Args({2, 1})->Args({2, 2})->Args({5, 0})->Args({5, 1})->Args({5, 2})
    ->Args({10, 0})->Args({10, 1})->Args({10, 2})->Args({15, 0})->Args({15, 1})->Args({15, 2})
    ->Args({20, 0})->Args({20, 1})->Args({20, 2})
    ->Unit(benchmark::kMicrosecond);
}  // namespace

namespace {
// Issue 10: the cost of the pier options on the reference case with the field: rigid supports
// (0), piers driven one way by the support reactions (1), and pier_feedback (2: the support
// motions act back on the chain). The piers are of the order of the default reinforced-concrete
// column on the Table 4.4 span (kappa = k_p y*/W ~ 400, tests/unit/test_pier.cpp; mu = 0.03,
// zeta = 0.015, pier.h); the cost hardly depends on their values.
void BM_PartialPiers(benchmark::State& state) {
  guideway::PartialProblem p = reference_case(3, 3);
  p.field = true;
  if (state.range(0) > 0) {
    guideway::PierGroups piers;
    piers.kappa = 400.0;
    piers.mu = 0.03;
    piers.zeta = 0.015;
    p.piers = piers;
    p.pier_feedback = state.range(0) == 2;
  }
  for (auto _ : state) benchmark::DoNotOptimize(guideway::solve_partial(p));
}
BENCHMARK(BM_PartialPiers)->ArgName("piers")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);
}  // namespace
