// The partially coupled solver for any set of loads: train_passage.h.
#include "guideway/train_passage.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <stdexcept>
#include <string>

#include "guideway/hold_step.h"
#include "guideway/numerics.h"
#include "guideway/validate.h"

namespace guideway {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// ---- Stage 1: the passage grid. The train's first load at s_n = (n + n_start) h, from the first
// load edge reaching the unit until the last has left (s_exit), plus one shorter last step to
// s_exit exactly (as constant_force.cpp). ----

struct TrainGrid {
  int k = 1, nm = 1;
  double h = 0;
  long n_start = 0, uniform = 0, points = 0;
  double s_exit = 0, last_fraction = 0, dtau = 0;
  double s(long n) const { return n < uniform ? static_cast<double>(n + n_start) * h : s_exit; }
};

TrainGrid train_grid(const BeamModes& modes, const TrainPassageProblem& p) {
  TrainGrid g;
  g.k = p.k;
  g.nm = modes.size();
  const int N = p.steps_per_span;
  g.h = 1.0 / N;
  double entry = kInf, last = -kInf;  // s at which the first edge reaches X = 0 / the last leaves X = k
  for (const SpanUnitLoad& l : p.loads) {
    entry = std::min(entry, l.X - 0.5 * l.Lp);
    last = std::max(last, l.X + 0.5 * l.Lp);
  }
  g.n_start = -static_cast<long>(std::ceil(-entry * N - 1e-9));
  g.s_exit = p.k + last;
  const long n_last = static_cast<long>(std::floor(g.s_exit * N + 1e-9));
  g.uniform = n_last - g.n_start + 1;
  const double frac = g.s_exit * N - static_cast<double>(n_last);
  g.last_fraction = frac > 1e-9 ? frac : 0.0;
  g.points = g.uniform + (g.last_fraction > 0 ? 1 : 0);
  g.dtau = 2.0 * kPi * g.h / p.Vc;
  return g;
}

// Modal forces -1/2 sum_p P_p psi_m(s - X_p) of the loads on the unit. The loads are sorted by X,
// so those that can touch the unit at s form a window [lo, hi) that slides along the train; only
// the window's samplers are advanced (each step O(loads on the unit x modes)).
class TrainForcing {
 public:
  TrainForcing(const BeamModes& modes, const TrainPassageProblem& p, const TrainGrid& g)
      : loads_(p.loads), nm_(g.nm), k_(p.k), h_(g.h), n_start_(g.n_start) {
    for (const SpanUnitLoad& l : loads_) margin_ = std::max(margin_, 0.5 * l.Lp);
    margin_ += g.h;  // one step early and late: a sampler is exact from its first point
    const double x_first = static_cast<double>(g.n_start) * g.h;
    edges_.reserve(2 * loads_.size());
    for (const SpanUnitLoad& l : loads_) {
      if (l.Lp > 0) {
        edges_.emplace_back(modes, x_first - l.X + 0.5 * l.Lp, g.h, ShapeSampler::kIntegral);
        edges_.emplace_back(modes, x_first - l.X - 0.5 * l.Lp, g.h, ShapeSampler::kIntegral);
      } else {
        edges_.emplace_back(modes, x_first - l.X, g.h, ShapeSampler::kShape);
        edges_.emplace_back(modes, 0.0, g.h, ShapeSampler::kShape);  // unused (point load)
      }
    }
  }
  // Modal forces at grid point n (called with n = 0, 1, 2, ... in order).
  void evaluate(long n, std::vector<double>& f) {
    const double s = static_cast<double>(n + n_start_) * h_;
    const long L = static_cast<long>(loads_.size());
    while (hi_ < L && s - loads_[hi_].X + margin_ > 0) {
      edges_[2 * hi_].seek(n);
      if (loads_[hi_].Lp > 0) edges_[2 * hi_ + 1].seek(n);
      ++hi_;
    }
    while (lo_ < hi_ && s - loads_[lo_].X - margin_ >= k_) ++lo_;
    std::fill(f.begin(), f.end(), 0.0);
    for (long p = lo_; p < hi_; ++p) {
      ShapeSampler& a = edges_[2 * p];
      ShapeSampler& b = edges_[2 * p + 1];
      const SpanUnitLoad& l = loads_[p];
      if (a.index() != n) {
        a.seek(n);
        if (l.Lp > 0) b.seek(n);
      }
      if (l.Lp > 0) {
        const double w = -0.5 * l.P / l.Lp;
        for (int m = 0; m < nm_; ++m) f[m] += w * (a.integral()[m] - b.integral()[m]);
      } else {
        const double w = -0.5 * l.P;
        for (int m = 0; m < nm_; ++m) f[m] += w * a.shape()[m];
      }
    }
  }
  long lo() const { return lo_; }
  long hi() const { return hi_; }

