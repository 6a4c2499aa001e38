// TEMPORARY (jobs branch): a weak stand-in for outputs_for (study.h) so that job files can check
// their `outputs:` names before study.cpp lands. The lead's study.cpp defines the real,
// strong outputs_for, which overrides this one at link time; delete this file then.
// Names and order from contract.md "Output names".
#include "guideway/study.h"

namespace guideway {

__attribute__((weak)) const std::vector<OutputInfo>& outputs_for(std::string_view study) {
  static const std::vector<OutputInfo> response{
      {"Ym", "1", "maximum mid-span deflection / y*", Trailing::None, false},
      {"Mtm", "1", "maximum moment / (2 W l_s / pi^2)", Trailing::None, false},
      {"Ym_span", "1", "maximum mid-span deflection per span / y*", Trailing::Span, false},
      {"af", "1", "front suspension deflection cosine coefficient", Trailing::Harmonic, false},
      {"bf", "1", "front suspension deflection sine coefficient", Trailing::Harmonic, false},
      {"ar", "1", "rear suspension deflection cosine coefficient", Trailing::Harmonic, false},
      {"br", "1", "rear suspension deflection sine coefficient", Trailing::Harmonic, false},
      {"rms_front", "1", "rms front body acceleration per harmonic", Trailing::Harmonic, false},
      {"rms_rear", "1", "rms rear body acceleration per harmonic", Trailing::Harmonic, false},
      {"freq_ratio", "1", "harmonic frequency / vehicle frequency", Trailing::Harmonic, false},
      {"peak_accel_front", "1", "peak front body acceleration", Trailing::None, false},
      {"peak_accel_rear", "1", "peak rear body acceleration", Trailing::None, false},
      {"force_variation", "1", "max |P/W - 1/2| / (1/2)", Trailing::None, false},
      {"peak_accel_front_g", "1", "peak front body acceleration in g", Trailing::None, true},
      {"peak_accel_rear_g", "1", "peak rear body acceleration in g", Trailing::None, true},
      {"Yof_max", "1", "largest downward front pad deflection / y*", Trailing::None, true},
      {"Yor_max", "1", "largest downward rear pad deflection / y*", Trailing::None, true},
  };
  static const std::vector<OutputInfo> design{
      {"EI", "N m^2", "flexural rigidity", Trailing::None, false},
      {"I", "m^4", "second moment of area", Trailing::None, false},
      {"area", "m^2", "section area", Trailing::None, false},
      {"height", "m", "section height", Trailing::None, false},
      {"f1", "Hz", "first span frequency", Trailing::None, false},
      {"Vc", "1", "crossing frequency ratio", Trailing::None, false},
      {"ym", "m", "maximum mid-span deflection", Trailing::None, false},
      {"deflection_ratio", "1", "y_m / l_s", Trailing::None, false},
      {"stress", "Pa", "maximum dynamic stress", Trailing::None, false},
      {"concrete_per_length", "m^3/m", "concrete per length", Trailing::None, false},
      {"limiting_frequency", "Hz", "frequency of the limiting harmonic", Trailing::None, false},
      {"limiting_harmonic", "1", "limiting harmonic", Trailing::None, false},
      {"comfort_ratio", "1", "largest rms / permissible rms", Trailing::None, false},
      {"iterations", "1", "design iterations", Trailing::None, false},
      {"converged", "1", "1 when the design iteration converged", Trailing::None, false},
  };
  static const std::vector<OutputInfo> none{};
  if (study == "response") return response;
  if (study == "design") return design;
  return none;
}

}  // namespace guideway
