// One case from canonical parameters to outputs (study.h): converts the dimensional description
// of a guideway and vehicle to the report's nondimensional groups (seed Table 2.1), chooses the
// solver, and turns every failure into a recorded result.
#include "guideway/study.h"

#include <algorithm>
#include <cmath>
#include <exception>
#include <limits>
#include <numbers>
#include <set>
#include <optional>
#include <stdexcept>

#include "guideway/beam_modes.h"
#include "guideway/comfort.h"
#include "guideway/constant_force.h"
#include "guideway/coupled.h"
#include "guideway/design_case.h"
#include "guideway/irregularity.h"
#include "guideway/partial_error.h"
#include "guideway/section.h"
#include "guideway/train.h"
#include "guideway/train_input.h"
#include "guideway/eurocode.h"
#include "guideway/train_passage.h"
#include "guideway/spec_text.h"
#include "guideway/units.h"

namespace guideway {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const std::vector<OutputInfo> kResponseOutputs = {
    {"Ym", "1", "maximum mid-span deflection over spans and time (passage and free vibration after it), in y*", Trailing::None},
    {"Mtm", "1", "maximum mid-span moment over spans and time (passage and free vibration after it), in 2 W l_s / pi^2", Trailing::None},
    {"Ym_passage", "1", "maximum mid-span deflection while the vehicle is on the unit, in y*", Trailing::None},
    {"Mtm_passage", "1", "maximum mid-span moment while the vehicle is on the unit, in 2 W l_s / pi^2", Trailing::None},
    {"Ym_span", "1", "maximum mid-span deflection of each span, in y*", Trailing::Span},
    {"Mtm_span", "1", "maximum mid-span moment of each span, in 2 W l_s / pi^2", Trailing::Span},
    {"af", "1", "front pad deflection Fourier cosine coefficient, in y*", Trailing::Harmonic, false, true},
    {"bf", "1", "front pad deflection Fourier sine coefficient, in y*", Trailing::Harmonic, false, true},
    {"ar", "1", "rear pad deflection Fourier cosine coefficient, in y*", Trailing::Harmonic, false, true},
    {"br", "1", "rear pad deflection Fourier sine coefficient, in y*", Trailing::Harmonic, false, true},
    {"rms_front", "1", "rms front body acceleration per harmonic, in omega_v^2 y*", Trailing::Harmonic, false, true},
    {"rms_rear", "1", "rms rear body acceleration per harmonic, in omega_v^2 y*", Trailing::Harmonic, false, true},
    {"freq_ratio", "1", "harmonic frequency over vehicle frequency, omega_i / omega_v", Trailing::Harmonic},
    {"peak_accel_front", "1", "peak front body acceleration, in omega_v^2 y*", Trailing::None, false, true},
    {"peak_accel_rear", "1", "peak rear body acceleration, in omega_v^2 y*", Trailing::None, false, true},
    {"peak_accel_front_g", "1", "peak front body acceleration, in g", Trailing::None, false, true},
    {"peak_accel_rear_g", "1", "peak rear body acceleration, in g", Trailing::None, false, true},
    {"force_variation", "1", "max |P/W - 1/2| / (1/2) of the suspension forces", Trailing::None, false, true},
    {"Yof_max", "1", "largest downward front pad deflection, in y*", Trailing::None, false, true},
    {"Yor_max", "1", "largest downward rear pad deflection, in y*", Trailing::None, false, true},
    {"crossings", "1", "unit crossings simulated to reach the steady state (coupled solver)",
     Trailing::None, true},
    // The whole guideway (issue 10; both solvers).
    {"x_station", "1", "station position along the unit, in spans (0..k)", Trailing::Station},
    {"deflection_envelope_max", "1", "largest deflection at each station (upward +), passage and free vibration, in y*", Trailing::Station},
    {"deflection_envelope_min", "1", "smallest deflection at each station (upward +), passage and free vibration, in y*", Trailing::Station},
    {"moment_envelope_max", "1", "largest bending moment at each station (sagging +), in 2 W l_s / pi^2", Trailing::Station},
    {"moment_envelope_min", "1", "smallest bending moment at each station (sagging +), in 2 W l_s / pi^2", Trailing::Station},
    {"M_sag_max", "1", "largest sagging moment over the unit, in 2 W l_s / pi^2", Trailing::None},
    {"x_sag_max", "1", "station of M_sag_max, in spans", Trailing::None},
    {"M_hog_max", "1", "largest hogging moment over the interior supports (NaN for k = 1), in 2 W l_s / pi^2", Trailing::None},
    {"x_hog_max", "1", "support of M_hog_max, in spans", Trailing::None},
    {"reaction_max", "1", "largest upward reaction at each support, in W", Trailing::Support},
    {"reaction_factor", "1", "reaction_max over the quasi-static maximum of the same loads", Trailing::Support},
    {"deflection_max", "m", "largest deflection magnitude over the unit (NaN without a dimensional span)", Trailing::None},
    {"deflection_midspan", "m", "largest mid-span deflection magnitude of each span (NaN without a dimensional span)", Trailing::Span},
    {"deck_accel_max", "m/s^2", "largest vertical deck acceleration |y''| over the stations and mid-spans, passage and free vibration (NaN without a dimensional span)", Trailing::None},
    {"deck_accel_midspan", "m/s^2", "largest vertical deck acceleration at the mid-point of each span (NaN without a dimensional span)", Trailing::Span},
    {"deck_accel_max_g", "1", "deck_accel_max in g", Trailing::None},
    {"deck_accel_midspan_g", "1", "deck_accel_midspan in g", Trailing::Span},
    {"x_deck_accel_max", "1", "station of deck_accel_max, in spans", Trailing::None},
    {"deck_accel_envelope", "m/s^2", "largest vertical deck acceleration |y''| at each station, passage and free vibration (NaN without a dimensional span)", Trailing::Station},
    {"deck_accel_envelope_g", "1", "deck_accel_envelope in g", Trailing::Station},
    {"modes_used", "1", "beam modes of the unit in this case (modes, or the count modes_up_to sets)", Trailing::None},
    {"phi_dyn", "1", "dynamic factor: largest |deflection| over the unit (passage and free vibration) over the largest quasi-static one of the same loads and modes", Trailing::None},
    {"phi_dyn_moment", "1", "dynamic factor of the bending moment: largest |moment| over the unit over the largest quasi-static one", Trailing::None},
    {"pier_motion_max", "1", "largest |pier motion| at each support (pier model), in y*",
     Trailing::Support, true},
    {"pier_motion_ratio", "1",
     "largest pier motion over the largest mid-span deflection of the spans beside it (pier model)",
     Trailing::Support, true},
    {"pier_rms_change", "1",
     "largest change of the body rms per harmonic (against the largest harmonic) when the pier "
     "motion is added to the guideway profile (pier model)", Trailing::None, true},
    {"partial_error_estimate", "1",
     "estimated relative distance of the partially coupled result from the coupled one on the "
     "comfort outputs (solver auto; partial_error.h)",
     Trailing::None, true},
    // Dimensional companions (docs/response-units.md): NaN where the inputs do not fix the scale.
    {"Ym_m", "m", "maximum mid-span deflection over spans and time", Trailing::None},
    {"Mtm_Nm", "N m", "maximum mid-span moment over spans and time", Trailing::None},
    {"y_star", "m", "reference deflection y* = 2 W l_s^3 / (pi^4 EI)", Trailing::None},
    {"rms_front_ms2", "m/s^2", "rms front body acceleration per harmonic", Trailing::Harmonic, false, true},
    {"rms_rear_ms2", "m/s^2", "rms rear body acceleration per harmonic", Trailing::Harmonic, false, true},
    {"rms_front_g", "1", "rms front body acceleration per harmonic, in g", Trailing::Harmonic, false, true},
    {"rms_rear_g", "1", "rms rear body acceleration per harmonic, in g", Trailing::Harmonic, false, true},
    {"peak_accel_front_ms2", "m/s^2", "peak front body acceleration", Trailing::None, false, true},
    {"peak_accel_rear_ms2", "m/s^2", "peak rear body acceleration", Trailing::None, false, true},
    {"freq_hz", "Hz", "frequency of each harmonic at the body", Trailing::Harmonic},
    // Comfort check of the given guideway (job key comfort; the design study's specification).
    {"permissible_rms", "m/s^2", "permissible rms acceleration of each harmonic (comfort)",
     Trailing::Harmonic},
    {"comfort_ratio", "1", "worst rms acceleration over its permissible level (comfort)",
     Trailing::None},
    {"limiting_harmonic", "1", "harmonic with the largest comfort ratio", Trailing::None},
    {"limiting_frequency", "Hz", "frequency of the limiting harmonic", Trailing::None},
    {"comfort_ok", "1", "1 if comfort_ratio <= 1, else 0 (comfort)", Trailing::None},
    // Trains (issue 13; docs/response-outputs.md "Trains"): only in cubes of jobs with a train.
    {"train_cars", "1", "number of cars in the train", Trailing::None, false, false, true},
    {"peak_accel_max", "1", "largest peak body acceleration over the cars (front and rear), in omega_v^2 y*", Trailing::None, false, false, true},
    {"peak_accel_max_ms2", "m/s^2", "largest peak body acceleration over the cars (front and rear)", Trailing::None, false, false, true},
    {"limiting_car", "1", "car with the largest comfort ratio (comfort)", Trailing::None, false, false, true},
    {"resonance_speeds", "m/s", "resonance speeds f1 D / i of the train's car spacing D, i = harmonic number", Trailing::Harmonic, false, false, true},
    {"deck_accel_ok", "1", "1 if deck_accel_max <= the EN 1990 A2 limit (deck_accel_limit), else 0", Trailing::None, false, false, true},
    // Random guideway irregularity (issue 15, irregularity.h; NaN without the irregularity key).
    {"profile_rms", "m", "rms of the random profile over the band of wavelengths (irregularity)", Trailing::None},
    {"rms_front_random", "m/s^2", "rms front body acceleration from the random irregularity (spectral integral)", Trailing::None},
    {"rms_rear_random", "m/s^2", "rms rear body acceleration from the random irregularity (spectral integral)", Trailing::None},
    {"rms_front_random_wk", "m/s^2", "ISO 2631-1 W_k-weighted rms front body acceleration from the random irregularity", Trailing::None},
    {"rms_rear_random_wk", "m/s^2", "ISO 2631-1 W_k-weighted rms rear body acceleration from the random irregularity", Trailing::None},
    {"rms_front_total", "m/s^2", "rms front body acceleration, periodic harmonics and random part added in power", Trailing::None},
    {"rms_rear_total", "m/s^2", "rms rear body acceleration, periodic harmonics and random part added in power", Trailing::None},
    {"rms_front_total_wk", "m/s^2", "W_k-weighted rms front body acceleration, periodic and random in power", Trailing::None},
    {"rms_rear_total_wk", "m/s^2", "W_k-weighted rms rear body acceleration, periodic and random in power", Trailing::None},
    {"sperling_front", "1", "Sperling ride index W_z (vertical, B_s weighting) of the front body acceleration: harmonic lines and random part in one weighted spectrum (irregularity)", Trailing::None},
    {"sperling_rear", "1", "Sperling ride index W_z (vertical, B_s weighting) of the rear body acceleration: harmonic lines and random part in one weighted spectrum (irregularity)", Trailing::None},
    {"rms_front_record", "m/s^2", "rms front body acceleration over the whole simulated record on the realised profile (coupled, irregularity)", Trailing::None, true},
    {"rms_rear_record", "m/s^2", "rms rear body acceleration over the whole simulated record on the realised profile (coupled, irregularity)", Trailing::None, true},
};


// The guideway span's stiffness and mass per length, when the case describes them.
struct SpanProperties {
  double EI = 0, rho_a = 0;
  bool known = false;
  double first_frequency(double span_length) const {  // f* of seed eq. 2.3
    return kPi / (2.0 * span_length * span_length) * std::sqrt(EI / rho_a);
  }
};

SpanProperties span_properties(const ParamSet& p) {
  SpanProperties s;
  if (auto ei = find_number(p, "EI")) {
    s.EI = *ei;
    s.rho_a = get_number(p, "mass_per_length");
    s.known = true;
  } else if (auto h = find_number(p, "height")) {
    // A guideway given by its section: the family gives I and the area at this height.
    SectionProperties sec;
    try {
      sec = section_from_text(get_text(p, "section")).at(*h);
    } catch (const std::exception& e) {
      throw ParamError("height", e.what());
    }
    s.EI = get_number(p, "E") * sec.I;
    s.rho_a = get_number(p, "density") * sec.area;
    s.known = true;
  }
  return s;
}

// Dimensional inputs of a response study -> the nondimensional problem.
PartialProblem response_problem(const ParamSet& p) {
  PartialProblem q;
  q.k = get_int(p, "k");
  q.modes = get_int(p, "modes");
  q.harmonics = get_int(p, "harmonics");
  q.steps_per_span = get_int(p, "steps_per_span");
  q.xi_m = get_number(p, "xi_m");
  q.camber = get_number(p, "camber");
  q.vehicle = {get_number(p, "K"), get_number(p, "Mu"), get_number(p, "Iv"), get_number(p, "xi_v")};
  if (auto frame = p.find("frame"); frame != p.end() && std::get<std::string>(frame->second) == "rear")
    q.frame = FourierFrame::RearPad;

  const SpanProperties span = span_properties(p);
  const std::optional<double> length = find_number(p, "span_length");
  auto need_span = [&](const char* key) {
    if (!length || !span.known)
      throw ParamError(key, std::string(key) +
                                " needs the span: give span_length and either EI + "
                                "mass_per_length or height (with section, E, density)");
  };
  if (auto vc = find_number(p, "Vc")) {
    q.Vc = *vc;
  } else {
    need_span("speed");
    q.Vc = get_number(p, "speed") / (*length * span.first_frequency(*length));
  }
  if (auto la = find_number(p, "La")) q.La = *la;
  else if (auto a = find_number(p, "attachment_length")) {
    if (!length) throw ParamError("attachment_length", "attachment_length needs span_length");
    q.La = *a / *length;
  }
  if (auto lp = find_number(p, "Lp")) q.Lp = *lp;
  else if (auto l = find_number(p, "pad_length")) {
    if (!length) throw ParamError("pad_length", "pad_length needs span_length");
    q.Lp = *l / *length;
  }
  if (auto omega = find_number(p, "Omega")) q.Omega = *omega;
  else if (auto fv = find_number(p, "fv")) {
    need_span("fv");
    q.Omega = span.first_frequency(*length) / *fv;
  }
  if (auto m = find_number(p, "M")) q.M = *m;
  else if (auto w = find_number(p, "weight")) {
    need_span("weight");
    q.M = *w / (kStandardGravity * span.rho_a * *length);
  }
  if (auto st = find_number(p, "stations")) q.stations = static_cast<int>(*st);
  if (auto hw = find_number(p, "headway")) {
    if (!length) throw ParamError("headway", "headway (a distance) needs span_length");
    q.headway = *hw / *length;
  } else if (const auto it = p.find("headway"); it != p.end()) {
    // A time between vehicles (params.cpp keeps it as "<seconds> s"): the distance travelled in
    // it at the case's speed, in spans: t v / l_s.
    const double t = parse_quantity(std::get<std::string>(it->second), Quantity::Time);
    std::optional<double> v = find_number(p, "speed");
    if (!v && length && span.known) v = q.Vc * *length * span.first_frequency(*length);
    if (!v || !length)
      throw ParamError("headway", "headway as a time needs the case's speed to become a distance: "
                                  "give speed (or Vc) with the span (span_length and EI + "
                                  "mass_per_length or height), or give headway as a distance");
    q.headway = t * *v / *length;
  }
  return q;
}

void put(CaseResult& r, const std::string& name, double v) { r.outputs[name] = {v}; }

// The outputs both solvers produce under the same names (PartialResult and CoupledResult).
template <class Result>
void put_common(CaseResult& r, const Result& s) {
  put(r, "Ym", s.Ym);
  put(r, "Mtm", s.Mtm);
  if constexpr (requires { s.Ym_passage; }) {
    put(r, "Ym_passage", s.Ym_passage);
    put(r, "Mtm_passage", s.Mtm_passage);
  } else {  // a solver whose maxima are over the passage only
    put(r, "Ym_passage", s.Ym);
    put(r, "Mtm_passage", s.Mtm);
  }
  r.outputs["Ym_span"] = s.Ym_span;
  r.outputs["Mtm_span"] = s.Mtm_span;
  r.outputs["af"] = s.af;
  r.outputs["bf"] = s.bf;
  r.outputs["ar"] = s.ar;
  r.outputs["br"] = s.br;
  put(r, "Yof_max", s.Yof_max);
  put(r, "Yor_max", s.Yor_max);
}

// The field along the unit (modal_field.h), from either solver's result.
template <class Result>
void put_field(CaseResult& r, const Result& s, std::optional<double> y_star,
               std::optional<double> deck_accel) {
  if (!s.has_field) return;
  const FieldResult& f = s.field;
  r.outputs["x_station"] = f.x_station;
  r.outputs["deflection_envelope_max"] = f.deflection_max;
  r.outputs["deflection_envelope_min"] = f.deflection_min;
  r.outputs["moment_envelope_max"] = f.moment_max;
  r.outputs["moment_envelope_min"] = f.moment_min;
  put(r, "M_sag_max", f.M_sag_max);
  put(r, "x_sag_max", f.x_sag_max);
  put(r, "M_hog_max", f.M_hog_max);
  put(r, "x_hog_max", f.x_hog_max);
  r.outputs["reaction_max"] = f.reaction_max;
  r.outputs["reaction_factor"] = f.reaction_factor;
  double dmax = 0;
  for (std::size_t i = 0; i < f.deflection_max.size(); ++i)
    dmax = std::max({dmax, std::abs(f.deflection_max[i]), std::abs(f.deflection_min[i])});
  put(r, "deflection_max", y_star ? dmax * *y_star : kNaN);
  std::vector<double> mid(s.Ym_span.size(), kNaN);
  if (y_star)
    for (std::size_t i = 0; i < mid.size(); ++i) mid[i] = s.Ym_span[i] * *y_star;
  r.outputs["deflection_midspan"] = mid;
  if (f.has_quasi_static) {  // FieldParts: absent when not asked
    put(r, "phi_dyn", f.phi_dyn);
    put(r, "phi_dyn_moment", f.phi_dyn_moment);
  }
  if (!f.has_deck_accel) return;
  // Deck acceleration: omega*^2 y* -> m/s^2 and g; NaN without the dimensional scale.
  const bool si = deck_accel.has_value() && !std::isnan(f.deck_accel_max);
  const double to_si = si ? *deck_accel : kNaN, to_g = si ? *deck_accel / kStandardGravity : kNaN;
  put(r, "deck_accel_max", f.deck_accel_max * to_si);
  put(r, "deck_accel_max_g", f.deck_accel_max * to_g);
  std::vector<double> acc(f.accel_midspan.size()), acc_g(acc.size());
  for (std::size_t i = 0; i < acc.size(); ++i) {
    acc[i] = f.accel_midspan[i] * to_si;
    acc_g[i] = f.accel_midspan[i] * to_g;
  }
  r.outputs["deck_accel_midspan"] = acc;
  r.outputs["deck_accel_midspan_g"] = acc_g;
  // At every station; |.| turns the -0 of a support (max(0, -0)) into 0, a magnitude.
  std::vector<double> env(f.accel_max.size()), env_g(env.size());
  for (std::size_t i = 0; i < env.size(); ++i) {
    env[i] = std::abs(f.accel_max[i]) * to_si;
    env_g[i] = std::abs(f.accel_max[i]) * to_g;
  }
  r.outputs["deck_accel_envelope"] = env;
  r.outputs["deck_accel_envelope_g"] = env_g;
  put(r, "x_deck_accel_max", f.x_deck_accel_max);
}

void put_partial(CaseResult& r, const PartialResult& s) {
  put_common(r, s);
  const std::size_t H = s.af.size();
  r.outputs["freq_ratio"] = s.has_vehicle ? s.freq_ratio : std::vector<double>(H, kNaN);
  r.outputs["rms_front"] = s.has_vehicle ? s.rms_front : std::vector<double>(H, kNaN);
  r.outputs["rms_rear"] = s.has_vehicle ? s.rms_rear : std::vector<double>(H, kNaN);
  put(r, "peak_accel_front", s.has_vehicle ? s.peak_accel_front : kNaN);
  put(r, "peak_accel_rear", s.has_vehicle ? s.peak_accel_rear : kNaN);
  const bool g = s.has_vehicle && s.has_mass_ratio;
  put(r, "peak_accel_front_g", g ? s.peak_accel_front_g : kNaN);
  put(r, "peak_accel_rear_g", g ? s.peak_accel_rear_g : kNaN);
  put(r, "force_variation", g ? s.force_variation : kNaN);
  if (s.has_piers) {  // the pier model (pier.h) in the partially coupled solver
    r.outputs["pier_motion_max"] = s.pier_motion_max;
    r.outputs["pier_motion_ratio"] = s.pier_motion_ratio;
    put(r, "pier_rms_change", s.has_vehicle ? s.pier_rms_change : kNaN);
  }
}

// Support reactions over the passage (with the field): reaction_support0 ... reaction_support<k>
// (supports 0..k, the `support` dimension's order), in W, against passage_s; from point-major
// (k+1) x n samples. Nothing without them (the field not asked).
void put_reaction_histories(CaseResult& r, const std::vector<double>& reactions, std::size_t n, int k) {
  const std::size_t J = static_cast<std::size_t>(k) + 1;
  if (n == 0 || reactions.size() != n * J) return;
  for (std::size_t j = 0; j < J; ++j) {
    std::vector<double> h(n);
    for (std::size_t i = 0; i < n; ++i) h[i] = reactions[i * J + j];
    r.histories["reaction_support" + std::to_string(j)] = std::move(h);
  }
}

void put_partial_histories(CaseResult& r, const PartialResult& s, int k) {
  r.histories["s"] = s.s;
  r.histories["Yof"] = s.Yof;
  r.histories["Yor"] = s.Yor;
  if (!s.accel_front.empty()) {
    r.histories["accel_front"] = s.accel_front;
    r.histories["accel_rear"] = s.accel_rear;
  }
  r.histories["passage_s"] = s.passage_s;
  const std::size_t n = s.passage_s.size();
  for (int i = 0; i < k; ++i)
    r.histories["midspan_deflection_span" + std::to_string(i + 1)] =
        std::vector<double>(s.midspan_deflection.begin() + static_cast<long>(i * n),
                            s.midspan_deflection.begin() + static_cast<long>((i + 1) * n));
  put_reaction_histories(r, s.passage_reactions, n, k);
}

// The pier model (pier.h) when pier_height is given: in the report's groups of this span.
std::optional<PierGroups> pier_model(const ParamSet& p) {
  const std::optional<double> height = find_number(p, "pier_height");
  if (!height) {
    for (const char* key : {"pier_area", "pier_E", "pier_density", "pier_damping", "pier_cap_weight"})
      if (find_number(p, key))
        throw ParamError(key, std::string(key) + " needs pier_height (which turns the pier model on)");
    return std::nullopt;
  }
  const SpanProperties span = span_properties(p);
  const std::optional<double> length = find_number(p, "span_length");
  if (!span.known || !length)
    throw ParamError("pier_height", "the pier model needs the span: give span_length and either "
                                    "EI + mass_per_length or height (with section, E, density)");
  PierParams pier;
  pier.height = *height;
  if (auto v = find_number(p, "pier_area")) pier.area = *v;
  if (auto v = find_number(p, "pier_E")) pier.E = *v;
  if (auto v = find_number(p, "pier_density")) pier.density = *v;
  if (auto v = find_number(p, "pier_damping")) pier.damping = *v;
  if (auto v = find_number(p, "pier_cap_weight")) pier.cap_mass = *v / kStandardGravity;
  try {
    return pier_groups(pier, span.EI, span.rho_a, *length);
  } catch (const std::invalid_argument& e) {
    throw ParamError("pier_height", e.what());
  }
}

CoupledProblem coupled_problem(const PartialProblem& q, const ParamSet& p, bool needs_vehicle = true) {
  if (needs_vehicle && !q.Omega)
    throw ParamError("Omega", "the fully coupled solver needs the vehicle frequency scale: give "
                              "Omega (or fv with the span's properties)");
  if (needs_vehicle && !q.M)
    throw ParamError("M", "the fully coupled solver needs the vehicle to span mass ratio: give M "
                          "(or weight with the span's mass per length)");
  CoupledProblem c;
  c.k = q.k;
  c.modes = q.modes;
  c.Vc = q.Vc;
  c.La = q.La;
  c.Lp = q.Lp;
  c.xi_m = q.xi_m;
  c.camber = q.camber;
  c.harmonics = q.harmonics;
  c.steps_per_span = q.steps_per_span;
  c.vehicle = q.vehicle;
  c.Omega = q.Omega;
  c.M = q.M;
  c.steady_tol = get_number(p, "steady_tol");
  c.max_crossings = get_int(p, "max_crossings");
  c.histories = q.histories;
  c.piers = pier_model(p);
  c.field = q.field;
  c.stations = q.stations;
  c.headway = q.headway;
  return c;
}

// A train (`train`, or `cars` + `car_spacing`) for the coupled solver (coupled.h, docs/coupled.md
// "Trains"): every car is the report's 2-D vehicle on its first and last load, so it must have
// exactly two loads of equal force and one pad length for the whole train. A car with a body
// (train file) brings its own groups (coupled_car, on the span's f* and mass); the others take the
// case's vehicle (K, Mu, Iv, xi_v, Omega; M scaled by the car's weight). The reference weight W
// (y*, P/W) is `weight` when given, else the first car's.
void set_coupled_train(CoupledProblem& c, const PartialProblem& q, const Train& train,
                       const ParamSet& p) {
  const double length = get_number(p, "span_length");  // the train keys need it (params.cpp)
  double W = 0;
  for (const TrainLoad& load : train.cars.front().loads) W += load.force;
  if (auto w = find_number(p, "weight")) W = *w;
  const SpanProperties span = span_properties(p);
  std::optional<double> pad;
  c.cars.clear();
  for (const Car& car : train.cars) {
    const std::string name = "car '" + car.name + "'";
    if (car.loads.size() != 2)
      throw ParamError("train", "solver coupled: " + name + " has " +
                                    std::to_string(car.loads.size()) +
                                    " loads; the coupled car is the report's 2-D vehicle on two "
                                    "suspensions (2 loads): use solver partial for axle trains");
    const TrainLoad& f = car.loads[0];
    const TrainLoad& r = car.loads[1];
    if (std::abs(f.force - r.force) > 1e-9 * std::max(f.force, r.force))
      throw ParamError("train", "solver coupled: " + name + " has unequal loads (" +
                                    std::to_string(f.force) + " N, " + std::to_string(r.force) +
                                    " N); the 2-D vehicle carries its weight equally on both");
    for (double lp : {f.pad_length, r.pad_length}) {
      if (!pad) pad = lp;
      if (std::abs(lp - *pad) > 1e-9 * std::max(1.0, *pad))
        throw ParamError("train", "solver coupled: every pad of the train must have one length "
                                  "(" + name + " has " + std::to_string(lp) + " m, another " +
                                  std::to_string(*pad) + " m)");
    }
    const double weight = (f.force + r.force) / W;
    CoupledCar cc;
    if (car.body) {
      if (!span.known)
        throw ParamError("train", "solver coupled: " + name + "'s body needs the span's EI and "
                                  "mass_per_length (or height) to be put in the report's groups");
      try {
        cc = coupled_car(*car.body, f.x, r.x - f.x, weight, length, span.rho_a * length,
                         span.first_frequency(length));
      } catch (const std::invalid_argument& e) {
        throw ParamError("train", name + ": " + e.what());
      }
    } else {
      if (!q.Omega || !q.M)
        throw ParamError(q.Omega ? "M" : "Omega",
                         "solver coupled: " + name + " has no body, so it is the case's vehicle: "
                         "give Omega and M (or fv and weight with the span's properties)");
      cc.offset = f.x / length;
      cc.La = (r.x - f.x) / length;
      cc.weight = weight;
      cc.vehicle = q.vehicle;
      cc.Omega = *q.Omega;
      cc.M = *q.M * weight;
    }
    c.cars.push_back(cc);
  }
  c.Lp = pad.value_or(0.0) / length;
  if (!c.M) {
    if (!span.known)
      throw ParamError("train", "solver coupled: the accelerations in g need the reference mass "
                                "ratio: give M, or weight with the span's mass_per_length");
    c.M = W / (kStandardGravity * span.rho_a * length);
  }
}

void put_coupled(CaseResult& r, const CoupledResult& s) {
  put_common(r, s);
  r.outputs["freq_ratio"] = s.freq_ratio;
  r.outputs["rms_front"] = s.rms_front;
  r.outputs["rms_rear"] = s.rms_rear;
  put(r, "peak_accel_front", s.peak_accel_front);
  put(r, "peak_accel_rear", s.peak_accel_rear);
  put(r, "peak_accel_front_g", s.peak_accel_front_g);
  put(r, "peak_accel_rear_g", s.peak_accel_rear_g);
  put(r, "force_variation", s.force_variation);
  put(r, "crossings", s.crossings);
  const bool piers = !s.pier_motion_max.empty();
  const std::vector<double> none(s.Ym_span.size() + 1, kNaN);  // supports 0..k
  r.outputs["pier_motion_max"] = piers ? s.pier_motion_max : none;
  r.outputs["pier_motion_ratio"] = piers ? s.pier_motion_ratio : none;
  put(r, "pier_rms_change", piers ? s.pier_rms_change : kNaN);
}

// Per-car outputs of a coupled train, car-major with `train_cars` rows (the layout of the
// partially coupled train, put_train; the cube's `car` dimension). Body accelerations are put in
// the leading car's omega_v^2 y* (x Omega_0^2 / Omega_c^2; 1 for identical cars), so that one
// acceleration scale turns every car's into m/s^2 and g.
void put_coupled_cars(CaseResult& r, const CoupledResult& s, const CoupledProblem& c) {
  put(r, "train_cars", static_cast<double>(s.cars.size()));
  auto per_car = [&](const char* name, auto&& get) {
    std::vector<double>& v = r.outputs[name];
    v.clear();
    for (std::size_t i = 0; i < s.cars.size(); ++i) {
      const std::vector<double> x = get(s.cars[i], i);
      v.insert(v.end(), x.begin(), x.end());
    }
  };
  auto to_leading = [&](std::size_t i) {
    const double o0 = c.cars.front().Omega, oc = c.cars[i].Omega;
    return oc == o0 ? 1.0 : (o0 * o0) / (oc * oc);
  };
  auto accel = [&](std::vector<double> v, std::size_t i) {
    const double f = to_leading(i);
    if (f != 1.0)
      for (double& x : v) x *= f;
    return v;
  };
  using CR = CarCoupledResult;
  per_car("af", [](const CR& x, std::size_t) { return x.af; });
  per_car("bf", [](const CR& x, std::size_t) { return x.bf; });
  per_car("ar", [](const CR& x, std::size_t) { return x.ar; });
  per_car("br", [](const CR& x, std::size_t) { return x.br; });
  per_car("Yof_max", [](const CR& x, std::size_t) { return std::vector<double>{x.Yof_max}; });
  per_car("Yor_max", [](const CR& x, std::size_t) { return std::vector<double>{x.Yor_max}; });
  per_car("rms_front", [&](const CR& x, std::size_t i) { return accel(x.rms_front, i); });
  per_car("rms_rear", [&](const CR& x, std::size_t i) { return accel(x.rms_rear, i); });
  per_car("peak_accel_front", [&](const CR& x, std::size_t i) { return accel({x.peak_accel_front}, i); });
  per_car("peak_accel_rear", [&](const CR& x, std::size_t i) { return accel({x.peak_accel_rear}, i); });
  per_car("peak_accel_front_g", [](const CR& x, std::size_t) { return std::vector<double>{x.peak_accel_front_g}; });
  per_car("peak_accel_rear_g", [](const CR& x, std::size_t) { return std::vector<double>{x.peak_accel_rear_g}; });
  per_car("force_variation", [](const CR& x, std::size_t) { return std::vector<double>{x.force_variation}; });
  double peak = 0;
  for (double v : r.outputs.at("peak_accel_front")) peak = std::max(peak, v);
  for (double v : r.outputs.at("peak_accel_rear")) peak = std::max(peak, v);
  put(r, "peak_accel_max", peak);
}

// The train outputs the coupled solver does not compute (NaN) and the resonance speeds f1 D / i
// (as run_train: EN 1991-2 6.4.6, D the median car spacing).
void put_train_extras(CaseResult& r, const ParamSet& p, const Train& train, int H) {
  put(r, "Ym_static", kNaN);
  put(r, "Mtm_static", kNaN);
  put(r, "deck_accel_ok", kNaN);
  std::vector<double> resonance(static_cast<std::size_t>(H), kNaN);
  double spacing = kNaN;
  if (train.cars.size() > 1) {
    std::vector<double> d;
    for (std::size_t c = 1; c < train.cars.size(); ++c)
      d.push_back(train.cars[c].loads.front().x - train.cars[c - 1].loads.front().x);
    std::sort(d.begin(), d.end());
    spacing = d.size() % 2 ? d[d.size() / 2] : 0.5 * (d[d.size() / 2 - 1] + d[d.size() / 2]);
  }
  const SpanProperties span = span_properties(p);
  if (const auto length = find_number(p, "span_length"); span.known && length && std::isfinite(spacing))
    for (int i = 1; i <= H; ++i)
      resonance[static_cast<std::size_t>(i - 1)] = span.first_frequency(*length) * spacing / i;
  r.outputs["resonance_speeds"] = resonance;
}

void put_coupled_histories(CaseResult& r, const CoupledResult& s) {
  r.histories["s"] = s.s;
  r.histories["Yof"] = s.Yof;
  r.histories["Yor"] = s.Yor;
  r.histories["accel_front"] = s.accel_front;
  r.histories["accel_rear"] = s.accel_rear;
  r.histories["force_front"] = s.force_front;
  r.histories["force_rear"] = s.force_rear;
  if (!s.passage_reactions.empty()) {
    r.histories["passage_s"] = s.passage_s;
    put_reaction_histories(r, s.passage_reactions, s.passage_s.size(), static_cast<int>(s.Ym_span.size()));
  }
}

// The scales that turn the nondimensional response into SI, as far as the case fixes them.
struct Scales {
  std::optional<double> accel;  // m/s^2 per omega_v^2 y*: 2 M g / Omega^2 (needs M, Omega)
  std::optional<double> y_star;  // m (needs W, l_s, EI)
  std::optional<double> moment;  // N m per 2 W l_s / pi^2 (needs W, l_s)
  std::optional<double> fv;      // Hz (fv, or f* / Omega)
  std::optional<double> deck_accel;  // m/s^2 per omega*^2 y*: (2 pi f*)^2 y* (needs W, l_s, EI, rho a)
};

Scales scales_of(const PartialProblem& q, const ParamSet& p) {
  Scales sc;
  if (q.M && q.Omega) sc.accel = 2.0 * *q.M * kStandardGravity / (*q.Omega * *q.Omega);
  const SpanProperties span = span_properties(p);
  const std::optional<double> length = find_number(p, "span_length");
  std::optional<double> weight = find_number(p, "weight");
  if (!weight && q.M && span.known && length) weight = *q.M * kStandardGravity * span.rho_a * *length;
  if (weight && length) {
    sc.moment = 2.0 * *weight * *length / (kPi * kPi);
    if (span.known) {
      sc.y_star = 2.0 * *weight * std::pow(*length, 3) / (std::pow(kPi, 4) * span.EI);
      const double omega_star = 2.0 * kPi * span.first_frequency(*length);
      sc.deck_accel = omega_star * omega_star * *sc.y_star;
    }
  }
  if (auto fv = find_number(p, "fv")) sc.fv = *fv;
  else if (q.Omega && span.known && length) sc.fv = span.first_frequency(*length) / *q.Omega;
  return sc;
}

bool comfort_asked(const ParamSet& p) { return p.count("comfort") > 0 || p.count("comfort_scale") > 0; }

// Throws a ParamError naming what is missing when comfort is asked but cannot be evaluated.
void require_comfort_inputs(const Scales& sc) {
  if (!sc.accel)
    throw ParamError("comfort", "comfort needs the accelerations in m/s^2: give M and Omega, or "
                                "weight and fv with the span (span_length and EI + "
                                "mass_per_length or height)");
  if (!sc.fv)
    throw ParamError("comfort", "comfort needs the harmonics' frequencies in Hz: give fv, or Omega "
                                "with the span (span_length and EI + mass_per_length or height)");
}

// The random irregularity of the case (irregularity key) with the dimensional vehicle it needs.
struct RandomPart {
  IrregularitySpec spec;
  RandomVehicle vehicle;
  RandomResponse response;
};

std::optional<IrregularitySpec> irregularity_of(const ParamSet& p) {
  const auto it = p.find("irregularity");
  if (it == p.end()) return std::nullopt;
  try {
    return irregularity_from_text(std::get<std::string>(it->second));
  } catch (const std::invalid_argument& e) {
    throw ParamError("irregularity", e.what());
  }
}

std::optional<RandomPart> random_part(const PartialProblem& q, const ParamSet& p, const Scales& sc) {
  std::optional<IrregularitySpec> spec = irregularity_of(p);
  if (!spec) return std::nullopt;
  RandomPart part{*spec, {}, {}};
  RandomVehicle& v = part.vehicle;
  v.vehicle = q.vehicle;
  if (!sc.fv)
    throw ParamError("irregularity", "irregularity: the random part needs the suspension frequency "
                                     "in Hz: give fv, or Omega with the span (span_length and EI + "
                                     "mass_per_length or height)");
  v.fv = *sc.fv;
  const SpanProperties span = span_properties(p);
  const std::optional<double> length = find_number(p, "span_length");
  if (auto speed = find_number(p, "speed")) v.speed = *speed;
  else if (span.known && length) v.speed = q.Vc * *length * span.first_frequency(*length);
  else
    throw ParamError("irregularity", "irregularity: the random part needs the speed in m/s: give "
                                     "speed, or Vc with span_length and the span's EI + "
                                     "mass_per_length or height");
  if (auto a = find_number(p, "attachment_length")) v.l_a = *a;
  else if (q.La == 0) v.l_a = 0;
  else if (length) v.l_a = q.La * *length;
  else
    throw ParamError("irregularity", "irregularity: the random part needs the pad distance in m: "
                                     "give attachment_length, or La with span_length");
  try {
    part.response = random_response(v, part.spec.psd);
  } catch (const std::invalid_argument& e) {
    throw ParamError("irregularity", std::string("irregularity: ") + e.what());
  }
  return part;
}

// The random outputs and the totals (periodic harmonics and random part uncorrelated: added in
// power); NaN without the irregularity key.
void put_random(CaseResult& r, const std::optional<RandomPart>& part) {
  const char* names[] = {"profile_rms", "rms_front_random", "rms_rear_random", "rms_front_random_wk",
                         "rms_rear_random_wk", "rms_front_total", "rms_rear_total",
                         "rms_front_total_wk", "rms_rear_total_wk", "sperling_front", "sperling_rear"};
  if (!part) {
    for (const char* n : names) put(r, n, kNaN);
    return;
  }
  const RandomResponse& rr = part->response;
  put(r, "profile_rms", rr.profile_rms);
  put(r, "rms_front_random", rr.rms_front);
  put(r, "rms_rear_random", rr.rms_rear);
  put(r, "rms_front_random_wk", rr.rms_front_wk);
  put(r, "rms_rear_random_wk", rr.rms_rear_wk);
  const std::vector<double>& f = r.outputs.at("freq_hz");
  auto total = [&](const char* harmonics, double random, bool weighted) {
    double power = random * random;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double a = r.outputs.at(harmonics)[i] * (weighted ? wk_weight(f[i]) : 1.0);
      power += a * a;  // NaN without the acceleration scale: the total is then not computed
    }
    return std::sqrt(power);
  };
  put(r, "rms_front_total", total("rms_front_ms2", rr.rms_front, false));
  put(r, "rms_rear_total", total("rms_rear_ms2", rr.rms_rear, false));
  put(r, "rms_front_total_wk", total("rms_front_ms2", rr.rms_front_wk, true));
  put(r, "rms_rear_total_wk", total("rms_rear_ms2", rr.rms_rear_wk, true));
  // Sperling W_z of the whole spectrum: each harmonic a line of mean square a_rms^2, weighted by
  // B_s(f)^2, added to the B_s-weighted random integral (docs/irregularity.md).
  auto sperling = [&](const char* harmonics, double random_power) {
    double power = random_power;
    for (std::size_t i = 0; i < f.size(); ++i) {
      const double a = r.outputs.at(harmonics)[i] * sperling_weight(f[i]);
      power += a * a;  // NaN without the acceleration scale
    }
    return sperling_index(power);
  };
  put(r, "sperling_front", sperling("rms_front_ms2", rr.sperling_power_front));
  put(r, "sperling_rear", sperling("rms_rear_ms2", rr.sperling_power_rear));
}

