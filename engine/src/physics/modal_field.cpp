// The guideway field along the unit: modal_field.h.
#include "guideway/modal_field.h"

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "guideway/numerics.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace guideway {

std::vector<double> unit_stations(int k, int per_span) {
  if (k < 1 || per_span < 1)
    throw std::invalid_argument("stations: need k >= 1 and stations >= 1 per span, got k = " +
                                std::to_string(k) + ", stations = " + std::to_string(per_span));
  std::vector<double> x;
  x.reserve(static_cast<std::size_t>(k) * per_span + 1);
  for (int i = 0; i < k; ++i)
    for (int j = 0; j < per_span; ++j) x.push_back(i + static_cast<double>(j) / per_span);
  x.push_back(k);
  return x;
}

// ---- StaticBeam ----

StaticBeam::StaticBeam(int k) : k_(k) {
  if (k < 1) throw std::invalid_argument("StaticBeam: k must be >= 1, got " + std::to_string(k));
  if (k >= 2) {
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(k - 1, k - 1);
    for (int i = 0; i < k - 1; ++i) {
      T(i, i) = 4.0;
      if (i > 0) T(i, i - 1) = 1.0;
      if (i < k - 2) T(i, i + 1) = 1.0;
    }
    Tinv_ = T.inverse();
  }
  prepare_polynomials();
}

namespace {
// Loaded span s and local position a in [0, 1] of X (clamped to the unit).
void loaded_span(int k, double X, int& s, double& a) {
  X = std::clamp(X, 0.0, static_cast<double>(k));
  s = std::min(static_cast<int>(std::floor(X)), k - 1);
  a = X - s;
}
}  // namespace

void StaticBeam::support_moments(double X, std::vector<double>& M) const {
  M.assign(k_ + 1, 0.0);
  if (k_ == 1) return;
  int s;
  double a;
  loaded_span(k_, X, s, a);
  // Clapeyron, equal spans (l = 1), sagging positive: M_{i-1} + 4 M_i + M_{i+1} = rhs_i with
  // -a (1 - a^2) at the loaded span's right support and -b (1 - b^2), b = 1 - a, at its left one.
  const double b = 1.0 - a;
  const double rl = -b * (1.0 - b * b), rr = -a * (1.0 - a * a);
  for (int i = 1; i < k_; ++i) {
    double m = 0;
    if (s >= 1) m += Tinv_(i - 1, s - 1) * rl;       // support s is interior
    if (s + 1 <= k_ - 1) m += Tinv_(i - 1, s) * rr;  // support s + 1 is interior
    M[i] = m;
  }
}

void StaticBeam::reactions(double X, std::vector<double>& R) const {
  std::vector<double> M;
  support_moments(X, M);
  int s;
  double a;
  loaded_span(k_, X, s, a);
  R.assign(k_ + 1, 0.0);
  R[s] += 1.0 - a;
  R[s + 1] += a;
  for (int i = 0; i < k_; ++i) {
    const double d = M[i + 1] - M[i];  // end moments shift shear between the span's two ends
    R[i] += d;
    R[i + 1] -= d;
  }
}

double StaticBeam::moment(double Xs, double X) const {
  std::vector<double> M;
  support_moments(X, M);
  int i;
  double xi;
  loaded_span(k_, Xs, i, xi);
  int s;
  double a;
  loaded_span(k_, X, s, a);
  double m = M[i] * (1.0 - xi) + M[i + 1] * xi;
  if (s == i) m += a <= xi ? a * (1.0 - xi) : xi * (1.0 - a);
  return m;
}

void StaticBeam::prepare_polynomials() {
  // R_j(X) is a cubic in the local position a on each span (three-moment right-hand sides are
  // cubic): interpolate it exactly at a = 0, 1/3, 2/3, 1, then integrate.
  poly_.assign(static_cast<std::size_t>(k_) * (k_ + 1), {});
  ipoly_.assign(poly_.size(), {});
  ipoly_by_support_.assign(4 * poly_.size(), 0.0);
  qstart_.assign(static_cast<std::size_t>(k_ + 1) * (k_ + 1), 0.0);
  Eigen::Matrix4d V;
  for (int r = 0; r < 4; ++r) {
    const double a = r / 3.0;
    V(r, 0) = 1, V(r, 1) = a, V(r, 2) = a * a, V(r, 3) = a * a * a;
  }
  const Eigen::Matrix4d Vinv = V.inverse();
  std::vector<double> R;
  for (int sp = 0; sp < k_; ++sp) {
    Eigen::Matrix<double, 4, Eigen::Dynamic> vals(4, k_ + 1);
    for (int r = 0; r < 4; ++r) {
      // a = 1 is evaluated as the limit from inside the span (the same value: R is continuous).
      reactions(sp + (r == 3 ? 1.0 - 1e-15 : r / 3.0), R);
      for (int j = 0; j <= k_; ++j) vals(r, j) = R[j];
    }
    const Eigen::Matrix<double, 4, Eigen::Dynamic> c = Vinv * vals;
    for (int j = 0; j <= k_; ++j) {
      auto& pc = poly_[static_cast<std::size_t>(sp) * (k_ + 1) + j];
      for (int q = 0; q < 4; ++q) pc[q] = c(q, j);
      ipoly_[static_cast<std::size_t>(sp) * (k_ + 1) + j] = {pc[0], pc[1] / 2, pc[2] / 3, pc[3] / 4};
      for (int q = 0; q < 4; ++q)
        ipoly_by_support_[(static_cast<std::size_t>(sp) * 4 + q) * (k_ + 1) + j] =
            ipoly_[static_cast<std::size_t>(sp) * (k_ + 1) + j][static_cast<std::size_t>(q)];
      qstart_[static_cast<std::size_t>(sp + 1) * (k_ + 1) + j] =
          qstart_[static_cast<std::size_t>(sp) * (k_ + 1) + j] + pc[0] + pc[1] / 2 + pc[2] / 3 + pc[3] / 4;
    }
  }
}

namespace {
// R_j += w (Q_j(ah) - Q_j(al)), Q_j(a) = qs_j + a (c0_j + a (c1_j + a (c2_j + a c3_j))) on the
// spans of the pad's ends (coefficient q of support j at [q J + j]).
template <int NJ>
void add_pad_span_integrals(int Jd, const double* __restrict qsl, const double* __restrict cl, double al,
                            const double* __restrict qsh, const double* __restrict ch, double ah,
                            double w, double* __restrict R) {
  const int J = NJ > 0 ? NJ : Jd;  // NJ > 0: the support count at compile time
  for (int j = 0; j < J; ++j) {
    const double ql = qsl[j] + al * (cl[j] + al * (cl[J + j] + al * (cl[2 * J + j] + al * cl[3 * J + j])));
    const double qh = qsh[j] + ah * (ch[j] + ah * (ch[J + j] + ah * (ch[2 * J + j] + ah * ch[3 * J + j])));
    R[j] += w * (qh - ql);
  }
}
}  // namespace

void StaticBeam::add_pad_reactions(double Xc, double Lp, double share, double* R) const {
  const int J = k_ + 1;
  // loaded_span without the library floor (X >= 0 here: truncation is floor).
  auto locate = [this](double X, int& s, double& a) {
    X = std::clamp(X, 0.0, static_cast<double>(k_));
    s = std::min(static_cast<int>(X), k_ - 1);
    a = X - s;
  };
  if (Lp <= 0) {
    if (Xc < 0 || Xc > k_) return;
    int s;
    double a;
    locate(Xc, s, a);
    const std::array<double, 4>* c = poly_.data() + static_cast<std::size_t>(s) * J;
    for (int j = 0; j < J; ++j) R[j] += share * (c[j][0] + a * (c[j][1] + a * (c[j][2] + a * c[j][3])));
    return;
  }
  const double lo = std::max(Xc - 0.5 * Lp, 0.0), hi = std::min(Xc + 0.5 * Lp, static_cast<double>(k_));
  if (!(hi > lo)) return;
  int sl, sh;
  double al, ah;
  locate(lo, sl, al);
  locate(hi, sh, ah);
  const double w = share / Lp;
  // The antiderivative c0 a + c1 a^2 / 2 + c2 a^3 / 3 + c3 a^4 / 4 from the span's start, with the
  // divided coefficients precomputed (a * c3 / 4 = a * (c3 / 4) exactly: a power of two).
  // Coefficient q of support j at [q J + j] (the loop over the supports vectorizes).
  const double* cl = ipoly_by_support_.data() + static_cast<std::size_t>(sl) * 4 * J;
  const double* ch = ipoly_by_support_.data() + static_cast<std::size_t>(sh) * 4 * J;
  const double* qsl = qstart_.data() + static_cast<std::size_t>(sl) * J;
  const double* qsh = qstart_.data() + static_cast<std::size_t>(sh) * J;
  switch (J) {  // unrolled for the usual units (k = 1 .. 4)
    case 2: add_pad_span_integrals<2>(J, qsl, cl, al, qsh, ch, ah, w, R); break;
    case 3: add_pad_span_integrals<3>(J, qsl, cl, al, qsh, ch, ah, w, R); break;
    case 4: add_pad_span_integrals<4>(J, qsl, cl, al, qsh, ch, ah, w, R); break;
    case 5: add_pad_span_integrals<5>(J, qsl, cl, al, qsh, ch, ah, w, R); break;
    default: add_pad_span_integrals<0>(J, qsl, cl, al, qsh, ch, ah, w, R); break;
  }
}

