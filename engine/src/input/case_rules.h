// Rules a case's parameters must meet that the case layer (study.cpp, design_case.cpp) would
// otherwise find only when the case runs (docs/job-files.md, "Errors"): checked by
// parameter_problems (params.h), so `validate`, `plan`, `run` and `case` refuse them before any
// case runs, with the key at fault. Internal to engine/src/input.
#pragma once

#include <string_view>
#include <vector>

#include "guideway/params.h"

namespace guideway::detail {

// Combinations of keys that cannot run, whatever their values (solver auto with a train, the
// random irregularity with a train, modes_up_to without the span's frequency, ...). `given` has
// passed the catalogue's checks of each value.
std::vector<ParamError> combination_problems(unsigned study_mask, std::string_view solver,
                                             const ParamSet& given);

// Relations between values: a headway shorter than the vehicle or train, a mode cutoff beyond
// 50 modes per span, a case too large for memory. Only when combination_problems found none.
std::vector<ParamError> value_problems(unsigned study_mask, std::string_view solver,
                                       const ParamSet& given);

// The largest memory one case may need (bytes): a case estimated above it is refused.
inline constexpr double kMaxCaseBytes = 2e9;

}  // namespace guideway::detail
