// The fully coupled solver: coupled.h (seed Chapter 2, Appendix C; physics.md section 5).
#include "guideway/coupled.h"

#include "guideway/constant_force.h"

#include <algorithm>
#include <functional>
#include <cmath>
#include <numbers>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include "guideway/integrator.h"
#include "guideway/train.h"
#include "guideway/numerics.h"
#include "guideway/pier.h"
#include "guideway/modal_field.h"
#include "guideway/vehicle.h"
#include "guideway/validate.h"

namespace guideway {
namespace {

// Equally spaced points X(n) = X0 + n dx on the chain, with every mode's shape and antiderivative
// on the unit the point lies on (unit u covers [u k, (u + 1) k)).
class PointTrack {
 public:
  PointTrack(const BeamModes& modes, double X0, double dx) : modes_(modes), X0_(X0), dx_(dx) {}
  void seek(long n) {
    if (sampler_ && n == index_) return;
    const double k = modes_.spans();
    const long u = static_cast<long>(std::floor((X0_ + static_cast<double>(n) * dx_) / k));
    if (!sampler_ || u != unit_) {
      unit_ = u;
      sampler_.emplace(modes_, X0_ - static_cast<double>(u) * k, dx_);
    }
    sampler_->seek(n);
    index_ = n;
  }
  long unit() const { return unit_; }
  double position(long n) const { return X0_ + static_cast<double>(n) * dx_; }
  const std::vector<double>& shape() const { return sampler_->shape(); }
  const std::vector<double>& integral() const { return sampler_->integral(); }

 private:
  const BeamModes& modes_;
  double X0_, dx_;
  long unit_ = 0, index_ = -1;
  std::optional<ShapeSampler> sampler_;
};

// The rearmost pad mid-point of the train, spans behind its first pad (La for one vehicle).
double train_length(const std::vector<CoupledCar>& train) {
  double length = 0;
  for (const CoupledCar& car : train) length = std::max(length, car.offset + car.La);
  return length;
}

// The train and the units under it as one second-order system (integrator.h). Coordinates: per
// car [Y_c, Z, (Y_1f, Y_1r if Mu > 0)], then unit slots x modes (then piers with feedback);
// first-order states: per car the strokes e_f, e_r of a massless suspension with a damper
// (Mu = 0, xi_v > 0). Pads: 2c (front) and 2c + 1 (rear) of car c. The cars share no coordinate:
// they interact only through the units. Units live in a ring of slots (slot = unit mod slots)
// and are zeroed when a new unit takes a slot: each unit starts at rest.
class CoupledSystem final : public SecondOrderSystem {
 public:
  CoupledSystem(const BeamModes& modes, const CoupledProblem& p, double s_start, double ds)
      : nm_(modes.size()),
        k_(p.k),
        xi_m_(p.xi_m),
        Lp_(p.Lp),
        camber_(p.camber),
        profile_(p.profile),
        pads_(p.Lp > 0) {
    const std::vector<CoupledCar> train = p.train();
    for (const CoupledCar& c : train) {
      CarSystem car;
      car.Omega = c.Omega;
      car.K = c.vehicle.K;
      car.Mu = c.vehicle.Mu;
      car.xi_v = c.vehicle.xi_v;
      car.Iv = c.vehicle.Iv;
      car.force_gain = c.vehicle.K * c.M / (c.Omega * c.Omega * (1.0 + c.vehicle.Mu));
      car.spring = 1.0 / (2.0 * c.Omega * c.Omega);
      car.half_weight = 0.5 * c.weight;
      car.q = nveh_;
      car.z = nz_;
      car.nz = c.vehicle.Mu == 0 && c.vehicle.xi_v > 0 ? 2 : 0;
      car.pad = static_cast<int>(2 * cars_.size());
      nveh_ += c.vehicle.Mu > 0 ? 4 : 2;
      nz_ += car.nz;
      cars_.push_back(car);
      offsets_.push_back(-c.offset);
      offsets_.push_back(-(c.offset + c.La));
    }
    np_ = static_cast<int>(offsets_.size());
    rearmost_ = static_cast<int>(std::min_element(offsets_.begin(), offsets_.end()) - offsets_.begin());
    slots_ = static_cast<int>(std::floor((train_length(train) + p.Lp + ds) / p.k)) + 2;
    const double dxh = 0.5 * ds;  // geometry is needed at half steps (RK4 mid stages)
    for (int pad = 0; pad < np_; ++pad) {
      const double x0 = s_start + offsets_[pad];
      mid_.emplace_back(modes, x0, dxh);
      if (pads_) {
        lead_.emplace_back(modes, x0 + 0.5 * p.Lp, dxh);
        trail_.emplace_back(modes, x0 - 0.5 * p.Lp, dxh);
      }
    }
    w_.resize(nm_);
    full_.resize(nm_);
    for (int m = 0; m < nm_; ++m) {
      w_[m] = modes.mode(m).frequency_ratio;
      full_[m] = modes.integral(m, static_cast<double>(k_));
    }
    slot_unit_.assign(slots_, -1);
    slot_active_.assign(slots_, 0);
    const std::size_t g = static_cast<std::size_t>(np_ * slots_ * nm_);
    for (auto& geo : geo_) {
      geo.phi.assign(static_cast<std::size_t>(np_ * nm_), 0.0);
      geo.slot.assign(np_, -1);
      geo.psi.assign(g, 0.0);
      geo.touch.assign(static_cast<std::size_t>(np_ * slots_), 0);
      geo.pads_on.assign(static_cast<std::size_t>(slots_), {});
      geo.x.assign(np_, 0.0);
      geo.camber.assign(np_, 0.0);
    }
    yg_.assign(np_, 0.0);
    fs_.assign(np_, 0.0);
    pw_.assign(np_, 0.0);
    force_.assign(nm_, 0.0);
    obs_ground_.assign(np_, 0.0);
    for (const CarSystem& car : cars_) obs_force_.insert(obs_force_.end(), 2, car.half_weight);
    if (p.piers && p.pier_feedback) set_up_piers(modes, *p.piers);
  }

  // Pier feedback (pier.h, docs/piers.md): one coordinate per pier under the units in the ring
  // (global support g = u k + j, pier slot g mod (slots k + 1)), at rest when first loaded. The
  // vehicle senses the support motions through their quasi-static shapes chi_j (natural cubic
  // spline cardinal functions: a continuous unit with pinned ends under support settlements);
  // the piers feel the reactions R_j = R_qs + sum_m r_jm (a_m - F_m / w_m^2) + sum_i S_ji U_i
  // (mode acceleration, modal_field.h, plus the unit's resistance to settlements). The beam's
  // inertia in the shapes chi_j is neglected (piers far stiffer than the span).
  void set_up_piers(const BeamModes& modes, const PierGroups& pier) {
    feedback_ = true;
    pier_ = pier;
    pr_ = slots_ * k_ + 1;
    beam_.emplace(k_);
    const ModalField field(modes, unit_stations(k_, 1));
    rmode_ = field.reaction();
    shapes_.emplace(k_);  // chi_j and the settlement reactions S(j, i) (pier.h)
    pier_g_.assign(pr_, -1);
    pier_active_.assign(pr_, 0);
    pier_force_.assign(pr_, 0.0);
    pier_modal_.assign(nm_, 0.0);
    for (auto& geo : geo_) geo.chi.assign(static_cast<std::size_t>(np_ * (k_ + 1)), 0.0);
  }

  int pier_ring() const { return feedback_ ? pr_ : 0; }
  int pier_offset(int ps) const { return nveh_ + slots_ * nm_ + ps; }
  bool pier_active(int ps) const { return pier_active_[ps] != 0; }
  long pier_support(int ps) const { return pier_g_[ps]; }

  int coordinates() const override { return nveh_ + slots_ * nm_ + (feedback_ ? pr_ : 0); }
  int first_order_states() const override { return nz_; }
  int vehicle_coordinates() const { return nveh_; }
  int cars() const { return static_cast<int>(cars_.size()); }
  int pads() const { return np_; }
  int car_coordinate(int car) const { return cars_[car].q; }  // its Y_c (Z follows)
  int slots() const { return slots_; }
  int slot_offset(int slot) const { return nveh_ + slot * nm_; }
  long slot_unit(int slot) const { return slot_unit_[slot]; }
  bool slot_active(int slot) const { return slot_active_[slot] != 0; }