// ---- ModalField ----

ModalField::ModalField(const BeamModes& modes, std::vector<double> stations)
    : k_(modes.spans()), x_(std::move(stations)) {
  const int nm = modes.size();
  const int S = static_cast<int>(x_.size());
  D_.resize(S, nm);
  M_.resize(S, nm);
  R_.resize(k_ + 1, nm);
  Dmid_.resize(k_, nm);
  omega_.resize(nm);
  for (int m = 0; m < nm; ++m) {
    omega_[m] = modes.mode(m).frequency_ratio;
    for (int s = 0; s < S; ++s) {
      D_(s, m) = modes.shape(m, x_[s]);
      M_(s, m) = modes.curvature(m, x_[s]) / (kPi * kPi);
    }
    for (int i = 0; i < k_; ++i) Dmid_(i, m) = modes.shape(m, i + 0.5);
    for (int j = 0; j <= k_; ++j) {
      const double right = j < k_ ? modes.third_derivative(m, j, 0.0) : 0.0;
      const double left = j > 0 ? modes.third_derivative(m, j - 1, 1.0) : 0.0;
      R_(j, m) = 2.0 / (kPi * kPi * kPi * kPi) * (right - left);  // R = EI [y'''(+) - y'''(-)]
    }
  }
  support_station_.assign(k_ + 1, -1);
  for (int s = 0; s < S; ++s) {
    const double r = std::round(x_[s]);
    if (std::abs(x_[s] - r) < 1e-12 && r >= 0 && r <= k_) support_station_[static_cast<int>(r)] = s;
  }
}

std::shared_ptr<const ModalField> shared_modal_field(const BeamModes& modes, int per_span) {
  struct Entry {
    int spans, count, per_span;
    std::shared_ptr<const ModalField> field;
  };
  thread_local std::vector<Entry> cache;  // most recently used last
  for (auto it = cache.begin(); it != cache.end(); ++it)
    if (it->spans == modes.spans() && it->count == modes.size() && it->per_span == per_span) {
      std::rotate(it, it + 1, cache.end());
      return cache.back().field;
    }
  auto field = std::make_shared<const ModalField>(modes, unit_stations(modes.spans(), per_span));
  if (cache.size() == 8) cache.erase(cache.begin());
  cache.push_back({modes.spans(), modes.size(), per_span, field});
  return field;
}

// ---- FreeVibration ----

FreeVibration::FreeVibration(const std::vector<double>& omega, double xi,
                             const std::vector<double>& a0, const std::vector<double>& v0)
    : w_(omega), xi_(xi) {
  const std::size_t n = w_.size();
  amp_.resize(n);
  c_.resize(n);
  s_.resize(n);
  for (std::size_t m = 0; m < n; ++m) {
    const double wd = w_[m] * std::sqrt(1.0 - xi * xi);
    const double B = (v0[m] + xi * w_[m] * a0[m]) / wd;
    amp_[m] = std::hypot(a0[m], B);
    c_[m] = {a0[m], -B};
    s_[m] = {-xi * w_[m], wd};
  }
}

double FreeVibration::coordinate(int m, double tau) const {
  return (c_[m] * std::exp(s_[m] * tau)).real();
}

double FreeVibration::bound(const double* c, long stride, double tau) const {
  double b = 0;
  for (int m = 0; m < size(); ++m)
    b += std::abs(c[m * stride]) * amp_[m] * std::exp(-xi_ * w_[m] * tau);
  return b;
}

double free_vibration_duration(const FreeVibration& fv, const Eigen::MatrixXd& deflection,
                               double passage_max, std::optional<double> headway_tau,
                               double fraction) {
  if (fv.size() == 0) return 0.0;
  double w_min = fv.omega(0);
  for (int m = 1; m < fv.size(); ++m) w_min = std::min(w_min, fv.omega(m));
  double b0 = 0;
  for (int s = 0; s < deflection.rows(); ++s) {
    double b = 0;
    for (int m = 0; m < fv.size(); ++m) b += std::abs(deflection(s, m)) * fv.amplitude(m);
    b0 = std::max(b0, b);
  }
  const double level = fraction * passage_max;
  double T = 0;
  if (b0 > level) {
    // Every mode decays at least as fast as the slowest: the bound is below `level` by then.
    T = fv.xi() > 0 ? std::log(b0 / level) / (fv.xi() * w_min) : std::numeric_limits<double>::infinity();
    T = std::min(T, kFreePeriodsMax * 2.0 * kPi / w_min);
  }
  if (headway_tau) T = std::min(T, std::max(0.0, *headway_tau));
  return T;
}

void signed_peaks(const double* v, long n, long stride, double& vmax, double& vmin) {
  long imax = 0, imin = 0;
  if (stride == 1 && n > 1) {
    // The first sample beating all before it (first_best_index, numerics.h): the first of the
    // largest after sample 0, if it beats sample 0.
    auto id = [](double x) { return x; };
    const long a = first_best_index(v + 1, n - 1, v[0], id, [](double x, double y) { return x > y; });
    const long b = first_best_index(v + 1, n - 1, v[0], id, [](double x, double y) { return x < y; });
    imax = a >= 0 ? a + 1 : 0;
    imin = b >= 0 ? b + 1 : 0;
  } else {
    for (long i = 1; i < n; ++i) {
      if (v[i * stride] > v[imax * stride]) imax = i;
      if (v[i * stride] < v[imin * stride]) imin = i;
    }
  }
  auto refine = [&](long i) {
    const double y1 = v[i * stride];
    if (i <= 0 || i >= n - 1) return y1;
    const double y0 = v[(i - 1) * stride], y2 = v[(i + 1) * stride];
    const double curv = y0 - 2.0 * y1 + y2;
    return curv != 0 ? y1 - (y0 - y2) * (y0 - y2) / (8.0 * curv) : y1;
  };
  if (n <= 0) return;
  vmax = std::max(vmax, refine(imax));
  vmin = std::min(vmin, refine(imin));
}

namespace {
void scan_extremes(const Eigen::MatrixXd& C, const double* X, long n, double* vmax, double* vmin,
                   bool refined, ScanScratch& scratch);
}  // namespace

