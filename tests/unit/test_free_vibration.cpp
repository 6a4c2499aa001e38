// The extremes of the free vibration after the vehicle (modal_field.h free_vibration_extremes,
// FieldEnvelope::add_free_vibration) are the continuous extremes of the closed-form motion.
// Convergence study (issue 10, speed): brute force, every sample of the closed form at 4096 a
// period of the fastest mode, the largest sample refined by the parabola through its neighbours
// (a sinusoid's crest to (2 pi / 4096)^4 / 96 ~ 1e-13), against the engine's coarse sampling with
// Newton-refined crests: the two agree to 1e-9 relative (the engine's own error is ~1e-13 of the
// amplitude); the parabola through 32 samples a period it replaced was ~2e-5 low.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <numbers>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "guideway/beam_modes.h"
#include "guideway/modal_field.h"

namespace guideway {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kTwoPi = 2.0 * std::numbers::pi;

// Extremes of every row of C y(tau) over [0, T], brute force: `per_period` samples a period of the
// fastest mode, the closed form every 1024 samples and a rotation between, the largest and the
// smallest sample of each row refined by a parabola (merged into vmax, vmin).
void dense_extremes(const FreeVibration& fv, const Eigen::MatrixXd& C, double T, double per_period,
                    std::vector<double>& vmax, std::vector<double>& vmin) {
  const int nm = fv.size();
  double w_max = 0;
  for (int m = 0; m < nm; ++m) w_max = std::max(w_max, fv.omega(m));
  const long n = static_cast<long>(std::ceil(T * w_max * per_period / kTwoPi));
  const double h = T / static_cast<double>(n);
  const long R = C.rows();
  std::vector<double> best_hi(R, -kInf), best_lo(R, kInf);
  std::vector<std::complex<double>> z(nm), rot(nm);
  for (int m = 0; m < nm; ++m) rot[m] = std::exp(fv.exponent()[m] * h);
  // Three consecutive samples per row (a, b, c); a crest at b refines with a and c.
  std::vector<double> ya(R), yb(R), yc(R);
  std::vector<double> a(nm);
  auto row_values = [&](std::vector<double>& out) {
    for (long r = 0; r < R; ++r) {
      double v = 0;
      for (int m = 0; m < nm; ++m) v += C(r, m) * a[m];
      out[r] = v;
    }
  };
  auto parabola = [](double y0_, double y1_, double y2_) {
    const double curv = y0_ - 2.0 * y1_ + y2_;
    return curv != 0 ? y1_ - (y0_ - y2_) * (y0_ - y2_) / (8.0 * curv) : y1_;
  };
  for (long i = 0; i <= n; ++i) {
    if (i % 1024 == 0)
      for (int m = 0; m < nm; ++m) z[m] = fv.phasor()[m] * std::exp(fv.exponent()[m] * (static_cast<double>(i) * h));
    for (int m = 0; m < nm; ++m) a[m] = z[m].real(), z[m] *= rot[m];
    std::swap(ya, yb);
    std::swap(yb, yc);
    row_values(yc);
    for (long r = 0; r < R; ++r) {
      best_hi[r] = std::max(best_hi[r], yc[r]);  // every sample, the ends included
      best_lo[r] = std::min(best_lo[r], yc[r]);
      if (i >= 2) {  // a local crest at the middle sample, refined
        if (yb[r] >= ya[r] && yb[r] >= yc[r]) best_hi[r] = std::max(best_hi[r], parabola(ya[r], yb[r], yc[r]));
        if (yb[r] <= ya[r] && yb[r] <= yc[r]) best_lo[r] = std::min(best_lo[r], parabola(ya[r], yb[r], yc[r]));
      }
    }
  }
  for (long r = 0; r < R; ++r) {
    vmax[r] = std::max(vmax[r], best_hi[r]);
    vmin[r] = std::min(vmin[r], best_lo[r]);
  }
}

// An exit state of the size a passage leaves: a_m ~ 1 / w_m^2 (quasi-static), a_m' ~ 1 / w_m.
FreeVibration random_exit(const BeamModes& modes, double xi, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const int nm = modes.size();
  std::vector<double> w(nm), a0(nm), v0(nm);
  for (int m = 0; m < nm; ++m) {
    w[m] = modes.mode(m).frequency_ratio;
    a0[m] = u(rng) / (w[m] * w[m]);
    v0[m] = u(rng) / w[m];
  }
  return FreeVibration(w, xi, a0, v0);
}

// Every row's amplitude bound sum_m |C_rm| A_m (the scale of its extremes).
std::vector<double> row_bounds(const FreeVibration& fv, const Eigen::MatrixXd& C) {
  std::vector<double> b(C.rows(), 0.0);
  for (long r = 0; r < C.rows(); ++r)
    for (int m = 0; m < fv.size(); ++m) b[r] += std::abs(C(r, m)) * fv.amplitude(m);
  return b;
}

void expect_continuous_extremes(const FreeVibration& fv, const Eigen::MatrixXd& C, double T,
                                const std::vector<double>& in_max, const std::vector<double>& in_min,
                                const char* what) {
  std::vector<double> vmax = in_max, vmin = in_min, dmax = in_max, dmin = in_min;
  free_vibration_extremes(fv, C, T, 0.0, vmax, vmin);
  dense_extremes(fv, C, T, 4096.0, dmax, dmin);
  const std::vector<double> b = row_bounds(fv, C);
  for (long r = 0; r < C.rows(); ++r) {
    // 1e-9 relative, with a floor of 1e-12 of the row's amplitude for extremes near zero.
    const double tol_hi = 1e-9 * std::abs(dmax[r]) + 1e-12 * b[r];
    const double tol_lo = 1e-9 * std::abs(dmin[r]) + 1e-12 * b[r];
    EXPECT_NEAR(vmax[r], dmax[r], tol_hi) << what << " row " << r;
    EXPECT_NEAR(vmin[r], dmin[r], tol_lo) << what << " row " << r;
  }
}

// The field rows FieldEnvelope scans: deflection, moment at the stations, and the reactions.
Eigen::MatrixXd field_rows(const BeamModes& modes, int per_span) {
  const ModalField field(modes, unit_stations(modes.spans(), per_span));
  Eigen::MatrixXd C(2 * field.deflection().rows() + field.reaction().rows(), modes.size());
  C << field.deflection(), field.moment(), field.reaction();
  return C;
}

// The reference case of issue 10's speed target (k = 3, 3 modes, undamped: 50 periods of the
// slowest mode), the field at 20 stations a span and the reactions, no incoming extremes (the
// free vibration's own, as Ym_free) and incoming extremes at half the amplitude (as after a
// passage: rows that cannot beat them are skipped).
TEST(FreeVibrationExtremes, ReferenceCaseMatchesDenseSampling) {
  std::mt19937 rng(20261215);
  const BeamModes modes(3, 3);
  const FreeVibration fv = random_exit(modes, 0.0, rng);
  const Eigen::MatrixXd C = field_rows(modes, 20);
  const double T = 50.0 * kTwoPi / modes.mode(0).frequency_ratio;
  const std::vector<double> none_max(C.rows(), -kInf), none_min(C.rows(), kInf);
  expect_continuous_extremes(fv, C, T, none_max, none_min, "own");
  std::vector<double> half_max = row_bounds(fv, C), half_min(C.rows());
  for (long r = 0; r < C.rows(); ++r) half_max[r] *= 0.5, half_min[r] = -0.7 * half_max[r];
  expect_continuous_extremes(fv, C, T, half_max, half_min, "after a passage");
  // The deck acceleration: the modal accelerations' own free vibration.
  const FreeVibration acc = free_accelerations(fv);
  const ModalField field(modes, unit_stations(3, 20));
  expect_continuous_extremes(acc, field.deflection(), T, none_max, none_min, "acceleration");
}

// Random cases over the report's range: k 1-5, modes 1-12, undamped and xi = 0.02; the duration
// is that of the engine's rule (free_vibration_duration: 1 % decay, at most 50 periods of the
// slowest mode) but at most 60 periods of the fastest (the brute force's cost).
TEST(FreeVibrationExtremes, RandomCasesMatchDenseSampling) {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> spans(1, 5), count(1, 12);
  for (int c = 0; c < 10; ++c) {
    const int k = spans(rng), nm = count(rng);
    const double xi = c % 2 == 0 ? 0.0 : 0.02;
    const BeamModes modes(k, nm);
    const FreeVibration fv = random_exit(modes, xi, rng);
    const Eigen::MatrixXd C = field_rows(modes, 4);
    double w_max = 0;
    for (int m = 0; m < nm; ++m) w_max = std::max(w_max, fv.omega(m));
    const ModalField field(modes, unit_stations(k, 4));
    double passage_max = 0;
    for (double b : row_bounds(fv, field.deflection())) passage_max = std::max(passage_max, b);
    const double T = std::min(free_vibration_duration(fv, field.deflection(), passage_max, std::nullopt),
                              60.0 * kTwoPi / w_max);
    ASSERT_GT(T, 0.0);
    const std::vector<double> none_max(C.rows(), -kInf), none_min(C.rows(), kInf);
    const std::string what = "k " + std::to_string(k) + " modes " + std::to_string(nm) + " xi " + std::to_string(xi);
    expect_continuous_extremes(fv, C, T, none_max, none_min, what.c_str());
  }
}

// A long free vibration (67,200 coarse samples in 2,100 blocks, as an undamped unit of high modes
// gives): its phasors run by rotation from block to block and restart from the closed form every
// 16 blocks, so their rounding stays bounded: the same continuous extremes.
TEST(FreeVibrationExtremes, LongFreeVibrationsScanBlockByBlock) {
  std::mt19937 rng(11);
  const BeamModes modes(1, 2);  // w = 1, 4
  const FreeVibration fv = random_exit(modes, 0.0, rng);
  const ModalField field(modes, unit_stations(1, 8));
  const Eigen::MatrixXd C = field.deflection().middleRows(1, 2);  // X = 1/8, 1/4: both modes
  const double T = 2100.0 * kTwoPi;  // 2100 x 4 x 8 = 67,200 coarse samples
  const std::vector<double> none_max(C.rows(), -kInf), none_min(C.rows(), kInf);
  expect_continuous_extremes(fv, C, T, none_max, none_min, "long");
}

// Maxima that count in magnitude only (Ym_free over the spans, Ym_span against the passage):
// free_vibration_magnitudes skips what cannot matter; the group's largest |y| and every
// max(floor, |y_r|) must be those of the exact per-row extremes (to rounding: 1e-13 relative).
TEST(FreeVibrationExtremes, MagnitudesAgainstAFloorAreThoseOfTheExtremes) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int c = 0; c < 8; ++c) {
    const int k = 1 + c % 5, nm = 2 + c;
    const BeamModes modes(k, nm);
    const FreeVibration fv = random_exit(modes, c % 2 == 0 ? 0.0 : 0.02, rng);
    Eigen::MatrixXd C(2 * k, nm);  // mid-span deflection and moment, as the solvers' rows
    for (int i = 0; i < k; ++i)
      for (int m = 0; m < nm; ++m) {
        C(i, m) = modes.shape(m, i + 0.5);
        C(k + i, m) = -modes.curvature(m, i + 0.5) / (std::numbers::pi * std::numbers::pi);
      }
    const double T = 20.0 * kTwoPi / modes.mode(0).frequency_ratio;
    std::vector<double> emax(2 * k, -kInf), emin(2 * k, kInf);
    free_vibration_extremes(fv, C, T, 0.0, emax, emin);
    // Floors from below the free vibration to above it (a passage that governs some spans).
    std::vector<double> floor(2 * k);
    for (int r = 0; r < 2 * k; ++r) floor[r] = 2.0 * u(rng) * std::max(emax[r], -emin[r]);
    std::vector<double> fmax, fmin;
    free_vibration_magnitudes(fv, C, T, k, floor, fmax, fmin);
    for (int g = 0; g < 2; ++g) {
      double exact = 0, got = 0;
      for (int r = g * k; r < (g + 1) * k; ++r) {
        exact = std::max({exact, emax[r], -emin[r]});
        got = std::max({got, fmax[r], -fmin[r]});
        EXPECT_NEAR(std::max({floor[r], fmax[r], -fmin[r]}), std::max({floor[r], emax[r], -emin[r]}),
                    1e-13 * std::max(floor[r], exact))
            << "case " << c << " row " << r;
      }
      EXPECT_NEAR(got, exact, 1e-13 * exact) << "case " << c << " group " << g;
    }
  }
}