// The random part's one-sided acceleration PSD [(m/s^2)^2/Hz] on 400 frequencies (log spaced over
// the band) as histories, for plots (scripts/plot_irregularity.py): psd_f_hz, psd_front,
// psd_rear, psd_front_wk, psd_rear_wk.
void put_random_psd(CaseResult& r, const RandomPart& part) {
  const RandomVehicle& v = part.vehicle;
  const double f_lo = v.speed * part.spec.psd.Omega_min() / (2 * kPi);
  const double f_hi = v.speed * part.spec.psd.Omega_max() / (2 * kPi);
  const int n = 400;
  std::vector<double> f(n), pf(n), pr(n), pfw(n), prw(n);
  for (int i = 0; i < n; ++i) {
    f[i] = f_lo * std::pow(f_hi / f_lo, i / static_cast<double>(n - 1));
    pf[i] = acceleration_psd(v, part.spec.psd, true, f[i], false);
    pr[i] = acceleration_psd(v, part.spec.psd, false, f[i], false);
    pfw[i] = acceleration_psd(v, part.spec.psd, true, f[i], true);
    prw[i] = acceleration_psd(v, part.spec.psd, false, f[i], true);
  }
  r.histories["psd_f_hz"] = f;
  r.histories["psd_front"] = pf;
  r.histories["psd_rear"] = pr;
  r.histories["psd_front_wk"] = pfw;
  r.histories["psd_rear_wk"] = prw;
}

