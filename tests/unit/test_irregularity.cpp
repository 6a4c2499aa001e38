// Random guideway irregularity (irregularity.h, issue 15): spectra, the ISO 2631-1 W_k weighting,
// the spectral integrals of the body accelerations and the seeded realisation.
#include "guideway/irregularity.h"

#include <gtest/gtest.h>

#include <cstdio>
#include "guideway/coupled.h"

#include <cmath>
#include <numbers>

#include "csv.h"

namespace guideway {
namespace {

constexpr double kPi = std::numbers::pi;

// ISO 2631-1:1997 Table 3 (W_k column, tests/data/iso2631_1_wk.csv): the standard's filter
// formulas reproduce the tabulated factors to their printed 3 digits; 1 % is the bound.
TEST(Irregularity, WkWeightingMatchesIsoTable) {
  const auto t = testing::read_csv(testing::data_path("iso2631_1_wk.csv"));
  ASSERT_EQ(t.rows.size(), 5u);
  for (std::size_t i = 0; i < t.rows.size(); ++i) {
    const double f = t.number(i, "frequency_hz"), expected = t.number(i, "wk_x1000") / 1000.0;
    EXPECT_NEAR(wk_weight(f), expected, 0.01 * expected) << "at " << f << " Hz";
  }
}

// Closed form of the German spectrum's band variance: partial fractions,
// A Oc^2 / (Oc^2 - Or^2) [atan(O/Or)/Or - atan(O/Oc)/Oc] between the band's ends.
TEST(Irregularity, GermanSpectrumVarianceMatchesClosedForm) {
  for (const char* name : {"german-low", "german-high"}) {
    RoughnessSpectrum s = german_spectrum(name);
    auto F = [&](double O) {
      return s.A * s.Omega_c * s.Omega_c / (s.Omega_c * s.Omega_c - s.Omega_r * s.Omega_r) *
             (std::atan(O / s.Omega_r) / s.Omega_r - std::atan(O / s.Omega_c) / s.Omega_c);
    };
    const double exact = F(2 * kPi / 1.0) - F(2 * kPi / 100.0);
    EXPECT_NEAR(s.variance(), exact, 1e-9 * exact) << name;
  }
  // scale multiplies S; scale 0 is no roughness.
  RoughnessSpectrum s = german_spectrum("german-low");
  const double v1 = s.variance();
  s.scale = 4;
  EXPECT_NEAR(s.variance(), 4 * v1, 1e-12 * v1);
  s.scale = 0;
  EXPECT_EQ(s.variance(), 0.0);
  EXPECT_THROW(german_spectrum("fra-6"), std::invalid_argument);
}

// Log-log interpolation is exact for a power law: S = c Omega^-3 from a two-row table.
TEST(Irregularity, TableInterpolatesLogLog) {
  RoughnessSpectrum s;
  const double c = 2e-7;
  s.table = {{0.01, c / 1e-6}, {10.0, c / 1e3}};
  EXPECT_NEAR(s.density(0.5), c / 0.125, 1e-12 * c / 0.125);
  // Variance c/2 (O_lo^-2 - O_hi^-2) over 1..100 m.
  const double lo = 2 * kPi / 100, hi = 2 * kPi;
  EXPECT_NEAR(s.variance(), c / 2 * (1 / (lo * lo) - 1 / (hi * hi)), 1e-8 * s.variance());
}

RandomVehicle table_4_4_vehicle() {
  RandomVehicle v;  // seed Table 4.3: f_v 2 Hz, xi_v 0.25, K 10, M_u 0, I_v 1, 150 mph, l_a 50 ft
  v.fv = 2.0;
  v.speed = 150 * 0.44704;
  v.l_a = 50 * 0.3048;
  return v;
}

// An independent quadrature (composite Simpson in Omega on 400000 panels, no Boost) of
// |H|^2 S over the band agrees with the adaptive integral to 0.01 % (the issue asks 0.1 %).
TEST(Irregularity, SpectralIntegralMatchesIndependentQuadrature) {
  const RandomVehicle v = table_4_4_vehicle();
  const RoughnessSpectrum s = german_spectrum("german-high");
  const RandomResponse r = random_response(v, s);
  for (int front = 0; front < 2; ++front)
    for (int weighted = 0; weighted < 2; ++weighted) {
      const int n = 400000;
      const double a = s.Omega_min(), b = s.Omega_max(), h = (b - a) / n;
      double sum = 0;
      for (int i = 0; i <= n; ++i) {
        const double O = a + i * h;
        const double w = weighted ? wk_weight(v.speed * O / (2 * kPi)) : 1.0;
        const double f = std::norm(random_gain(v, front == 1, O)) * w * w * s.density(O);
        sum += f * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
      }
      const double simpson = std::sqrt(sum * h / 3);
      const double ours = front ? (weighted ? r.rms_front_wk : r.rms_front)
                                : (weighted ? r.rms_rear_wk : r.rms_rear);
      EXPECT_NEAR(ours, simpson, 1e-4 * simpson) << "front " << front << " weighted " << weighted;
    }
}

// A band of many interference pieces: 100 ft between the pads over wavelengths down to 5 cm is
// 610 pieces of pi / l_a (the integral's tolerance per piece drove the bisection of near-empty
// pieces to full depth: 38 s; it is now relative to the whole band). Against composite Simpson
// on a grid of 60 points a piece; the 1e-4 as above.
TEST(Irregularity, ManyPiecesOfTheBand) {
  RandomVehicle v = table_4_4_vehicle();
  v.l_a = 30.48;
  RoughnessSpectrum s = german_spectrum("german-low");
  s.lambda_min = 0.05;
  const RandomResponse r = random_response(v, s);
  const int n = 1200000;
  const double a = s.Omega_min(), b = s.Omega_max(), h = (b - a) / n;
  for (int front = 0; front < 2; ++front) {
    double sum = 0;
    for (int i = 0; i <= n; ++i) {
      const double O = a + i * h;
      sum += std::norm(random_gain(v, front == 1, O)) * s.density(O) * (i == 0 || i == n ? 1 : (i % 2 ? 4 : 2));
    }
    const double simpson = std::sqrt(sum * h / 3);
    EXPECT_NEAR(front ? r.rms_front : r.rms_rear, simpson, 1e-4 * simpson) << "front " << front;
  }
}

// With the pads at one point (l_a = 0) pitch is not excited and front = rear = heave; at
// w_hat -> 0 the body follows the profile (|T| -> w_hat^2, acceleration omega^2 r).
TEST(Irregularity, GainLimits) {
  RandomVehicle v = table_4_4_vehicle();
  v.l_a = 0;
  const RoughnessSpectrum s = german_spectrum("german-low");
  const RandomResponse r = random_response(v, s);
  EXPECT_NEAR(r.rms_front, r.rms_rear, 1e-12 * r.rms_front);
  const double O = 1e-4, omega = v.speed * O;
  EXPECT_NEAR(std::abs(random_gain(v, true, O)), omega * omega, 1e-3 * omega * omega);
  // The rear pad sees the profile l_a / v later: at Omega l_a = 2 pi the two pads move together
  // (pure heave), at Omega l_a = pi in opposition (pure pitch).
  v = table_4_4_vehicle();
  const double O_heave = 2 * kPi / v.l_a, O_pitch = kPi / v.l_a;
  const double wv = 2 * kPi * v.fv;
  EXPECT_NEAR(std::abs(random_gain(v, true, O_heave) -
                       wv * wv * transfer(v.vehicle, Mode2D::Heave, v.speed * O_heave / wv).body),
              0.0, 1e-9 * wv * wv);
  EXPECT_NEAR(std::abs(random_gain(v, true, O_pitch) -
                       wv * wv * transfer(v.vehicle, Mode2D::Pitch, v.speed * O_pitch / wv).body),
              0.0, 1e-9 * wv * wv);
}

// The realisation's variance is the band variance (midpoint rule in ln Omega: 0.1 % with 2000
// components) and it is deterministic in its seed.
TEST(Irregularity, RealisationHasTheSpectrumsVarianceAndIsSeeded) {
  const RoughnessSpectrum s = german_spectrum("german-low");
  const ProfileRealisation p = realise_profile(s, 2000, 7);
  double var = 0;
  for (double a : p.amplitude) var += a * a / 2;
  EXPECT_NEAR(var, s.variance(), 1e-3 * s.variance());
  const ProfileRealisation q = realise_profile(s, 2000, 7);
  EXPECT_EQ(p(123.4), q(123.4));
  EXPECT_NE(p(123.4), realise_profile(s, 2000, 8)(123.4));
}

}  // namespace
}  // namespace guideway