  // Before the step from grid point i to i + 1 (half-step points 2i .. 2i + 2): brings the units
  // that any pad touches during the step into the ring (at rest if new) and evaluates the pad
  // geometry at the three stage positions.
  // With keep_state the slots are re-labelled for step i without zeroing (a restart from a
  // state given for that step).
  void prepare_step(long i, double h, std::vector<double>& y, bool keep_state = false) {
    half_h_ = 0.5 * h;
    half0_ = 2 * i;
    const long n0 = 2 * i, n2 = 2 * i + 2;
    const double k = k_;
    const double rear_trail = mid_[rearmost_].position(n0) - 0.5 * Lp_;
    const double front_lead = mid_[0].position(n2) + 0.5 * Lp_;
    const long u_lo = std::max(0L, static_cast<long>(std::floor(rear_trail / k)));
    const long u_hi = static_cast<long>(std::floor(front_lead / k));
    const int n = coordinates();
    std::fill(slot_active_.begin(), slot_active_.end(), 0);
    for (long u = u_lo; u <= u_hi; ++u) {
      const int slot = static_cast<int>(u % slots_);
      if (slot_unit_[slot] != u) {
        slot_unit_[slot] = u;
        if (keep_state) continue;
        for (int m = 0; m < nm_; ++m) {
          y[slot_offset(slot) + m] = 0.0;
          y[n + slot_offset(slot) + m] = 0.0;
        }
      }
    }
    for (long u = u_lo; u <= u_hi; ++u) slot_active_[u % slots_] = 1;
    if (keep_state) {
      for (int slot = 0; slot < slots_; ++slot) {
        if (slot_active_[slot]) continue;
        slot_unit_[slot] = -1;  // a later unit taking this slot must start at rest
        for (int m = 0; m < nm_; ++m) {
          y[slot_offset(slot) + m] = 0.0;
          y[n + slot_offset(slot) + m] = 0.0;
        }
      }
    }
    if (feedback_) prepare_piers(u_lo * k_, (u_hi + 1) * k_, y, keep_state);
    for (int c = 0; c < 3; ++c) fill_geometry(n0 + c, geo_[c]);
  }

  // Piers g_lo..g_hi are under the units of the step; new ones start at rest (as units do).
  void prepare_piers(long g_lo, long g_hi, std::vector<double>& y, bool keep_state) {
    const int n = coordinates();
    std::fill(pier_active_.begin(), pier_active_.end(), 0);
    for (long g = g_lo; g <= g_hi; ++g) {
      const int ps = static_cast<int>(g % pr_);
      pier_active_[ps] = 1;
      if (pier_g_[ps] == g) continue;
      pier_g_[ps] = g;
      if (keep_state) continue;
      y[pier_offset(ps)] = 0.0;
      y[n + pier_offset(ps)] = 0.0;
    }
    if (!keep_state) return;
    for (int ps = 0; ps < pr_; ++ps) {
      if (pier_active_[ps]) continue;
      pier_g_[ps] = -1;
      y[pier_offset(ps)] = 0.0;
      y[n + pier_offset(ps)] = 0.0;
    }
  }

  // Moves every unit's state one unit back (unit u takes the slot of u - 1), so that the state at
  // the start of crossing c + 1 can restart crossing c (the chain is periodic).
  void shift_units_back(std::vector<double>& y) const {
    const int n = coordinates();
    std::vector<double> copy(y);
    for (int s = 0; s < slots_; ++s) {
      const int to = (s + slots_ - 1) % slots_;
      for (int m = 0; m < nm_; ++m) {
        y[slot_offset(to) + m] = copy[slot_offset(s) + m];
        y[n + slot_offset(to) + m] = copy[n + slot_offset(s) + m];
      }
    }
    for (int ps = 0; ps < (feedback_ ? pr_ : 0); ++ps) {  // pier g + k takes the slot of g
      const int to = ((ps - k_) % pr_ + pr_) % pr_;
      y[pier_offset(to)] = copy[pier_offset(ps)];
      y[n + pier_offset(to)] = copy[n + pier_offset(ps)];
    }
  }

  // Quantities at the start of the last step (first stage), for the outputs.
  double ground(int pad) const { return obs_ground_[pad]; }
  double force(int pad) const { return obs_force_[pad]; }
  // Pad mid-point position (chain, spans) and pad averages psi_m on a slot's unit at the start of
  // the prepared step.
  double pad_position(int pad) const { return mid_[pad].position(half0_); }
  // (Only where touches(pad, slot).)
  const double* psi(int pad, int slot) const { return &geo_[0].psi[(pad * slots_ + slot) * nm_]; }
  bool touches(int pad, int slot) const { return geo_[0].touch[pad * slots_ + slot] != 0; }
  double frequency(int m) const { return w_[m]; }

  void evaluate(double t, const double* q, const double* v, const double* z, double* a,
                double* zdot) override {
    const long c = std::lround(t / half_h_) - half0_;
    const Geometry& g = geo_[std::clamp<long>(c, 0, 2)];
    // Guideway under every pad mid-point (the unit it lies on; camber).
    for (int pad = 0; pad < np_; ++pad) {
      double y = g.camber[pad];
      const int s = g.slot[pad];
      if (s >= 0) {
        const double* phi = &g.phi[pad * nm_];
        const double* am = q + slot_offset(s);
        for (int m = 0; m < nm_; ++m) y += am[m] * phi[m];
        if (feedback_) {
          const double* ch = &g.chi[pad * (k_ + 1)];
          const long g0 = slot_unit_[s] * k_;
          for (int j = 0; j <= k_; ++j) y += ch[j] * q[pier_offset(static_cast<int>((g0 + j) % pr_))];
        }
      }
      yg_[pad] = y;
    }
    // Every car on its own suspensions.
    const double sign[2] = {1.0, -1.0};
    for (const CarSystem& car : cars_) {
      const double* qc = q + car.q;
      const double* vc = v + car.q;
      for (int side = 0; side < 2; ++side) {
        const int pad = car.pad + side;
        const double y2 = qc[0] + sign[side] * qc[1];
        const double v2 = vc[0] + sign[side] * vc[1];
        double rel;  // primary spring extension Y_1p - Y_g,p
        if (car.Mu > 0) {
          const double y1 = qc[2 + side], v1 = vc[2 + side];
          fs_[pad] = car.spring * (y2 - y1) + (car.xi_v / car.Omega) * (v2 - v1);
          rel = y1 - yg_[pad];
          a[car.q + 2 + side] = (2.0 / car.Mu) * (fs_[pad] - car.K * car.spring * rel);
        } else if (car.nz > 0) {
          // Massless node: secondary force = primary force; the stroke e = Y_2 - Y_1 obeys
          // (xi_v/Omega) e' = K spring (Y_2 - e - Y_g) - spring e.
          const double e = z[car.z + side];
          rel = y2 - e - yg_[pad];
          fs_[pad] = car.K * car.spring * rel;
          zdot[car.z + side] = (car.Omega / car.xi_v) * (fs_[pad] - car.spring * e);
        } else {
          // Massless node, no damper: springs in series, Y_1 = (Y_2 + K Y_g) / (1 + K).
          rel = (y2 - yg_[pad]) / (1.0 + car.K);
          fs_[pad] = car.K * car.spring * rel;
        }
        pw_[pad] = car.half_weight - car.force_gain * rel;
      }
      a[car.q] = -(fs_[car.pad] + fs_[car.pad + 1]);
      a[car.q + 1] = -(3.0 / car.Iv) * (fs_[car.pad] - fs_[car.pad + 1]);
    }
    // Every unit under the train, driven by all pads on it.
    for (int s = 0; s < slots_; ++s) {
      const int off = slot_offset(s);
      if (!slot_active_[s]) {
        for (int m = 0; m < nm_; ++m) a[off + m] = 0.0;
        continue;
      }
      modal_force(g, s, pw_.data(), force_.data());
      for (int m = 0; m < nm_; ++m) {
        const double w = w_[m];
        a[off + m] = -2.0 * xi_m_ * w * v[off + m] - w * w * q[off + m] - 0.5 * force_[m];
      }
    }
    if (feedback_) pier_accelerations(g, q, v, pw_.data(), a);
    if (c == 0) {
      for (int pad = 0; pad < np_; ++pad) {
        obs_ground_[pad] = yg_[pad];
        obs_force_[pad] = pw_[pad];
      }
    }
  }

