// How far is the partially coupled (constant force) result from the fully coupled one? An
// estimate per case, for `solver: auto` (docs/solvers.md, issue 10 item 7).
//
// The partially coupled model (constant_force.h) loads the guideway with constant pad forces W/2
// and feeds the resulting pad deflections Y_0 to the vehicle. The fully coupled model (coupled.h)
// closes the loop: the vehicle's inertia makes the pad forces vary, P_p/W = 1/2 + dP_p/W, and the
// guideway deflects under the variation too. The guideway is linear, so one force-feedback
// correction is
//     dP_p/W  = [body heave + (Iv/3) pitch + Mu unsprung] accelerations implied by Y_0,
//               in g, over 2 (1 + Mu) (seed eqs. 3.1-3.2; the force_variation estimate)
//     Y_1     = Y_0 + G dP         (G: pad deflection on the endless chain under moving forces
//                                   dP_p(s) periodic in the front position s, period k spans)
// and the comfort outputs recomputed from Y_1 (every harmonic of the pad deflections up to the
// Nyquist limit of the grid, so that the time-domain peaks see the harmonics above `harmonics`
// as the coupled solver's sampled peaks do). The estimate is the largest relative change of the
// comfort outputs between the partial result and the corrected one:
//     Ym (|dYm| / Ym), rms per harmonic front and rear (max_i |d rms_i| / max_i rms_i: each
//     harmonic judged against the largest one), peak accelerations front and rear (relative).
// A second correction (Y_2 = Y_0 + G dP(Y_1)) measures the contraction rho of the feedback
// loop; the estimate is extrapolated as the first change / (1 - rho) when 0 < rho < 1 (the
// fixed point of the loop is the coupled steady state).
// Units: deflections in y*, accelerations in omega_v^2 y*, forces as P/W.
#pragma once

#include <vector>

#include "guideway/beam_modes.h"
#include "guideway/constant_force.h"

namespace guideway {

struct PartialErrorEstimate {
  double estimate = 0;  // the largest of the relative changes below (extrapolated)
  // Relative changes of each comfort output after the correction(s), not extrapolated.
  double Ym = 0, rms_front = 0, rms_rear = 0, peak_front = 0, peak_rear = 0;
  double contraction = 0;  // rho = |Y_2 - Y_1| / |Y_1 - Y_0| on the pad deflections
};

// `partial` must be solve_partial(modes, problem) with problem.histories = true (the pad and
// mid-span histories are the input); problem.Omega and problem.M are required. Throws
// std::invalid_argument when they are missing.
PartialErrorEstimate estimate_partial_error(const BeamModes& modes, const PartialProblem& problem,
                                            const PartialResult& partial);

}  // namespace guideway
