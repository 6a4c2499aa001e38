// Random guideway irregularity: spectra, the ISO 2631-1 W_k weighting, the spectral integrals of
// the body accelerations and a seeded realisation (irregularity.h, docs/irregularity.md).
#include "guideway/irregularity.h"

#include <boost/math/quadrature/gauss_kronrod.hpp>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>
#include <stdexcept>
#include <string>

namespace guideway {
namespace {

constexpr double kPi = std::numbers::pi;
using C = std::complex<double>;

[[noreturn]] void bad(const std::string& field, const std::string& rule) {
  throw std::invalid_argument(field + " " + rule);
}

// Adaptive Gauss-Kronrod (61 points, bisection to depth 20) of g(u) over [a, b], to an absolute
// error of tol (the error estimate of each bisection against tol scaled by its share of |g|).
template <class F>
double integrate(F g, double a, double b, double tol, double l1) {
  using boost::math::quadrature::gauss_kronrod;
  double error = 0;
  const double rel = l1 > 0 ? std::min(1.0, tol / l1) : 1.0;
  return gauss_kronrod<double, 61>::integrate(g, a, b, 20, rel, &error);
}

// Integral over the band of S(Omega) w(Omega) dOmega, in u = ln Omega (dOmega = Omega du). The band
// is split at every half period of the front/rear interference (pi / l_a) so each piece is smooth.
template <class F>
double band_integral(const RoughnessSpectrum& psd, double l_a, F w) {
  const double lo = psd.Omega_min(), hi = psd.Omega_max();
  std::vector<double> cuts{lo};
  if (l_a > 0) {
    const double step = kPi / l_a;
    for (double c = std::ceil(lo / step) * step; c < hi && cuts.size() < 4000; c += step)
      if (c > lo) cuts.push_back(c);
  }
  cuts.push_back(hi);
  auto g = [&](double u) {
    const double Om = std::exp(u);
    return psd.density(Om) * w(Om) * Om;
  };
  // The tolerance is relative to the whole band (1e-10 of the integral of |g|): a piece near a
  // zero of the interference holds almost nothing, and a tolerance relative to the piece itself
  // drove its bisection to the full depth there (minutes for bands of many pieces). A first
  // 61-point estimate of every piece gives the band's integral of |g| and each piece's share.
  using boost::math::quadrature::gauss_kronrod;
  std::vector<double> l1(cuts.size() - 1, 0.0);
  double total = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i) {
    double error = 0;
    gauss_kronrod<double, 61>::integrate(g, std::log(cuts[i]), std::log(cuts[i + 1]), 0, 0.0, &error, &l1[i]);
    total += l1[i];
  }
  double sum = 0;
  for (std::size_t i = 0; i + 1 < cuts.size(); ++i)
    sum += integrate(g, std::log(cuts[i]), std::log(cuts[i + 1]), 1e-10 * total, l1[i]);
  return sum;
}

// Second-order sections of ISO 2631-1:1997 Annex A (Table A.2 formulas), p = j 2 pi f.
C high_pass(C p, double w1) { return 1.0 / (1.0 + std::sqrt(2.0) * w1 / p + (w1 / p) * (w1 / p)); }
C low_pass(C p, double w2) { return 1.0 / (1.0 + std::sqrt(2.0) * p / w2 + (p / w2) * (p / w2)); }
C transition(C p, double w3, double w4, double Q4) {
  return (1.0 + p / w3) / (1.0 + p / (Q4 * w4) + (p / w4) * (p / w4));
}
C upward_step(C p, double w5, double Q5, double w6, double Q6) {
  return (1.0 + p / (Q5 * w5) + (p / w5) * (p / w5)) / (1.0 + p / (Q6 * w6) + (p / w6) * (p / w6)) *
         (w5 / w6) * (w5 / w6);
}

}  // namespace

double RoughnessSpectrum::Omega_min() const { return 2.0 * kPi / lambda_max; }
double RoughnessSpectrum::Omega_max() const { return 2.0 * kPi / lambda_min; }

