// Independent checks written to kill mutants that the rest of the suite let through (issue 12,
// item 10): each reference here is computed by a separate implementation in the test, not by the
// solver's own code path.
//   * The rear-pad Fourier frame (frame: rear) against the common-frame rear-pad history shifted
//     by La by hand, coefficient by coefficient (the frame-invariant magnitudes alone cannot tell a
//     rotation by +theta from one by -theta).
//   * Span damping xi_m > 0 in the partially coupled solver against a Duhamel (convolution)
//     solution of each modal equation, and in the fully coupled solver against the partially
//     coupled one for a light vehicle (M -> 0), at the audit's point k = 3, Vc = 1.9, xi_m = 0.05.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <numbers>
#include <vector>

#include "guideway/beam_modes.h"
#include "guideway/constant_force.h"
#include "guideway/coupled.h"
#include "reference_problems.h"

namespace guideway {
namespace {

constexpr double kPi = std::numbers::pi;

double max_abs(const std::vector<double>& v) {
  double m = 0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}

// Seed Appendix F / Step 2 geometry (La = 0.5, Lp = 0.3, k = 3), and a second one with an
// attachment length that is no simple fraction of the unit, so that no harmonic's rotation is a
// multiple of pi/2 (where a sign error in one term could hide).
PartialProblem rear_frame_problem(int k, double Vc, double La, double Lp) {
  PartialProblem p;
  p.k = k;
  p.Vc = Vc;
  p.La = La;
  p.Lp = Lp;
  p.harmonics = 2 * k + 2;
  p.Omega = 1.67;
  p.vehicle = {10.0, 0.0, 1.0, 0.25};
  p.histories = true;
  return p;
}

// Seed eqs. 3.10-3.14: in the rear-pad frame the rear series is written in the rear pad's own
// position s_r = s - La, Y_r(s) = ar0 + sum_i ar_i cos(2 pi i s_r / k) + br_i sin(2 pi i s_r / k).
// Reference: the Fourier sums taken directly over s_r on the history grid (a separate
// discretisation of the same integral, no rotation formula). Tolerance 1e-9 of the largest
// coefficient: both are exact discrete sums of the same samples up to rounding.
TEST(IndependentChecks, RearPadFrameMatchesHandShiftedSeries) {
  struct Geometry { int k; double Vc, La, Lp; };
  for (const Geometry g : {Geometry{3, 0.66, 0.5, 0.3}, Geometry{2, 1.3, 0.37, 0.2},
                           Geometry{1, 0.8, 0.61, 0.0}}) {
    PartialProblem p = rear_frame_problem(g.k, g.Vc, g.La, g.Lp);
    const PartialResult common = solve_partial(p);
    p.frame = FourierFrame::RearPad;
    const PartialResult rear = solve_partial(p);
    const std::size_t n = common.s.size();
    ASSERT_EQ(common.Yor.size(), n);
    const int H = p.harmonics;
    std::vector<double> a(H), b(H);
    for (int i = 1; i <= H; ++i) {
      double sa = 0, sb = 0;
      for (std::size_t j = 0; j < n; ++j) {
        const double th = 2.0 * kPi * i * (common.s[j] - g.La) / g.k;
        sa += common.Yor[j] * std::cos(th);
        sb += common.Yor[j] * std::sin(th);
      }
      a[i - 1] = 2.0 * sa / static_cast<double>(n);
      b[i - 1] = 2.0 * sb / static_cast<double>(n);
    }
    const double ref = std::max(max_abs(a), max_abs(b));
    ASSERT_GT(ref, 1e-3);  // a real response, not a vanishing one
    for (int i = 0; i < H; ++i) {
      EXPECT_NEAR(rear.ar[i], a[i], 1e-9 * ref) << "k=" << g.k << " harmonic " << i + 1;
      EXPECT_NEAR(rear.br[i], b[i], 1e-9 * ref) << "k=" << g.k << " harmonic " << i + 1;
    }
    // The front-pad series and the mean are not touched by the frame.
    EXPECT_EQ(rear.af, common.af);
    EXPECT_EQ(rear.bf, common.bf);
    EXPECT_EQ(rear.ar0, common.ar0);
  }
}

// Appendix F geometry, harmonic 1: the audit's mutant (rotation the wrong way) moved ar[0] from
// -0.059 to +0.019. Against the hand-shifted sum above this is a gross error; here the sign of the
// rotation is also checked on its own: rotating the rear-frame coefficients back by +theta must
// give the common-frame ones.
TEST(IndependentChecks, RearPadFrameRotatesByPlusTwoPiILaOverK) {
  PartialProblem p = rear_frame_problem(3, 0.66, 0.5, 0.3);
  const PartialResult common = solve_partial(p);
  p.frame = FourierFrame::RearPad;
  const PartialResult rear = solve_partial(p);
  for (int i = 1; i <= p.harmonics; ++i) {
    // Y_r = Re(c e^{-j phi}) with c = a + j b and phi the phase in the frame; shifting the origin by
    // La multiplies the common-frame c by e^{-j theta}, theta = 2 pi i La / k.
    const std::complex<double> c_common(common.ar[i - 1], common.br[i - 1]);
    const std::complex<double> c_rear(rear.ar[i - 1], rear.br[i - 1]);
    const std::complex<double> back = c_rear * std::polar(1.0, 2.0 * kPi * i * p.La / p.k);
    EXPECT_NEAR(back.real(), c_common.real(), 1e-12) << "harmonic " << i;
    EXPECT_NEAR(back.imag(), c_common.imag(), 1e-12) << "harmonic " << i;
  }
}

// Duhamel reference for one k-span unit under two point forces W/2 (Lp = 0) with span damping:
// each mode a'' + 2 xi w a' + w^2 a = f(tau), f = -1/4 [phi(X_f) + phi(X_f - La)], from rest,
// a(tau) = Im(e^{lambda tau} int_0^tau e^{-lambda sigma} f dsigma) / w_d, lambda = -xi w + j w_d,
// integrated by the trapezoidal rule on a grid `refine` times finer than the solver's, advanced
// by the exact factor e^{lambda dtau} (so no growing exponential). Returns the mid-span deflection
// of every span (span-major) at the solver's grid points s = n / steps_per_span, n = 0..points-1.
std::vector<double> duhamel_midspan(const PartialProblem& p, long points, int refine) {
  const BeamModes modes(p.k, p.modes > 0 ? p.modes : p.k);
  const int nm = modes.size();
  const double h = 1.0 / (p.steps_per_span * refine);
  const double dtau = 2.0 * kPi * h / p.Vc;
  const long fine = (points - 1) * refine + 1;
  std::vector<double> out(static_cast<std::size_t>(p.k) * points, 0.0);
  for (int m = 0; m < nm; ++m) {
    const double w = modes.mode(m).frequency_ratio, wd = w * std::sqrt(1.0 - p.xi_m * p.xi_m);
    const std::complex<double> lam(-p.xi_m * w, wd), step = std::exp(lam * dtau);
    auto force = [&](long n) {
      const double s = static_cast<double>(n) * h;
      return -0.25 * (modes.shape(m, s) + modes.shape(m, s - p.La));
    };
    std::vector<double> mid(p.k);
    for (int i = 0; i < p.k; ++i) mid[i] = modes.shape(m, i + 0.5);
    std::complex<double> J(0.0, 0.0);  // e^{lambda tau_n} int_0^{tau_n} e^{-lambda sigma} f
    double f_prev = force(0);
    for (long n = 1; n < fine; ++n) {
      const double f = force(n);
      J = step * J + 0.5 * dtau * (step * f_prev + f);
      f_prev = f;
      if (n % refine == 0) {
        const double a = J.imag() / wd;
        const long q = n / refine;
        for (int i = 0; i < p.k; ++i) out[static_cast<std::size_t>(i) * points + q] += a * mid[i];
      }
    }
  }
  return out;
}

// Partially coupled solver with xi_m > 0 on a three-span unit (the existing Frýba check covers a
// single span): mid-span deflection histories within 2e-4 of the largest deflection (the
// trapezoidal reference with 16x finer steps is good to about 1e-5; the solver's first-order hold
// at 256 steps per span to about 1e-5: its step convergence test), and Ym within 0.1 %.
TEST(IndependentChecks, PartialDampedThreeSpansMatchesDuhamelSeries) {
  for (double xi : {0.05, 0.1}) {
    PartialProblem p;
    p.k = 3;
    p.Vc = 1.9;
    p.La = 0.5;
    p.xi_m = xi;
    p.histories = true;
    const PartialResult r = solve_partial(p);
    const long points = static_cast<long>(r.passage_s.size());
    ASSERT_EQ(r.passage_s.front(), 0.0);  // Lp = 0: the passage starts at s = 0
    const std::vector<double> ref = duhamel_midspan(p, points, 16);
    const double peak = max_abs(ref);
    ASSERT_EQ(r.midspan_deflection.size(), ref.size());
    double worst = 0;
    for (std::size_t j = 0; j < ref.size(); ++j)
      worst = std::max(worst, std::abs(r.midspan_deflection[j] - ref[j]));
    EXPECT_LT(worst, 2e-4 * peak) << "xi " << xi;
    EXPECT_NEAR(r.Ym, peak, 1e-3 * peak) << "xi " << xi;
  }
}

// The damping matters at this point (so the checks above and below can see a damping error):
// xi_m = 0.05 lowers Ym by more than 5 % against xi_m = 0.025 (the audit's mutant moved Ym 10.7 %).
TEST(IndependentChecks, DampingIsVisibleAtTheAuditPoint) {
  PartialProblem p;
  p.k = 3;
  p.Vc = 1.9;
  p.La = 0.5;
  p.Lp = 0.3;
  p.xi_m = 0.05;
  const double full = solve_partial(p).Ym;
  p.xi_m = 0.025;
  const double half = solve_partial(p).Ym;
  EXPECT_GT(half, 1.05 * full);
}

// Fully coupled solver with span damping: a light vehicle (M = 1e-5, force variation < 1e-3)
// must reproduce the partially coupled model (physics.md section 5), here with xi_m > 0, which no
// other coupled test uses. Tolerance 0.5 % as in the undamped LightVehicle test (issue 3).
TEST(IndependentChecks, CoupledLightVehicleWithSpanDampingMatchesPartial) {
  struct Point { int k; double Vc, xi; };
  for (const Point pt : {Point{3, 1.9, 0.05}, Point{1, 1.2, 0.1}, Point{3, 1.0, 0.02}}) {
    CoupledProblem c;
    c.k = pt.k;
    c.Vc = pt.Vc;
    c.La = 0.5;
    c.Lp = 0.3;
    c.xi_m = pt.xi;
    c.Omega = 2.2;
    c.M = 1e-5;
    c.vehicle = {10.0, 0.0, 1.0, 0.25};
    const CoupledResult r = solve_coupled(c);
    ASSERT_TRUE(r.converged) << r.message;
    EXPECT_LT(r.force_variation, 1e-3);
    const PartialResult s = solve_partial(testing::partial_of(c));  // reference_problems.h
    EXPECT_NEAR(r.Ym, s.Ym, 0.005 * s.Ym) << pt.k << " " << pt.Vc << " " << pt.xi;
    EXPECT_NEAR(r.Mtm, s.Mtm, 0.005 * s.Mtm) << pt.k << " " << pt.Vc << " " << pt.xi;
    EXPECT_NEAR(r.Yof_max, s.Yof_max, 0.005 * std::abs(s.Yof_max));
    EXPECT_NEAR(r.Yor_max, s.Yor_max, 0.005 * std::abs(s.Yor_max));
    const double ref = std::max(max_abs(s.af), max_abs(s.ar));
    for (std::size_t i = 0; i < s.af.size(); ++i) {
      EXPECT_NEAR(r.af[i], s.af[i], 0.005 * ref) << "harmonic " << i + 1;
      EXPECT_NEAR(r.ar[i], s.ar[i], 0.005 * ref) << "harmonic " << i + 1;
    }
  }
}

}  // namespace
}  // namespace guideway