namespace {
// ---- The extremes of the free vibration (free_vibration_extremes) ----
//
// A row y(tau) = sum_m C_m a_m(tau) = Re sum_m d_m e^{s_m tau} (d_m = C_m c_m) is closed form with
// every derivative: y^(n)(tau) = Re sum_m d_m s_m^n e^{s_m tau}, |s_m| = w_m, and |y^(n)(tau)| <=
// sum_m |C_m| A_m w_m^n e^{-xi w_m tau} =: D_n(tau), decreasing in tau. Per row:
//  * rows whose amplitude bound D_0(0) cannot beat the incoming extremes are skipped; a row whose
//    modes all share one frequency has a closed-form maximum (its first crest, or an end);
//  * pass 1: coarse samples, kFreeCoarse a period of the fastest mode, in blocks of kFreeBlock
//    stretches from an exact start (the closed form; a rotation by e^{s h} inside the block): the
//    largest and smallest sample of each block and of the row. A damped row stops where D_0 can
//    no longer beat what it has reached;
//  * pass 2: the stretches around the largest (smallest) sample first, then every block and
//    stretch whose bound max(y_a, y_b) + D_2 h^2 / 8 (y minus its chord is at most D_2 (t - a)
//    (b - t) / 2) beats the row's extreme so far is refined: the Taylor polynomial of degree
//    kFreeTaylor about the stretch's mid-point (truncation <= D_0 (w_max h/2)^13 / 13! < 1e-15
//    D_0), maximised by branch and bound (the same chord bound with the local second derivative
//    |P''(c)| + D_3 |t - c|; where P'' + D_3 |t - c| < 0 the stretch is concave and Newton on
//    P' = 0 finds its one maximum). The result is the continuous maximum to about 1e-13 of D_0.
constexpr double kFreeCoarse = 8.0;  // coarse samples a period of the fastest mode  // coarse samples a period of the fastest mode  // coarse samples a period of the fastest mode  // coarse samples a period of the fastest mode  // coarse samples a period of the fastest mode
constexpr long kFreeBlock = 32;      // stretches a block
constexpr int kFreeTaylor = 12;      // degree of the local polynomial

// P, P', P'' of p_0 + p_1 t + ... + p_K t^K at t (Horner).
inline void poly_eval(const double* p, double t, double& v, double& d1, double& d2) {
  v = p[kFreeTaylor], d1 = 0.0, d2 = 0.0;
  for (int n = kFreeTaylor - 1; n >= 0; --n) {
    d2 = d2 * t + d1;
    d1 = d1 * t + v;
    v = v * t + p[n];
  }
  d2 *= 2.0;
}

inline double poly_value(const double* p, double t) {
  double v = p[kFreeTaylor];
  for (int n = kFreeTaylor - 1; n >= 0; --n) v = v * t + p[n];
  return v;
}

// The crest of P between lo < hi, where P' > 0 at lo and P' < 0 at hi (concave between): Newton
// on P' = 0 from t, kept inside the shrinking bracket by bisection, until a step is below tol.
double concave_crest(const double* p, double lo, double hi, double t, double tol) {
  for (int it = 0; it < 40; ++it) {
    double v, d, dd;
    poly_eval(p, t, v, d, dd);
    if (d > 0) lo = t;
    else hi = t;
    double next = t - d / dd;
    if (!(next > lo && next < hi)) next = 0.5 * (lo + hi);
    const double step = std::abs(next - t);
    t = next;
    if (step <= tol) break;
  }
  return t;
}

// max(best, max of P on [-L, L]), with |P'''| <= D3 there.
double poly_max(const double* p, double L, double D3, double best) {
  struct Interval {
    double a, b, pa, pb;
    int depth;
  };
  std::array<Interval, 128> stack;
  int top = 0;
  stack[top++] = {-L, L, poly_value(p, -L), poly_value(p, L), 0};
  best = std::max({best, stack[0].pa, stack[0].pb});
  while (top > 0) {
    const Interval iv = stack[--top];
    const double c = 0.5 * (iv.a + iv.b), hw = 0.5 * (iv.b - iv.a);
    double pc, dc, d2c;
    poly_eval(p, c, pc, dc, d2c);
    best = std::max(best, pc);
    const double curv = D3 * hw;  // |P''(t) - P''(c)| on the interval
    if (std::max(iv.pa, iv.pb) + (std::abs(d2c) + curv) * hw * hw * 0.5 <= best) continue;
    if (d2c + curv < 0) {  // concave: one maximum, where P' = 0 if P' changes sign
      double v, da, db, dd;
      poly_eval(p, iv.a, v, da, dd);
      poly_eval(p, iv.b, v, db, dd);
      if (!(da > 0 && db < 0)) continue;  // at an end: counted
      const double t = concave_crest(p, iv.a, iv.b, iv.a + da * (iv.b - iv.a) / (da - db), 1e-13 * L);
      best = std::max(best, poly_value(p, t));
      continue;
    }
    // An inflection may lie inside: split (a stretch of 2^-40 of a sample step holds nothing).
    if (iv.depth >= 40 || top + 2 > static_cast<int>(stack.size())) continue;
    stack[top++] = {iv.a, c, iv.pa, pc, iv.depth + 1};
    stack[top++] = {c, iv.b, pc, iv.pb, iv.depth + 1};
  }
  return best;
}

// max(best, max of P on [-L, L]), |P'''| <= D3 there. The usual stretch is concave (a crest): its
// one maximum by Newton on P' = 0 from the secant of P' between the ends; otherwise poly_max.
double stretch_max(const double* p, double L, double D3, double best) {
  if (!(2.0 * p[2] + D3 * L < 0)) return poly_max(p, L, D3, best);
  double v, da, db, dd;
  poly_eval(p, -L, v, da, dd);
  poly_eval(p, L, v, db, dd);
  if (!(da > 0 && db < 0)) return best;  // the maximum is at an end: a coarse sample, counted
  // A step of 1e-9 L leaves the value off by P'' (1e-9 L)^2 / 2: nothing.
  const double t = concave_crest(p, -L, L, -L + 2.0 * L * da / (da - db), 1e-9 * L);
  return std::max(best, poly_value(p, t));
}

// Largest value of Re(D e^{s tau}) on [0, T] (one frequency): an end, or the first crest, where
// y' = |D s| e^{-sigma tau} cos(w_d tau + arg(D s)) falls through zero (later crests are no larger).
double crest_max(std::complex<double> D, std::complex<double> s, double T) {
  double best = std::max(D.real(), (D * std::exp(s * T)).real());
  const double wd = s.imag();
  if (!(wd > 0) || D == 0.0) return best;
  double t = (0.5 * kPi - std::arg(D * s)) / wd;  // w_d t + arg(D s) = pi / 2 (mod 2 pi)
  const double period = 2.0 * kPi / wd;
  t -= std::floor(t / period) * period;
  if (t <= T) best = std::max(best, (D * std::exp(s * t)).real());
  return best;
}

// An upper bound of Q(t) = p_0 + p_1 t + ... + p_4 t^4 on [-L, L]; +inf unless Q is concave there.
// Concave with Q'' <= -kappa: Q(u) <= Q(t) + Q'(t) (u - t) - kappa (u - t)^2 / 2 <= Q(t) +
// Q'(t)^2 / (2 kappa) for any t, here one Newton step from the secant of Q' between the ends.
double quartic_bound(const double* p, double L) {
  const double kappa = -(2.0 * p[2] + 6.0 * std::abs(p[3]) * L + 12.0 * std::max(p[4], 0.0) * L * L);
  if (!(kappa > 0)) return std::numeric_limits<double>::infinity();
  auto q = [p](double t) { return p[0] + t * (p[1] + t * (p[2] + t * (p[3] + t * p[4]))); };
  auto dq = [p](double t) { return p[1] + t * (2.0 * p[2] + t * (3.0 * p[3] + t * 4.0 * p[4])); };
  const double da = dq(-L), db = dq(L);
  if (!(da > 0)) return q(-L);  // decreasing from -L on
  if (!(db < 0)) return q(L);   // increasing up to L
  double t = -L + 2.0 * L * da / (da - db);
  t = std::clamp(t - dq(t) / (2.0 * p[2] + t * (6.0 * p[3] + 12.0 * p[4] * t)), -L, L);
  const double d = dq(t);
  return q(t) + d * d / (2.0 * kappa);
}

// The scan of one free vibration over [0, duration], for any number of coefficient matrices: one
// pass over blocks of kFreeBlock stretches, every row of a block screened and refined against its
// extremes so far. Its buffers are a block long: a case allocates no more than a few KiB here
// (whole-duration buffers of 40-250 KiB made the heap's top grow and shrink every case, which on
// this machine doubled the wall-clock time of BM_PartialCaseWithField for fewer instructions).
constexpr std::size_t kFreeArena = 4096;     // doubles: the buffers of up to 38 modes
constexpr std::size_t kFreeArenaRows = 512;  // rows

class FreeScan {
 public:
  FreeScan(const FreeVibration& fv, double duration) : fv_(fv), nm_(fv.size()), T_(duration) {
    if (nm_ == 0 || !(duration > 0)) return;
    double w_max = 0;
    for (int m = 0; m < nm_; ++m) w_max = std::max(w_max, fv.omega(m));
    N_ = std::max(1L, static_cast<long>(std::ceil(duration * w_max * kFreeCoarse / (2.0 * kPi))));
    h_ = duration / static_cast<double>(N_);
    nb_ = (N_ + kFreeBlock - 1) / kFreeBlock;
    const std::size_t nm = static_cast<std::size_t>(nm_), K1 = kFreeTaylor + 1, B1 = kFreeBlock + 1;
    const std::size_t need = nm * (2 + 2 + 2 * K1 + kPowers + 1 + 2 + 2 * B1) + B1;
    double* next = need <= arena_.size() ? arena_.data() : (heap_.resize(need), heap_.data());
    auto take = [&next](std::size_t n) { double* p = next; next += n; return p; };
    rot_ = take(2 * nm), half_ = take(2 * nm), tre_ = take(nm * K1), tim_ = take(nm * K1);
    wn_ = take(nm * kPowers), decay_ = take(nm), zstart_ = take(2 * nm);
    zr_ = take(nm * B1), zi_ = take(nm * B1), y_ = take(B1);
    for (std::size_t m = 0; m < nm; ++m) {
      const std::complex<double> s = fv.exponent()[m];
      const std::complex<double> r = std::exp(s * h_), hr = std::exp(s * (0.5 * h_));
      rot_[2 * m] = r.real(), rot_[2 * m + 1] = r.imag();
      half_[2 * m] = hr.real(), half_[2 * m + 1] = hr.imag();
      std::complex<double> t = 1.0;  // s^n / n!
      for (std::size_t n = 0; n < K1; ++n) {
        tre_[m * K1 + n] = t.real();
        tim_[m * K1 + n] = t.imag();
        t *= s / static_cast<double>(n + 1);
      }
      const double w = fv.omega(static_cast<int>(m));
      double wp = 1.0;
      for (std::size_t q = 0; q < kPowers; ++q, wp *= w) wn_[m * kPowers + q] = wp;
    }
  }
  FreeScan(const FreeScan&) = delete;
  FreeScan& operator=(const FreeScan&) = delete;