double RoughnessSpectrum::density(double Omega) const {
  if (scale == 0.0 || Omega < Omega_min() * (1 - 1e-12) || Omega > Omega_max() * (1 + 1e-12))
    return 0.0;
  if (table.empty()) {
    const double O2 = Omega * Omega;
    return scale * A * Omega_c * Omega_c / ((O2 + Omega_r * Omega_r) * (O2 + Omega_c * Omega_c));
  }
  if (Omega < table.front().first || Omega > table.back().first) return 0.0;
  auto hi = std::lower_bound(table.begin(), table.end(), Omega,
                             [](const auto& row, double x) { return row.first < x; });
  if (hi == table.begin()) return scale * hi->second;
  auto lo = hi - 1;
  const double t = std::log(Omega / lo->first) / std::log(hi->first / lo->first);
  return scale * std::exp(std::log(lo->second) + t * std::log(hi->second / lo->second));
}

double RoughnessSpectrum::variance() const {
  if (zero()) return 0.0;
  return band_integral(*this, 0.0, [](double) { return 1.0; });
}

void RoughnessSpectrum::validate() const {
  if (!(lambda_min > 0) || !std::isfinite(lambda_min)) bad("wavelengths", "must be > 0 m");
  if (!(lambda_max > lambda_min) || !std::isfinite(lambda_max))
    bad("wavelengths", "must be [shortest, longest] with longest > shortest");
  if (!(scale >= 0) || !std::isfinite(scale)) bad("scale", "must be >= 0");
  if (table.empty()) {
    if (!(A > 0) || !(Omega_c > 0) || !(Omega_r > 0)) bad("psd", "needs A, Omega_c, Omega_r > 0");
    return;
  }
  if (table.size() < 2) bad("psd", "a table needs at least two rows [Omega, S]");
  for (std::size_t i = 0; i < table.size(); ++i) {
    if (!(table[i].first > 0) || !(table[i].second > 0))
      bad("psd", "table row " + std::to_string(i + 1) + ": Omega and S must be > 0");
    if (i > 0 && !(table[i].first > table[i - 1].first))
      bad("psd", "table rows must be in increasing Omega (row " + std::to_string(i + 1) + ")");
  }
}

RoughnessSpectrum german_spectrum(const std::string& name) {
  RoughnessSpectrum s;
  if (name == "german-low") s.A = 4.032e-7;
  else if (name == "german-high") s.A = 1.080e-6;
  else bad("psd", "must be german-low, german-high or {table: [[Omega, S], ...]}, got \"" + name + "\"");
  return s;
}

double wk_weight(double f_hz) {
  if (!(f_hz > 0)) return 0.0;
  const C p(0.0, 2.0 * kPi * f_hz);
  const double w = 2.0 * kPi;
  return std::abs(high_pass(p, w * 0.4) * low_pass(p, w * 100.0) *
                  transition(p, w * 12.5, w * 12.5, 0.63) *
                  upward_step(p, w * 2.37, 0.91, w * 3.35, 0.91));
}

double sperling_weight(double f_hz) {
  if (!(f_hz > 0)) return 0.0;
  const double f = f_hz, f2 = f * f;
  const double num = 1.911 * f2 + (0.25 * f2) * (0.25 * f2);
  const double d1 = 1.0 - 0.277 * f2, d2 = 1.563 * f - 0.0368 * f2 * f;
  return 0.588 * std::sqrt(num / (d1 * d1 + d2 * d2));
}

double sperling_index(double weighted_mean_square) {
  if (std::isnan(weighted_mean_square)) return weighted_mean_square;
  if (!(weighted_mean_square > 0)) return 0.0;
  return std::pow(1e4 * weighted_mean_square, 0.15);  // (m/s^2)^2 -> (cm/s^2)^2
}

void RandomVehicle::validate() const {
  vehicle.validate();
  if (!(fv > 0) || !std::isfinite(fv)) bad("fv", "must be > 0 Hz");
  if (!(speed > 0) || !std::isfinite(speed)) bad("speed", "must be > 0 m/s");
  if (!(l_a >= 0) || !std::isfinite(l_a)) bad("attachment_length", "must be >= 0 m");
}

C random_gain(const RandomVehicle& v, bool front, double Omega) {
  const double omega = v.speed * Omega;
  const double wv = 2.0 * kPi * v.fv;
  const double w_hat = omega / wv;
  const C delay = std::polar(1.0, -Omega * v.l_a);  // e^{-j omega tau}, tau = l_a / v
  const C heave = transfer(v.vehicle, Mode2D::Heave, w_hat).body * (1.0 + delay) * 0.5;
  const C pitch = v.l_a > 0 ? transfer(v.vehicle, Mode2D::Pitch, w_hat).body * (1.0 - delay) * 0.5
                            : C(0.0);
  return wv * wv * (front ? heave + pitch : heave - pitch);
}

