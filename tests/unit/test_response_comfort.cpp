// Comfort in response studies and the dimensional companions of the response outputs (issue 11,
// items 1 and 4): an existing guideway gets the same comfort verdict as the design study gives
// the guideway it designs, and the SI outputs are the nondimensional ones times the scales of
// seed Table 2.1 (y* = 2 W l_s^3 / (pi^4 EI), accelerations in omega_v^2 y*, moments in
// 2 W l_s / pi^2), computed here by hand.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <string>

#include "guideway/study.h"
#include "guideway/table.h"
#include "guideway/units.h"

namespace guideway {
namespace {

constexpr double kPi = std::numbers::pi;
constexpr double kFt = 0.3048, kMph = 0.44704, kLbf = 0.45359237 * 9.80665;

// The design study's 3-span guideway for 60,000 lb at 150 mph, 100 ft spans, fv = 1 Hz.
CaseResult design_case() {
  CaseSpec d;
  d.study = "design";
  d.params = {{"k", 3.0}, {"span_length", 100 * kFt}, {"speed", 150 * kMph},
              {"weight", 60000 * kLbf}, {"fv", 1.0}};
  return run_case(d);
}

CaseSpec check_of(const CaseResult& design, double speed) {
  CaseSpec r;
  r.params = {{"k", 3.0},
              {"span_length", 100 * kFt},
              {"speed", speed},
              {"weight", 60000 * kLbf},
              {"fv", 1.0},
              {"EI", design.outputs.at("EI")[0]},
              {"mass_per_length", design.outputs.at("mass_per_length")[0]},
              {"comfort", std::string("dot-tlv-1975")}};
  return r;
}

TEST(ResponseComfort, AnExistingGuidewayGetsTheDesignStudysVerdict) {
  const CaseResult d = design_case();
  ASSERT_EQ(d.status, CaseStatus::Done) << d.error;
  // At the design speed the designed guideway is at the limit: the same comfort specification
  // code (comfort.h) and rule (largest front/rear rms over permissible) give the same ratio.
  const CaseResult r = run_case(check_of(d, 150 * kMph));
  ASSERT_EQ(r.status, CaseStatus::Done) << r.error;
  EXPECT_NEAR(r.outputs.at("comfort_ratio")[0], d.outputs.at("comfort_ratio")[0], 1e-9);
  EXPECT_EQ(r.outputs.at("limiting_harmonic")[0], d.outputs.at("limiting_harmonic")[0]);
  EXPECT_NEAR(r.outputs.at("limiting_frequency")[0], d.outputs.at("limiting_frequency")[0], 1e-9);
  EXPECT_EQ(r.outputs.at("comfort_ok")[0], 1.0);
  // Same deflection in metres as the design's y_m, same y*.
  EXPECT_NEAR(r.outputs.at("Ym_m")[0], d.outputs.at("ym")[0], 1e-9 * d.outputs.at("ym")[0]);
  EXPECT_NEAR(r.outputs.at("y_star")[0], d.outputs.at("y_star")[0], 1e-12);
  // Faster than designed for: the limit is exceeded (harmonic 3 at 2.93 Hz: 1.30 x the limit).
  const CaseResult fast = run_case(check_of(d, 200 * kMph));
  ASSERT_EQ(fast.status, CaseStatus::Done) << fast.error;
  EXPECT_GT(fast.outputs.at("comfort_ratio")[0], 1.0);
  EXPECT_EQ(fast.outputs.at("comfort_ok")[0], 0.0);
  // comfort_scale multiplies the permissible levels: twice the levels, half the ratio.
  CaseSpec scaled = check_of(d, 200 * kMph);
  scaled.params["comfort_scale"] = 2.0;
  const CaseResult half = run_case(scaled);
  ASSERT_EQ(half.status, CaseStatus::Done) << half.error;
  EXPECT_NEAR(half.outputs.at("comfort_ratio")[0], fast.outputs.at("comfort_ratio")[0] / 2, 1e-12);
}

TEST(ResponseComfort, DimensionalCompanionsAreTheScaledOutputs) {
  const double l = 100 * kFt, EI = 6.0e9, rho_a = 2800, W = 60000 * kLbf, fv = 1.2;
  CaseSpec c;
  c.params = {{"k", 1.0}, {"span_length", l}, {"speed", 120 * kMph}, {"weight", W},
              {"fv", fv},  {"EI", EI},         {"mass_per_length", rho_a}};
  const CaseResult r = run_case(c);
  ASSERT_EQ(r.status, CaseStatus::Done) << r.error;
  const double y_star = 2 * W * l * l * l / (std::pow(kPi, 4) * EI);
  const double wv = 2 * kPi * fv, accel = wv * wv * y_star;  // m/s^2 per omega_v^2 y*
  EXPECT_NEAR(r.outputs.at("y_star")[0], y_star, 1e-12 * y_star);
  EXPECT_NEAR(r.outputs.at("Ym_m")[0], r.outputs.at("Ym")[0] * y_star, 1e-12);
  const double moment = 2 * W * l / (kPi * kPi);
  EXPECT_NEAR(r.outputs.at("Mtm_Nm")[0], r.outputs.at("Mtm")[0] * moment, 1e-9 * moment);
  const auto& rms = r.outputs.at("rms_front");
  for (std::size_t i = 0; i < rms.size(); ++i) {
    EXPECT_NEAR(r.outputs.at("rms_front_ms2")[i], rms[i] * accel, 1e-9 * accel);
    EXPECT_NEAR(r.outputs.at("rms_front_g")[i], rms[i] * accel / kStandardGravity, 1e-9);
    EXPECT_NEAR(r.outputs.at("rms_rear_g")[i], r.outputs.at("rms_rear")[i] * accel / kStandardGravity,
                1e-9);
    // Harmonic i + 1 of the span-crossing frequency v / (k l_s), seed eq. 3.12.
    EXPECT_NEAR(r.outputs.at("freq_hz")[i], static_cast<double>(i + 1) * 120 * kMph / l, 1e-9);
  }
  EXPECT_NEAR(r.outputs.at("peak_accel_front_ms2")[0], r.outputs.at("peak_accel_front_g")[0] * kStandardGravity,
              1e-9);
  // No comfort asked: no verdict.
  EXPECT_TRUE(std::isnan(r.outputs.at("comfort_ratio")[0]));
  EXPECT_TRUE(std::isnan(r.outputs.at("comfort_ok")[0]));
}

TEST(ResponseComfort, NondimensionalCasesHaveNoSiCompanions) {
  CaseSpec c;
  c.params = {{"k", 1.0}, {"Vc", 0.5}, {"Omega", 0.5}, {"M", 0.5}};
  const CaseResult r = run_case(c);
  ASSERT_EQ(r.status, CaseStatus::Done) << r.error;
  EXPECT_TRUE(std::isnan(r.outputs.at("Ym_m")[0]));     // y* needs the span's EI and W
  EXPECT_TRUE(std::isnan(r.outputs.at("freq_hz")[0]));  // Hz need fv
  // In g the accelerations need only M and Omega: omega_v^2 y* = 2 M g / Omega^2.
  EXPECT_NEAR(r.outputs.at("rms_front_g")[0], r.outputs.at("rms_front")[0] * 2 * 0.5 / 0.25, 1e-12);
}

TEST(ResponseComfort, ComfortWithoutTheScalesIsAnErrorNamingWhatIsMissing) {
  CaseSpec c;
  c.params = {{"k", 1.0}, {"Vc", 0.5}, {"comfort", std::string("dot-tlv-1975")}};
  CaseResult r = run_case(c);
  EXPECT_EQ(r.status, CaseStatus::Failed);
  EXPECT_NE(r.error.find("comfort"), std::string::npos) << r.error;
  EXPECT_NE(r.error.find("mass"), std::string::npos) << r.error;
  c.params = {{"k", 1.0}, {"Vc", 0.5}, {"M", 0.5}, {"Omega", 0.5}, {"comfort_scale", 2.0}};
  r = run_case(c);
  EXPECT_EQ(r.status, CaseStatus::Failed);
  EXPECT_NE(r.error.find("Hz"), std::string::npos) << r.error;
}

// guideway table on a response cube with a comfort check: one line per speed with the verdict.
TEST(ResponseComfort, TablePrintsASpeedBySpeedCheck) {
  const CaseResult d = design_case();
  ASSERT_EQ(d.status, CaseStatus::Done) << d.error;
  Cube cube;
  cube.attrs["study"] = "response";
  cube.dims = {{"speed", 2, false, {{"speed", "m/s", false, {150 * kMph, 200 * kMph}, {}}}}};
  cube.status = {1, 1};
  cube.case_id = {"a", "b"};
  cube.error = {"", ""};
  std::vector<CaseResult> results = {run_case(check_of(d, 150 * kMph)), run_case(check_of(d, 200 * kMph))};
  cube.harmonic = results[0].outputs.at("rms_front_g").size();
  for (const char* name : {"comfort_ratio", "limiting_harmonic", "limiting_frequency", "comfort_ok"}) {
    CubeVariable v{name, "1", "", TrailingDim::None, {}};
    for (const auto& r : results) v.data.push_back(r.outputs.at(name)[0]);
    cube.outputs.push_back(v);
  }
  for (const char* name : {"rms_front_g", "rms_rear_g", "permissible_rms"}) {
    CubeVariable v{name, "1", "", TrailingDim::Harmonic, {}};
    for (const auto& r : results)
      v.data.insert(v.data.end(), r.outputs.at(name).begin(), r.outputs.at(name).end());
    cube.outputs.push_back(v);
  }
  const std::string md = render_tables(cube, TableOptions{});
  // 150 mph: harmonic 3 at 2.20 Hz, limit 0.040 g sqrt(3 / 2.2) = 0.04671 g (dot-tlv-1975).
  EXPECT_NE(md.find("| 150 | 3 | 2.20 | 0.04671 | 0.04671 | 1.000 | ok |"), std::string::npos) << md;
  EXPECT_NE(md.find("| 200 | 3 | 2.93 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| exceeds |"), std::string::npos) << md;
  EXPECT_NE(md.find("1 ok, 1 exceeding the comfort limit"), std::string::npos) << md;
}

}  // namespace
}  // namespace guideway