  // Rows of C (rows x modes): vmax[r], vmin[r] come in with the extremes so far and go out with
  // the free vibration's counted.
  void extremes(const Eigen::MatrixXd& C, double* vmax, double* vmin) {
    if (C.rows() == 0 || N_ == 0) return;
    C_ = C.data();
    R_ = C.rows();
    select_rows(vmax, vmin);
    const double g = 0.125 * h_ * h_;
    for (long b = 0; b < nb_ && nrows_ > 0; ++b) {
      load_block(b);
      bool any = false;
      for (long q = 0; q < nrows_; ++q) {
        Row& row = rows_[q];
        if (row.stopped) continue;
        // From here on |y| <= D_0: a row whose extremes it cannot beat is done.
        if (b > 0 && fv_.xi() > 0) {
          const double B = bound(row, 0);
          if (!(B > row.hi) && !(-B < row.lo)) {
            row.stopped = true;
            continue;
          }
        }
        any = true;
        const long n = block_n_;
        compute_samples(row, y_);
        const double* y = y_;
        double bh = y[0], bl = y[0];
        for (long i = 1; i < n; ++i) bh = std::max(bh, y[i]), bl = std::min(bl, y[i]);
        row.hi = std::max(row.hi, bh);
        row.lo = std::min(row.lo, bl);
        const double m2 = g * bound(row, 2);
        const bool up = row.up && bh + m2 > row.hi, down = row.down && bl - m2 < row.lo;
        if (!up && !down) continue;
        const Bounds bd = bounds(row);
        if (up) refine_block(row, y, n, +1.0, m2, bd);
        if (down) refine_block(row, y, n, -1.0, m2, bd);
      }
      if (!any) break;
    }
    for (long q = 0; q < nrows_; ++q) {
      const Row& row = rows_[q];
      vmax[row.r] = std::max(vmax[row.r], row.hi);
      vmin[row.r] = std::min(vmin[row.r], row.lo);
    }
  }

 private:
  static constexpr std::size_t kPowers = 6;  // w_m^0 .. w_m^5

  struct Row {  // trivial (no initialisers): the row arena is not filled at construction
    long r;
    bool up, down;   // the largest / smallest can still be beaten
    bool stopped;    // the bound can no longer beat hi, lo
    double hi, lo;   // extremes so far (the incoming ones included)
  };
  struct Bounds {
    double d3 = 0, r5 = 0;  // |y'''| and the fifth-order Taylor remainder over half a stretch
  };

  double tau(long j) const { return static_cast<double>(j) * h_; }
  // Coefficient m of row r: C(r, m), column-major.
  double coef(const Row& row, long m) const { return C_[m * R_ + row.r]; }

  // The rows that can beat their extremes; the closed form for one frequency.
  void select_rows(double* vmax, double* vmin) {
    nrows_ = 0;
    rows_ = row_arena_.data();
    if (static_cast<std::size_t>(R_) > row_arena_.size()) row_heap_.resize(static_cast<std::size_t>(R_)), rows_ = row_heap_.data();
    for (long r = 0; r < R_; ++r) {
      const double* c = C_ + r;  // c[m * R_] = C(r, m)
      double b0 = 0;
      bool one_frequency = true;
      int first = -1;
      for (int m = 0; m < nm_; ++m) {
        const double b = std::abs(c[m * R_]) * fv_.amplitude(m);
        b0 += b;
        if (b != 0) {
          if (first < 0) first = m;
          else one_frequency = one_frequency && fv_.omega(m) == fv_.omega(first);
        }
      }
      Row row;
      row.r = r;
      row.up = b0 > vmax[r];
      row.down = -b0 < vmin[r];
      row.stopped = false;
      row.hi = vmax[r];
      row.lo = vmin[r];
      if (!row.up && !row.down) continue;
      if (first < 0 || one_frequency) {
        const int f = first < 0 ? 0 : first;
        std::complex<double> D = 0.0;
        for (int m = 0; m < nm_; ++m)
          if (fv_.omega(m) == fv_.omega(f)) D += c[m * R_] * fv_.phasor()[static_cast<std::size_t>(m)];
        const std::complex<double> s = fv_.exponent()[static_cast<std::size_t>(f)];
        if (row.up) vmax[r] = std::max(vmax[r], crest_max(D, s, T_));
        if (row.down) vmin[r] = std::min(vmin[r], -crest_max(-D, s, T_));
        continue;
      }
      rows_[nrows_++] = row;
    }
  }

  // sum_m |C_m| A_m w_m^n e^{-xi w_m tau_b} (tau_b: the loaded block's start): bounds |y^(n)|
  // from there on.
  double bound(const Row& row, std::size_t n) const {
    double s = 0;
    for (int m = 0; m < nm_; ++m)
      s += std::abs(coef(row, m)) * decay_[static_cast<std::size_t>(m)] * wn_[static_cast<std::size_t>(m) * kPowers + n];
    return s * (1.0 + 1e-12);
  }
  Bounds bounds(const Row& row) const {
    const double L = 0.5 * h_;
    Bounds bd;
    bd.d3 = bound(row, 3) * (1.0 + 1e-9);  // bounds |P'''| too (its truncation: < 3e-11 D_3)
    bd.r5 = bound(row, 5) * L * L * L * L * L / 120.0;
    return bd;
  }

  // Phasors c_m e^{s_m tau} at the samples of block b (blocks in order): the start from the
  // previous block's end (the closed form every 16 blocks), then rotated by e^{s h}, 1e-16 of
  // the amplitude a rotation; and the amplitudes A_m e^{-xi w_m tau_b} at its start.
  void load_block(long b) {
    const std::size_t nm = static_cast<std::size_t>(nm_), B1 = kFreeBlock + 1;
    const long j0 = b * kFreeBlock, n = std::min(N_, j0 + kFreeBlock) - j0 + 1;
    for (std::size_t m = 0; m < nm; ++m) {
      if (b % 16 == 0) {
        const std::complex<double> z = fv_.phasor()[m] * std::exp(fv_.exponent()[m] * tau(j0));
        zstart_[2 * m] = z.real(), zstart_[2 * m + 1] = z.imag();
      }
      double re = zstart_[2 * m], im = zstart_[2 * m + 1];
      const double rr = rot_[2 * m], ri = rot_[2 * m + 1];
      double* zr = &zr_[m * B1];
      double* zi = &zi_[m * B1];
      for (long i = 0; i < n; ++i) {
        zr[i] = re, zi[i] = im;
        const double t = re * rr - im * ri;
        im = re * ri + im * rr;
        re = t;
      }
      zstart_[2 * m] = zr[n - 1], zstart_[2 * m + 1] = zi[n - 1];  // the next block's start
      const int q = static_cast<int>(m);
      const double rate = fv_.xi() * fv_.omega(q);
      decay_[m] = fv_.amplitude(q) * (rate > 0 ? std::exp(-rate * tau(j0)) : 1.0);
    }
    block_n_ = n;
  }

  // The row's samples in the loaded block into y.
  void compute_samples(const Row& row, double* __restrict y) const {
    const int nm = nm_;
    const long n = block_n_;
    const std::size_t B1 = kFreeBlock + 1;
    const double c0 = coef(row, 0);
    const double* __restrict z0 = zr_;
    for (long i = 0; i < n; ++i) y[i] = c0 * z0[i];
    for (int m = 1; m < nm; ++m) {
      const double cm = coef(row, m);
      const double* __restrict zm = &zr_[static_cast<std::size_t>(m) * B1];
      for (long i = 0; i < n; ++i) y[i] += cm * zm[i];
    }
  }

  // Refines every stretch of the loaded block (samples y) whose bound max(y_a, y_b) + m2 beats
  // the row's largest (sign -1: smallest) so far: the stretches beside a sample above it less m2.
  void refine_block(Row& row, const double* y, long n, double sign, double m2, const Bounds& bd) {
    const double& best = sign > 0 ? row.hi : row.lo;
    double threshold = sign * best - m2;
    long done = -1;  // stretches up to this one are done
    for (long i = 0; i < n; ++i) {
      if (!(sign * y[i] > threshold)) continue;
      for (long j = std::max(i - 1, done + 1); j <= i && j + 1 < n; ++j)
        if (std::max(sign * y[j], sign * y[j + 1]) + m2 > sign * best) refine(row, j, sign, bd);
      done = i;
      threshold = sign * best - m2;
    }
  }