// comfort_measure total: the specification's levels are rms in one-octave bands (seed Fig. 4.1);
// each harmonic with the random power in its band [f_i / sqrt 2, f_i sqrt 2] added, and the
// random part alone in the octaves 0.5 ... 64 Hz; total_wk: the W_k-weighted total rms against the specification's
// lowest level over 0.5 ... 80 Hz (its plateau). Returns {ratio, limiting harmonic (0: a band
// not centred on a harmonic), limiting frequency}.
struct Verdict {
  double ratio = 0;
  int harmonic = 0;
  double frequency = kNaN;
};

Verdict total_verdict(const CaseResult& r, const ComfortSpec& spec, const std::optional<RandomPart>& part,
                      bool weighted) {
  Verdict v;
  if (weighted) {
    double lowest = std::numeric_limits<double>::infinity();
    for (int i = 0; i <= 200; ++i) {
      const double f = 0.5 * std::pow(160.0, i / 200.0);
      const double level = spec.permissible_rms(f);
      if (level < lowest) {
        lowest = level;
        v.frequency = f;
      }
    }
    v.ratio = std::max(r.outputs.at("rms_front_total_wk")[0], r.outputs.at("rms_rear_total_wk")[0]);
    if (!part) {  // no random part: the harmonics alone, weighted
      double pf = 0, pr = 0;
      const std::vector<double>& f = r.outputs.at("freq_hz");
      for (std::size_t i = 0; i < f.size(); ++i) {
        const double w = wk_weight(f[i]);
        pf += std::pow(r.outputs.at("rms_front_ms2")[i] * w, 2);
        pr += std::pow(r.outputs.at("rms_rear_ms2")[i] * w, 2);
      }
      v.ratio = std::sqrt(std::max(pf, pr));
    }
    v.ratio /= lowest;
    return v;
  }
  // Each harmonic with the random power in its octave band (the design study's rule with
  // comfort_measure total, design.cpp demand_of), then the random part alone in the octaves.
  const std::vector<double>& f = r.outputs.at("freq_hz");
  std::vector<double> centres = f;
  for (int n = -1; n <= 6; ++n) centres.push_back(std::ldexp(1.0, n));
  for (std::size_t c = 0; c < centres.size(); ++c) {
    const double fc = centres[c], lo = fc / std::sqrt(2.0), hi = fc * std::sqrt(2.0);
    const bool harmonic = c < f.size();
    if (!harmonic && !part) continue;
    double worst = 0;
    for (int side = 0; side < 2; ++side) {
      const std::vector<double>& a = r.outputs.at(side == 0 ? "rms_front_ms2" : "rms_rear_ms2");
      double power = harmonic ? a[c] * a[c] : 0.0;
      if (part) power += random_band_power(part->vehicle, part->spec.psd, side == 0, lo, hi);
      worst = std::max(worst, std::sqrt(power));
    }
    const double ratio = worst / spec.permissible_rms(fc);
    if (ratio > v.ratio) {
      v.ratio = ratio;
      v.harmonic = harmonic ? static_cast<int>(c) + 1 : 0;
      v.frequency = fc;
    }
  }
  return v;
}

