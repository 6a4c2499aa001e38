// The partially coupled (constant suspension force) solver: constant_force.h.
#include "guideway/constant_force.h"

#include <Eigen/Dense>
#include <unsupported/Eigen/MatrixFunctions>
#include <cmath>
#include <complex>
#include <limits>
#include <optional>
#include <numbers>
#include <stdexcept>
#include <string>

#include "guideway/numerics.h"
#include "guideway/hold_step.h"
#include "guideway/validate.h"

namespace guideway {
namespace {

// ---- Stage 1: the passage. Modal coordinates of one unit while the vehicle crosses it. ----

// Front pad mid-point positions s_n = n h, from the pad's leading edge reaching the unit
// (s = -Lp/2) until the rear pad has left it (s_exit = k + La + Lp/2), plus one shorter last step
// to s_exit exactly when it is not a grid point. Every s = j h on the steady window is a grid
// point, so the chain is assembled without interpolation.
struct PassageGrid {
  int k = 1, nm = 1;
  double h = 0;          // step in s (spans)
  long n_start = 0;      // first grid index (s = n_start h <= 0)
  long uniform = 0;      // uniform grid points n_start .. n_start + uniform - 1
  long points = 0;       // uniform points, + 1 if the exit is not a grid point
  double s_exit = 0;     // the rear pad's trailing edge leaves the unit
  double last_fraction = 0;  // length of the extra last step in h (0: none)
  double dtau = 0;       // step in tau = omega* t
  double s(long n) const { return n < uniform ? static_cast<double>(n + n_start) * h : s_exit; }
};

PassageGrid passage_grid(const BeamModes& modes, const PartialProblem& p) {
  PassageGrid g;
  g.k = p.k;
  g.nm = modes.size();
  const int N = p.steps_per_span;
  g.h = 1.0 / N;
  g.n_start = -static_cast<long>(std::ceil(0.5 * p.Lp * N - 1e-9));
  g.s_exit = p.k + p.La + 0.5 * p.Lp;
  const long n_last = static_cast<long>(std::floor(g.s_exit * N + 1e-9));
  g.uniform = n_last - g.n_start + 1;
  const double frac = g.s_exit * N - static_cast<double>(n_last);
  g.last_fraction = frac > 1e-9 ? frac : 0.0;
  g.points = g.uniform + (g.last_fraction > 0 ? 1 : 0);
  g.dtau = 2.0 * kPi * g.h / p.Vc;
  return g;
}

// Modal forces of the two pads, -1/4 [psi_m(X_f) + psi_m(X_r)] (each pad carries W/2), on the
// grid: pad averages from the antiderivative at the four pad edges, or point values.
class PadForcing {
 public:
  PadForcing(const BeamModes& modes, const PartialProblem& p, const PassageGrid& g)
      : nm_(g.nm), Lp_(p.Lp), pads_(p.Lp > 0) {
    const double x_first = static_cast<double>(g.n_start) * g.h;
    if (pads_) {
      // The four pad edges stepped together (IntegralSampler: the ShapeSamplers' values).
      std::vector<double> x0;
      for (double off : {0.5 * p.Lp, -0.5 * p.Lp, -p.La + 0.5 * p.Lp, -p.La - 0.5 * p.Lp}) x0.push_back(x_first + off);
      edges4_.emplace(modes, x0, g.h);
      edges4_->next();
    } else {
      for (double off : {0.0, -p.La}) edges_.emplace_back(modes, x_first + off, g.h, ShapeSampler::kShape);
      for (auto& e : edges_) e.seek(0);
    }
  }
  void next() {
    if (pads_) edges4_->next();
    for (auto& e : edges_) e.next();
  }
  void evaluate(std::vector<double>& f) const {
    for (int m = 0; m < nm_; ++m) {
      double psi;
      if (pads_) {
        const IntegralSampler& I = *edges4_;
        psi = (I.integral(m, 0) - I.integral(m, 1) + I.integral(m, 2) - I.integral(m, 3)) / Lp_;
      } else {
        psi = edges_[0].shape()[m] + edges_[1].shape()[m];
      }
      f[m] = -0.25 * psi;
    }
  }