  // Refines stretch i of the loaded block (sign -1: the smallest): the Taylor polynomial about
  // its mid-point; first to degree 4 with the remainder R5 (a stretch whose quartic cannot beat
  // the extreme so far is done), then to degree kFreeTaylor, maximised.
  void refine(Row& row, long i, double sign, const Bounds& bd) {
    const std::size_t nm = static_cast<std::size_t>(nm_), K1 = kFreeTaylor + 1, B1 = kFreeBlock + 1;
    const std::size_t zo = static_cast<std::size_t>(i);
    // d_m = sign C_m z_m e^{s_m h/2}: the mode's phasor at the mid-point; p_n = sum_m Re(d_m s_m^n / n!).
    auto phasor = [&](std::size_t m, double& dr, double& di) {
      const double zr = zr_[m * B1 + zo], zi = zi_[m * B1 + zo];
      const double hr = half_[2 * m], hi = half_[2 * m + 1], cm = sign * coef(row, static_cast<long>(m));
      dr = cm * (zr * hr - zi * hi);
      di = cm * (zr * hi + zi * hr);
    };
    std::array<double, kFreeTaylor + 1> p;
    for (std::size_t n = 0; n < 5; ++n) p[n] = 0.0;
    for (std::size_t m = 0; m < nm; ++m) {
      double dr, di;
      phasor(m, dr, di);
      const double* tr = &tre_[m * K1];
      const double* ti = &tim_[m * K1];
      for (std::size_t n = 0; n < 5; ++n) p[n] += dr * tr[n] - di * ti[n];
    }
    double& best = sign > 0 ? row.hi : row.lo;
    const double bs = sign * best, L = 0.5 * h_;
    if (quartic_bound(p.data(), L) + bd.r5 <= bs) return;
    for (std::size_t n = 5; n < K1; ++n) p[n] = 0.0;
    for (std::size_t m = 0; m < nm; ++m) {
      double dr, di;
      phasor(m, dr, di);
      const double* tr = &tre_[m * K1];
      const double* ti = &tim_[m * K1];
      for (std::size_t n = 5; n < K1; ++n) p[n] += dr * tr[n] - di * ti[n];
    }
    best = sign * stretch_max(p.data(), L, bd.d3, bs);
  }

  const FreeVibration& fv_;
  int nm_;
  double T_, h_ = 0;
  long N_ = 0, nb_ = 0, block_n_ = 0;
  const double* C_ = nullptr;  // the coefficients of the rows being scanned (column-major)
  long R_ = 0;
  std::array<double, kFreeArena> arena_;  // not initialised: written before read
  std::vector<double> heap_;              // instead of the arena when it is too small
  double *rot_ = nullptr, *half_ = nullptr, *tre_ = nullptr, *tim_ = nullptr, *wn_ = nullptr;
  double *decay_ = nullptr, *zstart_ = nullptr, *zr_ = nullptr, *zi_ = nullptr, *y_ = nullptr;
  std::array<Row, kFreeArenaRows> row_arena_;
  std::vector<Row> row_heap_;
  Row* rows_ = nullptr;
  long nrows_ = 0;
};
}  // namespace

void free_vibration_extremes(const FreeVibration& fv, const Eigen::MatrixXd& C, double duration,
                             double dtau, std::vector<double>& vmax, std::vector<double>& vmin) {
  // The passage step is not needed: the motion is closed form.
  (void)dtau;
  if (!(duration > 0) || fv.size() == 0 || C.rows() == 0) return;
  FreeScan scan(fv, duration);
  scan.extremes(C, vmax.data(), vmin.data());
}

void free_vibration_magnitudes(const FreeVibration& fv, const Eigen::MatrixXd& C, double duration,
                               long group, const std::vector<double>& floor, std::vector<double>& fmax,
                               std::vector<double>& fmin) {
  const double inf = std::numeric_limits<double>::infinity();
  const long R = C.rows();
  fmax.assign(static_cast<std::size_t>(R), -inf);
  fmin.assign(static_cast<std::size_t>(R), inf);
  if (!(duration > 0) || fv.size() == 0 || R == 0 || group < 1) return;
  FreeScan scan(fv, duration);
  // First the row of the largest amplitude bound of every group, exactly (one scan): its largest
  // |y| starts the group's.
  const long groups = (R + group - 1) / group;
  std::vector<long> first(static_cast<std::size_t>(groups));
  Eigen::MatrixXd top(groups, C.cols());
  std::vector<double> tmax(static_cast<std::size_t>(groups), -inf), tmin(static_cast<std::size_t>(groups), inf);
  for (long g = 0; g < groups; ++g) {
    double b_first = -1;
    for (long r = g * group; r < std::min(R, (g + 1) * group); ++r) {
      double b = 0;
      for (int m = 0; m < fv.size(); ++m) b += std::abs(C(r, m)) * fv.amplitude(m);
      if (b > b_first) b_first = b, first[static_cast<std::size_t>(g)] = r;
    }
    top.row(g) = C.row(first[static_cast<std::size_t>(g)]);
  }
  scan.extremes(top, tmax.data(), tmin.data());
  // Then the others (one scan): they count where they beat min(floor, the group's) in magnitude.
  Eigen::MatrixXd rest(R - groups, C.cols());
  std::vector<double> rmax, rmin;
  for (long r = 0, i = 0; r < R; ++r) {
    const std::size_t g = static_cast<std::size_t>(r / group);
    if (r == first[g]) continue;
    rest.row(i++) = C.row(r);
    const double t = std::min(floor[static_cast<std::size_t>(r)], std::max(tmax[g], -tmin[g]));
    rmax.push_back(t);
    rmin.push_back(-t);
  }
  scan.extremes(rest, rmax.data(), rmin.data());
  for (long r = 0, i = 0; r < R; ++r) {
    const std::size_t g = static_cast<std::size_t>(r / group), q = static_cast<std::size_t>(r);
    if (r == first[g]) {
      fmax[q] = tmax[g], fmin[q] = tmin[g];
    } else {
      fmax[q] = rmax[static_cast<std::size_t>(i)], fmin[q] = rmin[static_cast<std::size_t>(i)];
      ++i;
    }
  }
}

FreeVibration free_accelerations(const FreeVibration& fv) {
  // a(tau) = Re(c e^{s tau}) => a'' = Re(c s^2 e^{s tau}), a''' = Re(c s^3 e^{s tau}): a free
  // vibration of the same modes from (a''(0), a'''(0)).
  const int n = fv.size();
  std::vector<double> w(n), a0(n), v0(n);
  for (int m = 0; m < n; ++m) {
    w[m] = fv.omega(m);
    const std::complex<double> c = fv.phasor()[m], s = fv.exponent()[m];
    a0[m] = (c * s * s).real();
    v0[m] = (c * s * s * s).real();
  }
  return FreeVibration(w, fv.xi(), a0, v0);
}

void modal_accelerations(const std::vector<double>& omega, double xi, const double* alpha,
                         const double* velocity, const double* force, long n, double* accel) {
  const std::size_t nm = omega.size();
  for (long i = 0; i < n; ++i) {
    const std::size_t o = static_cast<std::size_t>(i) * nm;
    for (std::size_t m = 0; m < nm; ++m) {
      const double w = omega[m];
      accel[o + m] = force[o + m] - 2.0 * xi * w * velocity[o + m] - w * w * alpha[o + m];
    }
  }
}

std::vector<double> support_reactions(const ModalField& field, const FieldSamples& s) {
  if (!s.alpha || !s.force || !s.reactions_qs)
    throw std::invalid_argument("support_reactions: alpha, force and reactions_qs are required");
  const int nm = field.modes();
  const long J = field.spans() + 1;
  const Eigen::MatrixXd& Rm = field.reaction();
  const std::vector<double>& w = field.omega();
  std::vector<double> R(static_cast<std::size_t>(std::max(0L, s.n) * J));
  for (long i = 0; i < s.n; ++i)
    for (long j = 0; j < J; ++j) {
      double v = s.reactions_qs[static_cast<std::size_t>(i * J + j)];
      for (int m = 0; m < nm; ++m) {
        const std::size_t o = static_cast<std::size_t>(i) * nm + m;
        v += Rm(j, m) * (s.alpha[o] - s.force[o] / (w[m] * w[m]));
      }
      R[static_cast<std::size_t>(i * J + j)] = v;
    }
  return R;
}

// ---- FieldEnvelope ----