 private:
  struct Geometry {
    std::vector<double> phi;   // [pad][mode]: shapes at the pad mid-point, on the unit of slot[pad]
    std::vector<int> slot;     // [pad]: slot of the unit under the mid-point (-1: not on the chain)
    std::vector<double> psi;   // [pad][slot][mode]: pad averages on each slot's unit (where touch)
    std::vector<char> touch;   // [pad][slot]: the pad lies (partly) on that slot's unit
    std::vector<std::vector<int>> pads_on;  // [slot]: the pads on it, ascending
    std::vector<double> chi;   // [pad][support]: chi_j at the pad mid-point, on slot[pad]'s unit
    std::vector<double> x;     // [pad]: mid-point positions on the chain
    std::vector<double> camber;  // [pad]
  };

  // One car's parameters and where its coordinates, strokes and pads are.
  struct CarSystem {
    double Omega = 0, K = 0, Mu = 0, xi_v = 0, Iv = 1, force_gain = 0, spring = 0, half_weight = 0.5;
    int q = 0, z = 0, nz = 0, pad = 0;
  };

  // sum_p (P_p/W) psi_m(X_p) over the pads on slot s's unit.
  void modal_force(const Geometry& g, int s, const double* pw, double* f) const {
    std::fill(f, f + nm_, 0.0);
    for (const int pad : g.pads_on[s]) {
      const double* psi = &g.psi[(pad * slots_ + s) * nm_];
      for (int m = 0; m < nm_; ++m) f[m] += pw[pad] * psi[m];
    }
  }

  // 2 mu_p (U'' + 2 zeta_p w_p U' + w_p^2 U) = -R/W for every pier under the ring (pier.h).
  void pier_accelerations(const Geometry& g, const double* q, const double* v, const double* pw,
                          double* a) {
    std::fill(pier_force_.begin(), pier_force_.end(), 0.0);
    std::vector<double>& R = reaction_;
    for (int s = 0; s < slots_; ++s) {
      if (!slot_active_[s]) continue;
      const long u = slot_unit_[s];
      std::fill(R.begin(), R.end(), 0.0);
      for (int pad = 0; pad < np_; ++pad) {
        // A point load on a joint belongs to the unit its point is on (as its deflection does),
        // not to both.
        if (Lp_ == 0 && static_cast<long>(std::floor(g.x[pad] / k_)) != u) continue;
        beam_->add_pad_reactions(g.x[pad] - static_cast<double>(u * k_), Lp_, pw[pad], R.data());
      }
      const double* am = q + slot_offset(s);
      modal_force(g, s, pw, pier_modal_.data());
      for (int m = 0; m < nm_; ++m) {
        const double F = -0.5 * pier_modal_[m];
        const double corr = am[m] - F / (w_[m] * w_[m]);
        for (int j = 0; j <= k_; ++j) R[j] += rmode_(j, m) * corr;
      }
      for (int j = 0; j <= k_; ++j) {
        for (int i = 0; i <= k_; ++i)
          R[j] += shapes_->reaction(j, i) * q[pier_offset(static_cast<int>((u * k_ + i) % pr_))];
        pier_force_[(u * k_ + j) % pr_] += R[j];
      }
    }
    const double w = pier_.frequency_ratio(), z = pier_.zeta;
    for (int ps = 0; ps < pr_; ++ps) {
      const int off = pier_offset(ps);
      a[off] = pier_active_[ps]
                   ? -2.0 * z * w * v[off] - w * w * q[off] - pier_force_[ps] / (2.0 * pier_.mu)
                   : 0.0;
    }
  }

  // Pad geometry at half-step point n: every pad's mid-point shapes on its unit, and its pad
  // averages on the units it lies on (one, or two across a joint); per slot, the pads on it.
  void fill_geometry(long n, Geometry& g) {
    std::fill(g.touch.begin(), g.touch.end(), 0);
    for (auto& on_slot : g.pads_on) on_slot.clear();
    for (int pad = 0; pad < np_; ++pad) {
      PointTrack& mid = mid_[pad];
      mid.seek(n);
      g.camber[pad] = camber_at(camber_, mid.position(n));
      if (profile_) g.camber[pad] += profile_(mid.position(n));  // issue 15: r(X_p), y*
      g.x[pad] = mid.position(n);
      g.slot[pad] = -1;
      if (pads_) {
        lead_[pad].seek(n);
        trail_[pad].seek(n);
      }
      // The units under the pad: from its trailing edge's to its leading edge's.
      const long u_lo = pads_ ? trail_[pad].unit() : mid.unit();
      const long u_hi = pads_ ? lead_[pad].unit() : mid.unit();
      for (long u = std::max(u_lo, 0L); u <= u_hi; ++u) {
        const int s = static_cast<int>(u % slots_);
        if (!slot_active_[s] || slot_unit_[s] != u) continue;
        double* psi = &g.psi[(pad * slots_ + s) * nm_];
        g.touch[pad * slots_ + s] = 1;
        g.pads_on[s].push_back(pad);
        if (mid.unit() == u) {
          g.slot[pad] = s;
          std::copy(mid.shape().begin(), mid.shape().end(), &g.phi[pad * nm_]);
          if (feedback_)
            for (int j = 0; j <= k_; ++j)
              g.chi[pad * (k_ + 1) + j] = shapes_->shape(j, mid.position(n) - static_cast<double>(u * k_));
        }
        if (!pads_) {
          std::copy(mid.shape().begin(), mid.shape().end(), psi);
          continue;
        }
        // Part of the pad on unit u: antiderivative at the leading edge minus that at the
        // trailing edge, each taken on unit u (0 before the unit, the full integral after it).
        const PointTrack& ld = lead_[pad];
        const PointTrack& tr = trail_[pad];
        for (int m = 0; m < nm_; ++m) {
          const double il = ld.unit() > u ? full_[m] : (ld.unit() == u ? ld.integral()[m] : 0.0);
          const double it = tr.unit() > u ? full_[m] : (tr.unit() == u ? tr.integral()[m] : 0.0);
          psi[m] = (il - it) / Lp_;
        }
      }
    }
  }

  int nm_, k_;
  double xi_m_, Lp_, camber_;
  std::function<double(double)> profile_;  // random irregularity, y* (issue 15)
  bool pads_;
  std::vector<CarSystem> cars_;
  std::vector<double> offsets_;  // [pad]: mid-point behind the train's first pad (<= 0)
  int np_ = 0, rearmost_ = 0;
  int slots_ = 0, nveh_ = 0, nz_ = 0;
  std::vector<PointTrack> mid_, lead_, trail_;
  std::vector<double> w_, full_;
  std::vector<long> slot_unit_;
  std::vector<char> slot_active_;
  Geometry geo_[3];
  double half_h_ = 1;
  long half0_ = 0;
  std::vector<double> yg_, fs_, pw_, force_;  // evaluate()'s work: per pad, per mode
  std::vector<double> obs_ground_, obs_force_;
  // Pier feedback (set_up_piers).
  bool feedback_ = false;
  int pr_ = 0;
  PierGroups pier_;
  std::optional<StaticBeam> beam_;
  std::optional<SettlementShapes> shapes_;
  Eigen::MatrixXd rmode_;
  std::vector<long> pier_g_;
  std::vector<char> pier_active_;
  std::vector<double> pier_force_, pier_modal_, reaction_ = std::vector<double>(64, 0.0);
};

// Largest |eigenvalue| (per tau) of the uncoupled parts, to bound the RK4 step.
double fastest_rate(const BeamModes& modes, const CoupledProblem& p) {
  double rate = 0;
  for (const auto& m : modes.modes()) rate = std::max(rate, m.frequency_ratio * (1.0 + p.xi_m));
  if (p.piers && p.pier_feedback && p.piers->mu > 0)
    rate = std::max(rate, p.piers->frequency_ratio() * (1.0 + p.piers->zeta));
  for (const CoupledCar& car : p.train()) {
    const double Om = car.Omega;
    const auto& v = car.vehicle;
    // Body heave and pitch on the series springs (well below the guideway for typical Omega).
    rate = std::max(rate, std::sqrt(3.0 / v.Iv + 1.0) / Om * (1.0 + 2.0 * v.xi_v));
    if (v.Mu > 0) {
      const double damping = 2.0 * v.xi_v / (Om * v.Mu);
      rate = std::max(rate, damping + std::sqrt((1.0 + v.K) / v.Mu) / Om);
    } else if (v.xi_v > 0) {
      rate = std::max(rate, (1.0 + v.K) / (2.0 * Om * v.xi_v));
    }
  }
  return rate;
}

// Fourier series over one period of N equally spaced samples, y = a0 + sum a_i cos + b_i sin
// (numerics.h FourierSeries), from the run's tables cs, sn of cos, sin (2 pi j / N): the angle of
// sample j in harmonic i is looked up exactly (index i j mod N), where fourier_analysis turns a
// phasor; the two differ in the last bits, and the coupled outputs are those of this one.
FourierSeries fourier(const std::vector<double>& y, int H, const std::vector<double>& cs,
                      const std::vector<double>& sn) {
  const long N = static_cast<long>(y.size());
  FourierSeries r;
  r.a.assign(H, 0.0);
  r.b.assign(H, 0.0);
  for (long j = 0; j < N; ++j) r.a0 += y[j];
  r.a0 /= static_cast<double>(N);
  for (int i = 1; i <= H; ++i) {
    double a = 0, b = 0;
    long idx = 0;
    for (long j = 0; j < N; ++j) {
      a += y[j] * cs[idx];
      b += y[j] * sn[idx];
      idx += i;
      if (idx >= N) idx -= N;
    }
    r.a[i - 1] = 2.0 * a / static_cast<double>(N);
    r.b[i - 1] = 2.0 * b / static_cast<double>(N);
  }
  return r;
}


// Front pad positions of the coupled run: s_i = s_start + i ds, with s = 0 (and every joint
// s = n k) a grid point. The RK4 step is the crossing's steps_per_span refined by an integer
// factor so that h |lambda_max| <= 0.5.
struct CoupledGrid {
  long per_span = 0;  // grid steps per span actually used
  double ds = 0;      // spans per step
  double h = 0;       // tau per step
  long N = 0;         // steps per crossing (one unit, k spans)
  long i0 = 0;        // index of s = 0
  double s_start = 0;
  int first_reportable = 0;  // first crossing with the train's last pad on real units throughout

