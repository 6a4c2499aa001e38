// A design case: completed ParamSet (contract names, canonical SI) -> DesignProblem -> the
// design outputs by name. The boundary between the job layer and the pure design procedure.
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

#include "guideway/design_case.h"
#include "guideway/irregularity.h"
#include "guideway/spec_text.h"

namespace guideway {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

const ParamValue* lookup(const ParamSet& ps, std::string_view key) {
  auto it = ps.find(key);
  return it == ps.end() ? nullptr : &it->second;
}

double number(const ParamSet& ps, std::string_view key) {
  const ParamValue* v = lookup(ps, key);
  if (!v) throw ParamError(std::string(key), std::string(key) + ": required for a design study");
  if (const double* d = std::get_if<double>(v)) return *d;
  throw ParamError(std::string(key), std::string(key) + ": expected a number, got text \"" +
                                         std::get<std::string>(*v) + "\"");
}

double number_or(const ParamSet& ps, std::string_view key, double fallback) {
  return lookup(ps, key) ? number(ps, key) : fallback;
}

int integer_or(const ParamSet& ps, std::string_view key, int fallback) {
  if (!lookup(ps, key)) return fallback;
  const double v = number(ps, key);
  if (v != std::round(v) || std::abs(v) > 1e6)
    throw ParamError(std::string(key), std::string(key) + ": expected an integer, got " +
                                           std::to_string(v));
  return static_cast<int>(v);
}

std::string text_or(const ParamSet& ps, std::string_view key, const std::string& fallback) {
  const ParamValue* v = lookup(ps, key);
  if (!v) return fallback;
  if (const std::string* s = std::get_if<std::string>(v)) return *s;
  throw ParamError(std::string(key), std::string(key) + ": expected text (a name or a table)");
}

std::vector<double> speeds_from_text(const std::string& text) {
  YAML::Node node;
  try {
    node = YAML::Load(text);
  } catch (const YAML::Exception&) {
    throw ParamError("check_speeds", "check_speeds: expected a list of speeds such as "
                                     "\"[135 mph, 120 mph]\", got \"" + text + "\"");
  }
  if (node.IsScalar()) node = YAML::Load("[" + text + "]");
  if (!node.IsSequence())
    throw ParamError("check_speeds", "check_speeds: expected a list of speeds, got \"" + text + "\"");
  std::vector<double> out;
  for (const auto& item : node) {
    double v = 0;
    try {
      v = item.as<double>();
    } catch (const YAML::Exception&) {
      throw ParamError("check_speeds", "check_speeds: the canonical form is a list of numbers in "
                                       "m/s, got \"" + text + "\"");
    }
    out.push_back(v);
  }
  return out;
}

std::vector<double> scalar(double v) { return {v}; }

// modes_up_to in a design (docs/design.md "Modes by frequency"): the count every mode up to
// max(cutoff, 1.5 f1, f3) of a span needs depends on its f1, which the design finds. Start from
// the span of the first guess (f* = v / (l_s vc_initial)); design with that count; recount from
// the designed f1; redesign until the count repeats. A cycle of counts (a mode at the cutoff
// moving across it as the design moves) settles on the largest count of the cycle, which holds
// every mode its own design's cutoff asks for. At most 6 designs; `modes_used` is the count.
DesignResult design_with_mode_cutoff(DesignProblem p, double cutoff, bool histories, int& modes_used) {
  auto count = [&](double f1) {
    try {
      return modes_for_cutoff(p.k, cutoff / f1, 50 * p.k);
    } catch (const std::invalid_argument& e) {
      throw ParamError("modes_up_to", "modes_up_to: " + std::string(e.what()) + " (f1 = " + std::to_string(f1) +
                                          " Hz; at most 50 modes per span)");
    }
  };
  std::map<int, std::pair<DesignResult, int>> tried;  // count -> its design, the count it asks
  int n = count(p.speed / (p.span_length * p.vc_initial));
  while (tried.count(n) == 0) {
    if (tried.size() == 6)
      throw ParamError("modes_up_to", "modes_up_to: the mode count did not settle in 6 designs; "
                                      "give modes instead");
    p.modes = n;
    DesignResult d = design_guideway(p, histories);
    const int want = d.ok ? count(d.f1) : n;
    if (want == n) {
      modes_used = n;
      return d;
    }
    tried.emplace(n, std::make_pair(std::move(d), want));
    n = want;
  }
  int largest = n;  // n is on a cycle: follow it once
  for (int m = tried.at(n).second; m != n; m = tried.at(m).second) largest = std::max(largest, m);
  modes_used = largest;
  return std::move(tried.at(largest).first);
}

}  // namespace

