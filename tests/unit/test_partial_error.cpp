// The partial model's error estimate (partial_error.h) against the fully coupled solver, the
// accuracy guarantee of `solver: auto` (issue 10, item 7 and its "must show").
#include "guideway/partial_error.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>

#include "guideway/coupled.h"

namespace guideway {
namespace {

struct Case {
  PartialProblem partial;
  CoupledProblem coupled;
};

Case make_case(const Passage& g, const VehicleParams& v, double Omega, double M) {
  Case c;
  static_cast<Passage&>(c.partial) = g;
  static_cast<Passage&>(c.coupled) = g;
  c.partial.vehicle = c.coupled.vehicle = v;
  c.partial.Omega = c.coupled.Omega = Omega;
  c.partial.M = c.coupled.M = M;
  c.partial.histories = true;
  return c;
}

double relative(double a, double ref) { return std::abs(a - ref) / ref; }

// Each harmonic judged against the largest one (the estimate's measure, partial_error.h).
double relative_series(const std::vector<double>& a, const std::vector<double>& ref) {
  double d = 0, s = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    d = std::max(d, std::abs(a[i] - ref[i]));
    s = std::max(s, std::abs(ref[i]));
  }
  return d / s;
}

// The true distance of the partial result from the coupled one, on every comfort output.
double true_error(const PartialResult& p, const CoupledResult& c) {
  return std::max({relative(p.Ym_passage, c.Ym_passage), relative_series(p.rms_front, c.rms_front),
                   relative_series(p.rms_rear, c.rms_rear),
                   relative(p.peak_accel_front, c.peak_accel_front),
                   relative(p.peak_accel_rear, c.peak_accel_rear)});
}

struct Outcome {
  double estimate = 0, error = 0;
};

Outcome evaluate(const Case& c) {
  const BeamModes modes(c.partial.k, c.partial.mode_count());
  const PartialResult p = solve_partial(modes, c.partial);
  const CoupledResult r = solve_coupled(modes, c.coupled);
  return {estimate_partial_error(modes, c.partial, p).estimate, true_error(p, r)};
}

// The issue's case where the force-variation proxy (0.043 < 0.15) kept the partial model
// although its Ym is 5 % and its dominant rms 10 % off the coupled result: the estimate must see
// an error of that size (within the 1.5 factor of the guarantee) and so switch.
TEST(PartialError, FlagsTheIssuesCaseThatTheForceProxyKept) {
  Passage g;
  g.k = 2;
  g.Vc = 0.757;
  g.La = 0.875;
  g.Lp = 0.259;
  g.modes = 2;
  g.harmonics = 4;
  const Case c = make_case(g, {10.0, 0.25, 1.0, 0.25}, 3.138, 0.186);
  const Outcome o = evaluate(c);
  std::printf("issue case: estimate %.4f, partial vs coupled %.4f\n", o.estimate, o.error);
  EXPECT_GT(o.error, 0.05);  // the issue's measurement (Ym alone is 5 % off)
  EXPECT_GT(o.estimate, o.error / 1.5);
  EXPECT_LT(o.estimate, 1.5 * o.error);
}

// Light vehicle (M -> 0) on the Appendix F geometry (k = 3, Vc = 0.66, La = 0.5, Lp = 0.3): the
// force feedback vanishes to first order in M, so the Ym and rms parts of the estimate scale
// with M; what remains is the partial peaks' truncation to `harmonics` (2k = 6 by default), which
// the estimate counts as the coupled solver's time-domain peaks see every harmonic: 13.6 % here
// (partial 0.782 vs coupled 0.888 front), matched by the estimate to 5 %.
TEST(PartialError, FeedbackPartScalesWithMassRatioPeakTruncationRemains) {
  Passage g;
  g.k = 3;
  g.Vc = 0.66;
  g.La = 0.5;
  g.Lp = 0.3;
  const BeamModes modes(3, 3);
  PartialErrorEstimate e[2];
  double true_peak = 0;
  for (int n = 0; n < 2; ++n) {
    const Case c = make_case(g, {10.0, 0.0, 1.0, 0.25}, 2.2, n == 0 ? 1e-3 : 1e-2);
    const PartialResult p = solve_partial(modes, c.partial);
    e[n] = estimate_partial_error(modes, c.partial, p);
    if (n == 0) {
      const CoupledResult r = solve_coupled(modes, c.coupled);
      true_peak = std::abs(r.peak_accel_front - p.peak_accel_front) / p.peak_accel_front;
    }
  }
  const double feedback0 = std::max({e[0].Ym, e[0].rms_front, e[0].rms_rear});
  const double feedback1 = std::max({e[1].Ym, e[1].rms_front, e[1].rms_rear});
  EXPECT_LT(feedback0, 5e-4);
  EXPECT_NEAR(feedback1 / feedback0, 10.0, 3.0);  // first order in M
  EXPECT_GT(true_peak, 0.10);
  EXPECT_NEAR(e[0].peak_front, true_peak, 0.05 * true_peak);
}

// Seeded random cases across the report's ranges (issue 10: k 1-5, Vc 0.2-2.5, M 0.01-0.5
// log-uniform so that light vehicles near the tolerance are represented, Mu 0-0.3; the rest
// over the report's parameter studies): every case the estimate keeps on partial (estimate <=
// tol) is within 1.5 tol of the coupled result on every comfort output. Checked at the default
// auto_tolerance 0.02 and at 0.05 and 0.10, where more cases are kept. 128 steps a span keeps
// the run short; partial and coupled then still agree to < 0.2 % for M -> 0 (test above, 256).
TEST(PartialError, CasesKeptOnPartialAreWithinOneAndAHalfTolerances) {
  std::mt19937 rng(20261215);
  auto uni = [&](double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng); };
  std::vector<Outcome> outcomes;
  for (int n = 0; n < 100; ++n) {
    Passage g;
    g.k = std::uniform_int_distribution<int>(1, 5)(rng);
    g.Vc = uni(0.2, 2.5);
    g.La = uni(0.2, 1.2);
    g.Lp = uni(0.0, 0.4);
    g.xi_m = uni(0.0, 0.05);
    g.steps_per_span = 128;
    const VehicleParams v{uni(5.0, 20.0), uni(0.0, 0.3), uni(1.0, 3.0), uni(0.1, 0.5)};
    const double Omega = uni(1.0, 4.0), M = std::exp(uni(std::log(0.01), std::log(0.5)));
    outcomes.push_back(evaluate(make_case(g, v, Omega, M)));
  }
  double worst_ratio = 0;  // largest true error / estimate
  for (const Outcome& o : outcomes) worst_ratio = std::max(worst_ratio, o.error / o.estimate);
  std::printf("100 random cases: largest (partial vs coupled) / estimate = %.3f\n", worst_ratio);
  for (double tol : {0.02, 0.05, 0.10}) {
    int table[2][2] = {{0, 0}, {0, 0}};  // [kept, switched][within, outside tol]
    for (std::size_t n = 0; n < outcomes.size(); ++n) {
      const Outcome& o = outcomes[n];
      const bool kept = o.estimate <= tol;
      table[kept ? 0 : 1][o.error <= tol ? 0 : 1]++;
      EXPECT_FALSE(kept && o.error > 1.5 * tol)
          << "case " << n << " kept at tol " << tol << ": estimate " << o.estimate
          << ", partial vs coupled " << o.error;
    }
    std::printf("auto_tolerance %.2f: kept & within %d, kept & outside %d, switched & within %d, "
                "switched & outside %d\n",
                tol, table[0][0], table[0][1], table[1][0], table[1][1]);
    EXPECT_GT(table[0][0], 0) << "no case kept at tol " << tol << ": the check would be empty";
  }
}

}  // namespace
}  // namespace guideway
