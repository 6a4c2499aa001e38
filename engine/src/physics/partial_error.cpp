// The partial model's error estimate by force feedback: partial_error.h.
#include "guideway/partial_error.h"

#include <Eigen/Dense>
#include <unsupported/Eigen/FFT>
#include <algorithm>
#include <cmath>
#include <complex>
#include <stdexcept>

#include "guideway/hold_step.h"
#include "guideway/numerics.h"
#include "guideway/vehicle.h"

namespace guideway {
namespace {

using Complex = std::complex<double>;

// Pad deflections over one period (front position s = j h, j = 0 .. P-1) and the mid-span
// deflection of every span over the passage of one unit (span-major).
struct Deflections {
  std::vector<double> front, rear, mid;
};

struct ComfortOutputs {
  double Ym = 0, peak_front = 0, peak_rear = 0;
  std::vector<double> rms_front, rms_rear;  // harmonics 1..H
};

double relative(double a, double ref) { return ref > 0 ? std::abs(a - ref) / ref : std::abs(a); }

double relative_series(const std::vector<double>& a, const std::vector<double>& ref) {
  double diff = 0, scale = 0;
  for (std::size_t i = 0; i < ref.size(); ++i) {
    diff = std::max(diff, std::abs(a[i] - ref[i]));
    scale = std::max(scale, std::abs(ref[i]));
  }
  return scale > 0 ? diff / scale : diff;
}

// The feedback loop of partial_error.h, as stages over precomputed geometry: forces implied by
// pad deflections, the passage of one unit under them, the chain, the comfort outputs.
class FeedbackLoop {
 public:
  FeedbackLoop(const BeamModes& modes, const PartialProblem& p, const PartialResult& base)
      : p_(p),
        k_(p.k),
        nm_(modes.size()),
        P_(static_cast<long>(p.k) * p.steps_per_span),
        H_(p.harmonic_count()),
        h_(1.0 / p.steps_per_span),
        base_{base.Yof, base.Yor, base.midspan_deflection} {
    if (static_cast<long>(base.Yof.size()) != P_ || base.passage_s.empty())
      throw std::invalid_argument("estimate_partial_error needs the partial result's histories");
    n_start_ = std::lround(base.passage_s.front() / h_);
    points_ = static_cast<long>(base.passage_s.size());
    set_up_passage(modes);
    set_up_chain(modes);
    set_up_vehicle();
  }

  const Deflections& base() const { return base_; }

  // Y_0 + G dP(y): the deflections under the constant forces plus those under the force
  // variation that the vehicle riding on y implies.
  Deflections correct(const Deflections& y) {
    std::vector<double> dpf, dpr;
    forces(y, dpf, dpr);
    passage(dpf, dpr);
    Deflections out = base_;
    chain(out);
    return out;
  }

  ComfortOutputs outputs(const Deflections& y) {
    ComfortOutputs o;
    std::vector<Complex> yf, yr, acf, acr;
    spectrum(y, yf, yr);
    accelerations(yf, yr, acf, acr);
    o.rms_front.resize(H_);
    o.rms_rear.resize(H_);
    for (int i = 1; i <= H_; ++i) {
      o.rms_front[i - 1] = std::abs(acf[i]) / std::sqrt(2.0);
      o.rms_rear[i - 1] = std::abs(acr[i]) / std::sqrt(2.0);
    }
    o.peak_front = peak_magnitude(synthesis(acf));
    o.peak_rear = peak_magnitude(synthesis(acr));
    for (int i = 0; i < k_; ++i)
      o.Ym = std::max(o.Ym, peak_magnitude(&y.mid[static_cast<std::size_t>(i) * points_], points_));
    return o;
  }

 private:
  // Pad averages psi_m of both pads at every passage point, the hold steps of every mode.
  void set_up_passage(const BeamModes& modes) {
    const double x_first = static_cast<double>(n_start_) * h_;
    std::vector<ShapeSampler> edges;
    const bool pads = p_.Lp > 0;
    if (pads) {
      for (double off : {0.5 * p_.Lp, -0.5 * p_.Lp, -p_.La + 0.5 * p_.Lp, -p_.La - 0.5 * p_.Lp})
        edges.emplace_back(modes, x_first + off, h_, ShapeSampler::kIntegral);
    } else {
      for (double off : {0.0, -p_.La})
        edges.emplace_back(modes, x_first + off, h_, ShapeSampler::kShape);
    }
    psi_f_.resize(static_cast<std::size_t>(points_) * nm_);
    psi_r_.resize(psi_f_.size());
    for (long n = 0; n < points_; ++n) {
      for (auto& e : edges) e.seek(n);
      for (int m = 0; m < nm_; ++m) {
        const std::size_t at = static_cast<std::size_t>(n) * nm_ + m;
        if (pads) {
          psi_f_[at] = (edges[0].integral()[m] - edges[1].integral()[m]) / p_.Lp;
          psi_r_[at] = (edges[2].integral()[m] - edges[3].integral()[m]) / p_.Lp;
        } else {
          psi_f_[at] = edges[0].shape()[m];
          psi_r_[at] = edges[1].shape()[m];
        }
      }
    }
    const double dtau = 2.0 * kPi * h_ / p_.Vc;
    hold_.resize(nm_);
    for (int m = 0; m < nm_; ++m) hold_[m] = first_order_hold(modes.mode(m).frequency_ratio, p_.xi_m, dtau);
  }