// Dimensional companions and the comfort verdict, from the nondimensional outputs in r. A train
// (cars > 0) has per-car vehicle outputs (car-major, `cars` rows of the harmonics): the verdict is
// the worst car's, and limiting_car names it.
void put_dimensional(CaseResult& r, const Scales& sc, const ParamSet& p, std::size_t cars = 0,
                     const std::optional<RandomPart>& part = std::nullopt) {
  auto scaled = [&](const std::string& from, const std::optional<double>& by) {
    std::vector<double> v = r.outputs.at(from);
    for (double& x : v) x = by ? x * *by : kNaN;
    return v;
  };
  r.outputs["Ym_m"] = scaled("Ym", sc.y_star);
  r.outputs["Mtm_Nm"] = scaled("Mtm", sc.moment);
  put(r, "y_star", sc.y_star ? *sc.y_star : kNaN);
  std::optional<double> in_g;
  if (sc.accel) in_g = *sc.accel / kStandardGravity;
  r.outputs["rms_front_ms2"] = scaled("rms_front", sc.accel);
  r.outputs["rms_rear_ms2"] = scaled("rms_rear", sc.accel);
  r.outputs["rms_front_g"] = scaled("rms_front", in_g);
  r.outputs["rms_rear_g"] = scaled("rms_rear", in_g);
  r.outputs["peak_accel_front_ms2"] = scaled("peak_accel_front", sc.accel);
  r.outputs["peak_accel_rear_ms2"] = scaled("peak_accel_rear", sc.accel);
  r.outputs["freq_hz"] = scaled("freq_ratio", sc.fv);
  put_random(r, part);

  const std::size_t rows = cars > 0 ? cars : 1;
  const std::size_t H = r.outputs.at("rms_front").size() / rows;
  if (cars > 0) put(r, "limiting_car", kNaN);
  if (!comfort_asked(p)) {
    r.outputs["permissible_rms"] = std::vector<double>(H, kNaN);
    for (const char* name : {"comfort_ratio", "limiting_harmonic", "limiting_frequency", "comfort_ok"})
      put(r, name, kNaN);
    return;
  }
  require_comfort_inputs(sc);
  ComfortSpec spec;
  try {
    const auto it = p.find("comfort");
    spec = comfort_from_text(it == p.end() ? std::string("dot-tlv-1975")
                                           : std::get<std::string>(it->second),
                             find_number(p, "comfort_scale").value_or(1.0));
  } catch (const std::invalid_argument& e) {
    throw ParamError("comfort", e.what());
  }
  const auto measure_it = p.find("comfort_measure");
  const std::string measure =
      measure_it == p.end() ? std::string("harmonic") : std::get<std::string>(measure_it->second);
  if (measure != "harmonic") {
    const Verdict v = total_verdict(r, spec, part, measure == "total_wk");
    if (std::isnan(v.ratio))
      throw std::runtime_error("comfort: the total rms acceleration is not defined");
    std::vector<double> allowed(H, kNaN);
    const std::vector<double>& f = r.outputs.at("freq_hz");
    for (std::size_t i = 0; i < H; ++i) allowed[i] = spec.permissible_rms(f[i]);
    r.outputs["permissible_rms"] = allowed;
    put(r, "comfort_ratio", v.ratio);
    put(r, "limiting_harmonic", v.harmonic);
    put(r, "limiting_frequency", v.frequency);
    put(r, "comfort_ok", v.ratio <= 1.0 + 1e-9 ? 1.0 : 0.0);
    return;
  }
  // The design study's rule (design.cpp demand_of): the larger of front and rear rms of each
  // harmonic over the level permissible at its frequency; the largest ratio decides.
  const std::vector<double>& f = r.outputs.at("freq_hz");
  const std::vector<double>& front = r.outputs.at("rms_front_ms2");
  const std::vector<double>& rear = r.outputs.at("rms_rear_ms2");
  std::vector<double> allowed(H, kNaN);
  double worst = 0;
  int limiting = 0;
  std::size_t limiting_row = 0;
  for (std::size_t i = 0; i < H; ++i) allowed[i] = spec.permissible_rms(f[i]);
  for (std::size_t c = 0; c < rows; ++c)
    for (std::size_t i = 0; i < H; ++i) {
      const double ratio = std::max(front[c * H + i], rear[c * H + i]) / allowed[i];
      if (std::isnan(ratio))
        throw std::runtime_error("comfort: the rms acceleration of harmonic " + std::to_string(i + 1) +
                                 (cars > 0 ? " of car " + std::to_string(c + 1) : std::string()) +
                                 " is not defined" +
                                 (cars > 0 ? " (the car has no vehicle body: axle loads)" : ""));
      if (ratio > worst) {
        worst = ratio;
        limiting = static_cast<int>(i) + 1;
        limiting_row = c;
      }
    }
  if (cars > 0) put(r, "limiting_car", limiting > 0 ? static_cast<double>(limiting_row + 1) : kNaN);
  r.outputs["permissible_rms"] = allowed;
  put(r, "comfort_ratio", worst);
  put(r, "limiting_harmonic", limiting);
  put(r, "limiting_frequency", limiting > 0 ? f[static_cast<std::size_t>(limiting - 1)] : kNaN);
  // A guideway designed to the limit (design study comfort_ratio 1 to rounding) passes its check.
  put(r, "comfort_ok", worst <= 1.0 + 1e-9 ? 1.0 : 0.0);
}

