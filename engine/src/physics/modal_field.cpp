// The guideway field along the unit: modal_field.h.
#include "guideway/modal_field.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include "guideway/numerics.h"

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
      qstart_[static_cast<std::size_t>(sp + 1) * (k_ + 1) + j] =
          qstart_[static_cast<std::size_t>(sp) * (k_ + 1) + j] + pc[0] + pc[1] / 2 + pc[2] / 3 + pc[3] / 4;
    }
  }
}

void StaticBeam::add_pad_reactions(double Xc, double Lp, double share, double* R) const {
  const int J = k_ + 1;
  if (Lp <= 0) {
    if (Xc < 0 || Xc > k_) return;
    int s;
    double a;
    loaded_span(k_, Xc, s, a);
    for (int j = 0; j < J; ++j) {
      const auto& c = poly_[static_cast<std::size_t>(s) * J + j];
      R[j] += share * (c[0] + a * (c[1] + a * (c[2] + a * c[3])));
    }
    return;
  }
  const double lo = std::max(Xc - 0.5 * Lp, 0.0), hi = std::min(Xc + 0.5 * Lp, static_cast<double>(k_));
  if (!(hi > lo)) return;
  int sl, sh;
  double al, ah;
  loaded_span(k_, lo, sl, al);
  loaded_span(k_, hi, sh, ah);
  const double w = share / Lp;
  for (int j = 0; j < J; ++j) {
    const auto& cl = poly_[static_cast<std::size_t>(sl) * J + j];
    const auto& ch = poly_[static_cast<std::size_t>(sh) * J + j];
    const double ql = qstart_[static_cast<std::size_t>(sl) * J + j] +
                      al * (cl[0] + al * (cl[1] / 2 + al * (cl[2] / 3 + al * cl[3] / 4)));
    const double qh = qstart_[static_cast<std::size_t>(sh) * J + j] +
                      ah * (ch[0] + ah * (ch[1] / 2 + ah * (ch[2] / 3 + ah * ch[3] / 4)));
    R[j] += w * (qh - ql);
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
  omega_.resize(nm);
  for (int m = 0; m < nm; ++m) {
    omega_[m] = modes.mode(m).frequency_ratio;
    for (int s = 0; s < S; ++s) {
      D_(s, m) = modes.shape(m, x_[s]);
      M_(s, m) = modes.curvature(m, x_[s]) / (kPi * kPi);
    }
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
// Row-wise signed extremes of Y (rows x cols, column-major: each column one time sample), each
// refined by a parabola through its neighbours in time; merged into vmax / vmin. Columns are
// contiguous, so the scan runs down memory (the strided signed_peaks was a fifth of a solve).
void column_peaks(const Eigen::MatrixXd& Y, long cols, double* vmax, double* vmin,
                  std::vector<long>& imx, std::vector<long>& imn, bool refined = true) {
  const long R = Y.rows();
  if (cols <= 0 || R == 0) return;
  imx.assign(R, 0);
  imn.assign(R, 0);
  const double* y0 = Y.data();
  for (long c = 1; c < cols; ++c) {
    const double* y = y0 + c * R;
    for (long r = 0; r < R; ++r) {
      if (y[r] > y0[imx[r] * R + r]) imx[r] = c;
      if (y[r] < y0[imn[r] * R + r]) imn[r] = c;
    }
  }
  auto refine = [&](long r, long c) {
    const double y1 = y0[c * R + r];
    if (!refined || c <= 0 || c >= cols - 1) return y1;
    const double a = y0[(c - 1) * R + r], b = y0[(c + 1) * R + r];
    const double curv = a - 2.0 * y1 + b;
    return curv != 0 ? y1 - (a - b) * (a - b) / (8.0 * curv) : y1;
  };
  for (long r = 0; r < R; ++r) {
    vmax[r] = std::max(vmax[r], refine(r, imx[r]));
    vmin[r] = std::min(vmin[r], refine(r, imn[r]));
  }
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
  Eigen::MatrixXd A(nm, kChunk + 2), Ca, Y;
  std::vector<double> amax, amin;
  std::vector<long> imx, imn;
  long n0 = 0;  // first sample of the chunk (sample 0 = the exit state)
  while (!active.empty()) {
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
    Y.resize(Ca.rows(), cols);
    Y.noalias() = Ca.lazyProduct(A.leftCols(cols));
    amax.resize(active.size());
    amin.resize(active.size());
    for (std::size_t i = 0; i < active.size(); ++i) amax[i] = vmax[active[i]], amin[i] = vmin[active[i]];
    column_peaks(Y, cols, amax.data(), amin.data(), imx, imn);
    for (std::size_t i = 0; i < active.size(); ++i) vmax[active[i]] = amax[i], vmin[active[i]] = amin[i];
    // Drop rows that the free vibration can no longer push past their extremes.
    const double tau_end = static_cast<double>(n1) * step;
    std::vector<int> still;
    for (int r : active) {
      const Eigen::RowVectorXd row = C.row(r);
      const double b = fv.bound(row.data(), 1, tau_end);
      if (b > vmax[r] || -b < vmin[r]) still.push_back(r);
    }
    active.swap(still);
    if (n1 >= steps) break;
    n0 = n1 - 1;  // the next chunk starts at this one's last two samples (peaks refine across)
  }
}

// ---- FieldEnvelope ----

FieldEnvelope::FieldEnvelope(const ModalField& field) : field_(field) {
  const std::size_t S = field.stations().size(), J = field.spans() + 1;
  const double inf = std::numeric_limits<double>::infinity();
  dmax_.assign(S, -inf);
  dmin_.assign(S, inf);
  mmax_.assign(S, -inf);
  mmin_.assign(S, inf);
  rmax_.assign(J, -inf);
  rmin_.assign(J, inf);
  rstatic_.assign(J, -inf);
}

void FieldEnvelope::add_samples(const double* alpha, const double* force, const double* reactions_qs,
                                long n) {
  if (n <= 0) return;
  const int nm = field_.modes();
  const long J = field_.spans() + 1, S = static_cast<long>(field_.stations().size());
  // In chunks of a few hundred samples (overlapping by two, so peaks refine across chunks):
  // small buffers, reused, instead of station x time matrices.
  constexpr long kChunk = 192;
  long c0 = 0;
  while (true) {
    const long c1 = std::min(n, c0 + kChunk);
    const long cols = c1 - c0;
    const Eigen::Map<const Eigen::MatrixXd> A(alpha + c0 * nm, nm, cols);
    const Eigen::Map<const Eigen::MatrixXd> F(force + c0 * nm, nm, cols);
    const Eigen::Map<const Eigen::MatrixXd> Rqs(reactions_qs + c0 * J, J, cols);
    y_.resize(S, cols);
    m_.resize(S, cols);
    y_.noalias() = field_.deflection().lazyProduct(A);  // S x cols (inner dimension: modes)
    m_.noalias() = field_.moment().lazyProduct(A);
    column_peaks(y_, cols, dmax_.data(), dmin_.data(), imx_, imn_);
    column_peaks(m_, cols, mmax_.data(), mmin_.data(), imx_, imn_);
    // Mode acceleration: exact quasi-static reactions plus the modal dynamic remainder.
    dyn_ = A;
    for (int m = 0; m < nm; ++m) dyn_.row(m) -= F.row(m) / (field_.omega()[m] * field_.omega()[m]);
    r_ = Rqs;
    r_.noalias() += field_.reaction().lazyProduct(dyn_);  // J x cols
    // Reactions unrefined: a point load crossing a support puts a kink (not a smooth peak) in
    // their history, which a parabola would overshoot.
    column_peaks(r_, cols, rmax_.data(), rmin_.data(), imx_, imn_, false);
    q_ = Rqs;
    std::vector<double> lo(J, std::numeric_limits<double>::infinity());
    column_peaks(q_, cols, rstatic_.data(), lo.data(), imx_, imn_, false);
    if (c1 >= n) break;
    c0 = c1 - 2;
  }
}

void FieldEnvelope::add_free_vibration(const FreeVibration& fv, double duration, double dtau) {
  const long S = static_cast<long>(field_.stations().size()), J = field_.spans() + 1;
  const int nm = field_.modes();
  Eigen::MatrixXd C(2 * S + J, nm);
  C << field_.deflection(), field_.moment(), field_.reaction();
  std::vector<double> vmax(dmax_), vmin(dmin_);
  vmax.insert(vmax.end(), mmax_.begin(), mmax_.end());
  vmin.insert(vmin.end(), mmin_.begin(), mmin_.end());
  vmax.insert(vmax.end(), rmax_.begin(), rmax_.end());
  vmin.insert(vmin.end(), rmin_.begin(), rmin_.end());
  free_vibration_extremes(fv, C, duration, dtau, vmax, vmin);
  std::copy(vmax.begin(), vmax.begin() + S, dmax_.begin());
  std::copy(vmin.begin(), vmin.begin() + S, dmin_.begin());
  std::copy(vmax.begin() + S, vmax.begin() + 2 * S, mmax_.begin());
  std::copy(vmin.begin() + S, vmin.begin() + 2 * S, mmin_.begin());
  std::copy(vmax.begin() + 2 * S, vmax.end(), rmax_.begin());
  std::copy(vmin.begin() + 2 * S, vmin.end(), rmin_.begin());
}

FieldResult FieldEnvelope::result() const {
  FieldResult r;
  r.x_station = field_.stations();
  r.deflection_max = dmax_;
  r.deflection_min = dmin_;
  r.moment_max = mmax_;
  r.moment_min = mmin_;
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
  return r;
}

}  // namespace guideway