  CoupledGrid(const BeamModes& modes, const CoupledProblem& p) {
    const double h0 = 2.0 * kPi / (p.Vc * p.steps_per_span);
    const int refine = std::max(1, static_cast<int>(std::ceil(h0 * fastest_rate(modes, p) / 0.5)));
    per_span = static_cast<long>(p.steps_per_span) * refine;
    ds = 1.0 / static_cast<double>(per_span);
    h = 2.0 * kPi * ds / p.Vc;
    N = per_span * p.k;
    i0 = static_cast<long>(std::ceil(0.5 * p.Lp / ds - 1e-9)) + 1;
    s_start = -static_cast<double>(i0) * ds;
    first_reportable = static_cast<int>(std::ceil((train_length(p.train()) + 0.5 * p.Lp) / p.k - 1e-12));
  }
};

// One fully coupled run, in the manner of Ceres' TrustRegionMinimizer: the algorithm as short
// private stages over member state. run() = approach on the rigid level track, crossings until
// the vehicle state repeats (or a shooting solve of the crossing map when iteration contracts
// too slowly), then the outputs of the last crossing.
class CoupledRun {
 public:
  CoupledRun(const BeamModes& modes, const CoupledProblem& p)
      : p_(p),
        k_(p.k),
        H_(p.harmonics > 0 ? p.harmonics : 2 * p.k),
        nm_(modes.size()),
        train_(p.train()),
        length_(train_length(train_)),
        grid_(modes, p),
        sys_(modes, p, grid_.s_start, grid_.ds),
        rk_(sys_),
        y_(static_cast<std::size_t>(rk_.size()), 0.0),
        n_(sys_.coordinates()),
        nveh_(sys_.vehicle_coordinates()),
        nz_(sys_.first_order_states()) {
    set_up_records(modes);
  }

  CoupledResult run() {
    CoupledResult r;
    r.steps_per_span = static_cast<int>(grid_.per_span);
    approach();
    reach_steady_state(r);
    collect_guideway(r);
    collect_free_vibration(r);
    if (p_.field) collect_field(r);
    collect_vehicle(r);
    collect_forces(r);
    publish_leading_car(r);
    if (p_.histories) collect_histories(r);
    if (p_.piers) collect_piers(r);
    return r;
  }

 private:
  // Mid-span shape and curvature of every span per mode, and the per-crossing records (front
  // position s = j ds, j = 0 .. N-1 within the crossing).
  void set_up_records(const BeamModes& modes) {
    phi_mid_.resize(static_cast<std::size_t>(k_) * nm_);
    curv_mid_.resize(phi_mid_.size());
    for (int i = 0; i < k_; ++i)
      for (int m = 0; m < nm_; ++m) {
        phi_mid_[i * nm_ + m] = modes.shape(m, i + 0.5);
        curv_mid_[i * nm_ + m] = modes.curvature(m, i + 0.5);
      }
    const std::size_t nc = train_.size();
    for (auto* v : {&yof_, &yor_, &acf_, &acr_, &pf_, &pr_})
      v->assign(nc, std::vector<double>(static_cast<std::size_t>(grid_.N), 0.0));
    ym_span_.assign(k_, 0.0);
    mm_span_.assign(k_, 0.0);
    // The reference unit's life: from the train's first pad's arrival (n = life_lo_) until its
    // last pad has left (n_exit_ ds >= k + length + Lp/2), first pad's position n ds relative to
    // the unit's start.
    life_lo_ = -grid_.i0 - 1;
    n_exit_ = static_cast<long>(std::ceil((k_ + length_ + 0.5 * p_.Lp) / grid_.ds - 1e-9));
    life_len_ = n_exit_ - life_lo_;
    exit_a_.assign(nm_, 0.0);
    exit_v_.assign(nm_, 0.0);
    field_.emplace(modes, unit_stations(k_, p_.stations));
    keep_life_ = p_.field || p_.piers.has_value();
    if (keep_life_) {
      beam_.emplace(k_);
      life_alpha_.assign(static_cast<std::size_t>(life_len_) * nm_, 0.0);
      life_force_.assign(life_alpha_.size(), 0.0);
      life_velocity_.assign(life_alpha_.size(), 0.0);
      life_rqs_.assign(static_cast<std::size_t>(life_len_) * (k_ + 1), 0.0);
    }
  }

  // The life of every unit under the vehicle during step i, filed by the front position
  // relative to that unit's start: modal state, modal force -1/2 sum_p (P_p/W) psi_m and
  // quasi-static reactions at the start of the step (when kept), and the exit state at its end.
  void record_life(long i) {
    const long front = i - grid_.i0;
    for (int s = 0; s < sys_.slots(); ++s) {
      if (!sys_.slot_active(s)) continue;
      const long u = sys_.slot_unit(s);
      const long n = front - u * grid_.N;
      const int off = sys_.slot_offset(s);
      if (n + 1 == n_exit_)
        for (int m = 0; m < nm_; ++m) {
          exit_a_[m] = y_[off + m];
          exit_v_[m] = y_[n_ + off + m];
        }
      if (!keep_life_ || n < life_lo_ || n >= n_exit_) continue;
      const std::size_t at = static_cast<std::size_t>(n - life_lo_);
      double* F = &life_force_[at * nm_];
      double* R = &life_rqs_[at * (k_ + 1)];
      std::fill(F, F + nm_, 0.0);
      std::fill(R, R + k_ + 1, 0.0);
      for (int pad = 0; pad < sys_.pads(); ++pad) {
        const double P = sys_.force(pad);
        beam_->add_pad_reactions(sys_.pad_position(pad) - static_cast<double>(u * k_), p_.Lp, P, R);
        if (!sys_.touches(pad, s)) continue;  // off this unit: no modal force
        const double* psi = sys_.psi(pad, s);
        for (int m = 0; m < nm_; ++m) F[m] -= 0.5 * P * psi[m];
      }
      for (int m = 0; m < nm_; ++m) life_alpha_[at * nm_ + m] = y_start_[off + m];
      for (int m = 0; m < nm_; ++m) life_velocity_[at * nm_ + m] = y_start_[n_ + off + m];
    }
  }

  // The vehicle rolls on the rigid level approach up to s = 0.
  void approach() {
    for (long i = 0; i < grid_.i0; ++i) step(i, false);
    sys_.prepare_step(grid_.i0, grid_.h, y_);
    vehicle_state(start_prev_);
  }