 private:
  int nm_;
  double Lp_;
  bool pads_;
  std::optional<IntegralSampler> edges4_;  // pads: the four edges
  std::vector<ShapeSampler> edges_;        // point loads: the two points
};

// Modal coordinates a_m and modal forces F_m at every grid point (point-major: [n * nm + m]),
// and the state (a_m, a_m') when the rear pad leaves.
struct ModalHistory {
  PassageGrid grid;
  std::vector<double> alpha, force, velocity;  // velocity a_m' (d/dtau): the deck acceleration
  std::vector<double> exit_a, exit_v;
  const double* at(long n) const { return &alpha[static_cast<std::size_t>(n) * grid.nm]; }
};

ModalHistory integrate_passage(const BeamModes& modes, const PartialProblem& p) {
  ModalHistory hist;
  hist.grid = passage_grid(modes, p);
  const PassageGrid& g = hist.grid;
  std::vector<double> w(g.nm);
  for (int m = 0; m < g.nm; ++m) w[m] = modes.mode(m).frequency_ratio;
  PadForcing forcing(modes, p, g);
  auto pads = [&](long n, std::vector<double>& f) {
    if (n > 0) forcing.next();
    forcing.evaluate(f);
  };
  hold_histories(w, p.xi_m, g.dtau, g.uniform, g.points, g.last_fraction, pads, hist.alpha, hist.velocity,
                 hist.force, hist.exit_a, hist.exit_v);
  return hist;
}

// ---- Stage 2: the guideway. Mid-span deflection and moment of every span over the passage. ----

struct MidspanHistory {
  long points = 0;
  std::vector<double> y, m;  // span-major: [span * points + n]; moments in 2 W l_s / pi^2
};

MidspanHistory midspan_history(const BeamModes& modes, const ModalHistory& hist) {
  const int k = hist.grid.k, nm = hist.grid.nm;
  const long points = hist.grid.points;
  std::vector<double> phi_mid(static_cast<std::size_t>(k) * nm), curv_mid(phi_mid.size());
  for (int i = 0; i < k; ++i)
    for (int m = 0; m < nm; ++m) {
      phi_mid[i * nm + m] = modes.shape(m, i + 0.5);
      curv_mid[i * nm + m] = modes.curvature(m, i + 0.5);
    }
  MidspanHistory mh;
  mh.points = points;
  mh.y.resize(static_cast<std::size_t>(points) * k);
  mh.m.resize(mh.y.size());
  for (long n = 0; n < points; ++n) {
    const double* a = hist.at(n);
    for (int i = 0; i < k; ++i) {
      double y = 0, c = 0;
      for (int m = 0; m < nm; ++m) {
        y += a[m] * phi_mid[i * nm + m];
        c += a[m] * curv_mid[i * nm + m];
      }
      mh.y[static_cast<std::size_t>(i) * points + n] = y;
      mh.m[static_cast<std::size_t>(i) * points + n] = -c / (kPi * kPi);  // M = -EI y''
    }
  }
  return mh;
}

// Passage maxima (the exit point, off the uniform grid, counted unrefined), then the free
// vibration after the exit (closed form per mode) counted in Ym, Mtm.
void midspan_maxima(const BeamModes& modes, const PartialProblem& p, const ModalHistory& hist,
                    const MidspanHistory& mh, const FreeVibration& fv, double duration,
                    PartialResult& r) {
  const int k = hist.grid.k, nm = hist.grid.nm;
  const long P = mh.points, U = hist.grid.uniform;
  r.Ym_span.resize(k);
  r.Mtm_span.resize(k);
  Eigen::MatrixXd C(2 * k, nm);
  std::vector<double> vmax(2 * k), vmin(2 * k);
  for (int i = 0; i < k; ++i) {
    const double* y = &mh.y[static_cast<std::size_t>(i) * P];
    const double* m = &mh.m[static_cast<std::size_t>(i) * P];
    double ym = peak_magnitude(y, U), mm = peak_magnitude(m, U);
    vmax[i] = vmax[k + i] = -std::numeric_limits<double>::infinity();
    vmin[i] = vmin[k + i] = std::numeric_limits<double>::infinity();
    signed_peaks(y, P, 1, vmax[i], vmin[i]);
    signed_peaks(m, P, 1, vmax[k + i], vmin[k + i]);
    if (P > U) {
      ym = std::max(ym, std::abs(y[P - 1]));
      mm = std::max(mm, std::abs(m[P - 1]));
    }
    r.Ym_span[i] = ym;
    r.Mtm_span[i] = mm;
    r.Ym_passage = std::max(r.Ym_passage, ym);
    r.Mtm_passage = std::max(r.Mtm_passage, mm);
    for (int q = 0; q < nm; ++q) {
      C(i, q) = modes.shape(q, i + 0.5);
      C(k + i, q) = -modes.curvature(q, i + 0.5) / (kPi * kPi);  // the sign of mh.m
    }
  }
  r.Ym_span_passage = r.Ym_span;
  r.Mtm_span_passage = r.Mtm_span;
  {
    // The free vibration's own extremes, then merged with the passage's: they count in magnitude
    // only (Ym_free over the spans, Ym_span against the passage's), free_vibration_magnitudes.
    std::vector<double> floor(2 * k), fmax, fmin;
    for (int i = 0; i < k; ++i) floor[i] = r.Ym_span[i], floor[k + i] = r.Mtm_span[i];
    free_vibration_magnitudes(fv, C, duration, k, floor, fmax, fmin);
    for (int i = 0; i < 2 * k && duration > 0; ++i) {
      if (i < k) r.Ym_free = std::max({r.Ym_free, fmax[i], -fmin[i]});
      else r.Mtm_free = std::max({r.Mtm_free, fmax[i], -fmin[i]});
      vmax[i] = std::max(vmax[i], fmax[i]);
      vmin[i] = std::min(vmin[i], fmin[i]);
    }
  }
  if (p.histories) {  // on the passage step
    const long n = static_cast<long>(std::floor(duration / hist.grid.dtau)) + 1;
    r.free_tau.resize(n);
    r.free_midspan_deflection.assign(static_cast<std::size_t>(n) * k, 0.0);
    for (long j = 0; j < n; ++j) {
      r.free_tau[j] = static_cast<double>(j) * hist.grid.dtau;
      for (int q = 0; q < nm; ++q) {
        const double a = fv.coordinate(q, r.free_tau[j]);
        for (int i = 0; i < k; ++i) r.free_midspan_deflection[static_cast<std::size_t>(i) * n + j] += a * C(i, q);
      }
    }
  }
  for (int i = 0; i < k; ++i) {
    r.Ym_span[i] = std::max({r.Ym_span[i], vmax[i], -vmin[i]});
    r.Mtm_span[i] = std::max({r.Mtm_span[i], vmax[k + i], -vmin[k + i]});
    r.Ym = std::max(r.Ym, r.Ym_span[i]);
    r.Mtm = std::max(r.Mtm, r.Mtm_span[i]);
  }
}

// The free vibration after the exit and how long it counts.
double free_duration(const BeamModes& modes, const PartialProblem& p, const ModalHistory& hist,
                     const FreeVibration& fv, double passage_max) {
  Eigen::MatrixXd D(p.k, hist.grid.nm);
  for (int i = 0; i < p.k; ++i)
    for (int q = 0; q < hist.grid.nm; ++q) D(i, q) = modes.shape(q, i + 0.5);
  std::optional<double> headway_tau;
  if (p.headway) headway_tau = (*p.headway - (p.k + p.La + p.Lp)) * 2.0 * kPi / p.Vc;
  return free_vibration_duration(fv, D, passage_max, headway_tau);
}

// ---- Stage 2b: the field along the unit (envelopes, reactions), passage and free vibration. ----

FieldResult field_stage(const BeamModes& modes, const PartialProblem& p, const ModalHistory& hist,
                        const FreeVibration& fv, double duration, std::vector<double>* reactions) {
  const std::shared_ptr<const ModalField> shared = shared_modal_field(modes, p.stations);
  const ModalField& field = *shared;
  const StaticBeam beam(p.k);
  const PassageGrid& g = hist.grid;
  const int J = p.k + 1;
  std::vector<double> rqs(static_cast<std::size_t>(g.points) * J, 0.0);
  for (long n = 0; n < g.points; ++n) {
    double* R = &rqs[static_cast<std::size_t>(n) * J];
    const double s = g.s(n);
    beam.add_pad_reactions(s, p.Lp, 0.5, R);         // front pad, W/2
    beam.add_pad_reactions(s - p.La, p.Lp, 0.5, R);  // rear pad, W/2
  }
  FieldEnvelope env(field, p.xi_m, p.field_parts);
  FieldSamples samples;  // the uniform grid, then the exit point (off it: its own run)
  samples.alpha = hist.alpha.data();
  samples.force = hist.force.data();
  samples.velocity = hist.velocity.data();
  samples.reactions_qs = rqs.data();
  samples.n = g.uniform;
  env.add(samples);
  if (reactions) {  // histories: the reaction of every support over the whole passage
    FieldSamples all = samples;
    all.n = g.points;
    *reactions = support_reactions(field, all);
  }
  if (g.points > g.uniform) {
    const std::size_t o = static_cast<std::size_t>(g.uniform);
    samples.alpha += o * g.nm;
    samples.force += o * g.nm;
    samples.velocity += o * g.nm;
    samples.reactions_qs += o * J;
    samples.n = 1;
    env.add(samples);
  }
  env.add_free_vibration(fv, duration, g.dtau);
  return env.result();
}

// ---- Stage 2c: the piers (pier.h, docs/piers.md). Support reactions on the uniform grid, the
// pier motions of the chain, and the pad profile they add. ----

// Rigid-support reaction of every support j (in W, upward on the beam) at s = n h for grid
// indices n = n_start .. (passage, then the free vibration that counts): mode acceleration
// R_qs + sum_m r_jm (a_m - F_m / w_m^2) while loaded (modal_field.h), sum_m r_jm a_m after.
// A point load on the joint belongs to the next unit (the joint pier must not carry it twice).
std::vector<std::vector<double>> support_reactions(const BeamModes& modes, const PartialProblem& p,
                                                   const ModalHistory& hist, const FreeVibration& fv,
                                                   double duration) {
  const PassageGrid& g = hist.grid;
  const int J = p.k + 1, nm = g.nm;
  const ModalField field(modes, unit_stations(p.k, 1));
  const Eigen::MatrixXd& rm = field.reaction();
  const std::vector<double>& w = field.omega();
  const StaticBeam beam(p.k);
  // Uniform samples after the exit while the free vibration counts.
  const double s_end = g.s_exit + duration * p.Vc / (2.0 * kPi);
  const long n_first_free = g.uniform;  // s(n) > s_exit for n >= uniform (or = s_exit: no extra step)
  long total = g.uniform;
  while (static_cast<double>(total + g.n_start) * g.h <= s_end + 1e-12) ++total;
  std::vector<std::vector<double>> R(static_cast<std::size_t>(J), std::vector<double>(static_cast<std::size_t>(total), 0.0));
  std::vector<double> qs(static_cast<std::size_t>(J));
  for (long n = 0; n < n_first_free; ++n) {
    std::fill(qs.begin(), qs.end(), 0.0);
    const double s = g.s(n);
    for (double X : {s, s - p.La}) {
      if (p.Lp == 0 && X >= p.k) continue;
      beam.add_pad_reactions(X, p.Lp, 0.5, qs.data());
    }
    const double* a = hist.at(n);
    const double* f = &hist.force[static_cast<std::size_t>(n) * nm];
    for (int j = 0; j < J; ++j) {
      double v = qs[static_cast<std::size_t>(j)];
      for (int m = 0; m < nm; ++m) v += rm(j, m) * (a[m] - f[m] / (w[m] * w[m]));
      R[static_cast<std::size_t>(j)][static_cast<std::size_t>(n)] = v;
    }
  }
  std::vector<double> a(static_cast<std::size_t>(nm));
  for (long n = n_first_free; n < total; ++n) {
    const double tau = (static_cast<double>(n + g.n_start) * g.h - g.s_exit) * 2.0 * kPi / p.Vc;
    for (int m = 0; m < nm; ++m) a[static_cast<std::size_t>(m)] = fv.coordinate(m, std::max(0.0, tau));
    for (int j = 0; j < J; ++j) {
      double v = 0;
      for (int m = 0; m < nm; ++m) v += rm(j, m) * a[static_cast<std::size_t>(m)];
      R[static_cast<std::size_t>(j)][static_cast<std::size_t>(n)] = v;
    }
  }
  return R;
}

struct PierProfiles {
  std::vector<double> front, rear;  // profile added under the pads, s in [0, k)
};

// The pier motions of the chain (pier_chain_response) -> pier_motion_max, pier_motion_ratio,
// and the profile the vehicle rides on in addition: under a pad on unit u, the spline of that
// unit's support motions (SettlementShapes), unit u running u k spans behind unit 0.
PierProfiles pier_stage(const BeamModes& modes, const PartialProblem& p, const ModalHistory& hist,
                        const FreeVibration& fv, double duration, PartialResult& r) {
  const PassageGrid& g = hist.grid;
  const int k = p.k;
  const long period = static_cast<long>(k) * p.steps_per_span;
  const SettlementShapes shapes(k);
  const std::vector<std::vector<double>> R = support_reactions(modes, p, hist, fv, duration);
  const std::vector<std::vector<double>> U =
      pier_chain_response(*p.piers, shapes, R, g.n_start, period, g.dtau, p.pier_feedback);
  const long n0 = g.n_start - period;  // U[q][i] is at grid time n0 + i
  r.has_piers = true;
  r.pier_motion_max.assign(static_cast<std::size_t>(k + 1), 0.0);
  r.pier_motion_ratio.assign(static_cast<std::size_t>(k + 1), 0.0);
  for (int j = 0; j < k; ++j)
    for (double u : U[static_cast<std::size_t>(j)])
      r.pier_motion_max[static_cast<std::size_t>(j)] = std::max(r.pier_motion_max[static_cast<std::size_t>(j)], std::abs(u));
  r.pier_motion_max[static_cast<std::size_t>(k)] = r.pier_motion_max[0];
  for (int j = 0; j <= k; ++j) {
    // Spans beside support j (j = 0, k: the end spans of two neighbouring units), as coupled.h.
    const double beside = (j == 0 || j == k) ? std::max(r.Ym_span[0], r.Ym_span[static_cast<std::size_t>(k - 1)])
                                             : std::max(r.Ym_span[static_cast<std::size_t>(j - 1)], r.Ym_span[static_cast<std::size_t>(j)]);
    r.pier_motion_ratio[static_cast<std::size_t>(j)] = beside > 0 ? r.pier_motion_max[static_cast<std::size_t>(j)] / beside : 0.0;
  }
  PierProfiles d;
  d.front.assign(static_cast<std::size_t>(period), 0.0);
  d.rear.assign(static_cast<std::size_t>(period), 0.0);
  const long len = static_cast<long>(U[0].size());
  for (long jj = 0; jj < period; ++jj)
    for (int pad = 0; pad < 2; ++pad) {
      const double X = static_cast<double>(jj) * g.h - (pad == 0 ? 0.0 : p.La);
      const long u = static_cast<long>(std::floor(X / k + 1e-12));
      const double x = X - static_cast<double>(u * k);
      const long i = jj - u * period - n0;
      if (i < 0 || i >= len) continue;
      double y = 0;
      for (int q = 0; q <= k; ++q) y += shapes.shape(q, x) * U[static_cast<std::size_t>(q)][static_cast<std::size_t>(i)];
      (pad == 0 ? d.front : d.rear)[static_cast<std::size_t>(jj)] = y;
    }
  return d;
}

// ---- Stage 3: the chain. Steady deflections under the pad mid-points on the endless chain of
// identical units, front position s in [0, k), with camber. ----

struct PadDeflections {
  std::vector<double> front, rear;
  long period() const { return static_cast<long>(front.size()); }
};

PadDeflections chain_deflections(const BeamModes& modes, const PartialProblem& p,
                                 const ModalHistory& hist) {
  const int k = p.k, nm = hist.grid.nm;
  const double h = hist.grid.h;
  const long n_start = hist.grid.n_start;
  const long period = static_cast<long>(k) * p.steps_per_span;
  PadDeflections d;
  d.front.resize(period);
  d.rear.resize(period);
  ShapeSampler front(modes, 0.0, h, ShapeSampler::kShape), rear(modes, -p.La, h, ShapeSampler::kShape);
  for (long j = 0; j < period; ++j) {
    front.seek(j);
    const double* af = hist.at(j - n_start);
    double y = 0;
    for (int m = 0; m < nm; ++m) y += af[m] * front.shape()[m];
    d.front[j] = y + camber_at(p.camber, static_cast<double>(j) * h);
    // The rear pad is on unit u; that unit responds as unit 0 did when the front pad was u*k back.
    const long u = static_cast<long>(std::floor((static_cast<double>(j) * h - p.La) / k + 1e-12));
    const long idx = j - u * period;
    rear.seek(idx);
    const double* ar = hist.at(idx - n_start);
    y = 0;
    for (int m = 0; m < nm; ++m) y += ar[m] * rear.shape()[m];
    d.rear[j] = y + camber_at(p.camber, static_cast<double>(idx) * h - p.La);
  }
  return d;
}

// ---- Stage 4: Fourier series of the pad deflections over one unit (period k spans). ----

void fourier_stage(const PadDeflections& d, int H, PartialResult& r) {
  r.Yof_max = -1e300;
  r.Yor_max = -1e300;
  for (long j = 0; j < d.period(); ++j) {
    r.Yof_max = std::max(r.Yof_max, -d.front[j]);
    r.Yor_max = std::max(r.Yor_max, -d.rear[j]);
  }
  auto [ff, fr] = fourier_analysis(d.front, d.rear, H);
  r.af0 = ff.a0;
  r.af = std::move(ff.a);
  r.bf = std::move(ff.b);
  r.ar0 = fr.a0;
  r.ar = std::move(fr.a);
  r.br = std::move(fr.b);
}

// ---- Stage 5: the vehicle. Response per harmonic from the transfer functions (vehicle.h). ----

void vehicle_stage(const PartialProblem& p, long period, PartialResult& r) {
  r.has_vehicle = true;
  r.has_mass_ratio = p.M.has_value();
  HarmonicResponse h = harmonic_response(p.vehicle, p.Vc, *p.Omega, p.M, p.k, r.af, r.bf, r.ar, r.br);
  r.freq_ratio = std::move(h.freq_ratio);
  take_vehicle_response(h, r);
  if (p.histories) {  // on the same front-position grid as the deflection histories
    r.accel_front = harmonic_series(h.accel_front, period);
    r.accel_rear = harmonic_series(h.accel_rear, period);
  }
}

// The rear pad's coefficients in its own frame (shifted by La).
void to_rear_pad_frame(const PartialProblem& p, PartialResult& r) {
  const int H = static_cast<int>(r.ar.size());
  for (int i = 1; i <= H; ++i) {
    const double th = 2.0 * kPi * i * p.La / p.k;
    const double a = r.ar[i - 1], b = r.br[i - 1];
    r.ar[i - 1] = a * std::cos(th) + b * std::sin(th);
    r.br[i - 1] = b * std::cos(th) - a * std::sin(th);
  }
}

// Largest change of an rms harmonic (front or rear) from `rigid` to `moved`, against the largest
// harmonic of `rigid`.
double pier_rms_change(const PartialResult& rigid, const PartialResult& moved) {
  double change = 0, scale = 0;
  for (std::size_t i = 0; i < rigid.rms_front.size(); ++i) {
    change = std::max({change, std::abs(moved.rms_front[i] - rigid.rms_front[i]),
                       std::abs(moved.rms_rear[i] - rigid.rms_rear[i])});
    scale = std::max({scale, rigid.rms_front[i], rigid.rms_rear[i]});
  }
  return scale > 0 ? change / scale : 0.0;
}

}  // namespace

void PartialProblem::validate() const {
  Passage::validate();
  if (headway)
    check::gt("headway", *headway, k + La + Lp, "spans of travel: the next vehicle arrives after this one has left");
  if (field) check::ge("stations", stations, 1, "per span");
  if (pier_feedback && !piers)
    throw std::invalid_argument("pier_feedback needs the pier model (piers)");
  if (piers) {
    check::gt("pier kappa", piers->kappa, 0.0, "pier stiffness k_p y*/W");
    check::ge("pier mu", piers->mu, 0.0);
    check::ge("pier zeta", piers->zeta, 0.0);
  }
  if (Omega) check::gt("Omega", *Omega, 0.0);
  if (M) check::ge("M", *M, 0.0);
  vehicle.validate();
}

PartialResult solve_partial(const PartialProblem& problem) {
  problem.validate();
  return solve_partial(*shared_beam_modes(problem.k, problem.modes > 0 ? problem.modes : problem.k), problem);
}

PartialResult solve_partial(const BeamModes& modes, const PartialProblem& p) {
  p.validate();
  if (modes.spans() != p.k)
    throw std::invalid_argument("beam modes are for " + std::to_string(modes.spans()) +
                                " spans, the problem has k = " + std::to_string(p.k));
  const ModalHistory passage = integrate_passage(modes, p);
  const MidspanHistory midspan = midspan_history(modes, passage);
  std::vector<double> omega(passage.grid.nm);
  for (int m = 0; m < passage.grid.nm; ++m) omega[m] = modes.mode(m).frequency_ratio;
  const FreeVibration fv(omega, p.xi_m, passage.exit_a, passage.exit_v);
  PartialResult r;
  {
    // The free vibration counts until it has decayed below 1 % of the passage maximum.
    double passage_max = 0;
    for (int i = 0; i < p.k; ++i)
      passage_max = std::max(passage_max, peak_magnitude(&midspan.y[static_cast<std::size_t>(i) * midspan.points],
                                                         midspan.points));
    r.free_duration = free_duration(modes, p, passage, fv, passage_max);
  }
  midspan_maxima(modes, p, passage, midspan, fv, r.free_duration, r);
  if (p.field) {
    r.field = field_stage(modes, p, passage, fv, r.free_duration,
                          p.histories ? &r.passage_reactions : nullptr);
    r.has_field = true;
  }
  PadDeflections pads = chain_deflections(modes, p, passage);
  std::optional<PadDeflections> rigid;  // with piers: the other profile (rigid or with piers)
  if (p.piers) {
    const PierProfiles dy = pier_stage(modes, p, passage, fv, r.free_duration, r);
    PadDeflections moved = pads;
    for (long j = 0; j < pads.period(); ++j) {
      moved.front[static_cast<std::size_t>(j)] += dy.front[static_cast<std::size_t>(j)];
      moved.rear[static_cast<std::size_t>(j)] += dy.rear[static_cast<std::size_t>(j)];
    }
    // Feedback: the vehicle rides on the moving supports; one way: they are the estimate.
    if (p.pier_feedback) std::swap(pads, moved);
    rigid = std::move(moved);
  }
  fourier_stage(pads, p.harmonic_count(), r);
  if (p.Omega) vehicle_stage(p, pads.period(), r);
  if (rigid && p.Omega) {
    PartialProblem q = p;
    q.histories = false;
    PartialResult other;
    fourier_stage(*rigid, p.harmonic_count(), other);
    vehicle_stage(q, rigid->period(), other);
    r.pier_rms_change = pier_rms_change(p.pier_feedback ? other : r, p.pier_feedback ? r : other);
  }
  if (p.frame == FourierFrame::RearPad) to_rear_pad_frame(p, r);
  if (p.histories) {
    r.s.resize(pads.period());
    for (long j = 0; j < pads.period(); ++j) r.s[j] = static_cast<double>(j) * passage.grid.h;
    r.Yof = pads.front;
    r.Yor = pads.rear;
    r.passage_s.resize(passage.grid.points);
    for (long n = 0; n < passage.grid.points; ++n) r.passage_s[n] = passage.grid.s(n);
    r.midspan_deflection = midspan.y;
  }
  return r;
}

}  // namespace guideway
