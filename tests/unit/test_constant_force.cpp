// The partially coupled (constant force) solver against the report's numbers and closed forms.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "csv.h"
#include "guideway/constant_force.h"
#include "reference_problems.h"

namespace guideway {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kStaticManyModes = kPi * kPi * kPi * kPi / 96.0;  // W l^3 / 48 EI in units of y*

// Frýba's series for a point force crossing a simply supported span (undamped or damped), each
// mode solved in closed form from rest, evaluated on a fine time grid: an independent reference.
double fryba_peak(double Vc, double xi, int modes) {
  const double tau_end = 2.0 * kPi / Vc;
  const int samples = 40000;
  double peak = 0;
  for (int n = 0; n <= samples; ++n) {
    const double tau = tau_end * n / samples;
    double y = 0;
    for (int j = 1; j <= modes; j += 2) {  // even modes vanish at mid-span
      const double w = static_cast<double>(j * j), nu = j * Vc / 2.0, A = -std::sqrt(2.0) / 2.0;
      const double a = w * w - nu * nu, b = 2.0 * xi * w * nu;
      const double C = A * a / (a * a + b * b), D = -A * b / (a * a + b * b);
      const double wd = w * std::sqrt(1.0 - xi * xi);
      const double E = -D, F = (xi * w * E - C * nu) / wd;
      const double alpha = C * std::sin(nu * tau) + D * std::cos(nu * tau) +
                           std::exp(-xi * w * tau) * (E * std::cos(wd * tau) + F * std::sin(wd * tau));
      y += alpha * std::sqrt(2.0) * std::sin(j * kPi / 2.0);
    }
    peak = std::max(peak, std::abs(y));
  }
  return peak;
}

using guideway::testing::point_force;  // reference_problems.h

// Passage maxima (Ym_passage: while the force is on the span), as the references are.
// physics.md section 7: Frýba, all modes, undamped: peak 1.757 at Vc ~ 1.24, within 0.5 %.
TEST(ConstantForce, FrybaUndampedPeak) {
  const PartialResult r = solve_partial(point_force(1, 25, 1.24));
  EXPECT_NEAR(r.Ym_passage, 1.757, 0.005 * 1.757);
  EXPECT_NEAR(r.Ym_passage, fryba_peak(1.24, 0.0, 25), 1e-3);
  // pi/2 at Vc = 2, reached as the force leaves the span.
  EXPECT_NEAR(solve_partial(point_force(1, 25, 2.0)).Ym_passage, kPi / 2, 1e-3);
}

// A damped point of the closed form (xi_m = 0.05 and 0.1 at two speeds), to 0.1 %.
TEST(ConstantForce, FrybaDampedPoints) {
  for (double Vc : {0.8, 1.5}) {
    for (double xi : {0.05, 0.1}) {
      const double ref = fryba_peak(Vc, xi, 25);
      EXPECT_NEAR(solve_partial(point_force(1, 25, Vc, xi)).Ym_passage, ref, 1e-3 * ref) << Vc << " " << xi;
    }
  }
}

// Static limits (Vc -> 0, many modes), physics.md section 7: single span 1, three-span end span
// 0.700 and centre span 0.550 in units of W l^3 / 48 EI; within 1 %.
TEST(ConstantForce, StaticLimits) {
  const PartialResult one = solve_partial(point_force(1, 30, 0.001));
  EXPECT_NEAR(one.Ym_passage / kStaticManyModes, 1.0, 0.01);
  const PartialResult three = solve_partial(point_force(3, 30, 0.001));
  EXPECT_NEAR(three.Ym_span_passage[0] / kStaticManyModes, 0.700, 0.007);
  EXPECT_NEAR(three.Ym_span_passage[2] / kStaticManyModes, 0.700, 0.007);
  EXPECT_NEAR(three.Ym_span_passage[1] / kStaticManyModes, 0.550, 0.0055);
  // Static mid-span moment of a single span, W l / 4 = (pi^2 / 8) in units of 2 W l / pi^2; the
  // modal series of the moment converges like 1/m^2, so 30 modes are good to about 1 %.
  EXPECT_NEAR(one.Mtm_passage, kPi * kPi / 8.0, 0.015 * kPi * kPi / 8.0);
}

// Report Fig. 3.1 (k modes): single span quasi-static ~1.0 and 1.76 at Vc = 1.33; three spans
// ~0.70 quasi-static. The report's multispan resonance peaks (2.6 for three spans) are quoted in
// its summary for span damping 0.02 as 3.7 times the quasi-static value.
TEST(ConstantForce, ReportFigure31Points) {
  EXPECT_NEAR(solve_partial(point_force(1, 1, 0.05)).Ym_passage, 1.0, 0.03);
  EXPECT_NEAR(solve_partial(point_force(1, 1, 1.33)).Ym_passage, 1.764, 0.005);
  const double quasi_static = solve_partial(point_force(3, 3, 0.01)).Ym_passage;
  EXPECT_NEAR(quasi_static, 0.70, 0.02);
  double peak = 0, at = 0;
  for (double Vc = 1.5; Vc <= 2.5; Vc += 0.02) {
    const double y = solve_partial(point_force(3, 3, Vc, 0.02)).Ym_passage;
    if (y > peak) peak = y, at = Vc;
  }
  EXPECT_NEAR(peak / quasi_static, 3.7, 0.1);
  EXPECT_NEAR(peak, 2.6, 0.1);
  EXPECT_GT(at, 1.7);
  EXPECT_LT(at, 2.1);
}

// Report Figs. 3.4-3.7, Vc < 0.4: pads of 50 % and 100 % of the span reduce Y_m to 80 % and 60 %
// (single span) and 85 % and 57 % (three spans) of the point-force value. The report reads these
// off its plots to the nearest 5 %, hence the 0.04 tolerance on the ratio.
TEST(ConstantForce, PadReductions) {
  struct Case { int k; double Lp, ratio; };
  for (const Case c : {Case{1, 0.5, 0.80}, Case{1, 1.0, 0.60}, Case{3, 0.5, 0.85}, Case{3, 1.0, 0.57}}) {
    PartialProblem p = point_force(c.k, c.k, 0.2);
    const double base = solve_partial(p).Ym_passage;
    p.Lp = c.Lp;
    EXPECT_NEAR(solve_partial(p).Ym_passage / base, c.ratio, 0.04) << "k=" << c.k << " Lp=" << c.Lp;
  }
}

PartialProblem step2_problem() {
  PartialProblem p;
  p.k = 3;
  p.Vc = 0.66;
  p.La = 0.5;
  p.Lp = 0.3;
  p.harmonics = 6;
  // Omega = f*/fv with Vc = v/(l f*): Omega = (v / (l fv)) / Vc, v = 150 mph = 220 ft/s, l = 100 ft.
  p.Omega = (220.0 / 100.0 / 2.0) / 0.66;
  p.vehicle = {10.0, 0.0, 1.0, 0.25};
  return p;
}

// Appendix F (Table F.3) coefficients, each within 0.01 absolute (the report prints 3 decimals
// read from its program's output).
TEST(ConstantForce, AppendixFCoefficients) {
  const auto table = testing::read_csv(testing::data_path("report_appendix_f_vc066.csv"));
  const PartialResult r = solve_partial(step2_problem());
  ASSERT_EQ(table.rows.size(), 6u);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(r.af[i], table.number(i, "af"), 0.01) << "harmonic " << i + 1;
    EXPECT_NEAR(r.bf[i], table.number(i, "bf"), 0.01) << "harmonic " << i + 1;
    EXPECT_NEAR(r.ar[i], table.number(i, "ar"), 0.01) << "harmonic " << i + 1;
    EXPECT_NEAR(r.br[i], table.number(i, "br"), 0.01) << "harmonic " << i + 1;
  }
}

