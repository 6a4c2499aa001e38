// Cost of one design (issue 4's target: Table 5.3, 3 spans, 100 ft, f_v 2 Hz, 80,000 lb,
// 150 mph: <= 5 ms median on one core, all Vc evaluations included).
// Run: build/guideway_bench --benchmark_filter=Design --benchmark_repetitions=5
//      --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "guideway/design_case.h"

namespace {

guideway::ParamSet table_5_3_case(int k, double span_ft) {
  constexpr double ft = 0.3048, lbf = 0.45359237 * 9.80665, in = 0.0254;
  guideway::ParamSet ps;
  ps["speed"] = 150 * 0.44704;
  ps["weight"] = 80000 * lbf;
  ps["pad_length"] = 30 * ft;
  ps["attachment_length"] = 50 * ft;
  ps["fv"] = 2.0;
  ps["xi_v"] = 0.25;
  ps["K"] = 10.0;
  ps["Mu"] = 0.0;
  ps["Iv"] = 1.0;
  ps["span_length"] = span_ft * ft;
  ps["k"] = static_cast<double>(k);
  ps["E"] = 5e6 * lbf / (in * in);
  ps["density"] = 150 * 0.45359237 / (ft * ft * ft);
  ps["xi_m"] = 0.0;
  ps["section"] = std::string("twin_i_beam");
  ps["comfort"] = std::string("dot-tlv-1975");
  return ps;
}

// The whole case as the sweep runner pays it: parameters -> problem -> modes -> root-finding
// -> final solve -> outputs.
void BM_DesignCase(benchmark::State& state) {
  const guideway::ParamSet ps = table_5_3_case(static_cast<int>(state.range(0)),
                                               static_cast<double>(state.range(1)));
  int evaluations = 0;
  for (auto _ : state) {
    const guideway::CaseResult r = guideway::run_design_case(ps, false);
    evaluations = static_cast<int>(r.outputs.at("iterations").front());
    benchmark::DoNotOptimize(r);
  }
  state.counters["evaluations"] = evaluations;
  // Result check (scripts/bench-check.sh): relative deviation of EI and f1 from the converged
  // reference (the same design at 4x finer solver steps).
  guideway::ParamSet fine = ps;
  fine["steps_per_span"] = 1024.0;
  const auto a = guideway::run_design_case(ps, false), b = guideway::run_design_case(fine, false);
  double err = 0;
  for (const char* name : {"EI", "f1"})
    err = std::max(err, std::abs(a.outputs.at(name).front() / b.outputs.at(name).front() - 1.0));
  state.counters["ref_rel_err"] = err;
}
BENCHMARK(BM_DesignCase)
    ->ArgNames({"k", "span_ft"})
    ->Args({3, 100})  // the target case
    ->Args({1, 100})
    ->Args({3, 150})
    ->Unit(benchmark::kMillisecond);

// The same design with four lower-speed checks (seed Fig. 4.4).
void BM_DesignWithChecks(benchmark::State& state) {
  guideway::ParamSet ps = table_5_3_case(3, 100);
  ps["check_speeds"] = std::string("[60.35, 53.64, 46.94, 40.23]");
  for (auto _ : state) benchmark::DoNotOptimize(guideway::run_design_case(ps, false));
}
BENCHMARK(BM_DesignWithChecks)->Unit(benchmark::kMillisecond);

}  // namespace
