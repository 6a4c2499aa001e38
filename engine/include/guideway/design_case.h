// Case layer of the design study: a completed ParamSet (contract names, canonical SI values) to
// a DesignProblem (design.h), and the design's outputs for the sweep runner and `guideway case`.
#pragma once

#include <vector>

#include "guideway/design.h"
#include "guideway/params.h"
#include "guideway/spec_text.h"
#include "guideway/study.h"

namespace guideway {

// From a completed design ParamSet (contract names, canonical SI values) to the problem.
// Throws ParamError / std::invalid_argument naming the key.
DesignProblem design_problem_from_params(const ParamSet& completed);

// The design study's outputs: contract.md's list first, then the extras (worst_check_ratio,
// camber band ratios, per-harmonic accelerations ...), with units and long names.
const std::vector<OutputInfo>& design_outputs();

// One design case for the sweep runner and `guideway case study=design`: never throws; a bad
// parameter or an unreachable design is a failed result with its message. Outputs by the
// names of design_outputs(), SI.
CaseResult run_design_case(const ParamSet& completed, bool histories);

}  // namespace guideway