// Step 3 rms accelerations: every entry within 0.01 absolute, the dominant one (harmonic 3, rear)
// within 5 %; frequency ratios as tabulated.
TEST(ConstantForce, Step3RmsAccelerations) {
  const auto table = testing::read_csv(testing::data_path("report_step3_rms.csv"));
  const PartialResult r = solve_partial(step2_problem());
  for (std::size_t i = 0; i < 6; ++i) {
    // The report prints w_hat truncated to two decimals (1.4667 as 1.46).
    EXPECT_NEAR(r.freq_ratio[i], table.number(i, "w_hat"), 0.01);
    EXPECT_NEAR(r.rms_front[i], table.number(i, "rms_front"), 0.01) << "harmonic " << i + 1;
    EXPECT_NEAR(r.rms_rear[i], table.number(i, "rms_rear"), 0.01) << "harmonic " << i + 1;
  }
  const auto dominant = std::max_element(r.rms_rear.begin(), r.rms_rear.end()) - r.rms_rear.begin();
  EXPECT_EQ(dominant, 2);
  EXPECT_NEAR(r.rms_rear[2], 0.3870, 0.05 * 0.3870);
}

// Convergence study: halving the step changes every output by less than 1e-4.
TEST(ConstantForce, StepConvergence) {
  for (PartialProblem p : {step2_problem(), point_force(1, 3, 1.24), point_force(3, 6, 1.9, 0.02)}) {
    p.Omega = 1.7;
    p.M = 0.2;
    p.vehicle.Mu = 0.1;
    p.camber = 0.3;
    p.steps_per_span = 256;
    const PartialResult a = solve_partial(p);
    p.steps_per_span = 512;
    const PartialResult b = solve_partial(p);
    EXPECT_NEAR(a.Ym, b.Ym, 1e-4);
    EXPECT_NEAR(a.Mtm, b.Mtm, 1e-4);
    EXPECT_NEAR(a.Ym_passage, b.Ym_passage, 1e-4);
    EXPECT_NEAR(a.Mtm_passage, b.Mtm_passage, 1e-4);
    EXPECT_NEAR(a.Yof_max, b.Yof_max, 1e-4);
    EXPECT_NEAR(a.Yor_max, b.Yor_max, 1e-4);
    EXPECT_NEAR(a.peak_accel_front, b.peak_accel_front, 1e-4);
    EXPECT_NEAR(a.peak_accel_rear, b.peak_accel_rear, 1e-4);
    EXPECT_NEAR(a.force_variation, b.force_variation, 1e-4);
    for (std::size_t i = 0; i < a.af.size(); ++i) {
      EXPECT_NEAR(a.af[i], b.af[i], 1e-4);
      EXPECT_NEAR(a.bf[i], b.bf[i], 1e-4);
      EXPECT_NEAR(a.ar[i], b.ar[i], 1e-4);
      EXPECT_NEAR(a.br[i], b.br[i], 1e-4);
      EXPECT_NEAR(a.rms_front[i], b.rms_front[i], 1e-4);
      EXPECT_NEAR(a.rms_rear[i], b.rms_rear[i], 1e-4);
    }
  }
}

