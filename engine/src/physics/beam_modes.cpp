// Exact modes of a k-span continuous beam on pinned supports (beam_modes.h, physics.md section 2).
#include "guideway/beam_modes.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <cstdio>
#include <string>

namespace guideway {
namespace {

constexpr double kPi = std::numbers::pi;

// (cosh L sin L - sinh L cos L) / (sinh L - sin L): the ratio A/B of the three-moment equation,
// written with tanh and sech so that it stays finite for any L.
double moment_ratio(double L) {
  const double e = std::exp(-L);
  const double tanh_l = (1.0 - e * e) / (1.0 + e * e);
  const double sech_l = 2.0 * e / (1.0 + e * e);
  return (std::sin(L) - tanh_l * std::cos(L)) / (tanh_l - std::sin(L) * sech_l);
}

template <class F>
double bisect(F&& f, double a, double b) {
  double fa = f(a);
  for (int it = 0; it < 200 && b - a > 1e-15 * b; ++it) {
    const double m = 0.5 * (a + b);
    const double fm = f(m);
    if ((fm < 0) == (fa < 0)) {
      a = m;
      fa = fm;
    } else {
      b = m;
    }
  }
  return 0.5 * (a + b);
}

// Gauss-Legendre nodes and weights on [0, 1] (Newton on P_n), for the normalisation integral.
struct GaussRule {
  std::vector<double> x, w;
  explicit GaussRule(int n) : x(n), w(n) {
    for (int i = 0; i < n; ++i) {
      double z = std::cos(kPi * (i + 0.75) / (n + 0.5));
      double dp = 0;
      for (int it = 0; it < 100; ++it) {
        double p0 = 1, p1 = z;
        for (int j = 2; j <= n; ++j) {
          const double p2 = ((2.0 * j - 1) * z * p1 - (j - 1.0) * p0) / j;
          p0 = p1;
          p1 = p2;
        }
        dp = n * (z * p1 - p0) / (z * z - 1);
        const double dz = p1 / dp;
        z -= dz;
        if (std::abs(dz) < 1e-16) break;
      }
      x[i] = 0.5 * (1 - z);
      w[i] = 1.0 / ((1 - z * z) * dp * dp);
    }
  }
};

std::array<double, 4> basis(double lambda, double xi) {
  const double e1 = std::exp(lambda * (xi - 1.0));
  return {std::sin(lambda * xi), std::cos(lambda * xi), e1, std::exp(-lambda * xi)};
}

double dot(const std::array<double, 4>& c, const std::array<double, 4>& b) {
  return c[0] * b[0] + c[1] * b[1] + c[2] * b[2] + c[3] * b[3];
}

// integral_0^xi of c.b, given b(xi) and lambda.
double span_integral(const std::array<double, 4>& c, const std::array<double, 4>& b, double lambda,
                     double exp_neg_lambda) {
  return (c[0] * (1.0 - b[1]) + c[1] * b[0] + c[2] * (b[2] - exp_neg_lambda) +
          c[3] * (1.0 - b[3])) /
         lambda;
}

// Span i (0-based) and local coordinate of X in [0, k]; X == k maps to the end of the last span.
void locate(double X, int spans, int& span, double& xi) {
  span = static_cast<int>(std::floor(X));
  if (span >= spans) span = spans - 1;
  if (span < 0) span = 0;
  xi = X - span;
}

BeamMode make_sine_mode(int spans, int band) {
  BeamMode m;
  m.band = band;
  m.lambda = band * kPi;
  m.coef.resize(spans);
  const double scale = std::sqrt(2.0 / spans);
  for (int i = 0; i < spans; ++i) {
    const double sign = ((band * i) % 2 == 0) ? 1.0 : -1.0;
    m.coef[i] = {sign * scale, 0.0, 0.0, 0.0};
  }
  return m;
}

BeamMode make_coupled_mode(int spans, int band, int n, double lambda) {
  BeamMode m;
  m.band = band;
  m.lambda = lambda;
  m.coef.resize(spans);
  const double E = std::exp(-lambda);
  const double q = 1.0 / (1.0 - E * E);
  const double sin_l = std::sin(lambda);
  const double cot_l = std::cos(lambda) / sin_l;
  const double s2 = 2.0 * lambda * lambda;
  for (int i = 0; i < spans; ++i) {
    // Support moments at the left (i) and right (i + 1) supports of span i.
    const double ml = std::sin(i * n * kPi / spans);
    const double mr = std::sin((i + 1) * n * kPi / spans);
    // phi = [ml (S(1-xi) - s(1-xi)) + mr (S(xi) - s(xi))] / (2 L^2), with
    // S(xi) = sinh(L xi)/sinh L, s(xi) = sin(L xi)/sin L, written in the bounded basis.
    m.coef[i] = {(ml * cot_l - mr / sin_l) / s2, -ml / s2, (-ml * q * E + mr * q) / s2,
                 (ml * q - mr * q * E) / s2};
  }
  return m;
}

void normalise(BeamMode& m, int spans) {
  static const GaussRule rule(64);
  double sum = 0;
  for (int i = 0; i < spans; ++i) {
    for (std::size_t g = 0; g < rule.x.size(); ++g) {
      const double v = dot(m.coef[i], basis(m.lambda, rule.x[g]));
      sum += rule.w[g] * v * v;
    }
  }
  const double scale = 1.0 / std::sqrt(sum);
  // Sign convention: the first span deflects in the direction of the first nonzero lobe > 0.
  const double probe = dot(m.coef[0], basis(m.lambda, 0.5 / m.band));
  const double sign = probe < 0 ? -1.0 : 1.0;
  for (auto& c : m.coef)
    for (double& v : c) v *= scale * sign;
  m.exp_neg_lambda = std::exp(-m.lambda);
  m.integral_start.assign(spans + 1, 0.0);
  for (int i = 0; i < spans; ++i)
    m.integral_start[i + 1] =
        m.integral_start[i] + span_integral(m.coef[i], basis(m.lambda, 1.0), m.lambda, m.exp_neg_lambda);
  m.frequency_ratio = (m.lambda / kPi) * (m.lambda / kPi);
}

}  // namespace

double clamped_clamped_root(int band) {
  const double c = (band + 0.5) * kPi;
  auto f = [](double L) { return std::cos(L) - 2.0 * std::exp(-L) / (1.0 + std::exp(-2.0 * L)); };
  return bisect(f, c - 0.3, c + 0.3);
}

BeamModes::BeamModes(int spans, int mode_count) : spans_(spans) {
  if (spans < 1) throw std::invalid_argument("spans must be >= 1, got " + std::to_string(spans));
  if (mode_count < 1)
    throw std::invalid_argument("modes must be >= 1, got " + std::to_string(mode_count));
  for (int band = 1; static_cast<int>(modes_.size()) < mode_count; ++band) {
    std::vector<BeamMode> in_band;
    in_band.push_back(make_sine_mode(spans, band));
    const double lo = band * kPi;
    const double hi = clamped_clamped_root(band);
    for (int n = 1; n < spans; ++n) {
      const double target = -std::cos(n * kPi / spans);
      auto g = [&](double L) { return moment_ratio(L) - target; };
      // Scan the band for the sign change, then bisect (the ratio runs monotonically across it).
      const int samples = 64;
      double a = lo + 1e-12, ga = g(a);
      bool found = false;
      for (int s = 1; s <= samples && !found; ++s) {
        const double b = lo + (hi - lo) * s / samples - (s == samples ? 1e-12 : 0.0);
        const double gb = g(b);
        if ((ga < 0) != (gb < 0)) {
          in_band.push_back(make_coupled_mode(spans, band, n, bisect(g, a, b)));
          found = true;
        }
        a = b;
        ga = gb;
      }
      if (!found)
        throw std::runtime_error("beam modes: no eigenvalue for n = " + std::to_string(n) +
                                 " in band " + std::to_string(band));
    }
    std::sort(in_band.begin(), in_band.end(),
              [](const BeamMode& x, const BeamMode& y) { return x.lambda < y.lambda; });
    for (auto& m : in_band) {
      if (static_cast<int>(modes_.size()) == mode_count) break;
      normalise(m, spans);
      modes_.push_back(std::move(m));
    }
  }
}

double BeamModes::shape(int m, double X) const {
  if (X < 0 || X > spans_) return 0.0;
  int i;
  double xi;
  locate(X, spans_, i, xi);
  return dot(modes_[m].coef[i], basis(modes_[m].lambda, xi));
}

double BeamModes::slope(int m, double X) const {
  if (X < 0 || X > spans_) return 0.0;
  int i;
  double xi;
  locate(X, spans_, i, xi);
  const auto& c = modes_[m].coef[i];
  const auto b = basis(modes_[m].lambda, xi);
  return modes_[m].lambda * (c[0] * b[1] - c[1] * b[0] + c[2] * b[2] - c[3] * b[3]);
}

double BeamModes::curvature(int m, double X) const {
  if (X < 0 || X > spans_) return 0.0;
  int i;
  double xi;
  locate(X, spans_, i, xi);
  const auto& c = modes_[m].coef[i];
  const auto b = basis(modes_[m].lambda, xi);
  const double l = modes_[m].lambda;
  return l * l * (-c[0] * b[0] - c[1] * b[1] + c[2] * b[2] + c[3] * b[3]);
}

double BeamModes::third_derivative(int m, int span, double xi) const {
  const auto& c = modes_[m].coef[span];
  const auto b = basis(modes_[m].lambda, xi);
  const double l = modes_[m].lambda;
  return l * l * l * (-c[0] * b[1] + c[1] * b[0] + c[2] * b[2] - c[3] * b[3]);
}

double BeamModes::integral(int m, double X) const {
  const auto& mode = modes_[m];
  if (X <= 0) return 0.0;
  if (X >= spans_) return mode.integral_start[spans_];
  int i;
  double xi;
  locate(X, spans_, i, xi);
  return mode.integral_start[i] + span_integral(mode.coef[i], basis(mode.lambda, xi), mode.lambda, mode.exp_neg_lambda);
}

double BeamModes::pad_average(int m, double Xc, double Lp) const {
  if (Lp <= 0) return shape(m, Xc);
  return (integral(m, Xc + 0.5 * Lp) - integral(m, Xc - 0.5 * Lp)) / Lp;
}

// ---------------------------------------------------------------------------------------------

ShapeSampler::ShapeSampler(const BeamModes& modes, double x0, double dx, Outputs outputs)
    : modes_(modes), outputs_(outputs), nm_(modes.size()), k_(modes.spans()), x0_(x0), dx_(dx) {
  const std::size_t n = static_cast<std::size_t>(nm_);
  data_.assign(kSlots * n, 0.0);
  shape_.assign(n, 0.0);
  integral_.assign(n, 0.0);
  for (int m = 0; m < nm_; ++m) {
    const BeamMode& mode = modes.mode(m);
    const double l = mode.lambda;
    slot(kLambda)[m] = l;
    slot(kExpNegLambda)[m] = mode.exp_neg_lambda;
    slot(kStep)[m] = std::cos(l * dx);
    slot(kStep + 1)[m] = std::sin(l * dx);
    slot(kStep + 2)[m] = std::exp(l * dx);
    slot(kStep + 3)[m] = std::exp(-l * dx);
  }
}

void ShapeSampler::seek(long n) {
  const double x = x0_ + static_cast<double>(n) * dx_;
  // floor(x) for 0 <= x < k (truncation is floor there), -1 before the unit, k after it.
  const int span = x < 0 ? -1 : (x >= k_ ? k_ : static_cast<int>(x));
  const bool advance_step = (n == index_ + 1) && span == span_;
  index_ = n;
  x_ = x;
  const bool entered = span != span_;
  span_ = span;
  if (span < 0 || span >= k_) {
    if (entered)
      for (int m = 0; m < nm_; ++m) {
        shape_[m] = 0.0;
        integral_[m] = span < 0 ? 0.0 : modes_.mode(m).integral_start[k_];
      }
    return;
  }
  if (!advance_step) {
    enter_span();
    update_outputs();
    return;
  }
  switch (outputs_) {
    case kShape: advance<true, false>(); break;
    case kIntegral: advance<false, true>(); break;
    default: advance<true, true>(); break;
  }
}

// The rotation / scaling recurrences and the outputs, mode by mode (the expressions of
// update_outputs, in their order: the same doubles, also when the loop is vectorized).
namespace {
// One step dx along a span of the bounded basis (sin, cos of lambda xi rotated by the step's
// (s0, s1) = (sin, cos)(lambda dx); the two exponentials scaled by s2, s3), in place; returns the
// new basis (ShapeSampler and IntegralSampler share it).
struct Basis4 {
  double sn, cs, e1, e2;
};
inline Basis4 step_basis(double& b0, double& b1, double& b2, double& b3, double s0, double s1,
                         double s2, double s3) {
  const Basis4 b{b0 * s0 + b1 * s1, b1 * s0 - b0 * s1, b2 * s2, b3 * s3};
  b0 = b.sn, b1 = b.cs, b2 = b.e1, b3 = b.e2;
  return b;
}
}  // namespace

template <bool Shape, bool Integral>
void ShapeSampler::advance() {
  double* __restrict b0 = slot(kBasis);
  double* __restrict b1 = slot(kBasis + 1);
  double* __restrict b2 = slot(kBasis + 2);
  double* __restrict b3 = slot(kBasis + 3);
  const double* __restrict s0 = slot(kStep);
  const double* __restrict s1 = slot(kStep + 1);
  const double* __restrict s2 = slot(kStep + 2);
  const double* __restrict s3 = slot(kStep + 3);
  const double* __restrict c0 = slot(kCoef);
  const double* __restrict c1 = slot(kCoef + 1);
  const double* __restrict c2 = slot(kCoef + 2);
  const double* __restrict c3 = slot(kCoef + 3);
  const double* __restrict start = slot(kStart);
  const double* __restrict lambda = slot(kLambda);
  const double* __restrict enl = slot(kExpNegLambda);
  double* __restrict shape = shape_.data();
  double* __restrict integral = integral_.data();
  const int nm = nm_;
  for (int m = 0; m < nm; ++m) {
    const auto [sn, cs, e1, e2] = step_basis(b0[m], b1[m], b2[m], b3[m], s0[m], s1[m], s2[m], s3[m]);
    if constexpr (Shape) shape[m] = c0[m] * sn + c1[m] * cs + c2[m] * e1 + c3[m] * e2;
    if constexpr (Integral)
      integral[m] = start[m] + (c0[m] * (1.0 - cs) + c1[m] * sn + c2[m] * (e1 - enl[m]) + c3[m] * (1.0 - e2)) / lambda[m];
  }
}

void ShapeSampler::enter_span() {
  const double xi = x_ - span_;
  for (int m = 0; m < nm_; ++m) {
    const BeamMode& mode = modes_.mode(m);
    const std::array<double, 4> b = basis(mode.lambda, xi);
    const std::array<double, 4>& c = mode.coef[static_cast<std::size_t>(span_)];
    for (int q = 0; q < 4; ++q) {
      slot(kBasis + q)[m] = b[q];
      slot(kCoef + q)[m] = c[q];
    }
    slot(kStart)[m] = mode.integral_start[static_cast<std::size_t>(span_)];
  }
}

void ShapeSampler::update_outputs() {
  // The expressions of dot() and span_integral(), in their order.
  for (int m = 0; m < nm_; ++m) {
    const double b[4] = {slot(kBasis)[m], slot(kBasis + 1)[m], slot(kBasis + 2)[m], slot(kBasis + 3)[m]};
    const double c[4] = {slot(kCoef)[m], slot(kCoef + 1)[m], slot(kCoef + 2)[m], slot(kCoef + 3)[m]};
    if (outputs_ & kShape) shape_[m] = c[0] * b[0] + c[1] * b[1] + c[2] * b[2] + c[3] * b[3];
    if (outputs_ & kIntegral)
      integral_[m] = slot(kStart)[m] + (c[0] * (1.0 - b[1]) + c[1] * b[0] + c[2] * (b[2] - slot(kExpNegLambda)[m]) +
                                        c[3] * (1.0 - b[3])) /
                                           slot(kLambda)[m];
  }
}

// ---- IntegralSampler: ShapeSampler's kIntegral arithmetic for E points at once. ----

IntegralSampler::IntegralSampler(const BeamModes& modes, const std::vector<double>& x0, double dx)
    : modes_(modes), nm_(modes.size()), k_(modes.spans()), E_(static_cast<int>(x0.size())), dx_(dx),
      x0_(x0), x_(x0.size(), 0.0), span_(x0.size(), -2) {
  const std::size_t n = static_cast<std::size_t>(nm_ * E_);
  data_.assign(kSlots * n, 0.0);
  integral_.assign(n, 0.0);
  for (int m = 0; m < nm_; ++m) {
    const BeamMode& mode = modes.mode(m);
    const double l = mode.lambda;
    const double step[4] = {std::cos(l * dx), std::sin(l * dx), std::exp(l * dx), std::exp(-l * dx)};
    for (int e = 0; e < E_; ++e) {
      const int i = e * nm_ + m;
      slot(kLambda)[i] = l;
      slot(kExpNegLambda)[i] = mode.exp_neg_lambda;
      for (int q = 0; q < 4; ++q) slot(kStep + q)[i] = step[q];
    }
  }
}

void IntegralSampler::enter_span(int e) {
  const double xi = x_[static_cast<std::size_t>(e)] - span_[static_cast<std::size_t>(e)];
  const std::size_t sp = static_cast<std::size_t>(span_[static_cast<std::size_t>(e)]);
  for (int m = 0; m < nm_; ++m) {
    const BeamMode& mode = modes_.mode(m);
    const std::array<double, 4> b = basis(mode.lambda, xi);
    const int i = e * nm_ + m;
    for (int q = 0; q < 4; ++q) {
      slot(kBasis + q)[i] = b[q];
      slot(kCoef + q)[i] = mode.coef[sp][static_cast<std::size_t>(q)];
    }
    slot(kStart)[i] = mode.integral_start[sp];
  }
}

void IntegralSampler::output(int e) {
  for (int m = 0; m < nm_; ++m) {
    const int i = e * nm_ + m;
    const double b0 = slot(kBasis)[i], b1 = slot(kBasis + 1)[i], b2 = slot(kBasis + 2)[i], b3 = slot(kBasis + 3)[i];
    const double c0 = slot(kCoef)[i], c1 = slot(kCoef + 1)[i], c2 = slot(kCoef + 2)[i], c3 = slot(kCoef + 3)[i];
    integral_[static_cast<std::size_t>(i)] =
        slot(kStart)[i] + (c0 * (1.0 - b1) + c1 * b0 + c2 * (b2 - slot(kExpNegLambda)[i]) + c3 * (1.0 - b3)) / slot(kLambda)[i];
  }
}

namespace {
// The step within the span and the antiderivative (ShapeSampler::advance<false, true>'s
// expressions) for entries i = 0..n-1.
void advance_integrals(long n, double* __restrict b0, double* __restrict b1,
                       double* __restrict b2, double* __restrict b3, const double* __restrict s0,
                       const double* __restrict s1, const double* __restrict s2,
                       const double* __restrict s3, const double* __restrict c0,
                       const double* __restrict c1, const double* __restrict c2,
                       const double* __restrict c3, const double* __restrict start,
                       const double* __restrict lambda, const double* __restrict enl,
                       double* __restrict integral) {
  for (long i = 0; i < n; ++i) {
    const auto [sn, cs, e1, e2] = step_basis(b0[i], b1[i], b2[i], b3[i], s0[i], s1[i], s2[i], s3[i]);
    integral[i] = start[i] + (c0[i] * (1.0 - cs) + c1[i] * sn + c2[i] * (e1 - enl[i]) + c3[i] * (1.0 - e2)) / lambda[i];
  }
}
}  // namespace

int IntegralSampler::span_at(int e, long n) const {
  const double x = x0_[static_cast<std::size_t>(e)] + static_cast<double>(n) * dx_;
  return x < 0 ? -1 : (x >= k_ ? k_ : static_cast<int>(x));
}

long IntegralSampler::first_change(int e, long n, int span) const {
  // x = x0 + n dx increases with n (dx > 0; rounding is monotone), so the span does: the first
  // n' > n of another span, from the estimate, checked with the span's own formula.
  if (!(dx_ > 0)) return n + 1;
  if (span >= k_) return std::numeric_limits<long>::max();
  const double boundary = span < 0 ? 0.0 : span + 1.0;
  const double est = std::floor((boundary - x0_[static_cast<std::size_t>(e)]) / dx_);
  long m = est > static_cast<double>(n) && est < 1e15 ? static_cast<long>(est) : n + 1;
  while (span_at(e, m) == span) ++m;
  while (m - 1 > n && span_at(e, m - 1) != span) --m;
  return m;
}

void IntegralSampler::next() {
  const long n = ++index_;
  advance_.resize(static_cast<std::size_t>(E_));
  stable_until_.resize(static_cast<std::size_t>(E_), 0);
  for (int e = 0; e < E_; ++e) {
    const std::size_t q = static_cast<std::size_t>(e);
    if (n < stable_until_[q]) {  // the same span as at n - 1 (n > 0 here: stable_until_ starts at 0)
      advance_[q] = span_[q] >= 0 && span_[q] < k_;
      continue;
    }
    const double x = x0_[q] + static_cast<double>(n) * dx_;
    // As ShapeSampler::seek: floor(x) for 0 <= x < k, -1 before the unit, k after it.
    const int span = x < 0 ? -1 : (x >= k_ ? k_ : static_cast<int>(x));
    const bool inside = span >= 0 && span < k_;
    const bool advance = n > 0 && span == span_[q] && inside;
    advance_[q] = advance;
    const bool entered = span != span_[q];
    x_[q] = x;
    span_[q] = span;
    stable_until_[q] = first_change(e, n, span);
    if (advance) continue;
    if (!inside) {
      if (entered)
        for (int m = 0; m < nm_; ++m)
          integral_[static_cast<std::size_t>(e * nm_ + m)] =
              span < 0 ? 0.0 : modes_.mode(m).integral_start[static_cast<std::size_t>(k_)];
      continue;
    }
    enter_span(e);
    output(e);
  }
  // The points that step within their span, run by run of consecutive points (their entries are
  // contiguous).
  for (int e0 = 0; e0 < E_;) {
    if (!advance_[static_cast<std::size_t>(e0)]) {
      ++e0;
      continue;
    }
    int e1 = e0 + 1;
    while (e1 < E_ && advance_[static_cast<std::size_t>(e1)]) ++e1;
    const std::size_t o = static_cast<std::size_t>(e0) * static_cast<std::size_t>(nm_);
    advance_integrals(static_cast<long>(e1 - e0) * nm_, slot(kBasis) + o, slot(kBasis + 1) + o,
                      slot(kBasis + 2) + o, slot(kBasis + 3) + o, slot(kStep) + o, slot(kStep + 1) + o,
                      slot(kStep + 2) + o, slot(kStep + 3) + o, slot(kCoef) + o, slot(kCoef + 1) + o,
                      slot(kCoef + 2) + o, slot(kCoef + 3) + o, slot(kStart) + o, slot(kLambda) + o,
                      slot(kExpNegLambda) + o, integral_.data() + o);
    e0 = e1;
  }
}

}  // namespace guideway