namespace {
// ---- Exact extremes of many sampled series: Y = C X (rows of C x samples, columns of X). ----
//
// Row extremes of Y = C X over the columns of X (nm x n, column-major = point-major samples),
// each refined by a parabola through its neighbours in time (not the first and last sample);
// merged into vmax / vmin. The result is that of evaluating every sample of every row: the first
// largest and the first smallest sample of each row, then its refinement, bit for bit (a sample
// is always the sum c_r0 x_0 + c_r1 x_1 + ... in that order).
//
// Few rows: every sample is evaluated. Otherwise Y is evaluated on every kStride-th column, and a
// stretch of l = b - a samples between two such columns a, b is evaluated sample by sample only
// for the rows that it could give a larger extreme. Bounds on the samples a < i < b of row r,
// from its largest changes over one sample D1_r = sum_m |C_rm| max |X_m,i+1 - X_m,i| and
// D2_r = sum_m |C_rm| max |X_m,i+1 - 2 X_m,i + X_m,i-1|:
//   first order   y_i <= (y_a + y_b + D1_r l) / 2      (from y_i <= y_a + D1 (i - a), y_b + D1 (b - i)),
//   second order  y_i <= max(y_a, y_b) + D2_r l^2 / 8  (y_i less the chord through y_a, y_b is the
//                 discrete Green's function applied to the second differences: at most
//                 D2 (i - a) (b - i) / 2),
// and their mirror images below; the smaller counts. With D1, D2 over the whole series, both are
// below max(y_a, y_b) + Delta_r, Delta_r = min(D1_r l / 2, D2_r l^2 / 8): a coarse sample above
// threshold - Delta_r flags the two stretches beside it (all rows at once, bit masks); a flagged
// stretch is bounded again with its own D1, D2 and the row's threshold of the moment, and
// evaluated if it can still beat it. A row's threshold is its largest sample so far (a stretch
// whose bound cannot beat it holds no sample as large, so the first largest sample is found, ties
// included) or the incoming extreme less what a refinement can add: a refined peak
// y1 - (y0 - y2)^2 / (8 (y0 - 2 y1 + y2)) exceeds its sample by at most |y0 - 2 y1 + y2| / 8 <=
// D2_r / 8. Rounding: a sample is a sum of nm products, off by at most nm eps S_r with
// S_r = sum_m |C_rm| max_i |X_m,i|; a slack of 1e-12 (S_r (1 + l^2) + |threshold|) covers that and
// the rounding of the bounds (for nm up to thousands of modes).
constexpr long kStride = 16;  // 8 costs the same instructions and twice the scratch (callgrind, perf)
constexpr long kDenseRows = 8;  // up to this many rows, every sample is evaluated

// hi = y > hi ? y : hi and lo = y < lo ? y : lo elementwise, with ihi / ilo = at where they
// change (the scalar loop's semantics, NaN included: MAXPD / MINPD return their second operand
// unless the first is strictly larger / smaller).
void running_extremes(const double* y, long R, double at, double* hi, double* lo, double* ihi, double* ilo) {
  long r = 0;
#if defined(__SSE2__)
  const __m128d va = _mm_set1_pd(at);
  for (; r + 2 <= R; r += 2) {
    const __m128d v = _mm_loadu_pd(y + r), h = _mm_loadu_pd(hi + r), l = _mm_loadu_pd(lo + r);
    const __m128d up = _mm_cmpgt_pd(v, h), down = _mm_cmplt_pd(v, l);
    _mm_storeu_pd(hi + r, _mm_max_pd(v, h));
    _mm_storeu_pd(lo + r, _mm_min_pd(v, l));
    _mm_storeu_pd(ihi + r, _mm_or_pd(_mm_and_pd(up, va), _mm_andnot_pd(up, _mm_loadu_pd(ihi + r))));
    _mm_storeu_pd(ilo + r, _mm_or_pd(_mm_and_pd(down, va), _mm_andnot_pd(down, _mm_loadu_pd(ilo + r))));
  }
#endif
  for (; r < R; ++r) {
    if (y[r] > hi[r]) hi[r] = y[r], ihi[r] = at;
    if (y[r] < lo[r]) lo[r] = y[r], ilo[r] = at;
  }
}

// out_r = sum_m C(r, m) x_m for every row r, in the order of the modes (C column-major, R rows).
void column_values(const double* __restrict c, long R, long nm, const double* __restrict x,
                   double* __restrict out) {
  const double x0 = x[0];
  for (long r = 0; r < R; ++r) out[r] = c[r] * x0;
  for (long m = 1; m < nm; ++m) {
    const double xm = x[m];
    const double* __restrict cm = c + m * R;
    for (long r = 0; r < R; ++r) out[r] += cm[r] * xm;
  }
}

// Bit r of mask: y_r > above_r or y_r < below_r.
void flag_outside(const double* y, long R, const double* above, const double* below, std::uint64_t* mask) {
  for (long w = 0; w * 64 < R; ++w) {
    const long r0 = w * 64, r1 = std::min(R, r0 + 64);
    std::uint64_t bits = 0;
    long r = r0;
#if defined(__SSE2__)
    for (; r + 2 <= r1; r += 2) {
      const __m128d v = _mm_loadu_pd(y + r);
      const __m128d out = _mm_or_pd(_mm_cmpgt_pd(v, _mm_loadu_pd(above + r)), _mm_cmplt_pd(v, _mm_loadu_pd(below + r)));
      bits |= static_cast<std::uint64_t>(_mm_movemask_pd(out)) << (r - r0);
    }
#endif
    for (; r < r1; ++r)
      if (y[r] > above[r] || y[r] < below[r]) bits |= std::uint64_t{1} << (r - r0);
    mask[w] = bits;
  }
}

// Samples a < i < b of one row (coefficients cr, sum_m cr_m X(m, i) in the order of the modes)
// into its first largest / smallest sample so far; NM > 0: nm = NM at compile time.
template <int NM>
void stretch_extremes(const double* __restrict X, long nm, const double* __restrict cr, long a, long b,
                      double& hi, double& lo, long& ihi, long& ilo) {
  const long count = NM > 0 ? NM : nm;
  double h = hi, lw = lo;
  long ih = ihi, il = ilo;
  for (long i = a + 1; i < b; ++i) {
    const double* x = X + i * count;
    double y = cr[0] * x[0];
    for (long m = 1; m < count; ++m) y += cr[m] * x[m];
    if (y > h || (y == h && i < ih)) h = y, ih = i;
    if (y < lw || (y == lw && i < il)) lw = y, il = i;
  }
  hi = h, lo = lw, ihi = ih, ilo = il;
}

void scan_extremes(const Eigen::MatrixXd& C, const double* X, long n, double* vmax, double* vmin,
                   bool refined, ScanScratch& scratch) {
  const long R = C.rows(), nm = C.cols();
  if (n <= 0 || R == 0) return;
  const double* c = C.data();
  auto value = [&](long r, long col) {  // one row's sum, in the order of `column`
    const double* x = X + col * nm;
    double v = c[r] * x[0];
    for (long m = 1; m < nm; ++m) v += c[m * R + r] * x[m];
    return v;
  };
  auto column = [&](long col, double* out) { column_values(c, R, nm, X + col * nm, out); };
  auto refine = [&](long r, long i, double y1) {
    if (!refined || i <= 0 || i >= n - 1) return y1;
    const double y0 = value(r, i - 1), y2 = value(r, i + 1);
    const double curv = y0 - 2.0 * y1 + y2;
    return curv != 0 ? y1 - (y0 - y2) * (y0 - y2) / (8.0 * curv) : y1;
  };
  if (R <= kDenseRows || n <= 2 * kStride) {
    // Every sample, row by row (samples 1 .. n-1 after sample 0: no tie beats an earlier one).
    double* cr = scratch.doubles(static_cast<std::size_t>(nm));
    for (long r = 0; r < R; ++r) {
      double h = value(r, 0), l = h;
      long ih = 0, il = 0;
      for (long m = 0; m < nm; ++m) cr[m] = c[m * R + r];
      switch (nm) {
        case 1: stretch_extremes<1>(X, 1, cr, 0, n, h, l, ih, il); break;
        case 2: stretch_extremes<2>(X, 2, cr, 0, n, h, l, ih, il); break;
        case 3: stretch_extremes<3>(X, 3, cr, 0, n, h, l, ih, il); break;
        case 4: stretch_extremes<4>(X, 4, cr, 0, n, h, l, ih, il); break;
        default: stretch_extremes<0>(X, nm, cr, 0, n, h, l, ih, il); break;
      }
      vmax[r] = std::max(vmax[r], refine(r, ih, h));
      vmin[r] = std::min(vmin[r], refine(r, il, l));
    }
    return;
  }
  // Coarse columns 0, s, 2s, ... and the last one; stretch j runs from col(j) to col(j + 1).
  const long nc = (n - 1 + kStride - 1) / kStride + 1, ns = nc - 1, words = (R + 63) / 64;
  auto col = [&](long j) { return std::min(j * kStride, n - 1); };
  double* Yc = scratch.doubles(static_cast<std::size_t>(R * nc + 13 * R + 2 * nm * ns + 4 * nm));  // [j * R + r]
  long* ihi = scratch.longs(static_cast<std::size_t>(2 * R));  // per row: the first largest / smallest sample
  long* ilo = ihi + R;
  double* hi = Yc + R * nc;  // per row: the largest / smallest sample so far
  double* lo = hi + R;
  double* D1 = lo + R;  // per row: bounds over the whole series
  double* D2 = D1 + R;
  double* S = D2 + R;
  double* thr_hi = S + R;  // per row: what a stretch must beat
  double* thr_lo = thr_hi + R;
  double* above = thr_lo + R;  // per row: a coarse sample beyond these flags its stretches
  double* below = above + R;
  double* ihc = below + R;  // per row: the first coarse column of hi / lo (exact in a double)
  double* ilc = ihc + R;
  double* floor_hi = ilc + R;  // per row: no refinement of a sample below it beats vmax
  double* floor_lo = floor_hi + R;
  double* d1 = floor_lo + R;  // per stretch j and mode m: [m * ns + j]
  double* d2 = d1 + nm * ns;
  double* g1 = d2 + nm * ns;  // per mode: over the whole series
  double* g2 = g1 + nm;
  double* xa = g2 + nm;
  double* cr = xa + nm;  // the coefficients of the row being evaluated
  for (long j = 0; j < nc; ++j) column(col(j), Yc + j * R);
  for (long m = 0; m < nm; ++m) {
    const double* x = X + m;
    double a1 = 0, a2 = 0, ax = std::abs(x[0]);
    for (long j = 0; j < ns; ++j) {
      const long a = col(j), b = col(j + 1);
      double e1 = 0, e2 = 0;
      for (long i = a; i < b; ++i) e1 = std::max(e1, std::abs(x[(i + 1) * nm] - x[i * nm]));
      for (long i = a + 1; i < b; ++i)
        e2 = std::max(e2, std::abs(x[(i + 1) * nm] - 2.0 * x[i * nm] + x[(i - 1) * nm]));
      for (long i = a + 1; i <= b; ++i) ax = std::max(ax, std::abs(x[i * nm]));
      if (a > 0)  // a coarse column is interior to the series: a refined peak can sit there
        a2 = std::max(a2, std::abs(x[(a + 1) * nm] - 2.0 * x[a * nm] + x[(a - 1) * nm]));
      d1[m * ns + j] = e1;
      d2[m * ns + j] = e2;
      a1 = std::max(a1, e1);
      a2 = std::max(a2, e2);
    }
    g1[m] = a1, g2[m] = a2, xa[m] = ax;
  }
  for (long r = 0; r < R; ++r) D1[r] = D2[r] = S[r] = 0.0;
  for (long m = 0; m < nm; ++m) {
    const double* cm = c + m * R;
    for (long r = 0; r < R; ++r) {
      const double w = std::abs(cm[r]);
      D1[r] += w * g1[m];
      D2[r] += w * g2[m];
      S[r] += w * xa[m];
    }
  }
  // Coarse extremes per row and the first coarse column holding each (as a double: exact).
  std::copy(Yc, Yc + R, hi);
  std::copy(Yc, Yc + R, lo);
  std::fill(ihc, ilc + R, 0.0);
  for (long j = 1; j < nc; ++j) running_extremes(Yc + j * R, R, static_cast<double>(col(j)), hi, lo, ihc, ilc);
  for (long r = 0; r < R; ++r) {
    ihi[r] = static_cast<long>(ihc[r]);
    ilo[r] = static_cast<long>(ilc[r]);
  }
  const double ls = static_cast<double>(kStride);  // no stretch is longer
  const double q1 = 0.5 * ls * (1.0 + 1e-12), q2 = 0.125 * ls * ls * (1.0 + 1e-12), tol = 1e-12 * (1.0 + ls * ls);
  for (long r = 0; r < R; ++r) {
    const double margin = refined ? D2[r] * (0.125 + 1e-12) + 1e-12 * S[r] : 0.0;
    thr_hi[r] = std::max(hi[r], vmax[r] - margin);
    thr_lo[r] = std::min(lo[r], vmin[r] + margin);
    const double delta = std::min(q1 * D1[r], q2 * D2[r]) + tol * S[r];
    above[r] = thr_hi[r] - delta - 1e-12 * std::abs(thr_hi[r]);
    below[r] = thr_lo[r] + delta + 1e-12 * std::abs(thr_lo[r]);
    floor_hi[r] = vmax[r] - margin;
    floor_lo[r] = vmin[r] + margin;
  }
  std::uint64_t* flags = scratch.words(static_cast<std::size_t>(nc * words));  // flag_outside writes every word
  for (long j = 0; j < nc; ++j) flag_outside(Yc + j * R, R, above, below, flags + j * words);
  for (long j = 0; j < ns; ++j) {
    const long a = col(j), b = col(j + 1);
    if (b - a < 2) continue;
    const double l = static_cast<double>(b - a);
    const double p1 = 0.5 * l * (1.0 + 1e-12), p2 = 0.125 * l * l * (1.0 + 1e-12), t = 1e-12 * (1.0 + l * l);
    const double* ya = Yc + j * R;
    const double* yb = ya + R;
    for (long w = 0; w < words; ++w) {
      std::uint64_t bits = flags[j * words + w] | flags[(j + 1) * words + w];
      while (bits) {
        const long r = w * 64 + std::countr_zero(bits);
        bits &= bits - 1;
        // The stretch's own differences, against the threshold of the moment.
        double l1 = 0, l2 = 0;
        for (long m = 0; m < nm; ++m) {
          const double cw = std::abs(c[m * R + r]);
          l1 += cw * d1[m * ns + j];
          l2 += cw * d2[m * ns + j];
        }
        const double mid = 0.5 * (ya[r] + yb[r]);
        const double s = t * S[r] + 1e-12 * std::abs(mid);
        const double top = std::min(mid + p1 * l1, std::max(ya[r], yb[r]) + p2 * l2) + s;
        const double bottom = std::max(mid - p1 * l1, std::min(ya[r], yb[r]) - p2 * l2) - s;
        if (!(top > thr_hi[r]) && !(bottom < thr_lo[r])) continue;
        // Every sample of the stretch (value()'s sum, in its order), the extremes in registers.
        for (long m = 0; m < nm; ++m) cr[m] = c[m * R + r];
        switch (nm) {  // the sum unrolled for the usual mode counts
          case 1: stretch_extremes<1>(X, 1, cr, a, b, hi[r], lo[r], ihi[r], ilo[r]); break;
          case 2: stretch_extremes<2>(X, 2, cr, a, b, hi[r], lo[r], ihi[r], ilo[r]); break;
          case 3: stretch_extremes<3>(X, 3, cr, a, b, hi[r], lo[r], ihi[r], ilo[r]); break;
          case 4: stretch_extremes<4>(X, 4, cr, a, b, hi[r], lo[r], ihi[r], ilo[r]); break;
          default: stretch_extremes<0>(X, nm, cr, a, b, hi[r], lo[r], ihi[r], ilo[r]); break;
        }
        thr_hi[r] = std::max(thr_hi[r], hi[r]);
        thr_lo[r] = std::min(thr_lo[r], lo[r]);
      }
    }
  }
  // Only a row whose best sample reached the incoming extreme less the margin was scanned to its
  // first largest sample (and only that sample is a peak, whose refinement the margin bounds);
  // below it, every sample and every refinement of the row stays below the incoming extreme.
  for (long r = 0; r < R; ++r) {
    const long q = r;
    if (!(hi[r] < floor_hi[r])) vmax[r] = std::max(vmax[r], refine(r, ihi[q], hi[r]));
    if (!(lo[r] > floor_lo[r])) vmin[r] = std::min(vmin[r], refine(r, ilo[q], lo[r]));
  }
}

// Support reactions at n samples by mode acceleration, v_j = R_qs,j + sum_m r_jm (a_m - F_m / w_m^2)
// (the modes in order for every support), into the running extremes.
void reaction_extremes(long n, int nm, long J, const double* __restrict alpha,
                       const double* __restrict force, const double* __restrict rqs_all,
                       const double* __restrict rm, const double* __restrict w2, double* __restrict v,
                       double* __restrict rmax, double* __restrict rmin, double* __restrict rstatic) {
  for (long i = 0; i < n; ++i) {
    const double* a = alpha + static_cast<std::size_t>(i) * nm;
    const double* f = force + static_cast<std::size_t>(i) * nm;
    const double* rqs = rqs_all + static_cast<std::size_t>(i) * J;
    for (long j = 0; j < J; ++j) v[j] = rqs[j];
    for (int m = 0; m < nm; ++m) {
      const double d = a[m] - f[m] / w2[m];
      const double* rc = rm + static_cast<std::size_t>(m) * J;
      for (long j = 0; j < J; ++j) v[j] += rc[j] * d;
    }
    for (long j = 0; j < J; ++j) {
      rmax[j] = std::max(rmax[j], v[j]);
      rmin[j] = std::min(rmin[j], v[j]);
      rstatic[j] = std::max(rstatic[j], rqs[j]);
    }
  }
}
}  // namespace