  // Shapes under the pad mid-points on the chain (unit u responds as unit 0 did when the front
  // pad was u k spans back) and at mid-span of every span.
  void set_up_chain(const BeamModes& modes) {
    ShapeSampler front(modes, 0.0, h_, ShapeSampler::kShape), rear(modes, -p_.La, h_, ShapeSampler::kShape);
    phi_f_.resize(static_cast<std::size_t>(P_) * nm_);
    phi_r_.resize(phi_f_.size());
    rear_index_.resize(P_);
    for (long j = 0; j < P_; ++j) {
      front.seek(j);
      const long u = static_cast<long>(std::floor((static_cast<double>(j) * h_ - p_.La) / k_ + 1e-12));
      rear_index_[j] = j - u * P_;
      rear.seek(rear_index_[j]);
      for (int m = 0; m < nm_; ++m) {
        phi_f_[static_cast<std::size_t>(j) * nm_ + m] = front.shape()[m];
        phi_r_[static_cast<std::size_t>(j) * nm_ + m] = rear.shape()[m];
      }
    }
    phi_mid_.resize(static_cast<std::size_t>(k_) * nm_);
    for (int i = 0; i < k_; ++i)
      for (int m = 0; m < nm_; ++m) phi_mid_[i * nm_ + m] = modes.shape(m, i + 0.5);
  }

  // Heave and pitch transfer functions at every harmonic below the grid's Nyquist limit.
  void set_up_vehicle() {
    top_ = (P_ - 1) / 2;
    heave_.resize(top_ + 1);
    pitch_.resize(top_ + 1);
    for (long i = 1; i <= top_; ++i) {
      const double w = static_cast<double>(i) * p_.Vc * *p_.Omega / k_;
      heave_[i] = transfer(p_.vehicle, Mode2D::Heave, w);
      pitch_[i] = transfer(p_.vehicle, Mode2D::Pitch, w);
    }
  }

  // Complex amplitudes Y_i = a_i - j b_i (y = Re sum Y_i e^{j i theta}), i = 1 .. top.
  void spectrum(const Deflections& y, std::vector<Complex>& yf, std::vector<Complex>& yr) {
    fft_.fwd(yf, y.front);
    fft_.fwd(yr, y.rear);
    const double scale = 2.0 / static_cast<double>(P_);
    for (long i = 0; i <= top_; ++i) {
      yf[i] *= scale;
      yr[i] *= scale;
    }
  }

  // Body accelerations at the attachment points per harmonic, omega_v^2 y* (physics.md 4.5).
  void accelerations(const std::vector<Complex>& yf, const std::vector<Complex>& yr,
                     std::vector<Complex>& acf, std::vector<Complex>& acr) const {
    acf.assign(top_ + 1, 0.0);
    acr.assign(top_ + 1, 0.0);
    for (long i = 1; i <= top_; ++i) {
      const Complex ys = 0.5 * (yf[i] + yr[i]), ya = 0.5 * (yf[i] - yr[i]);
      acf[i] = heave_[i].body * ys + pitch_[i].body * ya;
      acr[i] = heave_[i].body * ys - pitch_[i].body * ya;
    }
  }

  // Re sum_{i=1..top} c_i e^{j i theta} at the P grid points.
  std::vector<double> synthesis(const std::vector<Complex>& c) {
    std::vector<Complex> full(P_, 0.0);
    for (long i = 1; i <= top_; ++i) {
      full[i] = 0.5 * static_cast<double>(P_) * c[i];
      full[P_ - i] = std::conj(full[i]);
    }
    std::vector<double> out;
    fft_.inv(out, full);
    return out;
  }

  // Force variations dP_p/W over one period implied by the vehicle riding on y (seed eqs.
  // 3.1-3.2: body heave + pitch inertia + unsprung inertia, relative to W).
  void forces(const Deflections& y, std::vector<double>& dpf, std::vector<double>& dpr) {
    std::vector<Complex> yf, yr, ff(top_ + 1, 0.0), fr(top_ + 1, 0.0);
    spectrum(y, yf, yr);
    const double Om = *p_.Omega, Mu = p_.vehicle.Mu;
    const double to_w = 0.5 * (2.0 * *p_.M / (Om * Om)) / (1.0 + Mu);  // omega_v^2 y* -> P/W
    for (long i = 1; i <= top_; ++i) {
      const Complex ys = 0.5 * (yf[i] + yr[i]), ya = 0.5 * (yf[i] - yr[i]);
      const Complex heave = heave_[i].body * ys, pitch = (p_.vehicle.Iv / 3.0) * pitch_[i].body * ya;
      const Complex uf = heave_[i].unsprung * ys + pitch_[i].unsprung * ya;
      const Complex ur = heave_[i].unsprung * ys - pitch_[i].unsprung * ya;
      ff[i] = (heave + pitch + Mu * uf) * to_w;
      fr[i] = (heave - pitch + Mu * ur) * to_w;
    }
    dpf = synthesis(ff);
    dpr = synthesis(fr);
  }

