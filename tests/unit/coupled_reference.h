// The one-car reference cases of the fully coupled solver (issue 13: "one-car trains reproduce
// today's outputs to 1e-12"). tests/data/coupled_one_car_reference.csv holds the outputs of these
// problems as the single-vehicle solver computed them before trains existed (commit 81e3a3d, by
// tests/tools/make_coupled_reference.cpp); test_coupled_train.cpp runs the same problems as
// explicit one-car trains and compares every value. They start from the Table 2.2 system
// (reference_problems.h table_2_2).
#pragma once

#include <map>
#include <string>
#include <utility>
#include <vector>

#include "guideway/coupled.h"
#include "reference_problems.h"

namespace guideway::testing {

// Together they cover every branch of the solver: point forces and pads, k = 1, 2, 3, more
// modes than spans, unsprung masses (Mu > 0), massless dampers (first-order strokes), springs
// in series (xi_v = 0, the shooting solve), camber, modal damping, headway, the field, piers
// with and without feedback.
inline std::vector<std::pair<std::string, CoupledProblem>> coupled_reference_cases() {
  std::vector<std::pair<std::string, CoupledProblem>> cases;
  auto base = [] { return table_2_2(3, 1.0); };
  {
    CoupledProblem p = base();  // the Table 2.2 vehicle on three spans, with the field
    p.field = true;
    cases.emplace_back("table22_k3_field", p);
  }
  {
    CoupledProblem p = base();  // unsprung masses, camber, modal damping, point forces
    p.k = 1;
    p.Vc = 0.8;
    p.La = 0.4;
    p.Lp = 0.0;
    p.vehicle = {8.0, 0.2, 1.5, 0.2};
    p.camber = 0.5;
    p.xi_m = 0.02;
    cases.emplace_back("k1_unsprung_camber", p);
  }
  {
    CoupledProblem p = base();  // springs in series (xi_v = 0): the shooting solve
    p.k = 2;
    p.modes = 4;
    p.Vc = 1.5;
    p.La = 0.3;
    p.Lp = 0.2;
    p.Omega = 1.5;
    p.M = 0.05;
    p.vehicle = {10.0, 0.0, 1.0, 0.0};
    p.xi_m = 0.01;
    p.headway = 6.0;
    p.max_crossings = 200;
    cases.emplace_back("k2_series_springs_headway", p);
  }
  {
    CoupledProblem p = base();  // piers driven by the reactions
    p.piers = PierGroups{400.0, 0.05, 0.015};
    cases.emplace_back("k3_piers", p);
  }
  {
    CoupledProblem p = base();  // piers as coordinates of the integration
    p.piers = PierGroups{180.0, 0.093, 0.015};
    p.pier_feedback = true;
    p.steps_per_span = 128;
    cases.emplace_back("k3_pier_feedback", p);
  }
  return cases;
}

// Every output of a result by name (vectors flattened), the values the reference file stores.
inline std::map<std::string, std::vector<double>> coupled_outputs(const CoupledResult& r) {
  std::map<std::string, std::vector<double>> o;
  auto one = [&](const char* name, double v) { o[name] = {v}; };
  one("Ym", r.Ym);
  one("Mtm", r.Mtm);
  one("Ym_passage", r.Ym_passage);
  one("Mtm_passage", r.Mtm_passage);
  one("Ym_free", r.Ym_free);
  one("Mtm_free", r.Mtm_free);
  one("free_duration", r.free_duration);
  o["Ym_span"] = r.Ym_span;
  o["Mtm_span"] = r.Mtm_span;
  one("Yof_max", r.Yof_max);
  one("Yor_max", r.Yor_max);
  one("af0", r.af0);
  one("ar0", r.ar0);
  o["af"] = r.af;
  o["bf"] = r.bf;
  o["ar"] = r.ar;
  o["br"] = r.br;
  o["freq_ratio"] = r.freq_ratio;
  o["rms_front"] = r.rms_front;
  o["rms_rear"] = r.rms_rear;
  one("peak_accel_front", r.peak_accel_front);
  one("peak_accel_rear", r.peak_accel_rear);
  one("peak_accel_front_g", r.peak_accel_front_g);
  one("peak_accel_rear_g", r.peak_accel_rear_g);
  one("force_variation", r.force_variation);
  one("force_front_min", r.force_front_min);
  one("force_front_max", r.force_front_max);
  one("force_rear_min", r.force_rear_min);
  one("force_rear_max", r.force_rear_max);
  one("crossings", r.crossings);
  one("steps_per_span", r.steps_per_span);
  if (r.has_field) {
    o["field_deflection_max"] = r.field.deflection_max;
    o["field_deflection_min"] = r.field.deflection_min;
    o["field_moment_max"] = r.field.moment_max;
    o["field_moment_min"] = r.field.moment_min;
    o["field_reaction_max"] = r.field.reaction_max;
    o["field_reaction_factor"] = r.field.reaction_factor;
  }
  if (!r.reaction_max.empty()) {
    o["reaction_max"] = r.reaction_max;
    o["pier_motion_max"] = r.pier_motion_max;
    o["pier_motion_ratio"] = r.pier_motion_ratio;
    one("pier_rms_change", r.pier_rms_change);
  }
  return o;
}

}  // namespace guideway::testing