DesignProblem design_problem_from_params(const ParamSet& ps) {
  DesignProblem p;
  p.speed = number(ps, "speed");
  p.weight = number(ps, "weight");
  p.pad_length = number(ps, "pad_length");
  p.attachment_length = number(ps, "attachment_length");
  p.fv = number(ps, "fv");
  p.vehicle.xi_v = number_or(ps, "xi_v", p.vehicle.xi_v);
  p.vehicle.K = number_or(ps, "K", p.vehicle.K);
  p.vehicle.Mu = number_or(ps, "Mu", p.vehicle.Mu);
  p.vehicle.Iv = number_or(ps, "Iv", p.vehicle.Iv);
  p.span_length = number(ps, "span_length");
  p.k = integer_or(ps, "k", 1);
  p.modes = integer_or(ps, "modes", 0);
  p.harmonics = integer_or(ps, "harmonics", 0);
  p.E = number(ps, "E");
  p.density = number(ps, "density");
  p.xi_m = number_or(ps, "xi_m", 0.0);
  try {
    p.section = section_from_text(text_or(ps, "section", "twin_i_beam"));
  } catch (const std::invalid_argument& e) {
    throw ParamError("section", e.what());
  }
  try {
    p.comfort = comfort_from_text(text_or(ps, "comfort", "dot-tlv-1975"),
                                  number_or(ps, "comfort_scale", 1.0));
  } catch (const std::invalid_argument& e) {
    throw ParamError("comfort", e.what());
  }
  p.peak_limit = number_or(ps, "peak_limit", 0.0);
  if (const std::string sf = text_or(ps, "stress_from", "moment"); sf == "deflection")
    p.stress_from = StressFrom::Deflection;
  else if (sf == "midspan_moment")
    p.stress_from = StressFrom::MidspanMoment;
  else if (sf == "moment")
    p.stress_from = StressFrom::Moment;
  else
    throw ParamError("stress_from", "stress_from must be moment, midspan_moment or deflection, got '" + sf + "'");
  // design_vc has no catalogue default (an absent key hashes as before): exact when not given.
  if (const std::string dv = text_or(ps, "design_vc", "exact"); dv == "appendix-f")
    p.design_vc = DesignVc::AppendixF;
  else if (dv != "exact")
    throw ParamError("design_vc", "design_vc must be exact or appendix-f, got '" + dv + "'");
  p.camber = number_or(ps, "camber", 0.0);
  if (lookup(ps, "camber_min")) p.camber_min = number(ps, "camber_min");
  if (lookup(ps, "camber_max")) p.camber_max = number(ps, "camber_max");
  if (const ParamValue* v = lookup(ps, "check_speeds")) {
    if (const double* d = std::get_if<double>(v)) p.check_speeds = {*d};
    else p.check_speeds = speeds_from_text(std::get<std::string>(*v));
  }
  if (const std::string m = text_or(ps, "comfort_measure", "harmonic"); m != "harmonic") {
    // issue 15: the random power in each harmonic's octave band (irregularity.h) leaves the
    // periodic part sqrt(permissible^2 - power); total_wk is a response-study check only.
    if (m != "total")
      throw ParamError("comfort_measure", "comfort_measure: a design study takes harmonic or total, "
                                          "got " + m);
    const ParamValue* v = lookup(ps, "irregularity");
    if (v == nullptr)
      throw ParamError("comfort_measure", "comfort_measure total in a design study needs the "
                                          "irregularity key (the random part it adds)");
    IrregularitySpec irr;
    try {
      irr = irregularity_from_text(std::get<std::string>(*v));
    } catch (const std::invalid_argument& e) {
      throw ParamError("irregularity", e.what());
    }
    RandomVehicle rv{p.vehicle, p.fv, p.speed, p.attachment_length};
    const int H = p.harmonics > 0 ? p.harmonics : 2 * p.k;
    for (int i = 1; i <= H; ++i) {
      const double f = i * p.speed / (p.k * p.span_length);  // omega_i / 2 pi (physics.md 4.3)
      p.random_power_front.push_back(random_band_power(rv, irr.psd, true, f / std::sqrt(2.0), f * std::sqrt(2.0)));
      p.random_power_rear.push_back(random_band_power(rv, irr.psd, false, f / std::sqrt(2.0), f * std::sqrt(2.0)));
    }
  } else if (lookup(ps, "irregularity")) {
    throw ParamError("irregularity", "irregularity in a design study acts through comfort_measure: "
                                     "total (give it, or remove irregularity)");
  }
  p.vc_initial = number_or(ps, "vc_initial", p.vc_initial);
  p.vc_min = number_or(ps, "vc_min", p.vc_min);
  p.vc_max = number_or(ps, "vc_max", p.vc_max);
  p.steps_per_span = integer_or(ps, "steps_per_span", p.steps_per_span);
  p.validate();
  return p;
}

