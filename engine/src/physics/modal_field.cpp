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
  for (long i = 1; i < n; ++i) {
    if (v[i * stride] > v[imax * stride]) imax = i;
    if (v[i * stride] < v[imin * stride]) imin = i;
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
// The same with a vector as the caller's buffer (unused: the scan's scratch is its own, not zeroed).
void scan_extremes(const Eigen::MatrixXd& C, const double* X, long n, double* vmax, double* vmin,
                   bool refined, std::vector<double>& /*work*/) {
  ScanScratch scratch;
  scan_extremes(C, X, n, vmax, vmin, refined, scratch);
}
}  // namespace

void free_vibration_extremes(const FreeVibration& fv, const Eigen::MatrixXd& C, double duration,
                             double dtau, std::vector<double>& vmax, std::vector<double>& vmin) {
  const int nm = fv.size();
  if (!(duration > 0) || nm == 0 || C.rows() == 0) return;
  double w_max = 0;
  for (int m = 0; m < nm; ++m) w_max = std::max(w_max, fv.omega(m));
  // 32 samples per period of the fastest mode, with parabolic refinement: a sinusoid's peak to
  // about 2e-5 (16 samples: 3e-4). The passage step is not needed: the motion is closed form.
  (void)dtau;
  const double step_max = 2.0 * kPi / (32.0 * w_max);
  const long steps = static_cast<long>(std::ceil(duration / step_max));
  const double step = duration / static_cast<double>(steps);
  // Active rows (their bound can still beat their extremes), sampled in chunks: Y = C_active A.
  std::vector<int> active(C.rows());
  for (int r = 0; r < C.rows(); ++r) active[r] = r;
  constexpr long kChunk = 256;
  Eigen::MatrixXd A(nm, kChunk + 2), Ca;
  std::vector<double> amax, amin, work;
  long n0 = 0;  // first sample of the chunk (sample 0 = the exit state)
  while (true) {
    // Drop rows that the free vibration can no longer push past their extremes from the chunk's
    // start on (the bound decreases in time): before the first chunk this drops the rows whose
    // passage extremes the whole free vibration cannot beat.
    {
      const double tau0 = static_cast<double>(n0) * step;
      std::vector<int> still;
      for (int r : active) {
        const Eigen::RowVectorXd row = C.row(r);
        const double b = fv.bound(row.data(), 1, tau0);
        if (b > vmax[r] || -b < vmin[r]) still.push_back(r);
      }
      active.swap(still);
    }
    if (active.empty()) break;
    const long n1 = std::min(steps, n0 + kChunk + 1);  // samples n0 .. n1
    const long cols = n1 - n0 + 1;
    for (int m = 0; m < nm; ++m) {  // exact at the chunk start, then rotation by e^{s step}
      std::complex<double> z = fv.phasor()[m] * std::exp(fv.exponent()[m] * (static_cast<double>(n0) * step));
      const std::complex<double> rot = std::exp(fv.exponent()[m] * step);
      for (long c = 0; c < cols; ++c) {
        A(m, c) = z.real();
        z *= rot;
      }
    }
    Ca.resize(static_cast<long>(active.size()), nm);
    for (std::size_t i = 0; i < active.size(); ++i) Ca.row(static_cast<long>(i)) = C.row(active[i]);
    amax.resize(active.size());
    amin.resize(active.size());
    for (std::size_t i = 0; i < active.size(); ++i) amax[i] = vmax[active[i]], amin[i] = vmin[active[i]];
    scan_extremes(Ca, A.data(), cols, amax.data(), amin.data(), true, work);
    for (std::size_t i = 0; i < active.size(); ++i) vmax[active[i]] = amax[i], vmin[active[i]] = amin[i];
    if (n1 >= steps) break;
    n0 = n1 - 1;  // the next chunk starts at this one's last two samples (peaks refine across)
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
  if (!(duration > 0)) return;
  const long S2 = P_.rows(), J = field_.spans() + 1;
  Eigen::MatrixXd C(S2 + J, field_.modes());
  C << P_, field_.reaction();
  std::vector<double> vmax(pmax_), vmin(pmin_);
  vmax.insert(vmax.end(), rmax_.begin(), rmax_.end());
  vmin.insert(vmin.end(), rmin_.begin(), rmin_.end());
  free_vibration_extremes(fv, C, duration, dtau, vmax, vmin);
  std::copy(vmax.begin(), vmax.begin() + S2, pmax_.begin());
  std::copy(vmin.begin(), vmin.begin() + S2, pmin_.begin());
  std::copy(vmax.begin() + S2, vmax.end(), rmax_.begin());
  std::copy(vmin.begin() + S2, vmin.end(), rmin_.begin());
  // The deck acceleration: the modal accelerations vibrate freely too.
  free_vibration_extremes(free_accelerations(fv), Dacc_, duration, dtau, amax_, amin_);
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