RandomResponse random_response(const RandomVehicle& v, const RoughnessSpectrum& psd) {
  v.validate();
  psd.validate();
  RandomResponse r;
  if (psd.zero()) return r;
  // weighting 0: none, 1: W_k, 2: Sperling B_s (mean square, no root)
  auto mean_square = [&](bool front, int weighting) {
    return band_integral(psd, v.l_a, [&](double Om) {
      const double g = std::norm(random_gain(v, front, Om));
      if (weighting == 0) return g;
      const double f = v.speed * Om / (2.0 * kPi);
      const double w = weighting == 1 ? wk_weight(f) : sperling_weight(f);
      return g * w * w;
    });
  };
  r.rms_front = std::sqrt(mean_square(true, 0));
  r.rms_rear = std::sqrt(mean_square(false, 0));
  r.rms_front_wk = std::sqrt(mean_square(true, 1));
  r.rms_rear_wk = std::sqrt(mean_square(false, 1));
  r.sperling_power_front = mean_square(true, 2);
  r.sperling_power_rear = mean_square(false, 2);
  r.profile_rms = std::sqrt(psd.variance());
  return r;
}

double acceleration_psd(const RandomVehicle& v, const RoughnessSpectrum& psd, bool front,
                        double f_hz, bool weighted) {
  const double Om = 2.0 * kPi * f_hz / v.speed;
  const double S = psd.density(Om);
  if (S == 0.0) return 0.0;
  const double w = weighted ? wk_weight(f_hz) : 1.0;
  // S_t(omega) domega = S(Omega) dOmega with dOmega = 2 pi df / v: per Hz, S(Omega) 2 pi / v.
  return std::norm(random_gain(v, front, Om)) * w * w * S * 2.0 * kPi / v.speed;
}

double random_band_power(const RandomVehicle& v, const RoughnessSpectrum& psd, bool front,
                         double f_lo, double f_hi) {
  if (psd.zero()) return 0.0;
  // The band in wavenumber, clipped to the spectrum's band: the same integral as random_response.
  RoughnessSpectrum band = psd;
  const double O_lo = std::max(psd.Omega_min(), 2.0 * kPi * f_lo / v.speed);
  const double O_hi = std::min(psd.Omega_max(), 2.0 * kPi * f_hi / v.speed);
  if (!(O_hi > O_lo)) return 0.0;
  band.lambda_max = 2.0 * kPi / O_lo;
  band.lambda_min = 2.0 * kPi / O_hi;
  return band_integral(band, v.l_a, [&](double Om) { return std::norm(random_gain(v, front, Om)); });
}

double ProfileRealisation::operator()(double x) const {
  double r = 0;
  for (std::size_t j = 0; j < wavenumber.size(); ++j)
    r += amplitude[j] * std::cos(wavenumber[j] * x + phase[j]);
  return r;
}

ProfileRealisation realise_profile(const RoughnessSpectrum& psd, int components, std::uint64_t seed) {
  psd.validate();
  if (components < 1) bad("components", "must be >= 1");
  ProfileRealisation p;
  if (psd.zero()) return p;
  const double lo = std::log(psd.Omega_min()), hi = std::log(psd.Omega_max());
  const double du = (hi - lo) / components;
  std::mt19937_64 gen(seed);
  for (int j = 0; j < components; ++j) {
    const double u0 = lo + j * du;
    const double Om = std::exp(u0 + 0.5 * du);
    const double dOm = std::exp(u0 + du) - std::exp(u0);
    // Uniform phase from the raw 64-bit draw (std::uniform_real_distribution is not specified
    // bit for bit across standard libraries).
    const double phase = 2.0 * kPi * static_cast<double>(gen() >> 11) * 0x1.0p-53;
    p.wavenumber.push_back(Om);
    p.amplitude.push_back(std::sqrt(2.0 * psd.density(Om) * dOm));
    p.phase.push_back(phase);
  }
  return p;
}

}  // namespace guideway
