// The guideway field along a k-span unit from its modal coordinates, for both solvers
// (constant_force.h, coupled.h): stations, deflection and moment envelopes, support reactions, and
// the free vibration after the vehicle has left (physics.md sections 2, 4; issue 10).
//
// Units and signs (as the solvers): X in spans (0..k); deflection y = sum_m a_m phi_m(X) in
// y* = 2 W l_s^3 / (pi^4 EI), positive upward (a load deflects the deck to y < 0); bending moment
// M = EI y'' in 2 W l_s / pi^2 (= sum_m a_m phi_m''(X) / pi^2), positive sagging; support reactions
// in W, positive upward on the beam (the pier pushes up).
//
// Reactions by the mode-acceleration method (the modal series of the shear, a third derivative,
// converges slowly): R_j(t) = R_j^qs(t) + sum_m r_jm (a_m - F_m / w_m^2), with R^qs the exact static
// reaction of the continuous beam under the instantaneous loads (StaticBeam, three-moment
// equation), F_m the modal force and r_jm = (2 / pi^4) [phi_m'''(j+) - phi_m'''(j-)] the reaction of
// mode m per unit a_m.
//
// Free vibration after the vehicle has left: per mode a damped oscillator from the exit state,
//     a_m(t) = e^{-xi w_m t} (a0 cos w_d t + (v0 + xi w_m a0) / w_d sin w_d t),  w_d = w_m sqrt(1 - xi^2),
// superposed (FreeVibration). Its maxima count until it has decayed below 1 % of the passage
// maximum deflection, or until a headway ends it, and at most kFreePeriodsMax periods of the first
// mode (an undamped unit never decays); a series stops being sampled once the bound
// sum_m |c_m| A_m e^{-xi w_m t} can no longer exceed what it already reached (exact for maxima).
//
// Deck acceleration (issue 10 item 5): the vertical acceleration y'' = sum_m phi_m(X) a_m'' (d/dtau,
// in omega*^2 y*) with the modal acceleration taken from the modal equation at each sample,
//     a_m'' = F_m - 2 xi w_m a_m' - w_m^2 a_m,
// exact given the state and the force (a point load entering the unit makes F_m, and so the
// acceleration, jump: that is the model's physics and it counts). After the exit the modal
// accelerations are themselves free damped oscillations (from a_m''(0) and a_m'''(0)).
//
// Quasi-static response (phi_dyn): the same modes loaded by the same forces at rest,
// a_m = F_m / w_m^2, so that phi_dyn = max |y| / max |y_qs| tends to 1 as Vc -> 0 for any mode
// count (the dynamic and static maxima carry the same modal truncation).
#pragma once

#include <Eigen/Dense>
#include <array>
#include <complex>
#include <cstdint>
#include <limits>
#include <memory>
#include <optional>
#include <vector>

#include "guideway/beam_modes.h"

namespace guideway {

// Stations X = i + j / per_span (i = 0..k-1, j = 0..per_span-1) and X = k: every support is one.
std::vector<double> unit_stations(int k, int per_span);

// Exact static response of a k-span continuous beam (equal spans, uniform EI, rigid pinned
// supports) to one downward unit point load at X in [0, k] (Clapeyron's three-moment equation).
class StaticBeam {
 public:
  explicit StaticBeam(int k);
  int spans() const { return k_; }
  // Support moments M_0..M_k (sagging positive; in P l_s): M_0 = M_k = 0.
  void support_moments(double X, std::vector<double>& M) const;
  // Support reactions R_0..R_k (upward; in P); they sum to 1.
  void reactions(double X, std::vector<double>& R) const;
  // Bending moment at station Xs (sagging positive; in P l_s).
  double moment(double Xs, double X) const;
  // Reactions (added to R[0..k], in W) of a load `share` W spread uniformly over
  // [Xc - Lp/2, Xc + Lp/2] (the part off the unit carries nothing here, as
  // BeamModes::pad_average); Lp = 0: a point load. Exact: the influence line of a reaction is a
  // cubic on each span, integrated in closed form. No allocation (the solvers call it per step).
  void add_pad_reactions(double Xc, double Lp, double share, double* R) const;