  // Vehicle coordinates, velocities and first-order states (the part of the state that decides
  // whether successive crossings repeat).
  void vehicle_state(std::vector<double>& out) const {
    out.clear();
    for (int c = 0; c < nveh_; ++c) out.push_back(y_[c]);
    for (int c = 0; c < nveh_; ++c) out.push_back(y_[n_ + c]);
    for (int c = 0; c < nz_; ++c) out.push_back(y_[2 * n_ + c]);
  }

  // Guideway maxima over the units under the vehicle and the vehicle state's scale, both at the
  // start of the step.
  void record_state() {
    for (int s = 0; s < sys_.slots(); ++s) {
      if (!sys_.slot_active(s)) continue;
      const double* am = &y_[sys_.slot_offset(s)];
      for (int sp = 0; sp < k_; ++sp) {
        double d = 0, c = 0;
        for (int m = 0; m < nm_; ++m) {
          d += am[m] * phi_mid_[sp * nm_ + m];
          c += am[m] * curv_mid_[sp * nm_ + m];
        }
        ym_span_[sp] = std::max(ym_span_[sp], std::abs(d));
        mm_span_[sp] = std::max(mm_span_[sp], std::abs(c) / (kPi * kPi));
      }
    }
    for (int c = 0; c < nveh_; ++c)
      scale_ = std::max({scale_, std::abs(y_[c]), std::abs(y_[n_ + c])});
    for (int c = 0; c < nz_; ++c) scale_ = std::max(scale_, std::abs(y_[2 * n_ + c]));
    for (int ps = 0; ps < sys_.pier_ring(); ++ps)
      if (sys_.pier_active(ps)) {
        const int j = static_cast<int>(sys_.pier_support(ps) % k_);
        pier_max_[j] = std::max(pier_max_[j], std::abs(y_[sys_.pier_offset(ps)]));
      }
  }

  // Accelerations, pad deflections and forces at the start of step i (sample j of the crossing).
  void record_step(long i) {
    const long j = (i - grid_.i0) % grid_.N;
    const auto& d = rk_.start_derivative();  // [v, a, zdot] at the start of the step
    for (int c = 0; c < sys_.cars(); ++c) {
      const int q = sys_.car_coordinate(c);
      acf_[c][j] = d[n_ + q + 0] + d[n_ + q + 1];
      acr_[c][j] = d[n_ + q + 0] - d[n_ + q + 1];
      yof_[c][j] = sys_.ground(2 * c);
      yor_[c][j] = sys_.ground(2 * c + 1);
      pf_[c][j] = sys_.force(2 * c);
      pr_[c][j] = sys_.force(2 * c + 1);
    }
    if (p_.profile && i - grid_.i0 >= static_cast<long>(grid_.first_reportable) * grid_.N) {
      record_sq_f_ += acf_[0][j] * acf_[0][j];  // the random record, leading car (issue 15)
      record_sq_r_ += acr_[0][j] * acr_[0][j];
      ++record_n_;
    }
  }

  // One grid step i -> i + 1; with `record`, the step's start is sample (i - i0) mod N.
  void step(long i, bool record) {
    sys_.prepare_step(i, grid_.h, y_);
    if (record) record_state();
    if (record && keep_life_) y_start_ = y_;
    rk_.step(sys_, static_cast<double>(i) * grid_.h, grid_.h, y_);
    if (record) record_step(i);
    if (record) record_life(i);
    for (double val : y_)
      if (!std::isfinite(val))
        throw CoupledNotConverged("coupled integration diverged at s = " +
                                  std::to_string(grid_.s_start + static_cast<double>(i) * grid_.ds) +
                                  " spans (non-finite state)");
  }

  // Crossing c: front pad from s = c k to (c + 1) k; leaves y prepared for the next crossing.
  void run_crossing(int c, bool record) {
    if (record) {
      scale_ = 0;
      std::fill(ym_span_.begin(), ym_span_.end(), 0.0);
      std::fill(mm_span_.begin(), mm_span_.end(), 0.0);
      std::fill(pier_max_.begin(), pier_max_.end(), 0.0);
    }
    const long ic = grid_.i0 + static_cast<long>(c) * grid_.N;
    for (long i = ic; i < ic + grid_.N; ++i) step(i, record);
    sys_.prepare_step(ic + grid_.N, grid_.h, y_);
  }

  double relative_change() const {
    double diff = 0;
    for (std::size_t c = 0; c < start_now_.size(); ++c)
      diff = std::max(diff, std::abs(start_now_[c] - start_prev_[c]));
    if (scale_ == 0) return diff == 0 ? 0.0 : 1.0;
    return diff / scale_;
  }

  // Indices in y of the state a crossing starts from: vehicle and the units already under it
  // (by position relative to the crossing), their velocities, the first-order states.
  std::vector<int> crossing_state_indices() const {
    std::vector<int> idx;
    for (int q = 0; q < nveh_; ++q) idx.push_back(q);
    for (int s = 0; s < sys_.slots(); ++s)
      if (sys_.slot_active(s))
        for (int m = 0; m < nm_; ++m) idx.push_back(sys_.slot_offset(s) + m);
    for (int ps = 0; ps < sys_.pier_ring(); ++ps)
      if (sys_.pier_active(ps)) idx.push_back(sys_.pier_offset(ps));
    const std::size_t nq = idx.size();
    for (std::size_t q = 0; q < nq; ++q) idx.push_back(n_ + idx[q]);
    for (int q = 0; q < nz_; ++q) idx.push_back(2 * n_ + q);
    return idx;
  }

  // The crossing map x_c -> x_{c+1} restarted from state x given on the indices idx.
  Eigen::VectorXd crossing_map(int c, const std::vector<int>& idx, const Eigen::VectorXd& x) {
    const long ic = grid_.i0 + static_cast<long>(c) * grid_.N;
    const int d = static_cast<int>(idx.size());
    std::fill(y_.begin(), y_.end(), 0.0);
    for (int q = 0; q < d; ++q) y_[idx[q]] = x[q];
    sys_.prepare_step(ic, grid_.h, y_, /*keep_state=*/true);
    run_crossing(c, false);
    sys_.shift_units_back(y_);
    Eigen::VectorXd out(d);
    for (int q = 0; q < d; ++q) out[q] = y_[idx[q]];
    return out;
  }

  // Periodic state by shooting: the crossing map is affine, x' = A x + b, so the periodic state
  // solves (I - A) x = b; A and b cost one crossing per state component. Used when successive
  // crossings contract too slowly (light damping, xi_v = 0) for iteration to be cheaper.
  int shoot(int c) {
    const long ic = grid_.i0 + static_cast<long>(c) * grid_.N;
    const std::vector<int> idx = crossing_state_indices();
    const int d = static_cast<int>(idx.size());
    const Eigen::VectorXd b = crossing_map(c, idx, Eigen::VectorXd::Zero(d));
    Eigen::MatrixXd I_A = Eigen::MatrixXd::Identity(d, d);
    for (int q = 0; q < d; ++q) I_A.col(q) -= crossing_map(c, idx, Eigen::VectorXd::Unit(d, q)) - b;
    const Eigen::VectorXd x = I_A.fullPivLu().solve(b);
    std::fill(y_.begin(), y_.end(), 0.0);
    for (int q = 0; q < d; ++q) y_[idx[q]] = std::isfinite(x[q]) ? x[q] : 0.0;
    sys_.prepare_step(ic, grid_.h, y_, /*keep_state=*/true);
    return d + 1;  // crossings spent
  }

  // Shooting pays off when the crossings still needed at the observed contraction rate exceed
  // its cost (one crossing per state component).
  bool shooting_pays(double change, double prev_change, int spent) const {
    const double rho = change / prev_change;
    const double remaining =
        (rho > 0 && rho < 1) ? std::log(p_.steady_tol / change) / std::log(rho) : 1e300;
    const int cost = 2 * (nveh_ + nm_ * sys_.slots() + sys_.pier_ring()) + nz_ + 2;
    return remaining > cost && spent + cost < p_.max_crossings;
  }

