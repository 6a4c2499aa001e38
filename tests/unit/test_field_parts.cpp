// Issue 10 speed target: the field along the unit computes only the parts the user asked for
// (modal_field.h FieldParts, study.cpp field_parts_asked). The contract (docs/response-outputs.md,
// ../shared/contract.md "outputs: optional; default every output of the study"): an output not
// asked may be absent, and the outputs that are computed do not depend on which others are asked.
// So a case asking only moment_envelope_max must give the full case's envelopes and reactions bit
// for bit, and lack the deck acceleration and the dynamic factors.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <string>
#include <vector>

#include "guideway/constant_force.h"
#include "guideway/study.h"

#include "reference_problems.h"

namespace guideway {
namespace {

ParamSet two_spans() { return testing::two_span_guideway(); }

const std::vector<std::string> kDeckAccel{"deck_accel_max",      "deck_accel_midspan",
                                          "deck_accel_max_g",    "deck_accel_midspan_g",
                                          "x_deck_accel_max",    "deck_accel_envelope",
                                          "deck_accel_envelope_g"};
const std::vector<std::string> kQuasiStatic{"phi_dyn", "phi_dyn_moment"};
const std::vector<std::string> kAlways{"x_station", "deflection_envelope_max",
                                       "deflection_envelope_min", "moment_envelope_max",
                                       "moment_envelope_min", "M_sag_max", "x_sag_max",
                                       "M_hog_max", "x_hog_max", "reaction_max",
                                       "reaction_factor", "deflection_max", "deflection_midspan"};

// Bit for bit: the same doubles (NaN where both are NaN, as an absent M_hog_max for k = 1 is).
void expect_identical(const CaseResult& full, const CaseResult& part, const std::string& what) {
  for (const auto& [name, values] : part.outputs) {
    const auto it = full.outputs.find(name);
    ASSERT_NE(it, full.outputs.end()) << what << ": " << name << " not in the full case";
    ASSERT_EQ(values.size(), it->second.size()) << what << ": " << name;
    for (std::size_t i = 0; i < values.size(); ++i)
      EXPECT_EQ(std::memcmp(&values[i], &it->second[i], sizeof(double)), 0)
          << what << ": " << name << "[" << i << "] " << values[i] << " vs " << it->second[i];
  }
}

void expect_present(const CaseResult& r, const std::vector<std::string>& names, bool present,
                    const std::string& what) {
  for (const std::string& name : names)
    EXPECT_EQ(r.outputs.count(name), present ? 1u : 0u) << what << ": " << name;
}

TEST(FieldParts, OnlyTheAskedPartsAndTheSameNumbersBitForBit) {
  CaseSpec spec;
  spec.params = two_spans();
  const CaseResult full = run_case(spec);  // no output list: every part
  ASSERT_EQ(full.status, CaseStatus::Done) << full.error;
  expect_present(full, kAlways, true, "full");
  expect_present(full, kDeckAccel, true, "full");
  expect_present(full, kQuasiStatic, true, "full");
  ASSERT_TRUE(std::isfinite(full.outputs.at("deck_accel_max")[0]));
  ASSERT_TRUE(std::isfinite(full.outputs.at("phi_dyn")[0]));

  // A case asking `outputs` has the parts `with` and lacks the parts `without`, and every output
  // it has is the full case's, bit for bit.
  auto check = [&](std::vector<std::string> outputs, const std::vector<const std::vector<std::string>*>& with,
                   const std::vector<const std::vector<std::string>*>& without, const std::string& what) {
    spec.outputs = std::move(outputs);
    const CaseResult r = run_case(spec);
    ASSERT_EQ(r.status, CaseStatus::Done) << what << ": " << r.error;
    for (const auto* names : with) expect_present(r, *names, true, what);
    for (const auto* names : without) expect_present(r, *names, false, what);
    expect_identical(full, r, what);
  };
  // Envelopes and reactions only (the speed target case).
  check({"moment_envelope_max"}, {&kAlways}, {&kDeckAccel, &kQuasiStatic}, "envelopes");
  // The dynamic factor brings the quasi-static response, not the deck acceleration.
  check({"phi_dyn"}, {&kQuasiStatic}, {&kDeckAccel}, "phi_dyn");
  // A deck acceleration output brings the deck acceleration, not the quasi-static response.
  check({"deck_accel_envelope_g"}, {&kDeckAccel}, {&kQuasiStatic}, "deck_accel");
  // No field output: no field at all (as before).
  check({"Ym"}, {}, {&kAlways}, "no field");
}

// deck_accel_ok (trains: EN 1990 A2 verdict on deck_accel_max) asks for the deck acceleration: a
// train case asking only for it is done with a 0/1 verdict (it failed with "map::at" before, the
// field being off).
TEST(FieldParts, DeckAccelOkAloneComputesTheDeckAcceleration) {
  CaseSpec spec;
  spec.params = two_spans();
  spec.params["cars"] = 1.0;
  spec.outputs = {"deck_accel_ok"};
  const CaseResult r = run_case(spec);
  ASSERT_EQ(r.status, CaseStatus::Done) << r.error;
  ASSERT_EQ(r.outputs.count("deck_accel_ok"), 1u);
  const double ok = r.outputs.at("deck_accel_ok")[0];
  EXPECT_TRUE(ok == 0.0 || ok == 1.0) << ok;
}

// The same at the solver (constant_force.h): every FieldResult member a part computes is the full
// field's, bit for bit, for k = 1 (no hogging support) and k = 3, with and without damping.
TEST(FieldParts, SolverEnvelopesAndReactionsIndependentOfTheOtherParts) {
  for (int k : {1, 3})
    for (double xi : {0.0, 0.02}) {
      PartialProblem p;
      p.k = k;
      p.modes = 3;
      p.Vc = 0.66;
      p.La = 0.5;
      p.Lp = 0.3;
      p.xi_m = xi;
      p.harmonics = 6;
      p.Omega = 1.6667;
      p.M = 0.2;
      p.field = true;
      const PartialResult a = solve_partial(p);
      p.field_parts.quasi_static = false;
      p.field_parts.deck_accel = false;
      const PartialResult b = solve_partial(p);
      const std::string what = "k = " + std::to_string(k) + ", xi = " + std::to_string(xi);
      ASSERT_TRUE(a.field.has_deck_accel && a.field.has_quasi_static) << what;
      EXPECT_FALSE(b.field.has_deck_accel) << what;
      EXPECT_FALSE(b.field.has_quasi_static) << what;
      EXPECT_TRUE(b.field.accel_max.empty()) << what;
      EXPECT_TRUE(std::isnan(b.field.phi_dyn)) << what;
      EXPECT_EQ(a.field.deflection_max, b.field.deflection_max) << what;
      EXPECT_EQ(a.field.deflection_min, b.field.deflection_min) << what;
      EXPECT_EQ(a.field.moment_max, b.field.moment_max) << what;
      EXPECT_EQ(a.field.moment_min, b.field.moment_min) << what;
      EXPECT_EQ(a.field.reaction_max, b.field.reaction_max) << what;
      EXPECT_EQ(a.field.reaction_static_max, b.field.reaction_static_max) << what;
      EXPECT_EQ(a.field.M_sag_max, b.field.M_sag_max) << what;
      EXPECT_EQ(a.field.deflection_dynamic_max, b.field.deflection_dynamic_max) << what;
      EXPECT_EQ(a.Ym, b.Ym) << what;
      EXPECT_EQ(a.rms_front, b.rms_front) << what;
    }
}

}  // namespace
}  // namespace guideway