 private:
  void prepare_polynomials();
  int k_;
  Eigen::MatrixXd Tinv_;  // inverse of the (k-1) x (k-1) three-moment matrix (4 on, 1 off)
  std::vector<std::array<double, 4>> poly_;  // [span * (k+1) + j]: R_j = sum c_q a^q on the span
  std::vector<double> qstart_;               // [span * (k+1) + j]: integral of R_j from 0 to span
  // [span * (k+1) + j]: the antiderivative's coefficients c_0, c_1 / 2, c_2 / 3, c_3 / 4.
  std::vector<std::array<double, 4>> ipoly_;
  std::vector<double> ipoly_by_support_;  // the same, [(span * 4 + q) * (k+1) + j]
};

// Modal coefficients of the field quantities at the stations and supports.
class ModalField {
 public:
  ModalField(const BeamModes& modes, std::vector<double> stations);
  int spans() const { return k_; }
  int modes() const { return static_cast<int>(omega_.size()); }
  const std::vector<double>& stations() const { return x_; }
  const std::vector<int>& support_station() const { return support_station_; }  // -1: none
  // Station x mode matrices: deflection phi_m(X_s); moment phi_m''(X_s) / pi^2.
  const Eigen::MatrixXd& deflection() const { return D_; }
  const Eigen::MatrixXd& moment() const { return M_; }
  // Span x mode: deflection phi_m at the mid-point of every span (X = i + 1/2).
  const Eigen::MatrixXd& midspan() const { return Dmid_; }
  // Support x mode: reaction of mode m per unit a_m, in W.
  const Eigen::MatrixXd& reaction() const { return R_; }
  const std::vector<double>& omega() const { return omega_; }  // w_m = omega_m / omega*

 private:
  int k_;
  std::vector<double> x_;
  std::vector<int> support_station_;
  Eigen::MatrixXd D_, M_, R_, Dmid_;
  std::vector<double> omega_;
};

// ModalField(modes, unit_stations(modes.spans(), per_span)), memoised per thread by (spans, mode
// count, per_span) as shared_beam_modes is: a pure function of them (BeamModes has no other
// state), bit for bit the constructor's object. At most 8 a thread (least recently used goes).
std::shared_ptr<const ModalField> shared_modal_field(const BeamModes& modes, int per_span);

// The free vibration of the modes from an exit state (a0_m, a0_m'), in tau = omega* t.
class FreeVibration {
 public:
  FreeVibration(const std::vector<double>& omega, double xi, const std::vector<double>& a0,
                const std::vector<double>& v0);
  int size() const { return static_cast<int>(w_.size()); }
  double omega(int m) const { return w_[m]; }
  double xi() const { return xi_; }
  double amplitude(int m) const { return amp_[m]; }  // A_m: |a_m(t)| <= A_m e^{-xi w_m t}
  double coordinate(int m, double tau) const;        // a_m(tau)
  // Bound of |sum_m c_m a_m(tau)|.
  double bound(const double* c, long stride, double tau) const;
  // Complex modal phasors: a_m(tau) = Re(c_m e^{s_m tau}), s_m = -xi w_m + j w_d.
  const std::vector<std::complex<double>>& phasor() const { return c_; }
  const std::vector<std::complex<double>>& exponent() const { return s_; }