  // Crossings until the vehicle state at the start of two successive units agrees to
  // steady_tol; the records then hold the last (steady) crossing.
  void reach_steady_state(CoupledResult& r) {
    if (p_.profile) {  // a random record: max_crossings crossings, no steady state (issue 15)
      for (int c = 0; c < p_.max_crossings; ++c) run_crossing(c, true);
      r.crossings = p_.max_crossings;
      r.converged = true;
      const double to_v = *p_.Omega * *p_.Omega;
      r.record_samples = record_n_;
      if (record_n_ > 0) {
        r.record_rms_front = to_v * std::sqrt(record_sq_f_ / static_cast<double>(record_n_));
        r.record_rms_rear = to_v * std::sqrt(record_sq_r_ / static_cast<double>(record_n_));
      }
      return;
    }
    int c = 0, spent = 0;
    double change = 1, prev_change = 1;
    bool shot = false;
    while (spent < p_.max_crossings) {
      run_crossing(c, true);
      ++spent;
      vehicle_state(start_now_);
      change = relative_change();
      if (c >= grid_.first_reportable && change <= p_.steady_tol) {
        r.converged = true;
        break;
      }
      ++c;
      if (!shot && c >= grid_.first_reportable + 2 && shooting_pays(change, prev_change, spent)) {
        spent += shoot(c);
        shot = true;
        vehicle_state(start_now_);
      }
      prev_change = change;
      start_prev_ = start_now_;
    }
    r.crossings = spent;
    r.steady_change = change;
    if (!r.converged) {
      r.message = "coupled solver: steady state not reached after " + std::to_string(r.crossings) +
                  " crossings (max_crossings = " + std::to_string(p_.max_crossings) +
                  "); relative change of the vehicle state over the last crossing " +
                  std::to_string(change) + " > steady_tol = " + std::to_string(p_.steady_tol);
      if (!p_.allow_unconverged) throw CoupledNotConverged(r.message);
    }
  }

  // Guideway outputs of the last crossing: mid-span maxima over the whole train; every car's pad
  // deflections and their series.
  void collect_guideway(CoupledResult& r) {
    const long N = grid_.N;
    r.Ym_span = ym_span_;
    r.Mtm_span = mm_span_;
    r.Ym = *std::max_element(ym_span_.begin(), ym_span_.end());
    r.Mtm = *std::max_element(mm_span_.begin(), mm_span_.end());
    cs_.resize(N);
    sn_.resize(N);
    for (long j = 0; j < N; ++j) {
      const double th = 2.0 * kPi * static_cast<double>(j) / static_cast<double>(N);
      cs_[j] = std::cos(th);
      sn_[j] = std::sin(th);
    }
    r.cars.resize(train_.size());
    for (std::size_t c = 0; c < train_.size(); ++c) collect_pads(c, r.cars[c]);
  }

  // Car c's pad deflections, in its own frame: the series of the train's first pad position s
  // turned into series of the car's front pad position s - offset (y(s) = a cos + b sin of
  // 2 pi i s / k; a shift by the offset turns each harmonic by 2 pi i offset / k).
  void collect_pads(std::size_t c, CarCoupledResult& car) const {
    const long N = grid_.N;
    car.Yof_max = -1e300;
    car.Yor_max = -1e300;
    for (long j = 0; j < N; ++j) {
      car.Yof_max = std::max(car.Yof_max, -yof_[c][j]);
      car.Yor_max = std::max(car.Yor_max, -yor_[c][j]);
    }
    FourierSeries sf = fourier(yof_[c], H_, cs_, sn_), sr = fourier(yor_[c], H_, cs_, sn_);
    const double offset = train_[c].offset;
    if (offset != 0)
      for (FourierSeries* series : {&sf, &sr})
        for (int i = 0; i < H_; ++i) {
          const double phase = 2.0 * kPi * (i + 1) * offset / k_;
          const double cp = std::cos(phase), sp = std::sin(phase);
          const double a = series->a[i], b = series->b[i];
          series->a[i] = a * cp + b * sp;
          series->b[i] = b * cp - a * sp;
        }
    car.af0 = sf.a0;
    car.ar0 = sr.a0;
    car.af = sf.a;
    car.bf = sf.b;
    car.ar = sr.a;
    car.br = sr.b;
  }

  // The free vibration of the reference unit after the rear pad has left (closed form per mode,
  // modal_field.h) counts in Ym, Mtm and the span maxima until it has decayed below 1 % of the
  // passage maximum, or the next vehicle arrives (headway); the passage values stay as *_passage.
  void collect_free_vibration(CoupledResult& r) {
    r.Ym_passage = r.Ym;
    r.Mtm_passage = r.Mtm;
    r.Ym_span_passage = r.Ym_span;
    r.Mtm_span_passage = r.Mtm_span;
    free_.emplace(field_->omega(), p_.xi_m, exit_a_, exit_v_);
    Eigen::MatrixXd D(k_, nm_), C(2 * k_, nm_);
    for (int i = 0; i < k_; ++i)
      for (int m = 0; m < nm_; ++m) {
        D(i, m) = C(i, m) = phi_mid_[i * nm_ + m];
        C(k_ + i, m) = curv_mid_[i * nm_ + m] / (kPi * kPi);
      }
    std::optional<double> headway_tau;
    if (p_.headway) headway_tau = (*p_.headway - (k_ + length_ + p_.Lp)) * 2.0 * kPi / p_.Vc;
    free_duration_ = free_vibration_duration(*free_, D, r.Ym_passage, headway_tau);
    r.free_duration = free_duration_;
    const double inf = std::numeric_limits<double>::infinity();
    // In magnitude only (Ym_free over the spans, Ym_span against the passage's).
    std::vector<double> floor(2 * k_), vmax(2 * k_, -inf), vmin(2 * k_, inf);
    for (int i = 0; i < k_; ++i) floor[i] = r.Ym_span[i], floor[k_ + i] = r.Mtm_span[i];
    if (free_duration_ > 0) free_vibration_magnitudes(*free_, C, free_duration_, k_, floor, vmax, vmin);
    for (int i = 0; i < k_ && free_duration_ > 0; ++i) {
      r.Ym_free = std::max({r.Ym_free, vmax[i], -vmin[i]});
      r.Mtm_free = std::max({r.Mtm_free, vmax[k_ + i], -vmin[k_ + i]});
      r.Ym_span[i] = std::max({r.Ym_span[i], vmax[i], -vmin[i]});
      r.Mtm_span[i] = std::max({r.Mtm_span[i], vmax[k_ + i], -vmin[k_ + i]});
    }
    r.Ym = *std::max_element(r.Ym_span.begin(), r.Ym_span.end());
    r.Mtm = *std::max_element(r.Mtm_span.begin(), r.Mtm_span.end());
  }

  // Envelopes at the stations and support reactions over the reference unit's life and its free
  // vibration (modal_field.h; the same accumulator as the partial solver).
  void collect_field(CoupledResult& r) const {
    FieldEnvelope env(*field_, p_.xi_m);
    FieldSamples samples;  // with velocities: the deck acceleration from the modal equation
    samples.alpha = life_alpha_.data();
    samples.force = life_force_.data();
    samples.velocity = life_velocity_.data();
    samples.reactions_qs = life_rqs_.data();
    samples.n = life_len_;
    env.add(samples);
    if (free_duration_ > 0) env.add_free_vibration(*free_, free_duration_, grid_.h);
    r.field = env.result();
    r.has_field = true;
  }

  // Body accelerations of every car: Y'' per tau^2 -> omega_v,c^2 y* (x Omega_c^2) and g (x 2M,
  // the reference mass ratio of y*).
  void collect_vehicle(CoupledResult& r) const {
    for (std::size_t c = 0; c < train_.size(); ++c) {
      CarCoupledResult& car = r.cars[c];
      const double Om = train_[c].Omega;
      const double to_v = Om * Om, to_g = 2.0 * *p_.M;
      const FourierSeries qf = fourier(acf_[c], H_, cs_, sn_), qr = fourier(acr_[c], H_, cs_, sn_);
      car.freq_ratio.resize(H_);
      car.rms_front.resize(H_);
      car.rms_rear.resize(H_);
      for (int i = 0; i < H_; ++i) {
        car.freq_ratio[i] = (i + 1) * p_.Vc * Om / k_;
        car.rms_front[i] = to_v * std::hypot(qf.a[i], qf.b[i]) / std::sqrt(2.0);
        car.rms_rear[i] = to_v * std::hypot(qr.a[i], qr.b[i]) / std::sqrt(2.0);
      }
      const double pkf = peak_magnitude(acf_[c]), pkr = peak_magnitude(acr_[c]);
      car.peak_accel_front = to_v * pkf;
      car.peak_accel_rear = to_v * pkr;
      car.peak_accel_front_g = to_g * pkf;
      car.peak_accel_rear_g = to_g * pkr;
    }
  }