// Camber alone on a span too stiff to matter shows up exactly in the coefficients: the cosine
// camber (1 - cos 2 pi X)/2 per span has, over a k-span period, a k-th harmonic of -camber/2.
TEST(ConstantForce, CamberEntersTheSuspensionDeflections) {
  PartialProblem p = step2_problem();
  const PartialResult flat = solve_partial(p);
  p.camber = 0.4;
  const PartialResult cambered = solve_partial(p);
  for (std::size_t i = 0; i < flat.af.size(); ++i) {
    const double expected = (i + 1 == 3) ? -0.2 : 0.0;
    EXPECT_NEAR(cambered.af[i] - flat.af[i], expected, 1e-9) << i;
  }
  EXPECT_NEAR(cambered.af0 - flat.af0, 0.2, 1e-9);
}

// The rear-pad frame (seed eqs. 3.10-3.14) is the common frame shifted by La.
TEST(ConstantForce, RearPadFrameIsAPhaseShift) {
  PartialProblem p = step2_problem();
  const PartialResult common = solve_partial(p);
  p.frame = FourierFrame::RearPad;
  const PartialResult rear = solve_partial(p);
  for (std::size_t i = 0; i < common.ar.size(); ++i) {
    EXPECT_NEAR(std::hypot(common.ar[i], common.br[i]), std::hypot(rear.ar[i], rear.br[i]), 1e-12);
    EXPECT_NEAR(common.rms_rear[i], rear.rms_rear[i], 1e-12);  // physics does not depend on frame
  }
}

TEST(ConstantForce, RejectsInvalidProblems) {
  PartialProblem p = step2_problem();
  p.Vc = 0;
  EXPECT_THROW(solve_partial(p), std::invalid_argument);
  p = step2_problem();
  p.Lp = -0.1;
  EXPECT_THROW(solve_partial(p), std::invalid_argument);
  p = step2_problem();
  p.vehicle.K = 0;
  EXPECT_THROW(solve_partial(p), std::invalid_argument);
}

}  // namespace
}  // namespace guideway
