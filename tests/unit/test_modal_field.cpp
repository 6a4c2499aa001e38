// The guideway field (modal_field.h) and the passage window / free vibration of the partially
// coupled solver (constant_force.h): issue 10, "Must show".
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <vector>

#include "guideway/beam_modes.h"
#include "guideway/constant_force.h"
#include "guideway/modal_field.h"
#include "guideway/numerics.h"

namespace guideway {
namespace {

PartialProblem point_force(int k, int modes, double Vc, double xi = 0.0) {
  PartialProblem p;
  p.k = k;
  p.modes = modes;
  p.Vc = Vc;
  p.xi_m = xi;
  return p;
}

// Issue 10: the passage window ends exactly when the rear pad leaves. The issue's case converges
// at second order: 256 vs 4096 steps per span agree to < 1e-4 (before the fix: 1.4533 vs 1.4393,
// first order), and quartering the step divides the change by about 16.
TEST(PassageWindow, IssueCaseConvergesAtSecondOrder) {
  PartialProblem p;
  p.k = 3;
  p.modes = 4;
  p.Vc = 2.3858;
  p.La = 0.0526;
  p.Lp = 0.0405;
  p.xi_m = 0.0226;
  p.harmonics = 6;
  p.Omega = 1.3946;
  p.vehicle = {10.214, 0.025, 1.799, 0.179};
  std::vector<double> ym, mm, yt;
  for (int N : {256, 1024, 4096}) {
    p.steps_per_span = N;
    const PartialResult r = solve_partial(p);
    ym.push_back(r.Ym_passage);
    mm.push_back(r.Mtm_passage);
    yt.push_back(r.Ym);
  }
  EXPECT_LT(std::abs(ym[0] - ym[2]), 1e-4);
  EXPECT_LT(std::abs(mm[0] - mm[2]), 1e-4);
  EXPECT_LT(std::abs(yt[0] - yt[2]), 1e-4);
  // Second order: the 256 -> 1024 change is about 16 x the 1024 -> 4096 one (at least 8 x).
  EXPECT_GT(std::abs(ym[0] - ym[1]), 8.0 * std::abs(ym[1] - ym[2]));
}

// Frýba (Vehicle Loading of Structures, 1972, ch. 1): a force crossing a simply supported span,
// one mode, undamped: after it leaves, the span vibrates freely with mid-span amplitude
//     Y_free / Y_static = 2 alpha |cos(pi / (2 alpha))| / |1 - alpha^2|,  alpha = Vc / 2
// (pi/2 at alpha = 1), Y_static = 1 (one mode, in y*). Ours: the free maximum to 1e-4.
TEST(FreeVibration, SingleModeAmplitudeMatchesFryba) {
  for (double Vc : {0.5, 0.8, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0}) {
    const double a = Vc / 2.0;
    const double ref = std::abs(a - 1.0) < 1e-12
                           ? kPi / 2.0
                           : 2.0 * a * std::abs(std::cos(kPi / (2.0 * a))) / std::abs(1.0 - a * a);
    const PartialResult r = solve_partial(point_force(1, 1, Vc));
    EXPECT_NEAR(r.Ym_free, ref, 1e-4 * std::max(ref, 0.1)) << "Vc " << Vc;
    EXPECT_GE(r.Ym, r.Ym_free);
    EXPECT_GE(r.Ym, r.Ym_passage);
  }
}

// With damping the free vibration decays as exp(-xi w t): successive same-sign peaks of the
// mid-span deflection, one damped period T_d = 2 pi / (w sqrt(1 - xi^2)) apart, have the ratio
// exp(-xi w T_d); and it counts until the bound is 1 % of the passage maximum.
TEST(FreeVibration, DampedDecayMatchesExponential) {
  const double xi = 0.05;
  PartialProblem p = point_force(1, 1, 1.5, xi);
  p.histories = true;
  const PartialResult r = solve_partial(p);
  const std::vector<double>& y = r.free_midspan_deflection;
  ASSERT_GT(y.size(), 100u);
  std::vector<double> peaks;  // local maxima of y (upward swings), refined
  for (std::size_t i = 1; i + 1 < y.size(); ++i)
    if (y[i] > y[i - 1] && y[i] >= y[i + 1]) {
      const double c = y[i - 1] - 2 * y[i] + y[i + 1];
      peaks.push_back(y[i] - (y[i - 1] - y[i + 1]) * (y[i - 1] - y[i + 1]) / (8 * c));
    }
  ASSERT_GE(peaks.size(), 5u);
  const double w = 1.0, Td = 2 * kPi / (w * std::sqrt(1 - xi * xi));
  for (std::size_t i = 1; i < 5; ++i)
    EXPECT_NEAR(peaks[i] / peaks[i - 1], std::exp(-xi * w * Td), 1e-4) << i;
  // Duration: the amplitude bound A e^{-xi w T} reaches 1 % of the passage maximum.
  const double A0 = std::abs(peaks[0]) * std::exp(xi * w * Td / 4);  // rough: first peak ~T_d/4
  EXPECT_NEAR(r.free_duration, std::log(A0 / (0.01 * r.Ym_passage)) / (xi * w), 0.5 * Td);
}

// A headway ends the free vibration when the next vehicle arrives: a headway just longer than
// the unit plus the vehicle leaves (almost) no free vibration.
TEST(FreeVibration, HeadwayEndsTheFreeVibration) {
  PartialProblem p = point_force(1, 1, 3.0);
  const PartialResult free = solve_partial(p);
  p.headway = 1.0 + 1e-6;
  const PartialResult close = solve_partial(p);
  EXPECT_GT(free.Ym_free, free.Ym_passage);  // at Vc = 3 the free vibration governs
  EXPECT_NEAR(close.Ym, close.Ym_passage, 1e-4);
  EXPECT_LT(close.free_duration, 1e-4);
  p.headway = 0.5;
  EXPECT_THROW(solve_partial(p), std::invalid_argument);
}

}  // namespace
}  // namespace guideway
