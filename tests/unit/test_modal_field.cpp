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
#include "guideway/study.h"
#include "reference_problems.h"

namespace guideway {
namespace {

using guideway::testing::point_force;  // reference_problems.h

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
// (pi/2 at alpha = 1), Y_static = 1 (one mode, in y*). Ours: the free maximum to 2e-5 (the free
// vibration's crest is exact, closed form; what remains, 1.25e-5 at every Vc, is the exit state's
// second-order error at the default 256 steps a span).
TEST(FreeVibration, SingleModeAmplitudeMatchesFryba) {
  for (double Vc : {0.5, 0.8, 1.0, 1.5, 2.0, 2.5, 3.0, 4.0}) {
    const double a = Vc / 2.0;
    const double ref = std::abs(a - 1.0) < 1e-12
                           ? kPi / 2.0
                           : 2.0 * a * std::abs(std::cos(kPi / (2.0 * a))) / std::abs(1.0 - a * a);
    const PartialResult r = solve_partial(point_force(1, 1, Vc));
    EXPECT_NEAR(r.Ym_free, ref, 2e-5 * std::max(ref, 0.1)) << "Vc " << Vc;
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

// Clapeyron's three-moment equation, two equal spans, load P at mid-span of the first: hogging
// 3 P l / 32 over the middle support; reactions 13/32, 22/32, -3/32 (any structures text).
TEST(StaticBeam, TwoSpansLoadAtMidspan) {
  const StaticBeam beam(2);
  std::vector<double> M, R;
  beam.support_moments(0.5, M);
  EXPECT_NEAR(M[1], -3.0 / 32.0, 1e-14);
  beam.reactions(0.5, R);
  EXPECT_NEAR(R[0], 13.0 / 32.0, 1e-14);
  EXPECT_NEAR(R[1], 22.0 / 32.0, 1e-14);
  EXPECT_NEAR(R[2], -3.0 / 32.0, 1e-14);
  EXPECT_NEAR(beam.moment(1.0, 0.5), -3.0 / 32.0, 1e-14);
  EXPECT_NEAR(beam.moment(0.5, 0.5), 13.0 / 64.0, 1e-14);  // 13/32 * l/2
}

// physics.md section 8: influence-line maxima (one load P, unit spans, moments in P l): two spans
// sagging 0.2074 at X ~ 0.43, hogging 0.0962; three spans 0.2049 at X ~ 0.43, hogging 0.1026.
// Reactions sum to P wherever the load is.
TEST(StaticBeam, InfluenceLineMaxima) {
  struct Case { int k; double sag, x_sag, hog; };
  for (const Case c : {Case{2, 0.2074, 0.43, 0.0962}, Case{3, 0.2049, 0.43, 0.1026}}) {
    const StaticBeam beam(c.k);
    double sag = 0, x_sag = 0, hog = 0;
    std::vector<double> R;
    for (int i = 0; i <= 200 * c.k; ++i) {
      const double X = i / 200.0;
      beam.reactions(X, R);
      double sum = 0;
      for (double r : R) sum += r;
      EXPECT_NEAR(sum, 1.0, 1e-13) << X;
      for (int j = 0; j <= 100 * c.k; ++j) {
        const double Xs = j / 100.0, m = beam.moment(Xs, X);
        if (m > sag) sag = m, x_sag = Xs;
        if (std::abs(Xs - std::round(Xs)) < 1e-12) hog = std::max(hog, -m);
      }
    }
    EXPECT_NEAR(sag, c.sag, 5e-4) << c.k;
    EXPECT_NEAR(x_sag, c.x_sag, 0.02) << c.k;
    EXPECT_NEAR(hog, c.hog, 5e-4) << c.k;
  }
}

// The pad-averaged reactions (closed-form integral of the cubic influence line) equal a fine
// midpoint average of point-load reactions; the part of a pad off the unit carries nothing.
TEST(StaticBeam, PadAverageReactions) {
  const StaticBeam beam(3);
  for (double Xc : {0.1, 0.9, 1.05, 2.5, 2.95}) {
    const double Lp = 0.3;
    std::vector<double> exact(4, 0.0), fine(4, 0.0), R;
    beam.add_pad_reactions(Xc, Lp, 1.0, exact.data());
    const int n = 24000;  // cell edges on the unit's ends and supports: midpoint rule O(1e-10)
    for (int i = 0; i < n; ++i) {
      const double X = Xc - Lp / 2 + Lp * (i + 0.5) / n;
      if (X < 0 || X > 3) continue;
      beam.reactions(X, R);
      for (int j = 0; j < 4; ++j) fine[j] += R[j] / n;
    }
    for (int j = 0; j < 4; ++j) EXPECT_NEAR(exact[j], fine[j], 1e-8) << Xc << " " << j;
  }
}

// The modal series of the reactions (third derivatives at the supports) converges to the exact
// static reactions for a static load, slowly (terms ~ 1/lambda): this checks the modal reaction
// coefficients and their sign against the three-moment solution independently, and shows why the
// solvers use the mode-acceleration form (exact quasi-static part + modal remainder).
TEST(ModalField, ModalReactionsConvergeToStatic) {
  const int k = 2;
  const StaticBeam beam(k);
  auto worst_error = [&](int nmodes) {
    const BeamModes modes(k, nmodes);
    const ModalField field(modes, unit_stations(k, 20));
    double worst = 0;
    for (double X : {0.5, 0.8, 1.3}) {
      Eigen::VectorXd a(modes.size());  // load W at X: F_m = -phi_m(X) / 2, a_m = F_m / w_m^2
      for (int m = 0; m < modes.size(); ++m)
        a(m) = -0.5 * modes.shape(m, X) / std::pow(modes.mode(m).frequency_ratio, 2);
      const Eigen::VectorXd R = field.reaction() * a;  // in W
      std::vector<double> exact;
      beam.reactions(X, exact);
      double sum = 0;
      for (int j = 0; j <= k; ++j) {
        worst = std::max(worst, std::abs(R(j) - exact[j]));
        sum += R(j);
      }
      if (nmodes >= 64) {
        EXPECT_NEAR(sum, 1.0, 0.05) << nmodes;  // it carries the whole load
      }
    }
    return worst;
  };
  const double e16 = worst_error(16), e64 = worst_error(64);
  EXPECT_LT(e64, 0.04);
  EXPECT_LT(e64, 0.5 * e16);  // converging, at about 1 / modes
}

// Quasi-static passage (Vc -> 0, many modes), one point load W: the field's maxima are the
// influence-line maxima of physics.md section 8 (moments in 2 W l / pi^2 = P l pi^2 / 2), the
// static maxima of the reactions are the influence lines' and the dynamic factors are 1. The modal moment under a concentrated load converges
// like 1 / modes (4.5 % low with 10 modes a span, 1.2 % with 40), so 40 modes a span and 1.5 %;
// the hogging moment over a support converges faster (2 %).
TEST(ModalField, QuasiStaticPassageGivesInfluenceLines) {
  struct Case { int k; double sag, hog; };
  for (const Case c : {Case{2, 0.2074, 0.0962}, Case{3, 0.2049, 0.1026}}) {
    PartialProblem p = point_force(c.k, 40 * c.k, 0.002, 0.02);
    p.field = true;
    const PartialResult r = solve_partial(p);
    ASSERT_TRUE(r.has_field);
    const double unit = 2.0 / (kPi * kPi);  // 2 W l / pi^2 in W l
    EXPECT_NEAR(r.field.M_sag_max * unit, c.sag, 0.015 * c.sag) << c.k;
    const double x = r.field.x_sag_max - std::floor(r.field.x_sag_max);
    EXPECT_NEAR(std::min(x, 1.0 - x), 0.43, 0.03) << c.k;  // 0.43 of an end span from its end
    EXPECT_NEAR(r.field.M_hog_max * unit, c.hog, 0.02 * c.hog) << c.k;
    // The influence line of a reaction peaks at 1 over its support, or a little above it just
    // beside an unsymmetric interior support (three spans: 1.0057); scanned independently.
    const StaticBeam beam(c.k);
    std::vector<double> il_max(c.k + 1, 0.0), R;
    for (int i = 0; i <= 20000 * c.k; ++i) {
      beam.reactions(i / 20000.0, R);
      for (int j = 0; j <= c.k; ++j) il_max[j] = std::max(il_max[j], R[j]);
    }
    for (int j = 0; j <= c.k; ++j) {
      EXPECT_NEAR(r.field.reaction_static_max[j], il_max[j], 1e-4) << j;
      EXPECT_NEAR(r.field.reaction_factor[j], 1.0, 0.01) << j;
    }
  }
}

// Periodic peaks wrap around: cos(theta + phase) sampled at 64 points with its peak between the
// last sample and sample 0 is refined like any other (the non-periodic estimate is not).
TEST(Numerics, PeriodicPeakWrapsAround) {
  const int P = 64;
  std::vector<double> v(P);
  const double phase = 0.3 * 2 * kPi / P;  // the peak lies 0.3 samples before sample 0
  for (int i = 0; i < P; ++i) v[i] = 2.0 * std::cos(2 * kPi * i / P + phase);
  EXPECT_NEAR(peak_magnitude_periodic(v), 2.0, 2e-5);
  EXPECT_LT(peak_magnitude(v), 2.0 - 5e-4);  // unrefined at the end: 0.04 % low here
}


// ---- Deck acceleration, mode cutoff, dynamic factors, reactions (issue 10 items 5 and must-shows) ----

// One span, one mode, one point force W, undamped: the modal equation a'' + a = -(1/2) phi(s),
// phi = sqrt(2) sin(pi X), s = Vc tau / (2 pi), has the closed form (Frýba 1972, ch. 1)
//     a(tau) = -(sqrt2/2) / (1 - W^2) [sin(W tau) - W sin(tau)],   W = Vc / 2,
// so the mid-span acceleration is sqrt2 a'' = -(1 / (1 - W^2)) [W sin(tau) - W^2 sin(W tau)]
// during the passage (tau in [0, pi / W]) and a free oscillation of amplitude
// sqrt2 sqrt(a_e^2 + a_e'^2) after it (w = 1: acceleration amplitude = displacement amplitude).
// Ours: the largest |y''| at mid-span, passage and free vibration, to 1e-3 (the passage samples
// are not refined: 256 steps a span resolve the mode to ~3e-4).
TEST(DeckAcceleration, SingleModeMatchesClosedForm) {
  for (double Vc : {0.5, 1.0, 1.5, 3.0}) {
    const double W = Vc / 2.0, T = kPi / W;
    auto acc = [&](double t) { return -(W * std::sin(t) - W * W * std::sin(W * t)) / (1.0 - W * W); };
    double ref = 0;
    for (int i = 0; i <= 200000; ++i) ref = std::max(ref, std::abs(acc(T * i / 200000.0)));
    const double c = -(std::sqrt(2.0) / 2.0) / (1.0 - W * W);
    const double ae = c * (std::sin(W * T) - W * std::sin(T));
    const double ve = c * (W * std::cos(W * T) - W * std::cos(T));
    ref = std::max(ref, std::sqrt(2.0) * std::hypot(ae, ve));
    PartialProblem p = point_force(1, 1, Vc);
    p.field = true;
    p.stations = 20;
    const PartialResult r = solve_partial(p);
    ASSERT_EQ(r.field.accel_midspan.size(), 1u);
    EXPECT_NEAR(r.field.accel_midspan[0], ref, 1e-3 * ref) << "Vc " << Vc;
    EXPECT_NEAR(r.field.deck_accel_max, ref, 1e-3 * ref) << "Vc " << Vc;  // mid-span governs
  }
}

// The same in the fully coupled solver's accumulator: without velocities there is no deck
// acceleration (NaN, never a number that misses the passage).
TEST(DeckAcceleration, WithoutVelocitiesIsNotComputed) {
  const BeamModes modes(2, 2);
  const ModalField field(modes, unit_stations(2, 4));
  FieldEnvelope env(field, 0.0);
  std::vector<double> a(2 * 3, 0.1), f(2 * 3, -0.2), rqs(3 * 3, 0.3);
  env.add_samples(a.data(), f.data(), rqs.data(), 3);
  const FieldResult r = env.result();
  EXPECT_TRUE(std::isnan(r.deck_accel_max));
  EXPECT_TRUE(std::isnan(r.accel_midspan[0]));
}

// EN 1990 A2.4.4.2.1 / EN 1991-2 6.4.6.3.3: modes up to max(cutoff, 1.5 f1, f3). Frequencies of a
// unit in f* (physics.md section 2): k = 1: 1, 4, 9, 16; k = 3: 1, 1.2815, 1.8712 (band 1),
// 4, 4.5586, 5.5926 (band 2, lambda = 2 pi, 6.7076, 7.4295).
TEST(ModeCutoff, CountsModesUpToTheCodesLimit) {
  EXPECT_EQ(modes_for_cutoff(1, 10.0, 50), 3);   // 1, 4, 9
  EXPECT_EQ(modes_for_cutoff(1, 0.5, 50), 3);    // f3 = 9 f* is always included
  EXPECT_EQ(modes_for_cutoff(1, 16.0, 50), 4);   // a mode exactly at the cutoff counts
  EXPECT_EQ(modes_for_cutoff(3, 1.0, 150), 3);   // max(1, 1.5, 1.8712): band 1
  EXPECT_EQ(modes_for_cutoff(3, 4.1, 150), 4);
  EXPECT_EQ(modes_for_cutoff(3, 5.0, 150), 5);
  EXPECT_NEAR(mode_cutoff_ratio(3, 1.0), std::pow(4.2975 / kPi, 2), 1e-4);
  EXPECT_NEAR(mode_cutoff_ratio(2, 1.0), 4.0, 1e-12);  // k = 2: f3 = 4 f* (band 2)
  EXPECT_THROW(modes_for_cutoff(1, 1e6, 50), std::invalid_argument);
  EXPECT_THROW(modes_for_cutoff(1, 0.0, 50), std::invalid_argument);
}

// phi_dyn: dynamic over quasi-static maxima of the same loads and modes. As Vc -> 0 the passage
// is quasi-static: the modal response tends to a_m = F_m / w_m^2 (the static solution of each
// modal equation) with an error of order Vc, so phi_dyn and phi_dyn_moment -> 1: within 1 % at
// Vc = 0.005 (damped, xi 0.05, so the entry transient dies out), within 5 % at Vc = 0.05.
// The static maximum itself is the beam's: one span, point load W at mid-span, W l^3 / (48 EI)
// = pi^4 / 96 y* (the modal series with 9 modes to 5e-4).
TEST(DynamicFactor, TendsToOneInTheQuasiStaticLimit) {
  for (const int k : {1, 3}) {
    for (const auto& [Vc, tol] : {std::pair{0.005, 0.01}, std::pair{0.05, 0.05}}) {
      PartialProblem p = point_force(k, 3 * k, Vc, 0.05);
      p.La = 0.3;
      p.Lp = 0.1;
      p.field = true;
      const PartialResult r = solve_partial(p);
      EXPECT_NEAR(r.field.phi_dyn, 1.0, tol) << "k " << k << " Vc " << Vc;
      EXPECT_NEAR(r.field.phi_dyn_moment, 1.0, tol) << "k " << k << " Vc " << Vc;
    }
  }
  PartialProblem p = point_force(1, 9, 0.01, 0.05);
  p.field = true;
  const PartialResult r = solve_partial(p);
  EXPECT_NEAR(r.field.deflection_static_max, std::pow(kPi, 4) / 96.0, 5e-4);
  // And a fast passage amplifies: at Vc = 1.5 (alpha 0.75) the one-mode factor is above 1.3.
  p = point_force(1, 1, 1.5);
  p.field = true;
  EXPECT_GT(solve_partial(p).field.phi_dyn, 1.3);
}

// Must show (issue 10): in the quasi-static limit the support reactions sum to the weight at every
// instant, and each is the continuous beam's static reaction (three-moment equation). Slow
// passage (Vc = 0.01, xi 0.05), 20 modes a span, two point loads W/2 on three spans; reactions by
// the mode-acceleration method (R = R_qs + sum_m r_jm (a_m - F_m / w_m^2); Craig & Kurdila,
// Fundamentals of Structural Dynamics, 2006, section 11.5): the dynamic remainder is of order
// Vc, so 1e-3 of W at every sample with both loads on the unit (equilibrium: sum R = W).
TEST(ModalField, ReactionsSumToTheWeightInTheQuasiStaticLimit) {
  const int k = 3;
  PartialProblem p = point_force(k, 20 * k, 0.01, 0.05);
  p.La = 0.4;
  p.field = true;
  p.histories = true;
  const PartialResult r = solve_partial(p);
  const StaticBeam beam(k);
  const std::size_t J = k + 1;
  ASSERT_EQ(r.passage_reactions.size(), r.passage_s.size() * J);
  long checked = 0;
  double worst_sum = 0, worst_each = 0;
  std::vector<double> Rf, Rr;
  for (std::size_t n = 0; n < r.passage_s.size(); ++n) {
    const double s = r.passage_s[n];
    if (s - p.La < 0.0 || s > k) continue;  // one load off the unit
    double sum = 0;
    beam.reactions(s, Rf);
    beam.reactions(s - p.La, Rr);
    for (std::size_t j = 0; j < J; ++j) {
      const double R = r.passage_reactions[n * J + j];
      sum += R;
      worst_each = std::max(worst_each, std::abs(R - 0.5 * (Rf[j] + Rr[j])));
    }
    worst_sum = std::max(worst_sum, std::abs(sum - 1.0));
    ++checked;
  }
  EXPECT_GT(checked, 500);
  EXPECT_LT(worst_sum, 1e-3);
  EXPECT_LT(worst_each, 1e-3);
}

// modes_up_to in a case: the mode count follows the span's frequency; with modes as well, or
// without a way to f* in Hz, the case fails naming the key.
TEST(ModeCutoff, JobKeyNeedsTheFrequencyScaleAndExcludesModes) {
  CaseSpec spec;
  spec.params = {{"k", 1.0}, {"Vc", 0.5}, {"modes_up_to", 30.0}};
  CaseResult r = run_case(spec);
  ASSERT_EQ(r.status, CaseStatus::Failed);
  EXPECT_NE(r.error.find("modes_up_to needs the span's first frequency"), std::string::npos) << r.error;
  // f* = pi / (2 l^2) sqrt(EI / rho a) = pi / 1800 * 1000 = 1.745 Hz (l = 30 m, EI = 1e10 N m^2,
  // rho a = 1e4 kg/m): 30 Hz = 17.2 f*, so the modes at 1, 4, 9 and 16 f*.
  const ParamSet span = {{"k", 1.0}, {"Vc", 0.5}, {"span_length", 30.0}, {"EI", 1e10},
                         {"mass_per_length", 1e4}, {"modes_up_to", 30.0}};
  spec.params = span;
  spec.params["modes"] = 2.0;
  r = run_case(spec);
  ASSERT_EQ(r.status, CaseStatus::Failed);
  EXPECT_NE(r.error.find("give modes or modes_up_to, not both"), std::string::npos) << r.error;
  spec.params = span;
  r = run_case(spec);
  ASSERT_EQ(r.status, CaseStatus::Done) << r.error;
  spec.params["modes"] = 4.0;
  spec.params.erase("modes_up_to");
  const CaseResult three = run_case(spec);
  spec.params["modes"] = 3.0;
  EXPECT_NE(run_case(spec).outputs.at("deck_accel_max"), three.outputs.at("deck_accel_max"));
  EXPECT_EQ(r.outputs.at("Ym"), three.outputs.at("Ym"));  // the same 3 modes, the same result
}

// The field is computed only when a field output is requested (the job's outputs:).
TEST(ModalField, NotComputedUnlessAsked) {
  CaseSpec spec;
  spec.params = {{"k", 2.0}, {"Vc", 0.5}};
  spec.outputs = {"Ym"};
  EXPECT_EQ(run_case(spec).outputs.count("phi_dyn"), 0u);
  spec.outputs = {"Ym", "phi_dyn"};
  EXPECT_EQ(run_case(spec).outputs.count("phi_dyn"), 1u);
}

}  // namespace
}  // namespace guideway
