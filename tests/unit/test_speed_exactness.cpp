// The speed work of issue 10 must not change a result (docs/solvers.md, "Cost"): the per-thread
// memos of the unit geometry return the objects their constructors build, and the four-lane
// search for the first largest sample returns the index of the one-chain loop it replaced, for
// ties, signed zeros and NaN included.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <thread>
#include <vector>

#include "guideway/beam_modes.h"
#include "guideway/constant_force.h"
#include "guideway/modal_field.h"
#include "guideway/numerics.h"

namespace guideway {
namespace {

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The loops before the four-lane search (peak_magnitude, signed_peaks of 290b5d4 ... a0f1401).
long reference_first_abs_max(const std::vector<double>& v) {
  long best = 0;
  double vmax = -1;
  for (long i = 0; i < static_cast<long>(v.size()); ++i)
    if (std::abs(v[i]) > vmax) vmax = std::abs(v[i]), best = i;
  return best;
}

TEST(SpeedExactness, FirstBestIndexEqualsTheOneChainLoop) {
  std::mt19937 rng(20261215);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  for (int trial = 0; trial < 4000; ++trial) {
    const long n = 1 + static_cast<long>(rng() % 40);
    std::vector<double> v(static_cast<std::size_t>(n));
    for (double& x : v) {
      switch (rng() % 8) {  // few distinct values: ties are common
        case 0: x = 0.0; break;
        case 1: x = -0.0; break;
        case 2: x = nan; break;
        default: x = static_cast<double>(static_cast<int>(rng() % 7) - 3); break;
      }
    }
    // |v|: peak_magnitude's rule (start -1: the first element beats it unless NaN).
    const long got = first_best_index(v.data(), n, -1.0, [](double x) { return std::abs(x); },
                                      [](double a, double b) { return a > b; });
    const long want = reference_first_abs_max(v);
    const bool any = std::any_of(v.begin(), v.end(), [](double x) { return !std::isnan(x); });
    EXPECT_EQ(any ? got : 0, want) << "trial " << trial;
    // signed_peaks: the first sample beating all before it, from sample 0.
    long imax = 0, imin = 0;
    for (long i = 1; i < n; ++i) {
      if (v[i] > v[imax]) imax = i;
      if (v[i] < v[imin]) imin = i;
    }
    double hi = -std::numeric_limits<double>::infinity(), lo = -hi;
    signed_peaks(v.data(), n, 1, hi, lo);
    double hi_ref = -std::numeric_limits<double>::infinity(), lo_ref = -hi_ref;
    // The same refinement as signed_peaks on the reference indices (n < 3 or an end: the sample).
    auto refine = [&](long i) {
      const double y1 = v[i];
      if (i <= 0 || i >= n - 1) return y1;
      const double y0 = v[i - 1], y2 = v[i + 1], curv = y0 - 2.0 * y1 + y2;
      return curv != 0 ? y1 - (y0 - y2) * (y0 - y2) / (8.0 * curv) : y1;
    };
    hi_ref = std::max(hi_ref, refine(imax));
    lo_ref = std::min(lo_ref, refine(imin));
    EXPECT_TRUE(same_bits(hi, hi_ref) || (std::isnan(hi) && std::isnan(hi_ref))) << "trial " << trial;
    EXPECT_TRUE(same_bits(lo, lo_ref) || (std::isnan(lo) && std::isnan(lo_ref))) << "trial " << trial;
  }
}

TEST(SpeedExactness, SharedBeamModesAreTheConstructorsObject) {
  for (int k : {1, 3, 5})
    for (int count : {1, 3, 12}) {
      const BeamModes made(k, count);
      const auto shared = shared_beam_modes(k, count);
      ASSERT_EQ(shared->size(), made.size());
      for (int m = 0; m < made.size(); ++m) {
        EXPECT_TRUE(same_bits(shared->mode(m).lambda, made.mode(m).lambda));
        EXPECT_TRUE(same_bits(shared->mode(m).frequency_ratio, made.mode(m).frequency_ratio));
        for (double X : {0.3, 0.5 * k, k - 0.01}) {
          EXPECT_TRUE(same_bits(shared->shape(m, X), made.shape(m, X)));
          EXPECT_TRUE(same_bits(shared->curvature(m, X), made.curvature(m, X)));
        }
      }
      EXPECT_EQ(shared.get(), shared_beam_modes(k, count).get()) << "the memo hands out its object";
    }
  // Nine units in turn: the least recently used goes, the results stay the constructor's.
  for (int k = 1; k <= 9; ++k) EXPECT_EQ(shared_beam_modes(k, 2)->spans(), k);
  EXPECT_TRUE(same_bits(shared_beam_modes(1, 2)->mode(1).lambda, BeamModes(1, 2).mode(1).lambda));
  // Per thread: another thread builds its own.
  const BeamModes* here = shared_beam_modes(3, 3).get();
  const BeamModes* there = nullptr;
  std::thread([&there] { there = shared_beam_modes(3, 3).get(); }).join();
  EXPECT_NE(here, there);
}

TEST(SpeedExactness, SharedModalFieldIsTheConstructorsObject) {
  const BeamModes modes(3, 4);
  const ModalField made(modes, unit_stations(3, 20));
  const auto shared = shared_modal_field(modes, 20);
  ASSERT_EQ(shared->stations(), made.stations());
  for (int m = 0; m < 4; ++m) {
    for (long s = 0; s < made.deflection().rows(); ++s) {
      EXPECT_TRUE(same_bits(shared->deflection()(s, m), made.deflection()(s, m)));
      EXPECT_TRUE(same_bits(shared->moment()(s, m), made.moment()(s, m)));
    }
    for (long j = 0; j < made.reaction().rows(); ++j)
      EXPECT_TRUE(same_bits(shared->reaction()(j, m), made.reaction()(j, m)));
  }
  EXPECT_NE(shared_modal_field(modes, 10)->stations().size(), shared->stations().size());
}

// solve_partial(problem) takes its modes from the memo; the result is that of modes built anew.
TEST(SpeedExactness, SolvePartialWithTheMemoEqualsFreshModes) {
  PartialProblem p;
  p.k = 3, p.modes = 3, p.Vc = 0.66, p.La = 0.5, p.Lp = 0.3, p.harmonics = 6, p.Omega = 1.6667, p.M = 0.2;
  p.field = true;
  const PartialResult a = solve_partial(p), b = solve_partial(BeamModes(3, 3), p);
  EXPECT_TRUE(same_bits(a.Ym, b.Ym));
  EXPECT_TRUE(same_bits(a.Mtm, b.Mtm));
  ASSERT_EQ(a.field.moment_max.size(), b.field.moment_max.size());
  for (std::size_t s = 0; s < a.field.moment_max.size(); ++s)
    EXPECT_TRUE(same_bits(a.field.moment_max[s], b.field.moment_max[s]));
  ASSERT_EQ(a.field.reaction_max.size(), b.field.reaction_max.size());
  for (std::size_t j = 0; j < a.field.reaction_max.size(); ++j)
    EXPECT_TRUE(same_bits(a.field.reaction_max[j], b.field.reaction_max[j]));
}

}  // namespace
}  // namespace guideway