namespace guideway {
namespace {
std::string display(double x) {
  char b[32];
  std::snprintf(b, sizeof b, "%.6g", x);
  return b;
}
}  // namespace

double mode_cutoff_ratio(int k, double cutoff_ratio) {
  if (k < 1) throw std::invalid_argument("mode cutoff: k must be >= 1, got " + std::to_string(k));
  if (!(cutoff_ratio > 0))
    throw std::invalid_argument("mode cutoff: the cutoff frequency must be > 0");
  // f1 = f* (the lowest mode of every k-span unit on pinned supports is lambda = pi); f3 is the
  // third mode of the unit (band 1 for k >= 3, band 2 or 3 for k = 2, 1).
  const BeamModes three(k, 3);
  const double f3 = three.mode(2).frequency_ratio;
  return std::max({cutoff_ratio, 1.5 * three.mode(0).frequency_ratio, f3});
}

int modes_for_cutoff(int k, double cutoff_ratio, int max_modes) {
  const double limit = mode_cutoff_ratio(k, cutoff_ratio);
  // Band j holds exactly k modes with (lambda / pi)^2 in [j^2, (lambda_cc,j / pi)^2): enough bands
  // for the limit, then count (a relative 1e-12 keeps a mode exactly at the limit, f3 say).
  const int bands = static_cast<int>(std::floor(std::sqrt(limit))) + 1;
  // Every band j <= sqrt(limit) lies below the limit from its first mode (j^2) on: k modes each.
  if (static_cast<double>(k) * std::floor(std::sqrt(limit)) > max_modes)
    throw std::invalid_argument("mode cutoff " + display(limit) + " f* takes more than the " +
                                std::to_string(max_modes) + " modes allowed");
  const BeamModes modes(k, k * bands);
  int count = 0;
  for (int m = 0; m < modes.size(); ++m)
    if (modes.mode(m).frequency_ratio <= limit * (1.0 + 1e-12)) count = m + 1;
  if (count > max_modes)
    throw std::invalid_argument("mode cutoff " + display(limit) + " f* takes " +
                                std::to_string(count) + " modes, more than the " +
                                std::to_string(max_modes) + " allowed");
  return count;
}

std::shared_ptr<const BeamModes> shared_beam_modes(int spans, int mode_count) {
  struct Entry {
    int spans, count;
    std::shared_ptr<const BeamModes> modes;
  };
  thread_local std::vector<Entry> cache;  // most recently used last
  for (auto it = cache.begin(); it != cache.end(); ++it)
    if (it->spans == spans && it->count == mode_count) {
      std::rotate(it, it + 1, cache.end());
      return cache.back().modes;
    }
  auto modes = std::make_shared<const BeamModes>(spans, mode_count);
  if (cache.size() == 8) cache.erase(cache.begin());
  cache.push_back({spans, mode_count, modes});
  return modes;
}

}  // namespace guideway