 private:
  std::vector<double> w_, amp_;
  double xi_;
  std::vector<std::complex<double>> c_, s_;
};

// The end of the free vibration that counts (tau after the exit): when the bound of the deflection
// at every station is below `fraction` of `passage_max`, or at `headway_tau`, and at most
// kFreePeriodsMax periods of the slowest mode.
inline constexpr double kFreePeriodsMax = 50.0;
double free_vibration_duration(const FreeVibration& fv, const Eigen::MatrixXd& deflection,
                               double passage_max, std::optional<double> headway_tau,
                               double fraction = 0.01);

// Signed extremes of series y_s(tau) = sum_m C(s, m) a_m(tau) over [0, duration]: the continuous
// extremes of the closed form (to ~1e-13 of the amplitude; dtau is not used): coarse samples, 8 a
// period of the fastest mode, a stretch refined only where its bound max(y_a, y_b) + D2 h^2 / 8
// can beat the row's extreme, by the Taylor polynomial about its mid-point (quartic with its
// remainder first, then degree 12, Newton on y' = 0); one frequency in closed form (modal_field.cpp,
// docs/solvers.md). vmax / vmin (one per row of C) come in with the passage values and go out with
// the residual's counted. Rows stop being sampled once their bound cannot beat their extremes.
void free_vibration_extremes(const FreeVibration& fv, const Eigen::MatrixXd& C, double duration,
                             double dtau, std::vector<double>& vmax, std::vector<double>& vmin);

// The same for maxima that count only in magnitude against a floor (Ym_free, the largest |y| of
// the free vibration over the spans; Ym_span[i] = max(passage_i, free_i)): the rows of C in
// consecutive groups of `group`; per row, fmax / fmin (out) are its free extremes wherever their
// magnitude beats min(floor[r], the group's largest |y|), and +-that value where they do not. The
// group's largest |y| and max(floor[r], |y_r|) are exact; a row that cannot matter costs nothing.
void free_vibration_magnitudes(const FreeVibration& fv, const Eigen::MatrixXd& C, double duration,
                               long group, const std::vector<double>& floor, std::vector<double>& fmax,
                               std::vector<double>& fmin);

// Largest and smallest of a sampled series, each refined by a parabola through its neighbours.
void signed_peaks(const double* v, long n, long stride, double& vmax, double& vmin);

// Modal accelerations a_m'' = F_m - 2 xi w_m a_m' - w_m^2 a_m at n samples (point-major, n x nm;
// accel may not alias the inputs).
void modal_accelerations(const std::vector<double>& omega, double xi, const double* alpha,
                         const double* velocity, const double* force, long n, double* accel);

// The modal accelerations a_m''(tau) of a free vibration, themselves a free vibration (phasors
// c_m s_m^2): their maxima and bounds come from the same functions.
FreeVibration free_accelerations(const FreeVibration& fv);

// One run of samples on a time grid for FieldEnvelope::add (point-major arrays: n x nm for the
// modal quantities, n x (k+1) for the reactions). A multi-load passage (trains) fills the same
// arrays: F_m is the total modal force and reactions_qs the sum of the loads' static reactions.
struct FieldSamples {
  const double* alpha = nullptr;         // modal coordinates a_m (required)
  const double* force = nullptr;         // modal forces F_m, the modal equation's right side (required)
  const double* velocity = nullptr;      // a_m' (d/dtau): deck acceleration from the modal equation
  const double* accel = nullptr;         // a_m'' given directly (instead of velocity)
  const double* reactions_qs = nullptr;  // exact quasi-static reactions, W (nullptr: no reactions)
  long n = 0;
};

// Support reactions at every sample by mode acceleration, R_j = R_qs,j + sum_m r_jm (a_m - F_m / w_m^2)
// (point-major, n x (k+1), in W, upward on the beam); needs samples.reactions_qs.
std::vector<double> support_reactions(const ModalField& field, const FieldSamples& samples);

// The optional parts of the field (issue 10 speed target): the envelopes of deflection and moment
// and the support reactions are always computed; the quasi-static response (phi_dyn,
// phi_dyn_moment) and the deck acceleration only when asked (study.cpp field_parts_asked: when one
// of their outputs is requested, or no output list is given). A part not computed is absent from
// FieldResult (has_quasi_static / has_deck_accel false) and its outputs from the case; the parts
// computed are the same numbers bit for bit whichever others are.
struct FieldParts {
  bool quasi_static = true;  // phi_dyn, phi_dyn_moment (deflection_static_max, moment_static_max)
  bool deck_accel = true;    // accel_max, accel_midspan, deck_accel_max, x_deck_accel_max
};

// Envelopes along the unit and support reactions over one passage and the free vibration after it.
struct FieldResult {
  bool has_quasi_static = true;  // FieldParts::quasi_static: else the quasi-static values are NaN
  bool has_deck_accel = true;    // FieldParts::deck_accel: else the acceleration vectors are empty
  std::vector<double> x_station;
  std::vector<double> deflection_max, deflection_min;  // y*, upward positive
  std::vector<double> moment_max, moment_min;          // 2 W l_s / pi^2, sagging positive
  double M_sag_max = 0, x_sag_max = 0;                 // largest sagging moment and where
  double M_hog_max = std::numeric_limits<double>::quiet_NaN();  // largest hogging over the
  double x_hog_max = std::numeric_limits<double>::quiet_NaN();  // interior supports (k >= 2)
  std::vector<double> reaction_max;         // per support 0..k, W (largest upward reaction)
  std::vector<double> reaction_static_max;  // the same load set at rest (quasi-static), W
  std::vector<double> reaction_factor;      // reaction_max / reaction_static_max
  // Deck acceleration, omega*^2 y* (multiply by (2 pi f*)^2 y* for m/s^2); NaN when some passage
  // samples came without velocities or accelerations.
  std::vector<double> accel_max;        // largest |y''| at each station
  std::vector<double> accel_midspan;    // largest |y''| at the mid-point of each span (k)
  double deck_accel_max = std::numeric_limits<double>::quiet_NaN();  // over stations and midspans
  double x_deck_accel_max = std::numeric_limits<double>::quiet_NaN();
  // Quasi-static response of the same loads (a_m = F_m / w_m^2) and the dynamic factors.
  double deflection_static_max = 0;  // largest |y_qs| over stations and the passage, y*
  double moment_static_max = 0;      // largest |M_qs| over stations, 2 W l_s / pi^2
  double deflection_dynamic_max = 0;  // largest |y| over stations, passage and free vibration
  double moment_dynamic_max = 0;      // largest |M| over stations
  double phi_dyn = std::numeric_limits<double>::quiet_NaN();         // max |y| / max |y_qs|
  double phi_dyn_moment = std::numeric_limits<double>::quiet_NaN();  // max |M| / max |M_qs|
};

// Scratch memory of the extremes scan (modal_field.cpp), reused across calls and never zeroed
// (every element is written before it is read; zeroing large buffers costs as much as a scan).
class ScanScratch {
 public:
  double* doubles(std::size_t n) { return grow(d_, dn_, n); }
  long* longs(std::size_t n) { return grow(l_, ln_, n); }
  std::uint64_t* words(std::size_t n) { return grow(w_, wn_, n); }