  // Unit 0 from the front pad's arrival until the rear pad has left, at rest at first, under
  // the modal forcing -1/2 sum_p (dP_p/W) psi_m(X_p); modal amplitudes at every passage point.
  void passage(const std::vector<double>& dpf, const std::vector<double>& dpr) {
    alpha_.assign(static_cast<std::size_t>(points_) * nm_, 0.0);
    std::vector<Eigen::Vector2d> state(nm_, Eigen::Vector2d::Zero());
    std::vector<double> force(nm_), next(nm_);
    auto load = [&](long n, std::vector<double>& f) {
      const long j = (((n + n_start_) % P_) + P_) % P_;
      for (int m = 0; m < nm_; ++m) {
        const std::size_t at = static_cast<std::size_t>(n) * nm_ + m;
        f[m] = -0.5 * (dpf[j] * psi_f_[at] + dpr[j] * psi_r_[at]);
      }
    };
    load(0, force);
    for (long n = 1; n < points_; ++n) {
      load(n, next);
      for (int m = 0; m < nm_; ++m) {
        state[m] = hold_[m].Phi * state[m] + hold_[m].G0 * force[m] + hold_[m].G1 * next[m];
        alpha_[static_cast<std::size_t>(n) * nm_ + m] = state[m](0);
      }
      force.swap(next);
    }
  }

  // Adds the deflections of the last passage: under the pads on the chain and at mid-span.
  void chain(Deflections& out) const {
    auto alpha = [&](long n) { return &alpha_[static_cast<std::size_t>(n - n_start_) * nm_]; };
    for (long j = 0; j < P_; ++j) {
      const double* af = alpha(j);
      const double* ar = alpha(rear_index_[j]);
      double yf = 0, yr = 0;
      for (int m = 0; m < nm_; ++m) {
        yf += af[m] * phi_f_[static_cast<std::size_t>(j) * nm_ + m];
        yr += ar[m] * phi_r_[static_cast<std::size_t>(j) * nm_ + m];
      }
      out.front[j] += yf;
      out.rear[j] += yr;
    }
    for (long n = 0; n < points_; ++n)
      for (int i = 0; i < k_; ++i) {
        double y = 0;
        for (int m = 0; m < nm_; ++m)
          y += alpha_[static_cast<std::size_t>(n) * nm_ + m] * phi_mid_[i * nm_ + m];
        out.mid[static_cast<std::size_t>(i) * points_ + n] += y;
      }
  }

  const PartialProblem& p_;
  const int k_, nm_;
  const long P_;
  const int H_;
  const double h_;
  Deflections base_;
  long n_start_ = 0, points_ = 0, top_ = 0;
  std::vector<HoldStep> hold_;
  std::vector<double> psi_f_, psi_r_, phi_f_, phi_r_, phi_mid_, alpha_;
  std::vector<long> rear_index_;
  std::vector<Transfer> heave_, pitch_;
  Eigen::FFT<double> fft_;
};

double pad_change(const Deflections& a, const Deflections& b) {
  double d = 0;
  for (std::size_t j = 0; j < a.front.size(); ++j)
    d = std::max({d, std::abs(a.front[j] - b.front[j]), std::abs(a.rear[j] - b.rear[j])});
  return d;
}

}  // namespace

PartialErrorEstimate estimate_partial_error(const BeamModes& modes, const PartialProblem& p,
                                            const PartialResult& partial) {
  if (!p.Omega || !p.M)
    throw std::invalid_argument("the partial error estimate needs Omega and M (the vehicle's "
                                "frequency scale and mass ratio)");
  FeedbackLoop loop(modes, p, partial);
  const Deflections y1 = loop.correct(loop.base());
  const Deflections y2 = loop.correct(y1);
  const ComfortOutputs o = loop.outputs(y1);
  PartialErrorEstimate e;
  e.Ym = relative(o.Ym, partial.Ym_passage);  // passage maxima on both sides
  e.rms_front = relative_series(o.rms_front, partial.rms_front);
  e.rms_rear = relative_series(o.rms_rear, partial.rms_rear);
  e.peak_front = relative(o.peak_front, partial.peak_accel_front);
  e.peak_rear = relative(o.peak_rear, partial.peak_accel_rear);
  const double d1 = pad_change(y1, loop.base()), d2 = pad_change(y2, y1);
  e.contraction = d1 > 0 ? d2 / d1 : 0.0;
  const double amplify = e.contraction < 1 ? 1.0 / (1.0 - e.contraction) : 1e300;
  e.estimate = std::max({e.Ym, e.rms_front, e.rms_rear, e.peak_front, e.peak_rear}) * amplify;
  return e;
}

}  // namespace guideway
