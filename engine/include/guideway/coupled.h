// The fully coupled vehicle-guideway simulation: seed Chapter 2, Appendix C, physics.md section 5.
//
// The two-dimensional vehicle (body heave Y_c and pitch Z, attachment points Y_2f,r = Y_c +/- Z,
// unsprung masses Y_1f,r; coordinates from static equilibrium on a rigid level guideway, in y*)
// travels at constant speed along an endless chain of identical k-span units. Time tau = omega* t;
// the front pad mid-point is at s = Vc tau / (2 pi) spans, the rear one at s - La. Per suspension p:
//     F_p   = (Y_2p - Y_1p) / (2 Omega^2) + (xi_v / Omega)(Y_2p' - Y_1p')
//     Y_c'' = -(F_f + F_r),   (Iv/3) Z'' = -(F_f - F_r)
//     (Mu/2) Y_1p'' = F_p - (K / (2 Omega^2)) (Y_1p - Y_g,p)
//     P_p / W = 1/2 - [K M / (Omega^2 (1 + Mu))] (Y_1p - Y_g,p)
// With Mu = 0 the unsprung mass drops out: the stroke e_p = Y_2p - Y_1p is a first-order state
// (xi_v > 0) or algebraic, e_p = K (Y_2p - Y_g,p) / (1 + K) (xi_v = 0).
// Guideway: every unit under the vehicle integrates its modal equations
//     a_m'' + 2 xi_m w_m a_m' + w_m^2 a_m = -1/2 sum_p (P_p/W) psi_m(X_p),   w_m = (lambda_m/pi)^2
// (psi = average of phi_m over the part of pad p on that unit, divided by the whole pad length),
// starting at rest when the front pad's leading edge reaches it; the vehicle senses
//     Y_g,p = sum_units sum_m a_m phi_m(X_p) + camber (1 - cos 2 pi X_p) / 2
// at the pad mid-points. Before s = 0 the vehicle rolls on a rigid, level approach.
// Integration: classical RK4 (integrator.h) on a grid aligned with the unit joints. Crossings are
// counted from s = n k; the steady state is reached when the vehicle state at the start of two
// successive units agrees to steady_tol (relative to its largest component over the crossing).
// Outputs come from the last (steady) crossing.
// Units: deflections in y*, moments in 2 W l_s / pi^2, accelerations in omega_v^2 y* (= Omega^2
// Y'') and in g (= 2 M Y''), forces as P/W.
//
// Trains (issue 13, docs/coupled.md "Trains"): CoupledProblem::cars lists N cars, each its own
// 2-D vehicle as above (own VehicleParams, Omega_c = f*/f_v,c, mass ratio M_c, static pad force
// w_c/2 in units of the reference weight W, attachment spacing La_c), its front pad offset_c
// spans behind the train's first pad. The cars share no coordinate: they are coupled only
// through the guideway, whose units (each at rest when the train's first pad reaches it)
// integrate their modes under every pad on them. Car c's force on the guideway is
//     P_p / W = w_c / 2 - [K_c M_c / (Omega_c^2 (1 + Mu_c))] (Y_1p - Y_g,p).
// The steady state is the train's state (every car) repeating at successive unit joints. With no
// cars listed, the problem is the one-car train {offset 0, La, w 1, vehicle, Omega, M}: the same
// code path, the same numbers.
#pragma once

#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "guideway/beam_modes.h"
#include "guideway/modal_field.h"
#include "guideway/passage.h"
#include "guideway/pier.h"
#include "guideway/vehicle.h"

