// The guideway design procedure of seed Chapter 4 (Table 4.2) and Appendix E, physics.md
// section 6: find the span section of a given family for which the vehicle just meets the
// comfort specification at the design speed.
//
// For a trial crossing frequency ratio Vc the partially coupled model (constant_force.h, with
// Omega = f*/f_v = v / (l_s Vc f_v); the harmonic frequencies f_i = i v / (k l_s) do not depend
// on the section) gives the rms body accelerations Y_i (units omega_v^2 y*) of each harmonic
// at the front and rear attachment points. The largest demand ratio
//     q = max_i Y_i / a_perm(f_i)     [and Y_peak / peak_limit for a peak criterion]
// fixes  y* = 1 / (q omega_v^2),  EI = 2 W l_s^3 / (pi^4 y*)  (this is seed eq. 4.4/4.5 in SI),
// I = EI / E, the family's section (h, a) of that I, and  Vc_next = v / (l_s f*) with
// f* = (pi / (2 l_s^2)) sqrt(E I / (rho a)). The design is the fixed point Vc = Vc_next, found
// by a bracketing scan (starting with one fixed-point step) and Brent's method on
// g(Vc) = Vc - Vc_next(Vc). Then y_m = Y_m y*, sigma = Mtm (2 W l_s / pi^2) c / I, concrete
// per length = a.
//
// Camber band: the rms and peak accelerations are |linear function of camber|, hence convex in
// the camber amplitude, so "comfort met for every camber in [camber_min, camber_max]" holds
// exactly when it holds at both ends; the design uses the worse end per harmonic.
// Lower speeds (seed Fig. 4.4): the final design is checked at each of check_speeds.
//
// All inputs and outputs are SI (m, s, N, Pa, kg/m^3, Hz). Pure: no I/O, no globals.
#pragma once

#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "guideway/beam_modes.h"
#include "guideway/comfort.h"
#include "guideway/constant_force.h"
#include "guideway/section.h"
#include "guideway/vehicle.h"