FieldEnvelope::FieldEnvelope(const ModalField& field, double xi, FieldParts parts)
    : field_(field), xi_(xi), parts_(parts) {
  const long S = static_cast<long>(field.stations().size()), J = field.spans() + 1;
  const int nm = field.modes();
  const double inf = std::numeric_limits<double>::infinity();
  P_.resize(2 * S, nm);
  P_ << field.deflection(), field.moment();
  if (parts_.deck_accel) {
    Dacc_.resize(S + field.spans(), nm);
    Dacc_ << field.deflection(), field.midspan();
  } else {
    Dacc_.resize(0, nm);  // free_vibration_extremes skips a matrix without rows
  }
  pmax_.assign(static_cast<std::size_t>(2 * S), -inf);
  pmin_.assign(static_cast<std::size_t>(2 * S), inf);
  qmax_ = pmax_;
  qmin_ = pmin_;
  amax_.assign(static_cast<std::size_t>(Dacc_.rows()), -inf);
  amin_.assign(static_cast<std::size_t>(Dacc_.rows()), inf);
  rmax_.assign(J, -inf);
  rmin_.assign(J, inf);
  rstatic_.assign(J, -inf);
}

void FieldEnvelope::add_samples(const double* alpha, const double* force, const double* reactions_qs,
                                long n) {
  FieldSamples s;
  s.alpha = alpha;
  s.force = force;
  s.reactions_qs = reactions_qs;
  s.n = n;
  add(s);
}

