// Issue 10, the outputs users see at the case layer (run_case): the deck acceleration along the
// unit (deck_accel_envelope, deck_accel_envelope_g), the support reactions over time as
// histories (reaction_support0 ... reaction_support<k>), and modes_up_to in design studies.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "guideway/beam_modes.h"
#include "guideway/study.h"
#include "guideway/units.h"

#include "reference_problems.h"

namespace guideway {
namespace {

ParamSet two_spans() { return testing::two_span_guideway(); }

const std::vector<double>& out(const CaseResult& r, const char* name) {
  const auto it = r.outputs.find(name);
  if (it == r.outputs.end()) throw std::runtime_error(std::string("no output ") + name);
  return it->second;
}

// The envelope of the deck acceleration against the outputs it must agree with (modal_field.h
// FieldEnvelope: the same accumulator gives the stations, the mid-spans and the maximum):
// stations 0, 1/20, ... (20 a span, supports included), so the mid-spans X = 0.5, 1.5 are
// stations and carry deck_accel_midspan; the maximum over the stations is deck_accel_max (every
// point deck_accel_max is taken over is a station here); the supports do not move (rigid
// pinned supports: every mode shape vanishes there, so y'' = 0); g = 9.80665 m/s^2.
void expect_consistent_envelope(const CaseResult& r, const std::string& what) {
  const std::vector<double>& x = out(r, "x_station");
  const std::vector<double>& a = out(r, "deck_accel_envelope");
  const std::vector<double>& g = out(r, "deck_accel_envelope_g");
  ASSERT_EQ(a.size(), x.size()) << what;
  ASSERT_EQ(g.size(), x.size()) << what;
  const double amax = out(r, "deck_accel_max")[0];
  ASSERT_TRUE(std::isfinite(amax) && amax > 0) << what;
  EXPECT_EQ(*std::max_element(a.begin(), a.end()), amax) << what;
  const std::vector<double>& mid = out(r, "deck_accel_midspan");
  int mids = 0, supports = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    EXPECT_NEAR(g[i], a[i] / kStandardGravity, 1e-15 * a[i]) << what << " station " << i;
    EXPECT_LE(a[i], amax) << what;
    const double frac = x[i] - std::floor(x[i]);
    if (frac == 0.5) {
      EXPECT_NEAR(a[i], mid[static_cast<std::size_t>(x[i])], 1e-12 * amax) << what << " X " << x[i];
      ++mids;
    }
    if (frac == 0.0) {
      EXPECT_LT(a[i], 1e-9 * amax) << what << " support X " << x[i];
      ++supports;
    }
  }
  EXPECT_EQ(mids, 2) << what;
  EXPECT_EQ(supports, 3) << what;
}

TEST(DeckAccelEnvelope, AgreesWithTheMaximumAndTheMidSpansInEverySolver) {
  CaseSpec spec;
  spec.params = two_spans();
  const CaseResult partial = run_case(spec);
  ASSERT_EQ(partial.status, CaseStatus::Done) << partial.error;
  expect_consistent_envelope(partial, "partial");

  spec.solver = "coupled";
  const CaseResult coupled = run_case(spec);
  ASSERT_EQ(coupled.status, CaseStatus::Done) << coupled.error;
  expect_consistent_envelope(coupled, "coupled");

  // The train path (train_passage.h): one car of the report's vehicle is the single vehicle
  // (docs/response-outputs.md "Trains": to 1e-12), station by station.
  spec.solver = "partial";
  spec.params["cars"] = 1.0;
  const CaseResult train = run_case(spec);
  ASSERT_EQ(train.status, CaseStatus::Done) << train.error;
  expect_consistent_envelope(train, "train");
  const std::vector<double>& a = out(partial, "deck_accel_envelope");
  const std::vector<double>& b = out(train, "deck_accel_envelope");
  ASSERT_EQ(a.size(), b.size());
  const double amax = out(partial, "deck_accel_max")[0];
  for (std::size_t i = 0; i < a.size(); ++i) EXPECT_NEAR(b[i], a[i], 1e-12 * amax) << "station " << i;
}

TEST(DeckAccelEnvelope, NaNWithoutTheDimensionalSpanAndOnlyWhenAsked) {
  CaseSpec spec;
  spec.params = {{"k", 2.0}, {"Vc", 1.0}, {"modes", 4.0}};
  CaseResult r = run_case(spec);
  ASSERT_EQ(r.status, CaseStatus::Done) << r.error;
  ASSERT_EQ(out(r, "deck_accel_envelope").size(), out(r, "x_station").size());
  for (double v : out(r, "deck_accel_envelope")) EXPECT_TRUE(std::isnan(v));
  for (double v : out(r, "deck_accel_envelope_g")) EXPECT_TRUE(std::isnan(v));
  // The field is computed when one of its outputs is requested: the new names count.
  spec.params = two_spans();
  spec.outputs = {"Ym"};
  EXPECT_EQ(run_case(spec).outputs.count("deck_accel_envelope"), 0u);
  for (const char* name : {"deck_accel_envelope", "deck_accel_envelope_g"}) {
    spec.outputs = {"Ym", name};
    r = run_case(spec);
    ASSERT_EQ(r.status, CaseStatus::Done) << r.error;
    EXPECT_EQ(r.outputs.count("deck_accel_envelope"), 1u) << name;
    EXPECT_TRUE(std::isfinite(out(r, "deck_accel_envelope_g")[1])) << name;
  }
}

// Share of the loads on the unit [0, k] at front pad position s: two pads of W/2 each, of length
// Lp (uniform pressure), La apart. In W.
double weight_on_unit(double s, double La, double Lp, int k) {
  auto on = [&](double c) {
    const double lo = std::max(0.0, c - 0.5 * Lp), hi = std::min<double>(k, c + 0.5 * Lp);
    return hi > lo ? (hi - lo) / Lp : 0.0;
  };
  return 0.5 * on(s) + 0.5 * on(s - La);
}

// Must show (issue 10): the reactions sum to the weight at every instant in the quasi-static
// limit, here through the case layer's histories (reaction_support0 ... reaction_support3 of a
// three-span unit, against passage_s). Mode acceleration (modal_field.h, Craig & Kurdila 2006
// section 11.5) makes each reaction the exact static one plus a dynamic remainder of order Vc:
// Vc = 0.01 (partial, 60 modes) keeps it below 1e-3 W at every sample, the loads entering and
// leaving included (pads of 0.1 spans: the share on the unit is continuous).
TEST(ReactionHistories, SumToTheWeightOnTheUnitInTheQuasiStaticLimit) {
  const int k = 3;
  const double La = 0.4, Lp = 0.1;
  CaseSpec spec;
  spec.histories = true;
  spec.params = {{"k", 3.0}, {"Vc", 0.01}, {"modes", 60.0}, {"xi_m", 0.05}, {"La", La}, {"Lp", Lp}};
  const CaseResult r = run_case(spec);
  ASSERT_EQ(r.status, CaseStatus::Done) << r.error;
  const std::vector<double>& s = r.histories.at("passage_s");
  ASSERT_EQ(r.histories.count("reaction_support" + std::to_string(k + 1)), 0u);
  double worst = 0, largest_share = 0;
  for (std::size_t n = 0; n < s.size(); ++n) {
    double sum = 0;
    for (int j = 0; j <= k; ++j) {
      const std::vector<double>& R = r.histories.at("reaction_support" + std::to_string(j));
      ASSERT_EQ(R.size(), s.size());
      sum += R[n];
    }
    const double share = weight_on_unit(s[n], La, Lp, k);
    largest_share = std::max(largest_share, share);
    worst = std::max(worst, std::abs(sum - share));
  }
  EXPECT_GT(s.size(), 500u);
  EXPECT_NEAR(largest_share, 1.0, 1e-12);  // both pads wholly on the unit at some samples
  EXPECT_LT(worst, 1e-3);
  // The histories' maxima are the envelope's reaction_max (the same samples: the passage grid;
  // the free vibration after the exit adds at most the decaying remainder, < 1e-3 here).
  for (int j = 0; j <= k; ++j) {
    const std::vector<double>& R = r.histories.at("reaction_support" + std::to_string(j));
    EXPECT_NEAR(*std::max_element(R.begin(), R.end()), out(r, "reaction_max")[j], 1e-3) << j;
  }
}

// The coupled solver's histories of the same kind: the reference unit's life, the vehicle's own
// pad forces (force_front, force_rear over one crossing, periodic with the unit: sample n of the
// life is sample n mod N of the crossing, the same grid) instead of W/2. Slow (Vc = 0.02) and
// light (M = 1e-3): the beam's inertia stays below 1e-3 W (the largest remainder is at the front
// pad's entry: 5.6e-4 W here; 1.8e-3 at Vc = 0.05, as the partially coupled solver's 1.8e-3).
TEST(ReactionHistories, CoupledSolverSumsToThePadForcesOnTheUnit) {
  const int k = 2;
  const double La = 0.4, Lp = 0.1;
  CaseSpec spec;
  spec.solver = "coupled";
  spec.histories = true;
  spec.params = {{"k", 2.0}, {"Vc", 0.02}, {"modes", 4.0}, {"xi_m", 0.05}, {"La", La},
                 {"Lp", Lp},  {"Omega", 0.5}, {"M", 1e-3}};
  const CaseResult r = run_case(spec);
  ASSERT_EQ(r.status, CaseStatus::Done) << r.error;
  const std::vector<double>& s = r.histories.at("passage_s");
  const std::vector<double>& grid = r.histories.at("s");
  const std::vector<double>& pf = r.histories.at("force_front");
  const std::vector<double>& pr = r.histories.at("force_rear");
  const long N = static_cast<long>(grid.size());
  const double ds = grid[1] - grid[0];
  double worst = 0;
  for (std::size_t n = 0; n < s.size(); ++n) {
    double sum = 0;
    for (int j = 0; j <= k; ++j) sum += r.histories.at("reaction_support" + std::to_string(j))[n];
    const long i = static_cast<long>(std::llround(s[n] / ds));
    ASSERT_NEAR(s[n], static_cast<double>(i) * ds, 1e-9);
    const long c = ((i % N) + N) % N;
    auto on = [&](double x) {
      const double lo = std::max(0.0, x - 0.5 * Lp), hi = std::min<double>(k, x + 0.5 * Lp);
      return hi > lo ? (hi - lo) / Lp : 0.0;
    };
    const double load = pf[c] * on(s[n]) + pr[c] * on(s[n] - La);
    worst = std::max(worst, std::abs(sum - load));
  }
  EXPECT_GT(s.size(), 500u);
  EXPECT_LT(worst, 1e-3);
}

// The two solvers' histories of the same passage: with a light vehicle (M = 1e-5) the coupled
// solver is the partially coupled one (docs/coupled.md "Validation", LightVehicle), so its
// reactions over the unit's life, interpolated linearly onto the partial passage grid, are the
// partial ones (3e-5 W found on reactions up to 1 W; 1e-4 W allowed for the interpolation).
// Their maxima are the coupled case's reaction_max (the passage governs it here).
TEST(ReactionHistories, CoupledWithALightVehicleIsThePartialHistory) {
  CaseSpec spec;
  spec.histories = true;
  spec.params = {{"k", 2.0},  {"Vc", 1.0},     {"La", 0.5}, {"Lp", 0.3},
                 {"M", 1e-5}, {"Omega", 1.667}};
  const CaseResult p = run_case(spec);
  spec.solver = "coupled";
  const CaseResult c = run_case(spec);
  ASSERT_EQ(p.status, CaseStatus::Done) << p.error;
  ASSERT_EQ(c.status, CaseStatus::Done) << c.error;
  const std::vector<double>& sp = p.histories.at("passage_s");
  const std::vector<double>& sc = c.histories.at("passage_s");
  for (int j = 0; j <= 2; ++j) {
    const std::string name = "reaction_support" + std::to_string(j);
    const std::vector<double>& rp = p.histories.at(name);
    const std::vector<double>& rc = c.histories.at(name);
    ASSERT_EQ(rc.size(), sc.size());
    double worst = 0;
    long compared = 0;
    for (std::size_t n = 0; n < sp.size(); ++n) {
      if (sp[n] < sc.front() || sp[n] > sc.back()) continue;
      const std::size_t i = static_cast<std::size_t>(std::upper_bound(sc.begin(), sc.end(), sp[n]) - sc.begin());
      const std::size_t lo = std::min(std::max<std::size_t>(i, 1), sc.size() - 1) - 1;
      const double t = (sp[n] - sc[lo]) / (sc[lo + 1] - sc[lo]);
      worst = std::max(worst, std::abs(rc[lo] + t * (rc[lo + 1] - rc[lo]) - rp[n]));
      ++compared;
    }
    EXPECT_GT(compared, 500) << name;
    EXPECT_LT(worst, 1e-4) << name;
    EXPECT_EQ(*std::max_element(rc.begin(), rc.end()), out(c, "reaction_max")[j]) << name;
  }
}

// Table 4.3's design (seed: 80,000 lb, 150 mph, 100 ft, k = 3, twin I-beam, dot-tlv-1975) in SI.
ParamSet table_4_3() {
  const double ft = 0.3048, lbf = 0.45359237 * 9.80665, mph = 0.44704;
  return {{"k", 3.0},           {"span_length", 100 * ft},       {"speed", 150 * mph},
          {"weight", 80000 * lbf}, {"pad_length", 30 * ft},      {"attachment_length", 50 * ft},
          {"fv", 2.0},          {"xi_v", 0.25},                   {"K", 10.0}};
}

// modes_up_to in a design (docs/design.md "Modes by frequency"): the design with the cutoff is
// the design with modes = modes_used, to 1e-12 (the same procedure on the same modes), and that
// count is every mode up to max(cutoff, 1.5 f1, f3) of the designed span (EN 1991-2 6.4.6.3.3),
// or more on a cycle of counts.
// The second design (50 mph, 150 ft spans) ends at Vc = 0.80, far from the first guess 0.5
// (f* 0.98 Hz guessed, 0.61 Hz designed), so the count changes on the way.
TEST(DesignModesUpTo, IsTheDesignWithTheCountOfItsOwnSpan) {
  ParamSet slow = table_4_3();
  slow["speed"] = 50 * 0.44704;
  slow["span_length"] = 150 * 0.3048;
  const struct {
    ParamSet params;
    double cutoff;
    bool count_changes;
  } designs[] = {{table_4_3(), 10.0, false}, {table_4_3(), 30.0, false}, {slow, 30.0, true}};
  for (const auto& [params, cutoff, count_changes] : designs) {
    CaseSpec by_cutoff;
    by_cutoff.study = "design";
    by_cutoff.params = params;
    by_cutoff.params["modes_up_to"] = cutoff;
    const CaseResult a = run_case(by_cutoff);
    ASSERT_EQ(a.status, CaseStatus::Done) << a.error;
    const int used = static_cast<int>(out(a, "modes_used")[0]);
    const double f1 = out(a, "f1")[0];
    // The fixed point: the count of the designed span's own cutoff.
    EXPECT_EQ(used, modes_for_cutoff(3, cutoff / f1, 150)) << cutoff;
    const double guess = std::get<double>(params.at("speed")) / (std::get<double>(params.at("span_length")) * 0.5);
    EXPECT_EQ(modes_for_cutoff(3, cutoff / guess, 150) != used, count_changes) << cutoff;
    CaseSpec by_count = by_cutoff;
    by_count.params.erase("modes_up_to");
    by_count.params["modes"] = static_cast<double>(used);
    const CaseResult b = run_case(by_count);
    ASSERT_EQ(b.status, CaseStatus::Done) << b.error;
    EXPECT_EQ(out(b, "modes_used")[0], used);
    for (const auto& [name, values] : b.outputs) {
      const std::vector<double>& v = out(a, name.c_str());
      ASSERT_EQ(v.size(), values.size()) << name;
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (std::isnan(values[i])) {
          EXPECT_TRUE(std::isnan(v[i])) << name;
          continue;
        }
        EXPECT_NEAR(v[i], values[i], 1e-12 * std::max(1.0, std::abs(values[i]))) << name << " cutoff " << cutoff;
      }
    }
  }
  // Without the cutoff the count is the job's modes (default k).
  CaseSpec plain;
  plain.study = "design";
  plain.params = table_4_3();
  const CaseResult c = run_case(plain);
  ASSERT_EQ(c.status, CaseStatus::Done) << c.error;
  EXPECT_EQ(out(c, "modes_used")[0], 3.0);
  // Both keys: refused, naming modes_up_to.
  plain.params["modes"] = 6.0;
  plain.params["modes_up_to"] = 30.0;
  const CaseResult both = run_case(plain);
  ASSERT_EQ(both.status, CaseStatus::Failed);
  EXPECT_NE(both.error.find("modes_up_to: give modes or modes_up_to, not both"), std::string::npos) << both.error;
}

}  // namespace
}  // namespace guideway