const std::vector<OutputInfo>& design_outputs() {
  static const std::vector<OutputInfo> list = {
      // contract.md, "Design" outputs.
      {"EI", "N m^2", "flexural rigidity of the designed span", Trailing::None, false},
      {"I", "m^4", "second moment of area of the designed section", Trailing::None, false},
      {"area", "m^2", "cross-section area of the designed section", Trailing::None, false},
      {"height", "m", "overall height of the designed section", Trailing::None, false},
      {"f1", "Hz", "first natural frequency f* of the designed span", Trailing::None, false},
      {"Vc", "1", "crossing frequency ratio v / (l_s f*) of the design", Trailing::None, false},
      {"ym", "m", "maximum midspan deflection during a passage", Trailing::None, false},
      {"deflection_ratio", "1", "maximum deflection to span length y_m / l_s", Trailing::None, false},
      {"stress", "Pa", "maximum dynamic extreme-fibre stress", Trailing::None, false},
      {"concrete_per_length", "m^3/m", "span material volume per unit guideway length",
       Trailing::None, false},
      {"limiting_frequency", "Hz", "frequency of the harmonic that limits comfort (NaN: peak)",
       Trailing::None, false},
      {"limiting_harmonic", "1", "harmonic that limits comfort (0: the peak criterion)",
       Trailing::None, false},
      {"comfort_ratio", "1", "worst acceleration / permissible at the design speed",
       Trailing::None, false},
      {"iterations", "1", "evaluations of the Vc fixed-point function", Trailing::None, false},
      {"converged", "1", "1 if the Vc root-finder met its tolerance", Trailing::None, false},
      {"vc_cycle", "1", "design_vc appendix-f: 1 if the procedure cycled between tabulated Vc "
       "(the design is then the exact fixed point between them)", Trailing::None, false},
      {"modes_used", "1", "beam modes of the unit in the design (modes, or the count modes_up_to settles on)",
       Trailing::None, false},
      // Extras.
      {"mass_per_length", "kg/m", "span mass per unit length rho a", Trailing::None, false},
      {"y_star", "m", "reference deflection y* = 2 W l_s^3 / (pi^4 EI)", Trailing::None, false},
      {"Ym", "1", "maximum midspan deflection in y*", Trailing::None, false},
      {"Mtm", "1", "maximum midspan moment in 2 W l_s / pi^2", Trailing::None, false},
      {"force_variation", "1", "estimated max |P/W - 1/2| / (1/2) (validity of the model)",
       Trailing::None, false},
      {"peak_accel", "m/s^2", "time-domain peak body acceleration at the design speed",
       Trailing::None, false},
      {"at_min_height", "1", "1 if the shallowest section of the family already suffices",
       Trailing::None, false},
      {"camber_min_ratio", "1", "comfort ratio at camber_min", Trailing::None, false},
      {"camber_max_ratio", "1", "comfort ratio at camber_max", Trailing::None, false},
      {"worst_check_ratio", "1", "worst comfort ratio over check_speeds", Trailing::None, false},
      {"worst_check_speed", "m/s", "check speed of the worst comfort ratio", Trailing::None, false},
      {"harmonic_frequency", "Hz", "frequency of each harmonic at the design speed",
       Trailing::Harmonic, false},
      {"accel_rms_front", "m/s^2", "rms front body acceleration per harmonic", Trailing::Harmonic,
       false},
      {"accel_rms_rear", "m/s^2", "rms rear body acceleration per harmonic", Trailing::Harmonic,
       false},
      {"permissible_rms", "m/s^2", "permissible rms acceleration per harmonic", Trailing::Harmonic,
       false},
      {"check_harmonic_frequency", "Hz", "harmonic frequencies at the worst check speed",
       Trailing::Harmonic, false},
      {"check_accel_rms_front", "m/s^2", "rms front acceleration per harmonic, worst check speed",
       Trailing::Harmonic, false},
      {"check_accel_rms_rear", "m/s^2", "rms rear acceleration per harmonic, worst check speed",
       Trailing::Harmonic, false},
  };
  return list;
}