 private:
  template <class T>
  static T* grow(std::unique_ptr<T[]>& p, std::size_t& size, std::size_t n) {
    if (n > size) {
      p.reset(new T[n]);
      size = n;
    }
    return p.get();
  }
  std::unique_ptr<double[]> d_;
  std::unique_ptr<long[]> l_;
  std::unique_ptr<std::uint64_t[]> w_;
  std::size_t dn_ = 0, ln_ = 0, wn_ = 0;
};

// Accumulates the field over passage samples and the free vibration.
class FieldEnvelope {
 public:
  // xi: the modal damping ratio (the modal equation's, for the accelerations from velocities).
  explicit FieldEnvelope(const ModalField& field, double xi = 0.0, FieldParts parts = {});
  void add(const FieldSamples& samples);
  // Without velocities (older callers): no deck acceleration (it comes out NaN).
  void add_samples(const double* alpha, const double* force, const double* reactions_qs, long n);
  // The free vibration after the exit (deflection, moment, reactions, and the deck acceleration
  // from the modal accelerations' own free oscillation).
  void add_free_vibration(const FreeVibration& fv, double duration, double dtau);
  FieldResult result() const;

 private:
  const ModalField& field_;
  double xi_ = 0;
  FieldParts parts_;
  bool accel_complete_ = true;  // every passage sample carried velocities or accelerations
  Eigen::MatrixXd P_;     // [deflection; moment] at the stations (2S x modes)
  Eigen::MatrixXd Dacc_;  // deflection at the stations and the mid-spans (S + k x modes; no rows
                          // without FieldParts::deck_accel)
  std::vector<double> pmax_, pmin_;  // extremes of P_ rows: deflection 0..S-1, moment S..2S-1
  std::vector<double> amax_, amin_;  // deck acceleration, rows of Dacc_
  std::vector<double> qmax_, qmin_;  // quasi-static extremes of P_ rows
  std::vector<double> rmax_, rmin_, rstatic_;
  std::vector<double> acc_, fw_, w2_, rv_;  // buffers reused across calls
  ScanScratch scratch_;
  std::vector<long> imx_, imn_;
};

}  // namespace guideway