// One frequency (one mode): the closed form, Re(D e^{s tau}) at its first crest: |D| undamped
// once a period has passed, and for a damped mode the first crest's e^{-xi w tau} |D| cos(...).
TEST(FreeVibrationExtremes, OneModeIsItsFirstCrest) {
  for (double xi : {0.0, 0.05}) {
    const double a0 = 0.3, v0 = -0.8, w = 1.7;
    const FreeVibration fv({w}, xi, {a0}, {v0});
    Eigen::MatrixXd C(1, 1);
    C(0, 0) = 1.0;
    std::vector<double> vmax{-kInf}, vmin{kInf};
    free_vibration_extremes(fv, C, 3.0 * kTwoPi / w, 0.0, vmax, vmin);
    std::vector<double> dmax{-kInf}, dmin{kInf};
    dense_extremes(fv, C, 3.0 * kTwoPi / w, 4096.0, dmax, dmin);
    // The brute force's parabola is itself ~1e-11 off a damped crest (its curvature changes).
    EXPECT_NEAR(vmax[0], dmax[0], 1e-10) << xi;
    EXPECT_NEAR(vmin[0], dmin[0], 1e-10) << xi;
    if (xi == 0) {  // undamped: the amplitude sqrt(a0^2 + (v0 / w)^2)
      EXPECT_NEAR(vmax[0], std::hypot(a0, v0 / w), 1e-14);
      EXPECT_NEAR(vmin[0], -std::hypot(a0, v0 / w), 1e-14);
    }
  }
}

}  // namespace
}  // namespace guideway