// The field along the unit and the SI companions, on one set of scales (y* once).
template <class Result>
void put_scaled(CaseResult& r, const Result& s, const PartialProblem& q, const ParamSet& p,
                std::size_t cars = 0) {
  const Scales sc = scales_of(q, p);
  put_field(r, s, sc.y_star, sc.deck_accel);
  std::optional<RandomPart> part;
  if (cars == 0) part = random_part(q, p, sc);
  else if (p.count("irregularity"))
    throw ParamError("irregularity", "irregularity: the random part is computed for the single "
                                     "vehicle only, not yet for trains (remove irregularity or the train)");
  put_dimensional(r, sc, p, cars, part);
  if (q.histories && part) put_random_psd(r, *part);
}

// Largest change of an rms harmonic (front or rear) between two runs, against the largest one.
double rms_change(const CoupledResult& a, const CoupledResult& b) {
  double change = 0, scale = 0;
  for (std::size_t i = 0; i < b.rms_front.size(); ++i) {
    change = std::max({change, std::abs(a.rms_front[i] - b.rms_front[i]),
                       std::abs(a.rms_rear[i] - b.rms_rear[i])});
    scale = std::max({scale, b.rms_front[i], b.rms_rear[i]});
  }
  return scale > 0 ? change / scale : 0.0;
}

