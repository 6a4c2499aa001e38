// Cost of the fully coupled solver to its steady state (issue 3 benchmark): k = 3, 3 modes,
// La = 0.5, Lp = 0.3, Vc = 1.0 on the Table 2.2 vehicle (Omega 2.2, M 0.15, K 10, Mu 0, Iv 1,
// xi_v 0.25), and the cost against k, modes and Vc. Beam modes are built once per case, outside
// the timed loop, as a sweep does.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <utility>

#include "guideway/constant_force.h"
#include "guideway/coupled.h"
#include "guideway/partial_error.h"
#include "../tests/unit/reference_problems.h"  // the Table 2.2 system

namespace {

guideway::CoupledProblem problem(int k, int modes, double Vc) {
  guideway::CoupledProblem p = guideway::testing::table_2_2(k, Vc);
  p.modes = modes;
  return p;
}

// Args: k, modes, 100 * Vc, steps_per_span.
void BM_Coupled(benchmark::State& state) {
  auto p = problem(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)),
                   static_cast<double>(state.range(2)) / 100.0);
  p.steps_per_span = static_cast<int>(state.range(3));
  const guideway::BeamModes modes(p.k, p.modes);
  int crossings = 0;
  for (auto _ : state) {
    auto r = guideway::solve_coupled(modes, p);
    crossings = r.crossings;
    benchmark::DoNotOptimize(r.peak_accel_front);
  }
  state.counters["crossings"] = crossings;
  // Result check (scripts/bench-check.sh): largest relative deviation of Ym, the peak
  // accelerations and the force variation from the converged reference (2x finer steps).
  auto fine = p;
  fine.steps_per_span = 2 * p.steps_per_span;
  const auto a = guideway::solve_coupled(modes, p), b = guideway::solve_coupled(modes, fine);
  double err = 0;
  for (auto [x, y] : {std::pair{a.Ym, b.Ym}, {a.peak_accel_front, b.peak_accel_front},
                      {a.peak_accel_rear, b.peak_accel_rear}, {a.force_variation, b.force_variation}})
    err = std::max(err, std::abs(x - y) / std::abs(y));
  state.counters["ref_rel_err"] = err;
}

BENCHMARK(BM_Coupled)
    ->ArgNames({"k", "modes", "Vc100", "steps"})
    ->Args({3, 3, 100, 256})  // the reference case
    ->Args({3, 3, 100, 128})
    ->Args({1, 1, 100, 256})
    ->Args({1, 3, 100, 256})
    ->Args({3, 6, 100, 256})
    ->Args({3, 9, 100, 256})
    ->Args({5, 5, 100, 256})
    ->Args({3, 3, 50, 256})
    ->Args({3, 3, 200, 256})
    ->Unit(benchmark::kMillisecond);

// Cost of the whole-guideway options on the reference case (k = 3, 3 modes, Vc 1.0, 256 steps):
// Arg 0 plain, 1 with the field (envelopes at 20 stations a span, reactions), 2 with the pier
// model (reaction histories, pier motions, the vehicle's rms change), 3 with both, 4 with pier
// feedback (the piers as coordinates of the integration; the default column on the Table 4.4
// span, w_p = 34 omega*, which refines the step).
void BM_CoupledOptions(benchmark::State& state) {
  auto p = problem(3, 3, 1.0);
  const int which = static_cast<int>(state.range(0));
  p.field = (which & 1) != 0;
  if (which & 2) p.piers = guideway::PierGroups{400.0, 0.05, 0.015};
  if (which == 4) {
    p.piers = guideway::PierGroups{180.0, 0.093, 0.015};  // Table 4.4 span, default column
    p.pier_feedback = true;
  }
  const guideway::BeamModes modes(p.k, p.modes);
  for (auto _ : state) {
    auto r = guideway::solve_coupled(modes, p);
    benchmark::DoNotOptimize(r.Ym);
  }
}

BENCHMARK(BM_CoupledOptions)->ArgName("options")->DenseRange(0, 4)->Unit(benchmark::kMillisecond);

// Cost of a train against the number of cars (issue 13 item 3): N Table 2.2 vehicles 1.1 spans
// apart (front to front) on the reference guideway (k = 3, 3 modes, Vc 1.0, 256 steps). The
// units under the train grow with its length, so a crossing costs about (cars + units) work;
// crossings to the steady state stay near the single vehicle's. Args: cars.
void BM_CoupledTrain(benchmark::State& state) {
  auto p = problem(3, 3, 1.0);
  const int n = static_cast<int>(state.range(0));
  for (int i = 0; i < n; ++i) {
    guideway::CoupledCar car;
    car.offset = 1.1 * i;
    car.La = p.La;
    car.vehicle = p.vehicle;
    car.Omega = *p.Omega;
    car.M = *p.M;
    p.cars.push_back(car);
  }
  const guideway::BeamModes modes(p.k, p.modes);
  int crossings = 0;
  for (auto _ : state) {
    auto r = guideway::solve_coupled(modes, p);
    crossings = r.crossings;
    benchmark::DoNotOptimize(r.Ym);
  }
  state.counters["crossings"] = crossings;
  state.counters["ms_per_crossing_car"] = benchmark::Counter(
      static_cast<double>(crossings) * n * static_cast<double>(state.iterations()),
      benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
}

BENCHMARK(BM_CoupledTrain)->ArgName("cars")->Arg(1)->Arg(2)->Arg(4)->Arg(8)->Arg(16)->Unit(benchmark::kMillisecond);

// Cost of solver auto's estimate (partial_error.h) against the partial solve it follows.
void BM_PartialErrorEstimate(benchmark::State& state) {
  guideway::PartialProblem p;
  p.k = 3;
  p.Vc = 1.0;
  p.La = 0.5;
  p.Lp = 0.3;
  p.Omega = 2.2;
  p.M = 0.15;
  p.histories = true;
  const guideway::BeamModes modes(p.k, 3);
  const auto partial = guideway::solve_partial(modes, p);
  for (auto _ : state) {
    auto e = guideway::estimate_partial_error(modes, p, partial);
    benchmark::DoNotOptimize(e.estimate);
  }
}

BENCHMARK(BM_PartialErrorEstimate)->Unit(benchmark::kMicrosecond);

}  // namespace