namespace guideway {
namespace {

// Fully coupled solver on a (nearly) rigid guideway, the realised profile added to the height the
// pads sense (issue 15 item 3): the rms of the body accelerations over the record converges to the
// spectral value of the partially coupled kernel (an independent path: time integration by RK4
// of the coupled equations against the frequency-domain integral with the heave/pitch split of
// the front/rear delay). y* = 1e-6 m makes the profile ~1000 y*, so the span's own deflection
// (order y*) adds < 1e-5 of the power; M = 1e-3 keeps the force feedback on the span negligible.
TEST(Irregularity, CoupledRealisationConvergesToTheSpectralRms) {
  const double ls = 30.0, fv = 1.0, Omega = 30.0, Vc = 0.1, La = 0.5, y_star = 1e-6;
  RoughnessSpectrum psd = german_spectrum("german-high");
  psd.lambda_min = 3.0;  // 3 ... 60 m: wavelengths the RK4 grid resolves (>= 25 steps each)
  psd.lambda_max = 60.0;
  RandomVehicle v;
  v.fv = fv;
  v.speed = Vc * ls * Omega * fv;  // v = Vc l_s f*, f* = Omega f_v
  v.l_a = La * ls;
  const RandomResponse spectral = random_response(v, psd);
  const ProfileRealisation real = realise_profile(psd, 600, 11);

  CoupledProblem c;
  c.k = 1;
  c.modes = 1;
  c.Vc = Vc;
  c.La = La;
  c.Omega = Omega;
  c.M = 1e-3;
  c.steps_per_span = 256;
  c.profile = [&](double X) { return real(X * ls) / y_star; };
  const double to_ms2 = std::pow(2 * kPi * fv, 2) * y_star;  // omega_v^2 y*
  double previous_error = 1;
  for (int crossings : {8, 32, 128}) {
    c.max_crossings = crossings;
    const CoupledResult r = solve_coupled(c);
    const double ef = r.record_rms_front * to_ms2 / spectral.rms_front - 1;
    const double er = r.record_rms_rear * to_ms2 / spectral.rms_rear - 1;
    std::printf("record %4d spans: front %.5f (spectral %.5f, %+.2f %%), rear %.5f (%.5f, %+.2f %%)\n",
                crossings, r.record_rms_front * to_ms2, spectral.rms_front, 100 * ef,
                r.record_rms_rear * to_ms2, spectral.rms_rear, 100 * er);
    previous_error = std::max(std::abs(ef), std::abs(er));
  }
  EXPECT_LT(previous_error, 0.03);
}

}  // namespace
}  // namespace guideway