 private:
  const std::vector<SpanUnitLoad>& loads_;
  int nm_, k_;
  double h_;
  long n_start_;
  double margin_ = 0;
  long lo_ = 0, hi_ = 0;
  std::vector<ShapeSampler> edges_;
};

struct ModalHistory {
  TrainGrid grid;
  std::vector<double> alpha, velocity, force;  // point-major [n * nm + m]
  std::vector<double> exit_a, exit_v;
  const double* at(long n) const { return &alpha[static_cast<std::size_t>(n) * grid.nm]; }
};

ModalHistory integrate_train(const BeamModes& modes, const TrainPassageProblem& p) {
  ModalHistory hist;
  hist.grid = train_grid(modes, p);
  const TrainGrid& g = hist.grid;
  std::vector<double> w(g.nm);
  for (int m = 0; m < g.nm; ++m) w[m] = modes.mode(m).frequency_ratio;
  TrainForcing forcing(modes, p, g);
  auto loads = [&](long n, std::vector<double>& f) { forcing.evaluate(n, f); };
  hold_histories(w, p.xi_m, g.dtau, g.uniform, g.points, g.last_fraction, loads, hist.alpha, hist.velocity,
                 hist.force, hist.exit_a, hist.exit_v);
  return hist;
}

// ---- Stage 2: mid-span deflection and moment of every span, passage maxima, the free vibration
// after the last load, and the quasi-static maxima of the same loads. ----

struct Midspan {
  Eigen::MatrixXd C;  // 2k x nm: deflection rows, then moment rows (M = -EI y'', constant_force)
  std::vector<double> y, m;  // span-major [span * points + n]
};

Midspan midspan_history(const BeamModes& modes, const ModalHistory& hist) {
  const int k = hist.grid.k, nm = hist.grid.nm;
  const long P = hist.grid.points;
  Midspan mh;
  mh.C.resize(2 * k, nm);
  for (int i = 0; i < k; ++i)
    for (int q = 0; q < nm; ++q) {
      mh.C(i, q) = modes.shape(q, i + 0.5);
      mh.C(k + i, q) = -modes.curvature(q, i + 0.5) / (kPi * kPi);
    }
  mh.y.resize(static_cast<std::size_t>(P) * k);
  mh.m.resize(mh.y.size());
  for (long n = 0; n < P; ++n) {
    const double* a = hist.at(n);
    for (int i = 0; i < k; ++i) {
      double y = 0, c = 0;
      for (int q = 0; q < nm; ++q) {
        y += a[q] * mh.C(i, q);
        c += a[q] * modes.curvature(q, i + 0.5);
      }
      mh.y[static_cast<std::size_t>(i) * P + n] = y;
      mh.m[static_cast<std::size_t>(i) * P + n] = -c / (kPi * kPi);
    }
  }
  return mh;
}

void midspan_maxima(const ModalHistory& hist, const Midspan& mh, const FreeVibration& fv,
                    TrainPassageResult& r) {
  const int k = hist.grid.k;
  const long P = hist.grid.points, U = hist.grid.uniform;
  r.Ym_span.resize(k);
  r.Mtm_span.resize(k);
  std::vector<double> vmax(2 * k, -kInf), vmin(2 * k, kInf);
  for (int i = 0; i < k; ++i) {
    const double* y = &mh.y[static_cast<std::size_t>(i) * P];
    const double* m = &mh.m[static_cast<std::size_t>(i) * P];
    double ym = peak_magnitude(y, U), mm = peak_magnitude(m, U);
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
  }
  r.Ym_span_passage = r.Ym_span;
  r.Mtm_span_passage = r.Mtm_span;
  {
    // In magnitude only (Ym_free over the spans, Ym_span against the passage's).
    std::vector<double> floor(2 * k), fmax, fmin;
    for (int i = 0; i < k; ++i) floor[i] = r.Ym_span[i], floor[k + i] = r.Mtm_span[i];
    free_vibration_magnitudes(fv, mh.C, r.free_duration, k, floor, fmax, fmin);
    for (int i = 0; i < 2 * k && r.free_duration > 0; ++i) {
      if (i < k) r.Ym_free = std::max({r.Ym_free, fmax[i], -fmin[i]});
      else r.Mtm_free = std::max({r.Mtm_free, fmax[i], -fmin[i]});
      vmax[i] = std::max(vmax[i], fmax[i]);
      vmin[i] = std::min(vmin[i], fmin[i]);
    }
  }
  for (int i = 0; i < k; ++i) {
    r.Ym_span[i] = std::max({r.Ym_span[i], vmax[i], -vmin[i]});
    r.Mtm_span[i] = std::max({r.Mtm_span[i], vmax[k + i], -vmin[k + i]});
    r.Ym = std::max(r.Ym, r.Ym_span[i]);
    r.Mtm = std::max(r.Mtm, r.Mtm_span[i]);
  }
}

// Quasi-static response of the same loads with the same modes: a_m = F_m / w_m^2 at every grid
// point (the denominators of phi_dyn, EN 1991-2 6.4.6.5: dynamic over static of the same train).
void static_maxima(const BeamModes& modes, const ModalHistory& hist, const Midspan& mh,
                   TrainPassageResult& r) {
  const int k = hist.grid.k, nm = hist.grid.nm;
  std::vector<double> inv_w2(nm);
  for (int q = 0; q < nm; ++q) inv_w2[q] = 1.0 / (modes.mode(q).frequency_ratio * modes.mode(q).frequency_ratio);
  for (long n = 0; n < hist.grid.points; ++n) {
    const double* f = &hist.force[static_cast<std::size_t>(n) * nm];
    for (int i = 0; i < 2 * k; ++i) {
      double v = 0;
      for (int q = 0; q < nm; ++q) v += mh.C(i, q) * f[q] * inv_w2[q];
      if (i < k) r.Ym_static = std::max(r.Ym_static, std::abs(v));
      else r.Mtm_static = std::max(r.Mtm_static, std::abs(v));
    }
  }
}

double free_duration(const BeamModes& modes, const TrainPassageProblem& p, const ModalHistory& hist,
                     const Midspan& mh, const FreeVibration& fv) {
  Eigen::MatrixXd D(p.k, hist.grid.nm);
  for (int i = 0; i < p.k; ++i)
    for (int q = 0; q < hist.grid.nm; ++q) D(i, q) = modes.shape(q, i + 0.5);
  double passage_max = 0;
  for (int i = 0; i < p.k; ++i)
    passage_max = std::max(passage_max, peak_magnitude(&mh.y[static_cast<std::size_t>(i) * hist.grid.points],
                                                       hist.grid.points));
  std::optional<double> headway_tau;
  if (p.headway) headway_tau = (*p.headway - p.extent()) * 2.0 * kPi / p.Vc;
  return free_vibration_duration(fv, D, passage_max, headway_tau);
}

// ---- Stage 2b: the field along the unit (envelopes, reactions). ----

FieldResult field_stage(const BeamModes& modes, const TrainPassageProblem& p, const ModalHistory& hist,
                        const FreeVibration& fv, double duration) {
  const ModalField field(modes, unit_stations(p.k, p.stations));
  const StaticBeam beam(p.k);
  const TrainGrid& g = hist.grid;
  const int J = p.k + 1;
  std::vector<double> rqs(static_cast<std::size_t>(g.points) * J, 0.0);
  long lo = 0;
  const long L = static_cast<long>(p.loads.size());
  for (long n = 0; n < g.points; ++n) {
    double* R = &rqs[static_cast<std::size_t>(n) * J];
    const double s = g.s(n);
    while (lo < L && s - p.loads[lo].X - 0.5 * p.loads[lo].Lp > p.k) ++lo;  // gone (a point at X = k still reacts)
    for (long q = lo; q < L; ++q) {
      const SpanUnitLoad& l = p.loads[q];
      if (s - l.X + 0.5 * l.Lp < 0) break;  // this load and every later one not yet on the unit
      beam.add_pad_reactions(s - l.X, l.Lp, l.P, R);
    }
  }
  // Deck acceleration from the velocities, quasi-static envelope and phi_dyn: modal_field.h (the
  // uniform grid, then the exit point off it as its own run), as constant_force.cpp.
  FieldEnvelope env(field, p.xi_m);
  FieldSamples samples;
  samples.alpha = hist.alpha.data();
  samples.force = hist.force.data();
  samples.velocity = hist.velocity.data();
  samples.reactions_qs = rqs.data();
  samples.n = g.uniform;
  env.add(samples);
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

// ---- Stage 3: per car, steady deflections under its first and last load on the endless chain.
// Load l of a car whose first load is at chain position x lies at x - d_l (d_l = X_l - X_first),
// on unit u = floor((x - d_l) / k), local position x - d_l - u k; unit u responds as unit 0 did
// when the train's first load was at X_l + local. The car's positions x are sampled on the grid
// x_j = delta + j h with delta in [0, h) chosen so that these states are grid points. ----

struct CarDeflections {
  std::vector<double> front, rear;
  double delta = 0;  // x of sample 0
};

std::vector<double> chain_series(const BeamModes& modes, const TrainPassageProblem& p,
                                 const ModalHistory& hist, double X_first, double X_load,
                                 long n0, double delta) {
  const int k = p.k, nm = hist.grid.nm;
  const double h = hist.grid.h, d = X_load - X_first;
  const long period = static_cast<long>(k) * p.steps_per_span;
  std::vector<double> y(period);
  ShapeSampler shape(modes, delta - d, h, ShapeSampler::kShape);
  for (long j = 0; j < period; ++j) {
    const double x = delta + static_cast<double>(j) * h;
    const long u = static_cast<long>(std::floor((x - d) / k + 1e-12));
    const long idx = j - u * period;
    shape.seek(idx);
    const double* a = hist.at(n0 + idx - hist.grid.n_start);
    double v = 0;
    for (int m = 0; m < nm; ++m) v += a[m] * shape.shape()[m];
    y[j] = v + camber_at(p.camber, delta + static_cast<double>(idx) * h - d);
  }
  return y;
}

CarDeflections car_deflections(const BeamModes& modes, const TrainPassageProblem& p,
                               const ModalHistory& hist, const TrainCar& car) {
  const SpanUnitLoad& first = p.loads[car.first];
  const SpanUnitLoad& last = p.loads[car.first + car.count - 1];
  const double N = p.steps_per_span;
  const double grid_pos = first.X * N;
  long n0 = static_cast<long>(std::llround(grid_pos));
  CarDeflections d;
  if (std::abs(grid_pos - static_cast<double>(n0)) > 1e-9) {
    n0 = static_cast<long>(std::ceil(grid_pos));
    d.delta = (static_cast<double>(n0) - grid_pos) * hist.grid.h;
  }
  d.front = chain_series(modes, p, hist, first.X, first.X, n0, d.delta);
  d.rear = chain_series(modes, p, hist, first.X, last.X, n0, d.delta);
  return d;
}

// Fourier series over one unit (period k) in the car's frame x (x = 0: the car's first load at a
// unit's start); samples from x = delta are phase-shifted back to that origin.
void car_fourier(const CarDeflections& d, int H, int k, TrainCarResult& r) {
  r.Yof_max = -1e300;
  r.Yor_max = -1e300;
  for (std::size_t j = 0; j < d.front.size(); ++j) {
    r.Yof_max = std::max(r.Yof_max, -d.front[j]);
    r.Yor_max = std::max(r.Yor_max, -d.rear[j]);
  }
  auto [ff, fr] = fourier_analysis(d.front, d.rear, H);
  if (d.delta != 0) {
    for (FourierSeries* f : {&ff, &fr})
      for (int i = 1; i <= H; ++i) {
        const double phi = 2.0 * kPi * i * d.delta / k;
        const double a = f->a[i - 1], b = f->b[i - 1];
        f->a[i - 1] = a * std::cos(phi) - b * std::sin(phi);
        f->b[i - 1] = a * std::sin(phi) + b * std::cos(phi);
      }
  }
  r.af0 = ff.a0;
  r.af = std::move(ff.a);
  r.bf = std::move(ff.b);
  r.ar0 = fr.a0;
  r.ar = std::move(fr.a);
  r.br = std::move(fr.b);
}

// ---- Stage 4: the vehicle of a car (constant_force.cpp vehicle_stage, per car). ----

void car_vehicle(const TrainPassageProblem& p, TrainCarResult& r) {
  r.has_vehicle = true;
  HarmonicResponse h = harmonic_response(p.vehicle, p.Vc, *p.Omega, p.M, p.k, r.af, r.bf, r.ar, r.br);
  take_vehicle_response(h, r);
}

}  // namespace

double TrainPassageProblem::extent() const {
  double first = kInf, last = -kInf;
  for (const SpanUnitLoad& l : loads) {
    first = std::min(first, l.X - 0.5 * l.Lp);
    last = std::max(last, l.X + 0.5 * l.Lp);
  }
  return loads.empty() ? static_cast<double>(k) : k + last - first;
}

void TrainPassageProblem::validate() const {
  check::ge("k", k, 1);
  check::ge("modes", modes, 0, "0 = k");
  check::gt("Vc", Vc, 0.0);
  check::in_half_open("xi_m", xi_m, 0.0, 1.0);
  check::finite("camber", camber);
  check::ge("harmonics", harmonics, 0, "0 = 2k");
  check::ge("steps_per_span", steps_per_span, 4);
  if (loads.empty()) throw std::invalid_argument("train: the train has no loads");
  for (std::size_t i = 0; i < loads.size(); ++i) {
    const std::string at = "train load " + std::to_string(i + 1);
    check::ge((at + " position").c_str(), loads[i].X, 0.0, "spans behind the first load");
    check::gt((at + " force").c_str(), loads[i].P, 0.0, "fraction of the reference weight");
    check::ge((at + " pad length").c_str(), loads[i].Lp, 0.0);
    if (i > 0 && loads[i].X < loads[i - 1].X)
      throw std::invalid_argument(at + ": loads must be in ascending position, got " +
                                  check::show(loads[i].X) + " after " + check::show(loads[i - 1].X));
  }
  int next = 0;
  for (std::size_t c = 0; c < cars.size(); ++c) {
    const TrainCar& car = cars[c];
    const std::string at = "train car " + std::to_string(c + 1);
    if (car.first != next || car.count < 1 || car.first + car.count > static_cast<int>(loads.size()))
      throw std::invalid_argument(at + ": cars must cover the loads in order, each with at least one load");
    if (car.vehicle && car.count != 2)
      throw std::invalid_argument(at + ": a car with a vehicle body has two pads, got " +
                                  std::to_string(car.count) + " loads");
    next += car.count;
  }
  if (!cars.empty() && next != static_cast<int>(loads.size()))
    throw std::invalid_argument("train: the cars hold " + std::to_string(next) + " of the " +
                                std::to_string(loads.size()) + " loads");
  if (headway)
    check::gt("headway", *headway, extent(), "spans of travel: the next train arrives after this one has left");
  if (field) check::ge("stations", stations, 1, "per span");
  if (Omega) check::gt("Omega", *Omega, 0.0);
  if (M) check::ge("M", *M, 0.0);
  vehicle.validate();
}

TrainPassageResult solve_train_passage(const TrainPassageProblem& problem) {
  problem.validate();
  return solve_train_passage(BeamModes(problem.k, problem.mode_count()), problem);
}

TrainPassageResult solve_train_passage(const BeamModes& modes, const TrainPassageProblem& p) {
  p.validate();
  if (modes.spans() != p.k)
    throw std::invalid_argument("beam modes are for " + std::to_string(modes.spans()) +
                                " spans, the problem has k = " + std::to_string(p.k));
  ModalHistory hist = integrate_train(modes, p);
  const Midspan mh = midspan_history(modes, hist);
  std::vector<double> omega(hist.grid.nm);
  for (int m = 0; m < hist.grid.nm; ++m) omega[m] = modes.mode(m).frequency_ratio;
  const FreeVibration fv(omega, p.xi_m, hist.exit_a, hist.exit_v);
  TrainPassageResult r;
  r.free_duration = free_duration(modes, p, hist, mh, fv);
  midspan_maxima(hist, mh, fv, r);
  static_maxima(modes, hist, mh, r);
  if (p.field) {
    r.field = field_stage(modes, p, hist, fv, r.free_duration);
    r.has_field = true;
  }
  std::vector<TrainCar> cars = p.cars;
  if (cars.empty()) cars.push_back({0, static_cast<int>(p.loads.size()), false});
  const int H = p.harmonic_count();
  if (p.Omega) {
    r.freq_ratio.resize(H);
    for (int i = 1; i <= H; ++i) r.freq_ratio[i - 1] = i * p.Vc * *p.Omega / p.k;
  }
  r.has_mass_ratio = p.M.has_value();
  r.cars.resize(cars.size());
  for (std::size_t c = 0; c < cars.size(); ++c) {
    const CarDeflections d = car_deflections(modes, p, hist, cars[c]);
    car_fourier(d, H, p.k, r.cars[c]);
    if (cars[c].vehicle && p.Omega) car_vehicle(p, r.cars[c]);
  }
  r.points = hist.grid.points;
  r.dtau = hist.grid.dtau;
  r.tau.resize(hist.grid.points);
  for (long n = 0; n < hist.grid.points; ++n)
    r.tau[n] = (hist.grid.s(n) - static_cast<double>(hist.grid.n_start) * hist.grid.h) * 2.0 * kPi / p.Vc;
  r.exit_a = std::move(hist.exit_a);
  r.exit_v = std::move(hist.exit_v);
  r.alpha = std::move(hist.alpha);
  r.velocity = std::move(hist.velocity);
  r.force = std::move(hist.force);
  return r;
}

}  // namespace guideway