CaseResult run_coupled(const PartialProblem& q, const ParamSet& p) {
  std::optional<Train> train;
  try {
    train = train_of_case(p);
  } catch (const std::invalid_argument& e) {
    throw ParamError(p.count("train") ? "train" : "cars", e.what());
  }
  CoupledProblem c = coupled_problem(q, p, !train);
  if (train) set_coupled_train(c, q, *train, p);
  if (auto fb = find_number(p, "pier_feedback"); fb && *fb != 0) {
    if (!c.piers) throw ParamError("pier_feedback", "pier_feedback needs the pier model: give pier_height");
    c.pier_feedback = true;
  }
  const std::optional<IrregularitySpec> irr = irregularity_of(p);
  const Scales scales = scales_of(q, p);
  ProfileRealisation realisation;
  if (irr && !irr->psd.zero()) {
    // issue 15: the seeded realisation of the spectrum on the guideway the pads sense, in y* at
    // the chain position X (spans).
    const std::optional<double> length = find_number(p, "span_length");
    if (!scales.y_star || !length)
      throw ParamError("irregularity", "irregularity with solver coupled needs y* and the span "
                                       "length to place the realised profile: give weight (or M), "
                                       "span_length and EI + mass_per_length or height");
    realisation = realise_profile(irr->psd, irr->components, irr->seed);
    const double ls = *length, ys = *scales.y_star;
    c.profile = [&realisation, ls, ys](double X) { return realisation(X * ls) / ys; };
  }
  CoupledResult s = solve_coupled(c);
  c.profile = nullptr;  // the realisation is local to this function
  if (c.pier_feedback) {  // with against without the piers: the vehicle's rms change
    CoupledProblem rigid = c;
    rigid.piers.reset();
    rigid.pier_feedback = false;
    rigid.histories = false;
    s.pier_rms_change = rms_change(s, solve_coupled(rigid));
  }
  CaseResult r;
  put_coupled(r, s);
  PartialProblem scaled = q;  // a train's scales: its reference M, the leading car's Omega
  if (train) {
    scaled.M = c.M;
    scaled.Omega = c.cars.front().Omega;
    put_coupled_cars(r, s, c);
    put_train_extras(r, p, *train, q.harmonic_count());
  }
  put_scaled(r, s, scaled, p, train ? s.cars.size() : 0);
  if (train) {
    const Scales sc = scales_of(scaled, p);
    put(r, "peak_accel_max_ms2", sc.accel ? r.outputs.at("peak_accel_max")[0] * *sc.accel : kNaN);
  }
  if (q.histories) put_coupled_histories(r, s);
  const bool record = s.record_samples > 0 && scales.accel;
  put(r, "rms_front_record", record ? s.record_rms_front * *scales.accel : kNaN);
  put(r, "rms_rear_record", record ? s.record_rms_rear * *scales.accel : kNaN);
  if (record) {  // the record is the periodic and random motion together: the total itself
    put(r, "rms_front_total", r.outputs.at("rms_front_record")[0]);
    put(r, "rms_rear_total", r.outputs.at("rms_rear_record")[0]);
    put(r, "rms_front_total_wk", kNaN);  // the record's harmonics are not the periodic part
    put(r, "rms_rear_total_wk", kNaN);
    put(r, "sperling_front", kNaN);  // likewise: W_z needs the periodic lines apart
    put(r, "sperling_rear", kNaN);
  }
  r.solver_used = "coupled";
  return r;
}