#include "guideway/constant_force.h"

namespace guideway {
namespace {

// The cross-spectrum against the existing periodic path: the built-in camber (1 - cos 2 pi X)/2
// is a harmonic profile of wavelength l_s, which the partially coupled solver already carries
// through its own front/rear frames and heave/pitch split (constant_force.cpp, physics.md 4.5).
// With camber 1000 y* (the span's own deflection, order 1 y*, is < 0.1 % of it) harmonic 1 of a
// single-span unit is that profile; its rms must be |H(2 pi / l_s)| (camber / 2) / sqrt 2 in the
// spectral kernel's gain, for several pad spacings (La 0.25 ... 0.75: heave and pitch mixed).
TEST(Irregularity, GainAgreesWithThePeriodicPathOnACamberHarmonic) {
  for (double La : {0.25, 0.5, 0.75}) {
    PartialProblem q;
    q.k = 1;
    q.Vc = 0.5;
    q.La = La;
    q.camber = 1000;
    q.Omega = 2.0;
    const PartialResult r = solve_partial(q);
    // Dimensional twin: l_s = 1 m, f_v = 1 Hz, so f* = Omega f_v = 2 Hz and v = Vc l_s f* = 1 m/s.
    RandomVehicle v;
    v.fv = 1.0;
    v.speed = q.Vc * 1.0 * (*q.Omega * v.fv);
    v.l_a = La;
    const double wv2 = std::pow(2 * kPi * v.fv, 2);
    for (int front = 0; front < 2; ++front) {
      const double expected = std::abs(random_gain(v, front == 1, 2 * kPi)) / wv2 * 500 / std::sqrt(2.0);
      const double got = (front ? r.rms_front : r.rms_rear)[0];
      EXPECT_NEAR(got, expected, 2e-3 * expected) << "La " << La << " front " << front;
    }
  }
}

}  // namespace
}  // namespace guideway