namespace guideway {

// Which moment sets the design stress sigma = M c / I (docs/design.md):
//   Moment         the governing |M| anywhere on the unit, sagging or hogging, over the passage and
//                  the free vibration after it (the field envelope, modal_field.h); the default;
//   MidspanMoment  the largest mid-span moment during the passage (the engine before issue 10);
//   Deflection     the report's sigma = pi^2 E c y_m / l_s^2 (the half-sine relation between the
//                  mid-span deflection during the passage and the moment; seed Tables 5.2-5.7).
enum class StressFrom { Moment, MidspanMoment, Deflection };

// How the design's Vc is found (docs/design.md, "How the report's stress columns relate to ours"):
//   Exact      the fixed point Vc = Vc_next (bracket + Brent): the section that just meets comfort
//              at its own crossing frequency; the default, the physically right answer;
//   AppendixF  the report's Chapter 4 hand procedure on the Vc its Appendix F tabulates
//              (kAppendixFVc): start at 0.66 (2/3), move to the tabulated Vc nearest Vc_next, stop
//              when it repeats; the design is that iteration, with y_m and the stress at the
//              tabulated Vc (seed Tables 4.4, 5.2-5.7). The procedure can cycle between tabulated
//              values (the report gives no rule then): the fixed point lies between two of them,
//              where the tables hold no data, and is solved for exactly (Brent's method on that
//              bracket; vc_cycle = true). A design whose own Vc lies more than half a table step
//              outside the tables fails.
enum class DesignVc { Exact, AppendixF };
inline constexpr double kAppendixFVc[] = {1.0 / 3, 0.5, 2.0 / 3, 5.0 / 6, 1.0};

struct DesignProblem {
  // Vehicle (seed Table 4.1 (1)).
  double speed = 0;              // design operating speed v, m/s
  double weight = 0;             // W, N
  double pad_length = 0;         // l_p, m
  double attachment_length = 0;  // l_a, m
  double fv = 0;                 // secondary suspension natural frequency, Hz
  VehicleParams vehicle;         // K, Mu, Iv, xi_v
  // Span (seed Table 4.1 (2)).
  double span_length = 0;  // l_s, m
  int k = 1;               // spans per unit
  int modes = 0;           // modes per unit (0 = k)
  int harmonics = 0;       // Fourier terms (0 = 2k)
  double E = 0;            // elastic modulus, Pa
  double density = 0;      // mass density, kg/m^3
  double xi_m = 0;         // modal damping ratio
  SectionFamily section;
  // Criteria.
  ComfortSpec comfort;
  double peak_limit = 0;  // m/s^2 on the time-domain peak body acceleration; 0 = none
  StressFrom stress_from = StressFrom::Moment;
  DesignVc design_vc = DesignVc::Exact;
  double camber = 0;      // cosine camber amplitude in y* (histories use this value)
  std::optional<double> camber_min, camber_max;  // tolerance band (both or neither)
  std::vector<double> check_speeds;              // m/s, lower-speed check (seed Fig. 4.4)
  // Random irregularity (issue 15, comfort_measure total): the random body acceleration power
  // [(m/s^2)^2] in the one-octave band [f_i / sqrt 2, f_i sqrt 2] of each harmonic i, front and
  // rear (irregularity.h random_band_power); the harmonic's rms then has the level
  // sqrt(permissible^2 - power) left. Empty: none (the report's rule). Not used at check_speeds.
  std::vector<double> random_power_front, random_power_rear;
  // Root finding on Vc.
  double vc_initial = 0.5;
  double vc_min = 0.05;  // = the catalogue default (params.cpp; test_params checks)
  double vc_max = 4.0;   // = the catalogue default
  double vc_tolerance = 1e-12;  // relative
  int max_iterations = 80;      // evaluations of g(Vc), scan included
  int steps_per_span = 256;     // solver resolution
  // Throws std::invalid_argument naming the field and the rule it broke.
  void validate() const;
};

// One evaluation of the procedure at a trial Vc (one pass of Table 4.2 steps 2-7).
struct DesignStep {
  double Vc = 0;
  double demand = 0;                 // q above, s^2/m
  int limiting_harmonic = 0;         // 1-based; 0 = the peak criterion limits
  double limiting_frequency = 0;     // Hz (NaN when the peak criterion limits)
  double limiting_accel = 0;         // Y of the limiting harmonic (omega_v^2 y*)
  double EI_required = 0;            // N m^2
  double I_required = 0;             // m^4
  SectionProperties section;         // family section for I_required (clamped to its range)
  bool too_deep = false;             // I_required > the family's deepest section
  bool at_min_height = false;        // I_required < the family's shallowest section
  double Vc_next = 0;                // v / (l_s f*) of `section`
};

struct DesignResult {
  bool ok = false;
  std::string error;  // why the design failed (too deep, no fixed point, ...)
  bool converged = false;  // the root met its tolerance (AppendixF, settled: the tabulated Vc repeated)
  bool vc_cycle = false;   // AppendixF: the procedure cycled; the design is the exact fixed point
  int iterations = 0;  // evaluations of g(Vc) (each one partially coupled solve per camber end)
  double Vc = 0;       // AppendixF: the tabulated Vc of the design (its own Vc is v / (l_s f1))
  double EI = 0, I = 0, area = 0, height = 0;  // N m^2, m^4, m^2, m
  double mass_per_length = 0;                  // kg/m
  double f1 = 0;                               // f*, Hz
  double y_star = 0;                           // m
  double Ym = 0, Mtm = 0;                      // nondimensional maxima of the passage
  double ym = 0, deflection_ratio = 0;         // m, 1
  double stress = 0;                           // Pa, extreme fibre (by stress_from)
  double stress_moment = 0, stress_midspan_moment = 0, stress_deflection = 0;  // Pa, each way
  double M_governing = 0;  // largest |M| on the unit, 2 W l_s / pi^2 (passage and after)
  double concrete_per_length = 0;              // m^3 per m
  double limiting_frequency = 0;               // Hz (NaN: peak criterion)
  int limiting_harmonic = 0;                   // 1-based (0: peak criterion)
  double comfort_ratio = 0;  // worst (accel / permissible) at the design speed, over the band
  double force_variation = 0;  // estimated max |P/W - 1/2| / (1/2): validity of the model
  double peak_accel = 0;       // m/s^2, worst time-domain peak body acceleration
  bool at_min_height = false;  // the shallowest section already over-satisfies comfort
  // Per harmonic at the design speed (worst camber end): Hz, m/s^2, m/s^2, m/s^2.
  std::vector<double> harmonic_frequency, accel_rms_front, accel_rms_rear, permissible_rms;
  // Camber band: comfort ratio at its ends (NaN without a band).
  double camber_min_ratio = std::numeric_limits<double>::quiet_NaN();
  double camber_max_ratio = std::numeric_limits<double>::quiet_NaN();
  // Lower speeds: comfort ratio at each check speed, the worst and where.
  std::vector<double> check_ratio;
  double worst_check_ratio = std::numeric_limits<double>::quiet_NaN();
  double worst_check_speed = std::numeric_limits<double>::quiet_NaN();
  // Per harmonic at the worst check speed: Hz, m/s^2, m/s^2.
  std::vector<double> check_harmonic_frequency, check_accel_rms_front, check_accel_rms_rear;
  std::vector<DesignStep> steps;  // every evaluation, in order
  PartialResult response;         // final solve at the design (camber = DesignProblem::camber)
};

// One pass of the procedure at a trial Vc (the report's "iteration"); `modes` must be the
// unit's modes for problem.k / problem.modes.
DesignStep design_step(const BeamModes& modes, const DesignProblem& problem, double Vc);

// The whole design. Throws std::invalid_argument for an invalid problem; a design the family
// cannot reach or without a fixed point in [vc_min, vc_max] is returned with ok = false and
// the reason in `error`. `histories` keeps the final solve's time histories.
DesignResult design_guideway(const DesignProblem& problem, bool histories = false);

}  // namespace guideway