namespace guideway {

// One car of a train (nondimensional; lengths in spans, forces in the train's reference weight W,
// the weight y* and P/W are measured in).
struct CoupledCar {
  double offset = 0;      // front pad mid-point, spans behind the train's first pad (>= 0)
  double La = 0;          // l_a / l_s of this car (front to rear pad mid-point)
  double weight = 1;      // W_c / W: each pad's static force is weight / 2 (> 0)
  VehicleParams vehicle;  // K, Mu, Iv, xi_v of this car
  double Omega = 0;       // f* / f_v of this car (> 0)
  double M = 0;           // (m_v + m_u) / (rho a l_s) of this car (>= 0)
  void validate(const std::string& where) const;  // throws std::invalid_argument naming the car
};

// A car from its dimensional body (train.h's CarBody, SI): Omega = f* / f_v with
// f_v = sqrt(2 k_b / m_v) / 2 pi, K = k_sr / k_b, Mu = 2 m_u,susp / m_v, Iv = I / (m_v l_a^2 / 12),
// xi_v = b_b omega_v / (2 k_b), M = (m_v + 2 m_u,susp) / (rho a l_s); the static pad force is
// carried by the loads (weight_fraction = the car's load over W). Lengths in m, f_star in Hz,
// span_mass = rho a l_s in kg.
struct CarBody;
CoupledCar coupled_car(const CarBody& body, double offset_m, double attachment_m,
                       double weight_fraction, double span_length_m, double span_mass_kg,
                       double f_star_hz);

// The passage fields (k, modes, Vc, La, Lp, xi_m, camber, harmonics, steps_per_span) are shared
// with the partially coupled problem: passage.h. steps_per_span is refined automatically (by an
// integer factor) when the fastest system eigenvalue |lambda| would exceed 0.5 / h.
struct CoupledProblem : Passage {
  VehicleParams vehicle;
  std::optional<double> Omega;  // f* / f_v, required without cars
  // (m_v + m_u) / (rho a l_s), required; with cars, the reference W / (g rho a l_s) that the
  // accelerations in g use (ydd / g = 2 M Y'').
  std::optional<double> M;
  // A train (issue 13): empty = the one vehicle above (vehicle, Omega, M, La). Given, it replaces
  // them (La, vehicle and Omega are not used; all pads have the passage's Lp). Sorted by offset,
  // the first at offset 0.
  std::vector<CoupledCar> cars;
  // The train as the solver runs it: cars, or the one-car train of the fields above.
  std::vector<CoupledCar> train() const;
  double steady_tol = 1e-4;     // relative agreement of successive crossings
  int max_crossings = 60;       // crossings (units passed) before giving up
  bool histories = false;
  // If false (default) solve_coupled throws CoupledNotConverged when the steady state is not
  // reached; if true it returns the last crossing with converged = false and a message.
  bool allow_unconverged = false;
  // Pier model (pier.h, docs/piers.md): when given, every support's reaction history over the
  // steady passage drives its pier; the pier motions and their first-order effect on the vehicle
  // (the pier motion added to the profile it rides on) are reported; without pier_feedback the
  // piers do not act back.
  std::optional<PierGroups> piers;
  // With pier_feedback the pier motions act back: every pier under the vehicle is a coordinate
  // of the coupled integration, driven by its reaction, and the vehicle rides on the support
  // motions' quasi-static shapes (docs/piers.md). Needs piers with mu > 0.
  bool pier_feedback = false;
  // The free vibration after the rear pad has left counts until the next vehicle's front pad
  // reaches the unit: `headway` spans of travel (front to front, > k + La + Lp); without it,
  // until it has decayed below 1 % of the passage maximum (modal_field.h).
  std::optional<double> headway;
  // Envelopes along the unit and support reactions (modal_field.h), at `stations` per span.
  bool field = false;
  int stations = 20;
  // Random irregularity (issue 15, irregularity.h): a profile r(X) in y* at chain position X
  // (spans) added to the guideway height the pads sense. With it the profile is not periodic:
  // the run is a record of max_crossings crossings (no steady state, no shooting), and the rms
  // of the body accelerations over the whole record after the first reportable crossing is
  // reported (CoupledResult::record_rms_*); the other outputs are those of the last crossing.
  std::function<double(double)> profile;
  void validate() const;  // throws std::invalid_argument naming the field
};

// The steady state was not reached within max_crossings (a failed case, not a crash).
class CoupledNotConverged : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// One car's outputs (CoupledResult::cars). Pad series in the car's own frame: functions of its
// front pad position, so a car alone on the guideway gives the single vehicle's numbers.
struct CarCoupledResult {
  double Yof_max = 0, Yor_max = 0;  // largest downward pad deflection, y* (positive number)
  double af0 = 0, ar0 = 0;
  std::vector<double> af, bf, ar, br;
  std::vector<double> freq_ratio;           // w_hat_i = i Vc Omega_c / k
  std::vector<double> rms_front, rms_rear;  // per harmonic, omega_v,c^2 y* (this car's omega_v)
  double peak_accel_front = 0, peak_accel_rear = 0;      // omega_v,c^2 y*
  double peak_accel_front_g = 0, peak_accel_rear_g = 0;  // g
  double force_variation = 0;  // max |P_p/W - w_c/2| / (w_c/2) over both pads
  double force_front_min = 0, force_front_max = 0, force_rear_min = 0, force_rear_max = 0;  // P/W
};

struct CoupledResult {
  // Guideway, over the units under the vehicle during the steady crossing (together they cover
  // one unit's whole time under the vehicle).
  // Ym, Mtm and the span maxima include the free vibration of the unit after the rear pad has
  // left; *_passage are the maxima while the vehicle is on it (the report's figures).
  double Ym = 0, Mtm = 0;
  std::vector<double> Ym_span, Mtm_span;
  double Ym_passage = 0, Mtm_passage = 0;
  std::vector<double> Ym_span_passage, Mtm_span_passage;
  double Ym_free = 0, Mtm_free = 0;  // the same over the free vibration
  double free_duration = 0;          // tau (omega* t) of free vibration counted
  bool has_field = false;
  FieldResult field;                 // when CoupledProblem::field
  // Guideway (with camber) under the pad mid-points, steady crossing, s in [0, k).
  double Yof_max = 0, Yor_max = 0;  // largest downward deflection (positive number)
  double af0 = 0, ar0 = 0;
  std::vector<double> af, bf, ar, br;  // harmonics 1..n, common frame (front pad position)
  // Body at the attachment points.
  std::vector<double> freq_ratio;                      // w_hat_i = i Vc Omega / k
  std::vector<double> rms_front, rms_rear;             // per harmonic, omega_v^2 y*
  double peak_accel_front = 0, peak_accel_rear = 0;    // omega_v^2 y*
  double peak_accel_front_g = 0, peak_accel_rear_g = 0;  // g
  // Suspension forces on the guideway, P/W.
  double force_variation = 0;  // max |P_p/W - 1/2| / (1/2) over both pads, simulated
  double force_front_min = 0, force_front_max = 0, force_rear_min = 0, force_rear_max = 0;
  // Every car of the train (one for the single vehicle); the vehicle fields above are car 0's
  // (the leading car), the guideway fields cover the whole train and the free vibration after it.
  std::vector<CarCoupledResult> cars;
  // Convergence.
  int crossings = 0;       // unit crossings simulated (the last one is the reported one)
  bool converged = false;
  double steady_change = 0;  // relative change of the vehicle state over the last crossing
  std::string message;       // why it did not converge
  int steps_per_span = 0;    // grid actually used
  // Histories of the steady crossing (when asked), at s = 0 .. k - ds.
  std::vector<double> s, Yof, Yor, accel_front, accel_rear, force_front, force_rear;
  // With histories and the field (or piers): the reference unit's support reactions over its
  // life (modal_field.h support_reactions, in W, upward on the beam), (k+1) per sample of
  // passage_s (the first pad's position relative to the unit's start, spans), point-major.
  std::vector<double> passage_s, passage_reactions;
  // With piers (support j = 0..k of a unit; support k is support 0 of the next unit, the same
  // pier): reactions in W (support_reactions.h), pier motions in y*.
  std::vector<double> reaction_max;       // largest downward reaction on the pier, W
  std::vector<double> pier_motion_max;    // largest |pier motion|, y*
  std::vector<double> pier_motion_ratio;  // over the largest mid-span deflection of the spans beside it
  // Largest change of the body rms per harmonic (front and rear, each harmonic against the
  // largest one) when the pier motion is added to the guideway profile under the pads.
  double pier_rms_change = 0;
  // With a profile: rms of the body accelerations over the record, omega_v^2 y*.
  double record_rms_front = 0, record_rms_rear = 0;
  long record_samples = 0;
};

CoupledResult solve_coupled(const BeamModes& modes, const CoupledProblem& problem);
CoupledResult solve_coupled(const CoupledProblem& problem);  // builds the modes

}  // namespace guideway