  // Suspension forces of every car on the guideway, P/W, over the last crossing.
  void collect_forces(CoupledResult& r) const {
    for (std::size_t c = 0; c < train_.size(); ++c) {
      CarCoupledResult& car = r.cars[c];
      auto [fmin, fmax] = std::minmax_element(pf_[c].begin(), pf_[c].end());
      auto [rmin, rmax] = std::minmax_element(pr_[c].begin(), pr_[c].end());
      car.force_front_min = *fmin;
      car.force_front_max = *fmax;
      car.force_rear_min = *rmin;
      car.force_rear_max = *rmax;
      const double half = 0.5 * train_[c].weight;
      double fv = 0;
      for (long j = 0; j < grid_.N; ++j)
        fv = std::max({fv, std::abs(pf_[c][j] - half), std::abs(pr_[c][j] - half)});
      car.force_variation = fv / half;
    }
  }

  // The single-vehicle fields of the result are the leading car's.
  static void publish_leading_car(CoupledResult& r) {
    const CarCoupledResult& car = r.cars.front();
    r.Yof_max = car.Yof_max;
    r.Yor_max = car.Yor_max;
    r.af0 = car.af0;
    r.ar0 = car.ar0;
    r.af = car.af;
    r.bf = car.bf;
    r.ar = car.ar;
    r.br = car.br;
    r.freq_ratio = car.freq_ratio;
    r.rms_front = car.rms_front;
    r.rms_rear = car.rms_rear;
    r.peak_accel_front = car.peak_accel_front;
    r.peak_accel_rear = car.peak_accel_rear;
    r.peak_accel_front_g = car.peak_accel_front_g;
    r.peak_accel_rear_g = car.peak_accel_rear_g;
    r.force_variation = car.force_variation;
    r.force_front_min = car.force_front_min;
    r.force_front_max = car.force_front_max;
    r.force_rear_min = car.force_rear_min;
    r.force_rear_max = car.force_rear_max;
  }

  // Reaction of support j of the reference unit, in W, at n = life_lo_ .. n_end - 1 (front
  // position relative to the unit's start): mode acceleration over its life (modal_field.h:
  // R = R_qs + sum_m r_jm (a_m - F_m / w_m^2)), then its free vibration (R = sum_m r_jm a_m).
  std::vector<double> support_reaction(int j, long n_end, const std::vector<double>& free) const {
    const Eigen::MatrixXd& r = field_->reaction();
    const std::vector<double>& w = field_->omega();
    std::vector<double> R(static_cast<std::size_t>(n_end - life_lo_), 0.0);
    for (long n = 0; n < life_len_; ++n) {
      double v = life_rqs_[static_cast<std::size_t>(n) * (k_ + 1) + j];
      for (int m = 0; m < nm_; ++m)
        v += r(j, m) * (life_alpha_[static_cast<std::size_t>(n) * nm_ + m] -
                        life_force_[static_cast<std::size_t>(n) * nm_ + m] / (w[m] * w[m]));
      R[n] = v;
    }
    for (long n = life_len_; n < n_end - life_lo_; ++n) {
      const double* a = &free[static_cast<std::size_t>(n - life_len_) * nm_];
      double v = 0;
      for (int m = 0; m < nm_; ++m) v += r(j, m) * a[m];
      R[n] = v;
    }
    return R;
  }

  // Reaction history of pier j, downward on the pier, over n = life_lo_ - N .. n_end - 1: the
  // joint pier (j = 0) also carries support k of the previous unit (whose n is ours + N).
  std::vector<double> pier_history(int j, long n_end, const std::vector<double>& free) const {
    const long N = grid_.N;
    const std::vector<double> Rj = support_reaction(j, n_end, free);
    std::vector<double> h(Rj.size() + static_cast<std::size_t>(N), 0.0);
    for (std::size_t n = 0; n < Rj.size(); ++n) h[n + N] += Rj[n];
    if (j == 0) {
      const std::vector<double> Rk = support_reaction(k_, n_end, free);
      for (std::size_t n = 0; n < Rk.size(); ++n) h[n] += Rk[n];
    }
    return h;
  }

  // Pier motions from the reaction histories (passage and free vibration), and their first-order
  // effect on the vehicle.
  void collect_piers(CoupledResult& r) const {
    const long n_end = n_exit_ + static_cast<long>(std::ceil(free_duration_ / grid_.h)) + 1;
    // Modal coordinates of the free vibration on the grid, once for every support.
    const long nf = n_end - n_exit_;
    std::vector<double> free(static_cast<std::size_t>(std::max(0L, nf)) * nm_);
    for (long n = 0; n < nf; ++n)
      for (int m = 0; m < nm_; ++m)
        free[static_cast<std::size_t>(n) * nm_ + m] = free_->coordinate(m, static_cast<double>(n) * grid_.h);
    std::vector<std::vector<double>> U(k_);
    r.reaction_max.assign(k_ + 1, 0.0);
    r.pier_motion_max.assign(k_ + 1, 0.0);
    r.pier_motion_ratio.assign(k_ + 1, 0.0);
    for (int j = 0; j < k_; ++j) {
      const std::vector<double> h = pier_history(j, n_end, free);
      U[j] = pier_response(*p_.piers, h, grid_.h);
      for (std::size_t n = 0; n < h.size(); ++n) {
        r.reaction_max[j] = std::max(r.reaction_max[j], h[n]);
        r.pier_motion_max[j] = std::max(r.pier_motion_max[j], std::abs(U[j][n]));
      }
    }
    if (p_.pier_feedback)  // the integrated piers (while the vehicle is on their units)
      for (int j = 0; j < k_; ++j) r.pier_motion_max[j] = pier_max_[j];
    r.reaction_max[k_] = r.reaction_max[0];
    r.pier_motion_max[k_] = r.pier_motion_max[0];
    for (int j = 0; j <= k_; ++j) {
      // Spans beside support j (j = 0, k: the end spans of two neighbouring units).
      const double beside = (j == 0 || j == k_) ? std::max(r.Ym_span[0], r.Ym_span[k_ - 1])
                                                : std::max(r.Ym_span[j - 1], r.Ym_span[j]);
      r.pier_motion_ratio[j] = beside > 0 ? r.pier_motion_max[j] / beside : 0.0;
    }
    r.pier_rms_change = pier_rms_change(r, U);
  }

  // Profile change under pad p at front position s = j ds: the natural cubic spline through the
  // support motions of the pad's unit (the quasi-static shape of a continuous beam with pinned
  // ends under support settlements); Fourier series; body rms change from the transfer functions.
  double pier_rms_change(const CoupledResult& r, const std::vector<std::vector<double>>& U) const {
    const long N = grid_.N;
    std::vector<double> dy[2] = {std::vector<double>(N), std::vector<double>(N)};
    std::vector<double> u(k_ + 1);
    const SettlementShapes shapes(k_);
    for (long j = 0; j < N; ++j)
      for (int pad = 0; pad < 2; ++pad) {
        const double X = static_cast<double>(j) * grid_.ds - (pad == 0 ? 0.0 : train_[0].La);
        const long unit = static_cast<long>(std::floor(X / k_ + 1e-12));
        const long n = j - unit * N - life_lo_ + N;  // index into the pier histories
        auto at = [&](const std::vector<double>& h, long i) {
          return (i >= 0 && i < static_cast<long>(h.size())) ? h[i] : 0.0;
        };
        for (int q = 0; q < k_; ++q) u[q] = at(U[q], n);
        u[k_] = at(U[0], n - N);  // support k is the next unit's joint pier, N steps later
        dy[pad][j] = shapes.spline(u, X - static_cast<double>(unit * k_));
      }
    const FourierSeries sf = fourier(dy[0], H_, cs_, sn_), sr = fourier(dy[1], H_, cs_, sn_);
    double change = 0, scale = 0;
    for (int i = 0; i < H_; ++i) {
      const double w = (i + 1) * p_.Vc * train_[0].Omega / k_;
      const Transfer th = transfer(train_[0].vehicle, Mode2D::Heave, w);
      const Transfer tp = transfer(train_[0].vehicle, Mode2D::Pitch, w);
      const std::complex<double> yf(r.af[i], -r.bf[i]), yr(r.ar[i], -r.br[i]);
      const std::complex<double> df(sf.a[i], -sf.b[i]), dr(sr.a[i], -sr.b[i]);
      for (int sign : {1, -1}) {
        auto body = [&](std::complex<double> f, std::complex<double> b) {
          return th.body * 0.5 * (f + b) + static_cast<double>(sign) * tp.body * 0.5 * (f - b);
        };
        const double base = std::abs(body(yf, yr));
        change = std::max(change, std::abs(std::abs(body(yf + df, yr + dr)) - base));
        scale = std::max(scale, base);
      }
    }
    return scale > 0 ? change / scale : 0.0;
  }