CaseResult run_partial(const PartialProblem& q, const ParamSet& p) {
  const PartialResult s = solve_partial(q);
  CaseResult r;
  put_partial(r, s);
  put_scaled(r, s, q, p);
  if (q.histories) put_partial_histories(r, s, q.k);
  r.solver_used = "partial";
  return r;
}

// solver auto: the partially coupled result, kept when its estimated distance from the fully
// coupled one (one force-feedback correction, partial_error.h) is within auto_tolerance on every
// comfort output, else the coupled run. Both record the estimate.
CaseResult run_auto(const PartialProblem& q, const ParamSet& p) {
  if (!q.M || !q.Omega)
    throw ParamError(q.M ? "Omega" : "M",
                     "solver auto estimates the partial model's error from the suspension forces, "
                     "which needs the vehicle frequency scale and mass ratio: give Omega and M (or "
                     "fv and weight with the span's properties)");
  PartialProblem with_histories = q;
  with_histories.histories = true;  // the estimate's input
  const BeamModes modes(q.k, q.mode_count());
  const PartialResult s = solve_partial(modes, with_histories);
  const double estimate = estimate_partial_error(modes, with_histories, s).estimate;
  CaseResult r;
  if (estimate > get_number(p, "auto_tolerance")) {
    r = run_coupled(q, p);
  } else {
    put_partial(r, s);
    put_scaled(r, s, q, p);
    if (q.histories) put_partial_histories(r, s, q.k);
    r.solver_used = "partial";
  }
  put(r, "partial_error_estimate", estimate);
  return r;
}

// ---- Trains (issue 13): the partially coupled solver for any set of loads (train_passage.h). ----

bool has_train(const ParamSet& p) {
  return p.count("train") > 0 || p.count("cars") > 0 || p.count("car_spacing") > 0;
}

struct TrainSetup {
  std::vector<SpanUnitLoad> loads;
  std::vector<TrainCar> cars;
  std::optional<double> weight;  // the reference weight W (N) when it is not the job's `weight`
  double spacing = kNaN;         // D (m): the train's car spacing, for the resonance speeds
};

// `cars: N` (+ car_spacing): N of the report's vehicle, two pads P = 1/2 of its weight W each, La
// apart; W is the reference weight, so one car is exactly the single-vehicle case.
// `train: HSLM-A1..A10 | HSLM-B`: EN 1991-2 axle trains (train.h), no vehicle bodies; reference
// weight the job's `weight` if given, else the heaviest car's.
TrainSetup train_setup(const PartialProblem& q, const ParamSet& p) {
  TrainSetup t;
  const std::optional<double> length = find_number(p, "span_length");
  if (p.count("train") > 0) {
    Train train;
    try {
      train = *train_of_case(p);  // train_input.h: built in, HSLM-B (N, d) or a file
      train.validate();
    } catch (const std::invalid_argument& e) {
      throw ParamError("train", e.what());
    }
    if (!length) throw ParamError("train", "a train (positions in m) needs span_length");
    const double span_m = *length;
    double heaviest = 0;
    for (const Car& c : train.cars) {
      double w = 0;
      for (const TrainLoad& l : c.loads) w += l.force;
      heaviest = std::max(heaviest, w);
    }
    const double W = find_number(p, "weight").value_or(heaviest);
    if (!find_number(p, "weight")) t.weight = W;
    for (const Car& c : train.cars) {
      t.cars.push_back({static_cast<int>(t.loads.size()), static_cast<int>(c.loads.size()), false});
      for (const TrainLoad& l : c.loads) t.loads.push_back({l.x / span_m, l.force / W, l.pad_length / span_m});
    }
    t.spacing = regular_spacing(train).value_or(kNaN);  // eurocode.h: HSLM-A D, HSLM-B d
    return t;
  }
  const int n = p.count("cars") ? get_int(p, "cars") : 1;
  if (n < 1) throw ParamError("cars", "cars must be >= 1, got " + std::to_string(n));
  double S = 0;  // spans, front pad to front pad
  if (n > 1 || p.count("car_spacing")) {
    const std::optional<double> spacing = find_number(p, "car_spacing");
    if (!spacing) throw ParamError("cars", "cars: " + std::to_string(n) + " needs car_spacing (front pad to front pad)");
    if (!length) throw ParamError("car_spacing", "car_spacing (a distance) needs span_length");
    S = *spacing / *length;
    t.spacing = *spacing;
    if (!(S > q.La + q.Lp))
      throw ParamError("car_spacing", "car_spacing must exceed the car's attachment length plus its "
                                      "pad length (cars must not overlap), got " +
                                          std::to_string(S) + " spans against La + Lp = " +
                                          std::to_string(q.La + q.Lp));
  }
  for (int c = 0; c < n; ++c) {
    t.cars.push_back({2 * c, 2, true});
    t.loads.push_back({c * S, 0.5, q.Lp});
    t.loads.push_back({c * S + q.La, 0.5, q.Lp});
  }
  return t;
}

TrainPassageProblem train_problem(const PartialProblem& q, TrainSetup&& t) {
  TrainPassageProblem tp;
  tp.k = q.k;
  tp.modes = q.modes;
  tp.Vc = q.Vc;
  tp.xi_m = q.xi_m;
  tp.camber = q.camber;
  tp.harmonics = q.harmonics;
  tp.steps_per_span = q.steps_per_span;
  tp.loads = std::move(t.loads);
  tp.cars = std::move(t.cars);
  tp.vehicle = q.vehicle;
  tp.Omega = q.Omega;
  tp.M = q.M;
  tp.headway = q.headway;
  tp.field = q.field;
  tp.stations = q.stations;
  return tp;
}

// Per-car outputs, car-major (train_cars rows); NaN rows for cars without a vehicle body.
void put_train(CaseResult& r, const TrainPassageResult& s, int H) {
  put(r, "Ym", s.Ym);
  put(r, "Mtm", s.Mtm);
  put(r, "Ym_passage", s.Ym_passage);
  put(r, "Mtm_passage", s.Mtm_passage);
  r.outputs["Ym_span"] = s.Ym_span;
  r.outputs["Mtm_span"] = s.Mtm_span;
  put(r, "train_cars", static_cast<double>(s.cars.size()));
  auto per_car = [&](const char* name, auto&& get) {
    std::vector<double>& v = r.outputs[name];
    v.clear();
    for (const TrainCarResult& c : s.cars) {
      const std::vector<double> x = get(c);
      v.insert(v.end(), x.begin(), x.end());
    }
  };
  const std::vector<double> none(static_cast<std::size_t>(H), kNaN);
  per_car("af", [](const TrainCarResult& c) { return c.af; });
  per_car("bf", [](const TrainCarResult& c) { return c.bf; });
  per_car("ar", [](const TrainCarResult& c) { return c.ar; });
  per_car("br", [](const TrainCarResult& c) { return c.br; });
  per_car("Yof_max", [](const TrainCarResult& c) { return std::vector<double>{c.Yof_max}; });
  per_car("Yor_max", [](const TrainCarResult& c) { return std::vector<double>{c.Yor_max}; });
  per_car("rms_front", [&](const TrainCarResult& c) { return c.has_vehicle ? c.rms_front : none; });
  per_car("rms_rear", [&](const TrainCarResult& c) { return c.has_vehicle ? c.rms_rear : none; });
  auto scalar = [&](const char* name, bool needs_g, double TrainCarResult::*field) {
    per_car(name, [&](const TrainCarResult& c) {
      const bool ok = c.has_vehicle && (!needs_g || s.has_mass_ratio);
      return std::vector<double>{ok ? c.*field : kNaN};
    });
  };
  scalar("peak_accel_front", false, &TrainCarResult::peak_accel_front);
  scalar("peak_accel_rear", false, &TrainCarResult::peak_accel_rear);
  scalar("peak_accel_front_g", true, &TrainCarResult::peak_accel_front_g);
  scalar("peak_accel_rear_g", true, &TrainCarResult::peak_accel_rear_g);
  scalar("force_variation", true, &TrainCarResult::force_variation);
  r.outputs["freq_ratio"] = s.freq_ratio.empty() ? none : s.freq_ratio;
  double peak = kNaN;
  for (const TrainCarResult& c : s.cars)
    if (c.has_vehicle) peak = std::isnan(peak) ? std::max(c.peak_accel_front, c.peak_accel_rear)
                                               : std::max({peak, c.peak_accel_front, c.peak_accel_rear});
  put(r, "peak_accel_max", peak);
}