CaseResult run_design_case(const ParamSet& completed, bool histories) {
  CaseResult out;
  out.solver_used = "partial";
  try {
    const DesignProblem p = design_problem_from_params(completed);
    int modes_used = p.modes > 0 ? p.modes : p.k;
    const ParamValue* cutoff = lookup(completed, "modes_up_to");
    const DesignResult d = cutoff ? design_with_mode_cutoff(p, number(completed, "modes_up_to"),
                                                            histories, modes_used)
                                  : design_guideway(p, histories);
    out.outputs["iterations"] = scalar(d.iterations);
    out.outputs["converged"] = scalar(d.converged ? 1.0 : 0.0);
    out.outputs["vc_cycle"] = scalar(d.vc_cycle ? 1.0 : 0.0);
    out.outputs["modes_used"] = scalar(modes_used);
    if (!d.ok) {
      out.status = CaseStatus::Failed;
      out.error = d.error;
      return out;
    }
    auto& o = out.outputs;
    o["EI"] = scalar(d.EI);
    o["I"] = scalar(d.I);
    o["area"] = scalar(d.area);
    o["height"] = scalar(d.height);
    o["f1"] = scalar(d.f1);
    o["Vc"] = scalar(d.Vc);
    o["ym"] = scalar(d.ym);
    o["deflection_ratio"] = scalar(d.deflection_ratio);
    o["stress"] = scalar(d.stress);
    o["concrete_per_length"] = scalar(d.concrete_per_length);
    o["limiting_frequency"] = scalar(d.limiting_frequency);
    o["limiting_harmonic"] = scalar(d.limiting_harmonic);
    o["comfort_ratio"] = scalar(d.comfort_ratio);
    o["mass_per_length"] = scalar(d.mass_per_length);
    o["y_star"] = scalar(d.y_star);
    o["Ym"] = scalar(d.Ym);
    o["Mtm"] = scalar(d.Mtm);
    o["force_variation"] = scalar(d.force_variation);
    o["peak_accel"] = scalar(d.peak_accel);
    o["at_min_height"] = scalar(d.at_min_height ? 1.0 : 0.0);
    o["camber_min_ratio"] = scalar(d.camber_min_ratio);
    o["camber_max_ratio"] = scalar(d.camber_max_ratio);
    o["worst_check_ratio"] = scalar(d.worst_check_ratio);
    o["worst_check_speed"] = scalar(d.worst_check_speed);
    o["harmonic_frequency"] = d.harmonic_frequency;
    o["accel_rms_front"] = d.accel_rms_front;
    o["accel_rms_rear"] = d.accel_rms_rear;
    o["permissible_rms"] = d.permissible_rms;
    const std::size_t n = d.harmonic_frequency.size();
    auto or_nan = [n](const std::vector<double>& v) {
      return v.empty() ? std::vector<double>(n, kNaN) : v;
    };
    o["check_harmonic_frequency"] = or_nan(d.check_harmonic_frequency);
    o["check_accel_rms_front"] = or_nan(d.check_accel_rms_front);
    o["check_accel_rms_rear"] = or_nan(d.check_accel_rms_rear);
    if (histories) {
      // The final solve's histories, nondimensional as in a response study (s in spans,
      // deflections in y*, accelerations in omega_v^2 y*); y_star and the outputs scale them.
      const PartialResult& r = d.response;
      out.histories["s"] = r.s;
      out.histories["Yof"] = r.Yof;
      out.histories["Yor"] = r.Yor;
      out.histories["accel_front"] = r.accel_front;
      out.histories["accel_rear"] = r.accel_rear;
    }
    out.status = CaseStatus::Done;
  } catch (const std::exception& e) {
    out.status = CaseStatus::Failed;
    out.error = e.what();
  }
  return out;
}

}  // namespace guideway