  void collect_histories(CoupledResult& r) const {
    const long N = grid_.N;
    const double to_v = train_[0].Omega * train_[0].Omega;  // the leading car's
    r.s.resize(N);
    for (long j = 0; j < N; ++j) r.s[j] = static_cast<double>(j) * grid_.ds;
    r.Yof = yof_[0];
    r.Yor = yor_[0];
    r.accel_front.resize(N);
    r.accel_rear.resize(N);
    for (long j = 0; j < N; ++j) {
      r.accel_front[j] = to_v * acf_[0][j];
      r.accel_rear[j] = to_v * acr_[0][j];
    }
    r.force_front = pf_[0];
    r.force_rear = pr_[0];
    if (keep_life_) {  // the reference unit's support reactions over its life
      r.passage_s.resize(static_cast<std::size_t>(life_len_));
      for (long n = 0; n < life_len_; ++n) r.passage_s[n] = static_cast<double>(n + life_lo_) * grid_.ds;
      FieldSamples samples;
      samples.alpha = life_alpha_.data();
      samples.force = life_force_.data();
      samples.reactions_qs = life_rqs_.data();
      samples.n = life_len_;
      r.passage_reactions = support_reactions(*field_, samples);
    }
  }

  const CoupledProblem& p_;
  const int k_, H_, nm_;
  const std::vector<CoupledCar> train_;
  const double length_;  // the train's last pad mid-point behind its first (La for one car)
  const CoupledGrid grid_;
  CoupledSystem sys_;
  RungeKutta4 rk_;
  std::vector<double> y_;  // integrator state [q, v, z]
  const int n_, nveh_, nz_;
  std::vector<double> phi_mid_, curv_mid_;
  // Records of the current crossing, per car: pad deflections, body accelerations, pad forces.
  std::vector<std::vector<double>> yof_, yor_, acf_, acr_, pf_, pr_;
  double record_sq_f_ = 0, record_sq_r_ = 0;  // sums over the random record (issue 15)
  long record_n_ = 0;
  std::vector<double> ym_span_, mm_span_;
  std::vector<double> start_prev_, start_now_;  // vehicle state at the start of two crossings
  double scale_ = 0;  // largest |vehicle state component| over the current crossing
  std::vector<double> cs_, sn_;  // cos, sin of 2 pi j / N
  // The reference unit's life (record_life), n = life_lo_ .. n_exit_ - 1, point-major.
  long life_lo_ = 0, n_exit_ = 0, life_len_ = 0;
  bool keep_life_ = false;
  std::optional<ModalField> field_;
  std::optional<StaticBeam> beam_;
  std::vector<double> life_alpha_, life_force_, life_rqs_, y_start_;
  std::vector<double> life_velocity_;  // modal velocities over the life (deck acceleration)
  std::vector<double> exit_a_, exit_v_;        // modal state when the rear pad has left
  std::optional<FreeVibration> free_;         // the free vibration after it
  double free_duration_ = 0;                  // tau of it that counts
  std::vector<double> pier_max_ = std::vector<double>(64, 0.0);  // pier feedback: max |U| by support
};

}  // namespace

void CoupledCar::validate(const std::string& where) const {
  check::ge(where + " offset", offset, 0.0);
  check::ge(where + " La", La, 0.0);
  check::gt(where + " weight", weight, 0.0);
  check::gt(where + " Omega", Omega, 0.0);
  check::ge(where + " M", M, 0.0);
  try {
    vehicle.validate();
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(where + ": " + e.what());
  }
}

std::vector<CoupledCar> CoupledProblem::train() const {
  if (!cars.empty()) return cars;
  CoupledCar car;  // the report's single vehicle: the one-car train
  car.offset = 0;
  car.La = La;
  car.weight = 1;
  car.vehicle = vehicle;
  car.Omega = Omega.value_or(0.0);
  car.M = M.value_or(0.0);
  return {car};
}

void CoupledProblem::validate() const {
  Passage::validate();
  if (cars.empty() && !Omega)
    throw std::invalid_argument("Omega is required by the coupled solver (f*/f_v > 0)");
  if (!M) throw std::invalid_argument("M is required by the coupled solver ((m_v+m_u)/(rho a l_s) >= 0)");
  if (cars.empty()) check::gt("Omega", *Omega, 0.0);
  check::ge("M", *M, 0.0);
  check::gt("steady_tol", steady_tol, 0.0);
  check::ge("max_crossings", max_crossings, 2);
  if (pier_feedback && (!piers || !(piers->mu > 0)))
    throw std::invalid_argument("pier_feedback needs the pier model with a pier mass (mu > 0)");
  if (cars.empty()) {
    vehicle.validate();
    return;
  }
  for (std::size_t c = 0; c < cars.size(); ++c) {
    const std::string where = "car " + std::to_string(c + 1);
    cars[c].validate(where);
    if (c == 0 && cars[c].offset != 0)
      throw std::invalid_argument("car 1 offset must be 0 (offsets are measured from the train's "
                                  "first pad), got " + check::show(cars[c].offset));
    if (c > 0 && !(cars[c].offset > cars[c - 1].offset))
      throw std::invalid_argument(where + " offset must exceed car " + std::to_string(c) +
                                  "'s (cars in train order), got " + check::show(cars[c].offset) +
                                  " after " + check::show(cars[c - 1].offset));
  }
  if (headway)
    check::gt("headway", *headway, k + train_length(cars) + Lp,
              "spans of travel: the next train arrives after this one has left");
}

CoupledCar coupled_car(const CarBody& body, double offset_m, double attachment_m,
                       double weight_fraction, double span_length_m, double span_mass_kg,
                       double f_star_hz) {
  check::gt("car mass", body.mass, 0.0);
  check::gt("car secondary_stiffness", body.secondary_stiffness, 0.0);
  check::gt("car primary_stiffness", body.primary_stiffness, 0.0);
  check::ge("car secondary_damping", body.secondary_damping, 0.0);
  check::ge("car unsprung_mass", body.unsprung_mass, 0.0);
  check::gt("car pitch_inertia", body.pitch_inertia, 0.0);
  check::gt("car attachment length", attachment_m, 0.0, "its first to last load");
  check::gt("span_length", span_length_m, 0.0);
  check::gt("span mass", span_mass_kg, 0.0);
  check::gt("f*", f_star_hz, 0.0);
  const double omega_v = std::sqrt(2.0 * body.secondary_stiffness / body.mass);
  CoupledCar car;
  car.offset = offset_m / span_length_m;
  car.La = attachment_m / span_length_m;
  car.weight = weight_fraction;
  car.vehicle.K = body.primary_stiffness / body.secondary_stiffness;
  car.vehicle.Mu = 2.0 * body.unsprung_mass / body.mass;
  car.vehicle.Iv = body.pitch_inertia / (body.mass * attachment_m * attachment_m / 12.0);
  car.vehicle.xi_v = body.secondary_damping * omega_v / (2.0 * body.secondary_stiffness);
  car.Omega = f_star_hz / (omega_v / (2.0 * kPi));
  car.M = (body.mass + 2.0 * body.unsprung_mass) / span_mass_kg;
  return car;
}

CoupledResult solve_coupled(const CoupledProblem& problem) {
  problem.validate();
  return solve_coupled(BeamModes(problem.k, problem.modes > 0 ? problem.modes : problem.k),
                       problem);
}

CoupledResult solve_coupled(const BeamModes& modes, const CoupledProblem& p) {
  p.validate();
  if (modes.spans() != p.k)
    throw std::invalid_argument("beam modes are for " + std::to_string(modes.spans()) +
                                " spans, the problem has k = " + std::to_string(p.k));
  return CoupledRun(modes, p).run();
}

}  // namespace guideway