CaseResult run_train(const PartialProblem& q, const ParamSet& p) {
  if (q.frame == FourierFrame::RearPad)
    throw ParamError("frame", "frame: rear is not available for trains (each car's Fourier series "
                              "is in the frame of its first load)");
  TrainSetup setup = train_setup(q, p);
  ParamSet scaled = p;  // the reference weight fixes y* and the moment scale
  if (setup.weight) scaled["weight"] = *setup.weight;
  const double spacing = setup.spacing;
  const TrainPassageProblem tp = train_problem(q, std::move(setup));
  const TrainPassageResult s = solve_train_passage(tp);
  CaseResult r;
  const int H = tp.harmonic_count();
  put_train(r, s, H);
  const Scales sc = scales_of(q, scaled);
  put_scaled(r, s, q, scaled, s.cars.size());
  put(r, "peak_accel_max_ms2", sc.accel ? r.outputs.at("peak_accel_max")[0] * *sc.accel : kNaN);
  // Resonance speeds f1 D / i (EN 1991-2 6.4.6; f1 = f* of the unit's first mode).
  std::vector<double> resonance(static_cast<std::size_t>(H), kNaN);
  const SpanProperties span = span_properties(p);
  if (const auto length = find_number(p, "span_length"); span.known && length && std::isfinite(spacing))
    for (int i = 1; i <= H; ++i) resonance[static_cast<std::size_t>(i - 1)] = span.first_frequency(*length) * spacing / i;
  r.outputs["resonance_speeds"] = resonance;
  // EN 1990 A2.4.4.2.1 (eurocode.h): deck_accel_limit, 3.5 m/s^2 (ballasted) when not given.
  const double limit = find_number(p, "deck_accel_limit").value_or(kDeckAccelBallasted);
  const double deck_accel = r.outputs.at("deck_accel_max")[0];  // NaN without the SI scale
  put(r, "deck_accel_ok", std::isnan(deck_accel) ? kNaN : static_cast<double>(deck_accel_verdict(deck_accel, limit)));
  r.solver_used = "partial";
  return r;
}

// The outputs that need the field along the unit (modal_field.h): without one of them among the
// requested outputs the field is not computed (its outputs are then absent from the case). Of the
// field, the envelopes and reactions are always computed with it; the quasi-static response only
// for phi_dyn / phi_dyn_moment and the deck acceleration only for the deck_accel_* outputs
// (FieldParts; the partially coupled solver for one vehicle; trains and the coupled solver compute
// every part). No output list: everything.
const std::set<std::string, std::less<>>& quasi_static_outputs() {
  static const std::set<std::string, std::less<>> names{"phi_dyn", "phi_dyn_moment"};
  return names;
}
const std::set<std::string, std::less<>>& deck_accel_outputs() {
  static const std::set<std::string, std::less<>> names{
      "deck_accel_max",    "deck_accel_midspan",  "deck_accel_max_g",      "deck_accel_midspan_g",
      "x_deck_accel_max",  "deck_accel_envelope", "deck_accel_envelope_g", "deck_accel_ok"};
  return names;
}

bool field_asked(const CaseSpec& spec) {
  static const std::set<std::string, std::less<>> field_outputs{
      "x_station", "deflection_envelope_max", "deflection_envelope_min", "moment_envelope_max",
      "moment_envelope_min", "M_sag_max", "x_sag_max", "M_hog_max", "x_hog_max", "reaction_max",
      "reaction_factor", "deflection_max", "deflection_midspan"};
  if (spec.outputs.empty()) return true;
  for (const std::string& name : spec.outputs)
    if (field_outputs.count(name) > 0 || quasi_static_outputs().count(name) > 0 ||
        deck_accel_outputs().count(name) > 0)
      return true;
  return false;
}

FieldParts field_parts_asked(const CaseSpec& spec) {
  FieldParts parts;
  if (spec.outputs.empty()) return parts;
  auto any_of = [&](const std::set<std::string, std::less<>>& names) {
    for (const std::string& name : spec.outputs)
      if (names.count(name) > 0) return true;
    return false;
  };
  parts.quasi_static = any_of(quasi_static_outputs());
  parts.deck_accel = any_of(deck_accel_outputs());
  return parts;
}

// modes_up_to: the mode count by frequency (EN 1990 A2 / EN 1991-2 6.4.6.3.3): every mode up to
// max(modes_up_to, 1.5 f1, f3). Needs f* in Hz: from the span (span_length with EI +
// mass_per_length or height); a nondimensional case has no frequency scale.
void apply_mode_cutoff(const CaseSpec& spec, const ParamSet& p, PartialProblem& q) {
  const std::optional<double> cutoff = find_number(p, "modes_up_to");
  if (!cutoff) return;
  if (spec.params.count("modes") > 0)
    throw ParamError("modes_up_to", "give modes or modes_up_to, not both (modes_up_to sets the "
                                    "number of modes by frequency)");
  const SpanProperties span = span_properties(p);
  const std::optional<double> length = find_number(p, "span_length");
  std::optional<double> fstar;
  if (span.known && length) fstar = span.first_frequency(*length);
  if (!fstar)
    throw ParamError("modes_up_to", "modes_up_to needs the span's first frequency in Hz: give "
                                    "span_length with EI + mass_per_length or height (section, E, "
                                    "density)");
  try {
    q.modes = modes_for_cutoff(q.k, *cutoff / *fstar, 50 * q.k);
  } catch (const std::invalid_argument& e) {
    throw ParamError("modes_up_to", std::string(e.what()) + " (f* = " + std::to_string(*fstar) +
                                        " Hz; at most 50 modes per span)");
  }
}

// The response study, by solver: trains (issue 13) run train_passage.h (solver partial) or the
// coupled cars (coupled.h, run_coupled); solver auto has no train estimate yet.
CaseResult solve_response(const CaseSpec& spec, const ParamSet& p, PartialProblem& q) {
  if (has_train(p)) {
    if (spec.solver == "coupled") {
      CaseResult r = run_coupled(q, p);
      put(r, "partial_error_estimate", kNaN);
      return r;
    }
    if (spec.solver != "partial")
      throw ParamError("solver", "a train runs with solver partial or coupled, got solver " +
                                     spec.solver);
    return run_train(q, p);
  }
  if (comfort_asked(p)) require_comfort_inputs(scales_of(q, p));  // before any solving
  if (spec.solver == "coupled") {
    CaseResult r = run_coupled(q, p);
    put(r, "partial_error_estimate", kNaN);
    return r;
  }
  // The pier model in the partially coupled solver (and in auto, whichever solver it keeps).
  q.piers = pier_model(p);
  if (auto fb = find_number(p, "pier_feedback"); fb && *fb != 0) {
    if (!q.piers) throw ParamError("pier_feedback", "pier_feedback needs the pier model: give pier_height");
    q.pier_feedback = true;
  }
  return spec.solver == "auto" ? run_auto(q, p) : run_partial(q, p);
}

CaseResult run_response(const CaseSpec& spec, const ParamSet& p) {
  PartialProblem q = response_problem(p);
  q.histories = spec.histories;
  q.field = field_asked(spec);
  q.field_parts = field_parts_asked(spec);
  apply_mode_cutoff(spec, p, q);
  CaseResult r = solve_response(spec, p, q);
  put(r, "modes_used", q.mode_count());
  return r;
}

}  // namespace

const std::vector<OutputInfo>& outputs_for(std::string_view study) {
  if (study == "design") return design_outputs();
  return kResponseOutputs;
}

CaseResult run_case(const CaseSpec& spec) {
  try {
    const ParamSet p = complete_parameters(spec.study, spec.solver, spec.params);
    CaseResult r;
    if (spec.study == "response") r = run_response(spec, p);
    else if (spec.study == "design") {
      if (spec.params.count("modes_up_to") > 0 && spec.params.count("modes") > 0)
        throw ParamError("modes_up_to", "give modes or modes_up_to, not both (modes_up_to sets the "
                                        "number of modes by frequency)");
      r = run_design_case(p, spec.histories);
    }
    else
      throw ParamError("study", "study must be response or design, got '" + spec.study + "'");
    if (r.status == CaseStatus::Failed) return r;  // a design the family cannot reach, say
    r.status = CaseStatus::Done;
    // Final guard (hardening issue 12, item 4): never "done" with garbage. Infinities anywhere,
    // NaN in an output that is always computed, or NaN mixed with numbers in one series fail the
    // case with the reason. (An output that is NaN as a whole means "not computed": vehicle
    // outputs without a frequency scale, limiting_frequency when the peak criterion limits.)
    static const std::set<std::string, std::less<>> always_finite{
        "Ym", "Mtm", "Ym_span", "Mtm_span", "af", "bf", "ar", "br", "Yof_max", "Yor_max",
        "EI", "I", "area", "height", "f1", "Vc", "ym", "deflection_ratio", "stress",
        "concrete_per_length"};
    for (const auto& [name, values] : r.outputs) {
      std::size_t nan = 0;
      for (double v : values) {
        if (std::isinf(v)) throw std::runtime_error("output " + name + " is not finite (infinite)");
        if (std::isnan(v)) ++nan;
      }
      if (nan > 0 && (always_finite.count(name) > 0 || nan < values.size()))
        throw std::runtime_error("output " + name + " is not finite (NaN): the numerics broke down "
                                 "for these parameters");
    }
    return r;
  } catch (const ParamError& e) {
    CaseResult r;
    r.status = CaseStatus::Failed;
    r.error = e.key() + ": " + e.what();
    return r;
  } catch (const std::exception& e) {
    CaseResult r;
    r.status = CaseStatus::Failed;
    r.error = e.what();
    return r;
  }
}

}  // namespace guideway
