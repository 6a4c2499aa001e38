// The partially coupled (constant suspension force) model: seed sections 3.2-3.4, Appendix D,
// physics.md sections 3-4.
//
// 1. One k-span unit under the full passage of a two-pad vehicle whose pads each push with W/2
//    spread over the pad length: modal equations
//        a_m'' + 2 xi_m w_m a_m' + w_m^2 a_m = -1/4 [psi_m(X_f) + psi_m(X_r)],   w_m = (lambda_m/pi)^2
//    in tau = omega* t, front pad mid-point at s = Vc tau / (2 pi) spans. Each step is integrated
//    exactly for forcing that is linear in s over the step (first-order hold), so accuracy is set
//    by the sampling of the forcing alone. The window ends exactly when the rear pad leaves
//    (a shorter last step); the free vibration after it is closed form per mode (modal_field.h).
// 2. Steady deflections under the pad mid-points on the endless chain of identical units (each at
//    rest when the front pad reaches it), plus camber; Fourier series over one unit (period k).
// 3. Vehicle response per harmonic from the transfer functions (vehicle.h).
// Units: deflections in y* = 2 W l_s^3 / (pi^4 EI), moments in 2 W l_s / pi^2, accelerations in
// omega_v^2 y* (and in g where M and Omega are given).
#pragma once

#include <optional>
#include <vector>

#include "guideway/beam_modes.h"
#include "guideway/modal_field.h"
#include "guideway/passage.h"
#include "guideway/pier.h"
#include "guideway/vehicle.h"

namespace guideway {

enum class FourierFrame { Common, RearPad };

// The passage fields (k, modes, Vc, La, Lp, xi_m, camber, harmonics, steps_per_span) are shared
// with the fully coupled problem: passage.h.
struct PartialProblem : Passage {
  FourierFrame frame = FourierFrame::Common;
  // Vehicle (optional: without Omega there is no frequency scale and no vehicle output).
  VehicleParams vehicle;
  std::optional<double> Omega;  // f* / f_v
  std::optional<double> M;      // (m_v + m_u) / (rho a l_s): accelerations in g, force variation
  bool histories = false;
  // The free vibration after the rear pad has left counts until the next vehicle's front pad
  // reaches the unit: `headway` spans of travel between successive vehicles (front to front; it
  // must exceed k + La + Lp). Without it, until the vibration has decayed (modal_field.h).
  std::optional<double> headway;
  // Envelopes along the unit and support reactions (modal_field.h), at `stations` per span.
  bool field = false;
  int stations = 20;
  // Which optional parts of the field to compute (modal_field.h FieldParts; default: all).
  FieldParts field_parts;
  // Pier model (pier.h, docs/piers.md): every support's reaction history over the passage and
  // the free vibration after it (mode acceleration, modal_field.h) drives its pier; the pier
  // motions and their effect on the vehicle (added to the profile under the pads) are reported.
  std::optional<PierGroups> piers;
  // With pier_feedback the support motions are coordinates of the chain with their quasi-static
  // shapes (pier.h SettlementShapes): the units resist the settlements, and the pad deflections,
  // Fourier series and vehicle response are those with the pier motions (forces still W/2).
  bool pier_feedback = false;
  void validate() const;  // throws std::invalid_argument naming the field
};

struct PartialResult {
  // Guideway, one passage of one unit and the free vibration after it.
  double Ym = 0, Mtm = 0;            // max |midspan deflection| / |midspan moment| over spans, time
  std::vector<double> Ym_span, Mtm_span;
  double Ym_passage = 0, Mtm_passage = 0;  // the same while the vehicle is on the unit
  std::vector<double> Ym_span_passage, Mtm_span_passage;
  double Ym_free = 0, Mtm_free = 0;        // the same over the free vibration after the exit
  double free_duration = 0;                // tau (omega* t) of free vibration counted
  bool has_field = false;
  FieldResult field;                       // when PartialProblem::field
  // Pad mid-point deflections on the chain, s in [0, k) (front pad position).
  double Yof_max = 0, Yor_max = 0;  // largest downward deflection (positive number)
  double af0 = 0, ar0 = 0;           // mean values
  std::vector<double> af, bf, ar, br;  // harmonics 1..n
  // Vehicle (NaN-free only when Omega is given).
  std::vector<double> freq_ratio;            // w_hat_i = i Vc Omega / k
  std::vector<double> rms_front, rms_rear;   // per harmonic, units omega_v^2 y*
  double peak_accel_front = 0, peak_accel_rear = 0;  // time-domain peaks, omega_v^2 y*
  double peak_accel_front_g = 0, peak_accel_rear_g = 0;  // in g (needs M)
  double force_variation = 0;  // estimated max |P/W - 1/2| / (1/2) (needs M), seed eqs. 3.1-3.2
  bool has_vehicle = false;
  bool has_mass_ratio = false;
  // With piers (support j = 0..k; support k is the next unit's support 0, the same pier).
  bool has_piers = false;
  std::vector<double> pier_motion_max;    // largest |pier motion|, y*
  std::vector<double> pier_motion_ratio;  // over the largest mid-span deflection beside it
  // Largest change of an rms harmonic (front or rear, against the largest harmonic): without
  // feedback the first-order estimate (pier motions added to the profile), with feedback the
  // change of the reported rms against rigid supports. Needs Omega.
  double pier_rms_change = 0;
  // Histories (when asked): front position s over one period, pad deflections, accelerations.
  std::vector<double> s, Yof, Yor, accel_front, accel_rear;
  // Guideway histories over the passage: s, midspan deflection of every span (span-major).
  std::vector<double> passage_s, midspan_deflection;
  // With the field: support reactions over the passage, (k+1) per sample of passage_s, W.
  std::vector<double> passage_reactions;
  // Free vibration after the exit: tau since the exit, midspan deflection of every span (span-major).
  std::vector<double> free_tau, free_midspan_deflection;
};

PartialResult solve_partial(const BeamModes& modes, const PartialProblem& problem);

PartialResult solve_partial(const PartialProblem& problem);  // builds the modes

}  // namespace guideway