void FieldEnvelope::add(const FieldSamples& s) {
  const long n = s.n;
  if (n <= 0) return;
  if (!s.alpha || !s.force) throw std::invalid_argument("FieldEnvelope::add: alpha and force are required");
  const int nm = field_.modes();
  const long J = field_.spans() + 1;
  const std::vector<double>& w = field_.omega();
  // Deflection and moment at the stations.
  scan_extremes(P_, s.alpha, n, pmax_.data(), pmin_.data(), true, scratch_);
  // The quasi-static response of the same loads: a_m = F_m / w_m^2.
  if (parts_.quasi_static) {
    fw_.resize(static_cast<std::size_t>(n) * nm);
    for (long i = 0; i < n; ++i)
      for (int m = 0; m < nm; ++m) {
        const std::size_t o = static_cast<std::size_t>(i) * nm + m;
        fw_[o] = s.force[o] / (w[m] * w[m]);
      }
  }
  if (parts_.quasi_static) scan_extremes(P_, fw_.data(), n, qmax_.data(), qmin_.data(), true, scratch_);
  // Deck acceleration from the modal equation (or as given), when asked.
  if (parts_.deck_accel) {
    const double* acc = s.accel;
    if (!acc && s.velocity) {
      acc_.resize(static_cast<std::size_t>(n) * nm);
      modal_accelerations(w, xi_, s.alpha, s.velocity, s.force, n, acc_.data());
      acc = acc_.data();
    }
    if (acc) {
      // Unrefined: the acceleration jumps where a load's modal force does (a parabola through a
      // jump would overshoot); the passage step must resolve the fastest mode (docs/solvers.md).
      scan_extremes(Dacc_, acc, n, amax_.data(), amin_.data(), false, scratch_);
    } else {
      accel_complete_ = false;
    }
  }
  // Reactions by mode acceleration: exact quasi-static reactions plus the modal dynamic
  // remainder sum_m r_jm (a_m - F_m / w_m^2). Unrefined: a point load crossing a support puts a
  // kink (not a smooth peak) in their history, which a parabola would overshoot.
  if (!s.reactions_qs) return;
  const double* rm = field_.reaction().data();  // column-major: [m * J + j]
  w2_.resize(static_cast<std::size_t>(nm));
  for (int m = 0; m < nm; ++m) w2_[static_cast<std::size_t>(m)] = w[m] * w[m];
  rv_.resize(static_cast<std::size_t>(J));
  double* v = rv_.data();
  reaction_extremes(n, nm, J, s.alpha, s.force, s.reactions_qs, rm, w2_.data(), v, rmax_.data(),
                    rmin_.data(), rstatic_.data());
}

void FieldEnvelope::add_free_vibration(const FreeVibration& fv, double duration, double dtau) {
  (void)dtau;  // the motion is closed form: free_vibration_extremes
  if (!(duration > 0) || fv.size() == 0) return;
  {
    FreeScan scan(fv, duration);
    scan.extremes(P_, pmax_.data(), pmin_.data());
    scan.extremes(field_.reaction(), rmax_.data(), rmin_.data());
  }
  // The deck acceleration: the modal accelerations vibrate freely too.
  const FreeVibration acc = free_accelerations(fv);
  FreeScan scan(acc, duration);
  scan.extremes(Dacc_, amax_.data(), amin_.data());
}

FieldResult FieldEnvelope::result() const {
  FieldResult r;
  r.x_station = field_.stations();
  const std::size_t S = r.x_station.size();
  const long Sl = static_cast<long>(S);
  r.deflection_max.assign(pmax_.begin(), pmax_.begin() + Sl);
  r.deflection_min.assign(pmin_.begin(), pmin_.begin() + Sl);
  r.moment_max.assign(pmax_.begin() + Sl, pmax_.end());
  r.moment_min.assign(pmin_.begin() + Sl, pmin_.end());
  const std::vector<double>& mmax_ = r.moment_max;
  const std::vector<double>& mmin_ = r.moment_min;
  r.M_sag_max = -std::numeric_limits<double>::infinity();
  for (std::size_t s = 0; s < mmax_.size(); ++s)
    if (mmax_[s] > r.M_sag_max) {
      r.M_sag_max = mmax_[s];
      r.x_sag_max = r.x_station[s];
    }
  const int k = field_.spans();
  for (int j = 1; j < k; ++j) {
    const int s = field_.support_station()[j];
    if (s < 0) continue;
    const double hog = -mmin_[s];
    if (!(hog <= r.M_hog_max)) {  // also replaces the initial NaN
      r.M_hog_max = hog;
      r.x_hog_max = j;
    }
  }
  r.reaction_max = rmax_;
  r.reaction_static_max = rstatic_;
  r.reaction_factor.resize(rmax_.size());
  for (std::size_t j = 0; j < rmax_.size(); ++j)
    r.reaction_factor[j] =
        rstatic_[j] > 0 ? rmax_[j] / rstatic_[j] : std::numeric_limits<double>::quiet_NaN();
  // Dynamic factors: the largest |deflection| / |moment| anywhere over the largest quasi-static.
  for (std::size_t i = 0; i < S; ++i) {
    r.deflection_dynamic_max = std::max({r.deflection_dynamic_max, pmax_[i], -pmin_[i]});
    r.moment_dynamic_max = std::max({r.moment_dynamic_max, pmax_[S + i], -pmin_[S + i]});
    r.deflection_static_max = std::max({r.deflection_static_max, qmax_[i], -qmin_[i]});
    r.moment_static_max = std::max({r.moment_static_max, qmax_[S + i], -qmin_[S + i]});
  }
  const double nan = std::numeric_limits<double>::quiet_NaN();
  r.has_quasi_static = parts_.quasi_static;
  if (!parts_.quasi_static) r.deflection_static_max = r.moment_static_max = nan;
  r.phi_dyn = r.deflection_static_max > 0 ? r.deflection_dynamic_max / r.deflection_static_max : nan;
  r.phi_dyn_moment = r.moment_static_max > 0 ? r.moment_dynamic_max / r.moment_static_max : nan;
  r.has_deck_accel = parts_.deck_accel;
  if (!parts_.deck_accel) return r;
  // Deck acceleration: largest |y''| at the stations and at the mid-spans.
  const std::size_t nspan = static_cast<std::size_t>(field_.spans());
  r.accel_max.assign(S, nan);
  r.accel_midspan.assign(nspan, nan);
  if (accel_complete_ && amax_[0] >= amin_[0]) {
    r.deck_accel_max = -1;
    for (std::size_t i = 0; i < S + nspan; ++i) {
      const double a = std::max(amax_[i], -amin_[i]);
      (i < S ? r.accel_max[i] : r.accel_midspan[i - S]) = a;
      if (a > r.deck_accel_max) {
        r.deck_accel_max = a;
        r.x_deck_accel_max = i < S ? r.x_station[i] : static_cast<double>(i - S) + 0.5;
      }
    }
  }
  return r;
}

}  // namespace guideway
