// Rules found by the hostile-input review (issue 10): combinations and values the case layer
// refuses only when a case runs, checked before any case runs (case_rules.h). Each rule mirrors
// the run-time check it names, so a job that validates runs; the run-time checks stay as they are.
#include "case_rules.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>
#include <optional>
#include <stdexcept>
#include <string>

#include "guideway/train.h"
#include "guideway/train_input.h"
#include "guideway/units.h"

namespace guideway::detail {

namespace {

struct Given {
  const ParamSet& p;
  bool has(std::string_view key) const { return p.find(key) != p.end(); }
  std::optional<double> number(std::string_view key) const {
    const auto it = p.find(key);
    if (it == p.end()) return std::nullopt;
    if (const double* v = std::get_if<double>(&it->second)) return *v;
    return std::nullopt;
  }
  const std::string* text(std::string_view key) const {
    const auto it = p.find(key);
    if (it == p.end()) return nullptr;
    return std::get_if<std::string>(&it->second);
  }
  double number_or(std::string_view key, double fallback) const {
    return number(key).value_or(fallback);
  }
  // The span's frequency f* (Hz, seed eq. 2.3) when the case gives span_length, EI and
  // mass_per_length (a span given by height needs its section table: left to the case layer).
  std::optional<double> first_frequency() const {
    const auto l = number("span_length"), ei = number("EI"), m = number("mass_per_length");
    if (!l || !ei || !m) return std::nullopt;
    return std::numbers::pi / (2.0 * *l * *l) * std::sqrt(*ei / *m);
  }
  bool span_known() const { return (has("EI") && has("mass_per_length")) || has("height"); }
  bool train() const { return has("train") || has("cars") || has("car_spacing"); }
};

std::string show(double x) {
  if (!std::isfinite(x)) return "more than 1e308";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", x);
  return buf;
}

std::string show_bytes(double b) {
  if (!(b < 1e18)) return "more than 1e9 GB";
  char buf[32];
  if (b >= 1e9) std::snprintf(buf, sizeof buf, "%.3g GB", b / 1e9);
  else std::snprintf(buf, sizeof buf, "%.3g MB", b / 1e6);
  return buf;
}

// Extent of a train file's or built-in train's loads (m): first edge to last edge, and its load
// and car counts. The last train read is kept per thread: a sweep checks every case of one train.
struct TrainExtent {
  double length = 0;  // m, pads included
  std::size_t loads = 0;
  std::size_t cars = 0;
  bool axles_only = true;  // no car with exactly two loads (the coupled solver's cars)
};

TrainExtent train_extent(const std::string& text) {
  // The trains of a sweep, per thread (a grid may vary the train fastest): a few dozen at most.
  thread_local std::map<std::string, TrainExtent, std::less<>> seen;
  if (const auto it = seen.find(text); it != seen.end()) return it->second;
  if (seen.size() >= 64) seen.clear();
  const Train t = train_from_param(text, NAN);
  TrainExtent e;
  double first = INFINITY, end = -INFINITY;
  for (const Car& c : t.cars) {
    for (const TrainLoad& l : c.loads) {
      first = std::min(first, l.x - 0.5 * l.pad_length);
      end = std::max(end, l.x + 0.5 * l.pad_length);
    }
    e.loads += c.loads.size();
    if (c.loads.size() == 2) e.axles_only = false;
  }
  e.cars = t.cars.size();
  e.length = e.loads ? end - first : 0.0;
  seen.emplace(text, e);
  return e;
}

}  // namespace

std::vector<ParamError> combination_problems(unsigned study_mask, std::string_view solver,
                                             const ParamSet& given) {
  std::vector<ParamError> out;
  const Given g{given};
  auto add = [&out](const std::string& key, const std::string& message) { out.emplace_back(key, message); };
  if (study_mask == kDesign) {
    // design_case.cpp: the random part acts through comfort_measure total only.
    const std::string* m = g.text("comfort_measure");
    if (m && *m == "total_wk")
      add("comfort_measure", "a design study takes harmonic or total, got "
                             "total_wk (the W_k-weighted total is a response-study check)");
    else if (m && *m == "total" && !g.has("irregularity"))
      add("comfort_measure", "comfort_measure total in a design study needs the irregularity key "
                             "(the random part it adds)");
    else if (g.has("irregularity") && !(m && *m == "total"))
      add("irregularity", "irregularity in a design study acts through comfort_measure: total "
                          "(give it, or remove irregularity)");
    return out;
  }
  if (study_mask != kResponse) return out;
  const bool span = g.span_known();
  // modes_up_to (study.cpp apply_mode_cutoff): needs f* in Hz, and sets the mode count itself.
  if (g.has("modes_up_to")) {
    if (g.has("modes"))
      add("modes_up_to", "give modes or modes_up_to, not both (modes_up_to sets the number of modes "
                         "by frequency)");
    else if (!g.has("span_length") || !span)
      add("modes_up_to", "modes_up_to needs the span's first frequency in Hz: give span_length with "
                         "EI + mass_per_length or height (section, E, density)");
  }
  // headway (study.cpp response_problem): a distance needs the span length; a time needs the speed.
  if (g.has("headway")) {
    if (g.text("headway") && !g.has("speed") && !(g.has("Vc") && span && g.has("span_length")))
      add("headway", "headway as a time needs the case's speed to become a distance: give speed "
                     "(or Vc) with the span (span_length and EI + mass_per_length or height), or "
                     "give headway as a distance");
    else if (!g.has("span_length"))
      add("headway", "headway needs span_length (the distance between vehicles in spans)");
  }
  // Trains (study.cpp solve_response, put_scaled, run_train, set_coupled_train).
  if (g.train()) {
    const char* key = g.has("train") ? "train" : "cars";
    if (solver == "auto")
      add(key, std::string("solver auto does not take trains yet (its error estimate is "
                                  "for the single vehicle): use solver partial or coupled"));
    if (g.has("irregularity"))
      add("irregularity", "the random part is computed for the single vehicle only, "
                          "not yet for trains (remove irregularity or the " + std::string(key) + ")");
    if (const std::string* f = g.text("frame"); f && *f == "rear")
      add("frame", "rear is not available for trains (each car's Fourier series is in the "
                   "frame of its first load)");
    // study.cpp run_train: the partially coupled train solver has no pier model (it would
    // ignore pier_height); the coupled one has.
    if (solver != "coupled" && g.has("pier_height"))
      add("pier_height", "the pier model with a train runs with solver coupled only "
                         "(the partially coupled train solver has no piers yet)");
    // The partially coupled train has no vehicle bodies (study.cpp train_setup): no body
    // accelerations to check ("harmonic 1 of car 1 is not defined").
    if (solver != "coupled" && g.has("train") && (g.has("comfort") || g.has("comfort_scale")))
      add(g.has("comfort") ? "comfort" : "comfort_scale",
          "the comfort check of a train needs its cars' bodies: solver coupled with a train file "
          "whose cars have two pads (docs/coupled.md), or cars: N of the report's vehicle");
    if (solver == "coupled" && g.has("train")) {
      const std::string& t = *g.text("train");
      if (t.rfind("HSLM-", 0) == 0 || t.rfind("{\"hslm-b\"", 0) == 0)
        add("train", "solver coupled: " + std::string(t.rfind("HSLM-", 0) == 0 ? t : "HSLM-B") +
                         " is an axle train; the coupled car is the report's 2-D vehicle on two "
                         "suspensions (2 loads): use solver partial for axle trains");
    }
    if (solver == "coupled" && g.has("cars")) {
      if (!g.has("Omega") && !g.has("fv"))
        add("Omega", "solver coupled: the cars are the case's vehicle: give Omega and M (or fv and "
                     "weight with the span's properties)");
      else if (!g.has("M") && !g.has("weight"))
        add("M", "solver coupled: the cars are the case's vehicle: give Omega and M (or fv and "
                 "weight with the span's properties)");
    }
  } else if (solver == "coupled") {
    // study.cpp coupled_problem: the single vehicle needs its frequency and mass scales.
    if (!g.has("Omega") && !g.has("fv"))
      add("Omega", "the fully coupled solver needs the vehicle frequency scale: give Omega (or fv "
                   "with the span's properties)");
    if (!g.has("M") && !g.has("weight"))
      add("M", "the fully coupled solver needs the vehicle to span mass ratio: give M (or weight "
               "with the span's mass per length)");
  }
  // comfort_measure chooses what the comfort check compares: without the check it did nothing.
  if (g.has("comfort_measure") && !g.has("comfort") && !g.has("comfort_scale"))
    add("comfort_measure", "comfort_measure chooses what the comfort check compares: give comfort "
                           "(dot-tlv-1975 or a table) too, or remove comfort_measure");
  // Piers (study.cpp pier_model): the pier keys describe the column pier_height turns on.
  if (!g.has("pier_height")) {
    for (const char* key : {"pier_area", "pier_E", "pier_density", "pier_damping", "pier_cap_weight"})
      if (g.has(key)) add(key, std::string(key) + " needs pier_height (which turns the pier model on)");
    if (g.number_or("pier_feedback", 0) != 0)
      add("pier_feedback", "pier_feedback needs the pier model: give pier_height");
  } else if (!g.has("span_length") || !span) {
    add("pier_height", "the pier model needs the span: give span_length and either EI + "
                       "mass_per_length or height (with section, E, density)");
  }
  return out;
}

std::vector<ParamError> value_problems(unsigned study_mask, std::string_view /*solver*/,
                                       const ParamSet& given) {
  std::vector<ParamError> out;
  if (study_mask != kResponse) return out;
  const Given g{given};
  const double k = g.number_or("k", 1);
  const std::optional<double> length = g.number("span_length");
  // What travels over the unit, in spans: the single vehicle's La + Lp, a consist's cars, or a
  // train's loads with their pads (train_passage.cpp extent(): k + last edge - first edge).
  double vehicle = 0;
  std::string vehicle_key;
  std::size_t loads = 2;
  if (g.has("train") && length) {
    TrainExtent e;
    try {
      e = train_extent(*g.text("train"));
    } catch (const std::invalid_argument&) {
      return out;  // the case layer names the problem
    }
    vehicle = e.length / *length;
    vehicle_key = "train";
    loads = e.loads;
  } else {
    const double la = g.has("attachment_length") && length ? *g.number("attachment_length") / *length
                                                           : g.number_or("La", 0);
    const double lp = g.has("pad_length") && length ? *g.number("pad_length") / *length
                                                    : g.number_or("Lp", 0);
    vehicle = la + lp;
    vehicle_key = g.has("attachment_length") ? "attachment_length" : "La";
    const double cars = g.number_or("cars", 1);
    if (cars > 1 && length && g.has("car_spacing")) {
      vehicle += (cars - 1) * *g.number("car_spacing") / *length;
      vehicle_key = "car_spacing";
      loads = static_cast<std::size_t>(2 * cars);
    }
  }
  // The headway: the next vehicle must arrive after this one has left (constant_force.cpp,
  // train_passage.cpp: headway > k + extent, in spans of travel).
  if (length && g.has("headway")) {
    std::optional<double> distance = g.number("headway");
    std::string as_time;
    if (const std::string* t = g.text("headway")) {
      double seconds = NAN;
      try {
        seconds = parse_quantity(*t, Quantity::Time);
      } catch (const UnitError&) {
      }
      std::optional<double> v = g.number("speed");
      const std::optional<double> fstar = g.first_frequency();
      if (!v && g.has("Vc") && fstar) v = *g.number("Vc") * *length * *fstar;
      if (v && std::isfinite(seconds)) {
        distance = seconds * *v;
        as_time = " (" + show(seconds) + " s at " + show(*v) + " m/s)";
      }
    }
    const double need = k + vehicle;
    if (distance && !(*distance / *length > need))
      out.emplace_back("headway", "headway must be longer than the unit plus the " +
                                      std::string(g.has("train") || g.number_or("cars", 1) > 1 ? "train" : "vehicle") +
                                      " (" + show(need) + " spans, " + show(need * *length) +
                                      " m: the next one arrives after this one has left), got " +
                                      show(*distance) + " m" + as_time);
  }
  // The pier column (pier.h, pier.cpp pier_groups): its stiffness E A / H, its modal mass and the
  // stiffness ratio kappa = 2 k_p l^3 / (pi^4 EI) must be finite and > 0 (pier_height = 1e-300 m
  // gave kappa = inf, a failed case).
  if (const auto h = g.number("pier_height")) {
    const double E = g.number_or("pier_E", 27.79e9), A = g.number_or("pier_area", 1.8241);
    const double kp = E * A / *h;
    const double mass = g.number_or("pier_cap_weight", 0) / 9.80665 +
                        g.number_or("pier_density", 2402.8) * A * *h / 3.0;
    double kappa = 1.0;
    if (const auto ei = g.number("EI"); ei && length)
      kappa = 2.0 * kp * *length * *length * *length / (std::pow(std::numbers::pi, 4) * *ei);
    if (!(std::isfinite(kp) && kp > 0 && std::isfinite(kappa) && kappa > 0 && std::isfinite(mass)))
      out.emplace_back("pier_height", "the pier's stiffness pier_E x pier_area / pier_height (" +
                                          show(kp) + " N/m) and mass must be finite and > 0 "
                                          "(with the span: kappa " + show(kappa) + ")");
  }
  // modes_up_to (beam_modes.cpp modes_for_cutoff): band j holds k modes from (j pi)^2 on, so a
  // cutoff of r f* takes at least k floor(sqrt(r)) modes; at most 50 per span.
  std::optional<double> modes = g.number("modes");
  if (const auto cutoff = g.number("modes_up_to"); cutoff && !modes) {
    if (const auto fstar = g.first_frequency()) {
      const double ratio = *cutoff / *fstar;
      const double at_least = k * std::floor(std::sqrt(std::max(ratio, 1.0)));
      if (at_least > 50 * k)
        out.emplace_back("modes_up_to", "modes_up_to " + show(*cutoff) + " Hz is " + show(ratio) +
                                            " f* (f* = " + show(*fstar) + " Hz): it takes more "
                                            "than the " + show(50 * k) + " modes allowed (50 per span)");
      modes = std::max(at_least, k);
    }
  }
  // Memory of the passage (measured on the partially coupled solver, 2026-12-15: about 224 bytes
  // per time sample, 32 per mode and 3.5 per station, within a factor of 2 for trains): the
  // samples are steps_per_span per span of travel, k + the vehicle + 1 spans.
  const double steps = g.number_or("steps_per_span", 256);
  const double stations = k * g.number_or("stations", 20) + 1;
  const double samples = steps * (k + vehicle + 1);
  const double bytes = samples * (224 + 3.5 * stations + 32 * modes.value_or(k)) +
                       16.0 * static_cast<double>(loads);
  if (!(bytes <= kMaxCaseBytes)) {
    std::string key = vehicle > 40 ? vehicle_key : g.has("steps_per_span") ? "steps_per_span"
                                   : g.has("stations")                     ? "stations"
                                   : g.has("modes")                        ? "modes"
                                                                           : vehicle_key;
    out.emplace_back(key, std::string("the case would need ") + (bytes < 1e18 ? "about " : "") +
                              show_bytes(bytes) + " of memory (" +
                              show(samples) + " time samples: steps_per_span " + show(steps) + " x " +
                              show(k + vehicle + 1) + " spans of travel, " + show(stations) +
                              " stations, " + show(modes.value_or(k)) + " modes); at most " +
                              show_bytes(kMaxCaseBytes) + " a case: lower steps_per_span, stations " +
                              "or modes, or shorten the train");
  }
  return out;
}

}  // namespace guideway::detail
