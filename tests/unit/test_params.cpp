// The parameter catalogue and its rules (params.h; contract.md "Parameter names"; defaults and
// ranges from the jobs issue). Bad inputs assert the message.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "guideway/params.h"

using namespace guideway;

namespace {

ParamSet set(std::initializer_list<std::pair<const char*, ParamValue>> items) {
  ParamSet s;
  for (const auto& [k, v] : items) s.emplace(k, v);
  return s;
}

// Key and message of the first problem, or "ok".
std::string first_problem(std::string_view study, const ParamSet& given,
                          std::string_view solver = "partial") {
  try {
    complete_parameters(study, solver, given);
  } catch (const ParamError& e) {
    return e.key() + ": " + e.what();
  }
  return "ok";
}

constexpr double kPsi = 4.4482216152605 / (0.0254 * 0.0254);
constexpr double kPcf = 0.45359237 / (0.3048 * 0.3048 * 0.3048);

}  // namespace

TEST(Params, ResponseDefaults) {
  const ParamSet p = complete_parameters("response", "partial", set({{"Vc", 0.66}, {"k", 3.0}}));
  EXPECT_EQ(get_int(p, "k"), 3);
  EXPECT_EQ(get_int(p, "modes"), 3);      // default k: one band
  EXPECT_EQ(get_int(p, "harmonics"), 6);  // default 2k (seed Step 2 uses i = 1..2k)
  EXPECT_EQ(get_number(p, "La"), 0.0);
  EXPECT_EQ(get_number(p, "Lp"), 0.0);
  EXPECT_EQ(get_number(p, "xi_m"), 0.0);
  EXPECT_EQ(get_number(p, "K"), 10.0);
  EXPECT_EQ(get_number(p, "Mu"), 0.0);
  EXPECT_EQ(get_number(p, "Iv"), 1.0);
  EXPECT_EQ(get_number(p, "xi_v"), 0.25);
  EXPECT_EQ(get_number(p, "camber"), 0.0);
  EXPECT_EQ(get_int(p, "steps_per_span"), 256);
  EXPECT_EQ(get_text(p, "frame"), "common");
  EXPECT_EQ(get_number(p, "force_threshold"), 0.15);
  EXPECT_EQ(get_int(p, "max_crossings"), 60);
  EXPECT_EQ(get_number(p, "steady_tol"), 1e-4);
  EXPECT_FALSE(find_number(p, "Omega").has_value());  // optional, no default
  EXPECT_FALSE(find_number(p, "M").has_value());
  EXPECT_EQ(p.count("section"), 0u);  // only with height
}

TEST(Params, HeightBringsSectionMaterialDefaults) {
  const ParamSet p = complete_parameters(
      "response", "partial",
      set({{"speed", 67.056}, {"span_length", 30.48}, {"height", 2.0}, {"weight", 355857.7}}));
  EXPECT_EQ(get_text(p, "section"), "twin_i_beam");
  EXPECT_NEAR(get_number(p, "E"), 5e6 * kPsi, 1e-3);            // 5e6 psi (seed 4.3)
  EXPECT_NEAR(get_number(p, "density"), 150 * kPcf, 1e-9);      // 150 lb/ft^3
  EXPECT_EQ(p.count("Vc"), 0u);  // dimensional inputs are not converted here
}

TEST(Params, DesignDefaults) {
  const ParamSet p = complete_parameters(
      "design", "partial",
      set({{"weight", 355857.7}, {"speed", 67.056}, {"span_length", 30.48}, {"fv", 2.0}}));
  EXPECT_EQ(get_int(p, "k"), 1);
  EXPECT_EQ(get_int(p, "harmonics"), 2);
  EXPECT_EQ(get_number(p, "pad_length"), 0.0);
  EXPECT_EQ(get_number(p, "attachment_length"), 0.0);
  EXPECT_EQ(get_text(p, "section"), "twin_i_beam");
  EXPECT_EQ(get_text(p, "comfort"), "dot-tlv-1975");
  EXPECT_EQ(get_number(p, "comfort_scale"), 1.0);
  EXPECT_EQ(get_number(p, "vc_min"), 0.05);
  EXPECT_EQ(get_number(p, "vc_max"), 4.0);
  EXPECT_NEAR(get_number(p, "E"), 5e6 * kPsi, 1e-3);
  EXPECT_EQ(p.count("frame"), 0u);
  EXPECT_EQ(p.count("Vc"), 0u);
}

TEST(Params, ResponseRules) {
  EXPECT_EQ(first_problem("response", {}),
            "Vc: missing: a response study needs Vc (crossing frequency ratio) or speed (with "
            "span_length and EI + mass_per_length or height)");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"speed", 67.0}})),
            "speed: give Vc or speed, not both (the crossing frequency ratio follows from speed)");
  EXPECT_EQ(first_problem("response", set({{"speed", 67.0}, {"span_length", 30.0}})),
            "speed: speed needs the span's frequency to compute Vc: give EI and mass_per_length, "
            "or height");
  EXPECT_EQ(first_problem("response", set({{"speed", 67.0}, {"height", 2.0}})),
            "span_length: missing: speed needs span_length to compute Vc");
  EXPECT_EQ(first_problem("response", set({{"speed", 67.0}, {"span_length", 30.0}, {"EI", 1e10}})),
            "mass_per_length: missing: EI and mass_per_length go together");
  EXPECT_EQ(first_problem("response", set({{"speed", 67.0}, {"span_length", 30.0}, {"EI", 1e10},
                                            {"mass_per_length", 5e3}, {"height", 2.0}})),
            "EI: give either height (EI and mass_per_length follow from section, E and density) or "
            "EI and mass_per_length, not both");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"La", 0.5}, {"attachment_length", 10.0},
                                            {"span_length", 30.0}})),
            "attachment_length: give La or attachment_length, not both (La = attachment_length / "
            "span_length)");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"pad_length", 10.0}})),
            "span_length: missing: pad_length needs span_length to compute Lp");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"Omega", 1.0}, {"fv", 2.0}})),
            "fv: give Omega or fv, not both (Omega = f* / fv)");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"fv", 2.0}, {"span_length", 30.0}})),
            "fv: fv needs the span's frequency to compute Omega: give EI and mass_per_length, or "
            "height");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"M", 1.0}, {"weight", 3e5}})),
            "weight: give M or weight, not both (M = weight / (g mass_per_length span_length))");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"weight", 3e5}, {"span_length", 30.0},
                                            {"EI", 1e10}})),
            "mass_per_length: missing: EI and mass_per_length go together");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"weight", 3e5}, {"span_length", 30.0}})),
            "weight: weight needs the span's mass per length to compute M: give mass_per_length, or "
            "height");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"E", 3e10}})),
            "E: E is used only to derive the span from height; give height, or remove E");
  // A complete dimensional response case is accepted.
  EXPECT_EQ(first_problem("response", set({{"speed", 67.0}, {"span_length", 30.0}, {"height", 2.0},
                                            {"weight", 3e5}, {"fv", 2.0}, {"pad_length", 9.0},
                                            {"attachment_length", 15.0}})),
            "ok");
}

TEST(Params, DesignRules) {
  EXPECT_EQ(first_problem("design", set({{"speed", 67.0}, {"span_length", 30.0}, {"fv", 2.0}})),
            "weight: missing: a design study needs weight (required: weight, speed, span_length, fv)");
  const ParamSet base =
      set({{"weight", 3e5}, {"speed", 67.0}, {"span_length", 30.0}, {"fv", 2.0}});
  auto with = [&](const char* k, ParamValue v) {
    ParamSet s = base;
    s[k] = v;
    return s;
  };
  EXPECT_EQ(first_problem("design", with("Vc", 1.0)),
            "Vc: \"Vc\" is a response-study parameter; this is a design study");
  EXPECT_EQ(first_problem("design", with("camber_min", -0.5)),
            "camber_max: missing: camber_min and camber_max go together");
  ParamSet cam = with("camber_min", 0.5);
  cam["camber_max"] = 0.2;
  EXPECT_EQ(first_problem("design", cam), "camber_min: camber_min (0.5) must not exceed camber_max (0.2)");
  EXPECT_EQ(first_problem("design", with("vc_min", 5.0)),
            "vc_min: vc_min (5) must be below vc_max (4)");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"peak_limit", 1.0}})),
            "peak_limit: \"peak_limit\" is a design-study parameter; this is a response study");
  // Issue 11.4: comfort is a response-study key too (a comfort check), given the vehicle's scales.
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"comfort", std::string("dot-tlv-1975")}})),
            "comfort: the comfort check needs the vehicle's mass: give M, or weight with the span's "
            "mass_per_length (or height)");
}

TEST(Params, RangesAndTypes) {
  EXPECT_EQ(first_problem("response", set({{"Vc", 0.0}})), "Vc: Vc must be > 0, got 0");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"k", 0.0}})), "k: k must be >= 1, got 0");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"k", 2.5}})),
            "k: k: expected a whole number, got 2.5");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"xi_m", 1.0}})),
            "xi_m: xi_m must be < 1, got 1");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"xi_v", -0.1}})),
            "xi_v: xi_v must be >= 0, got -0.1");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"pad_length", -1.0}, {"span_length", 30.0}})),
            "pad_length: pad_length must be >= 0 m, got -1 m");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"harmonics", 501.0}})),
            "harmonics: harmonics must be <= 500, got 501");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"steps_per_span", 8.0}})),
            "steps_per_span: steps_per_span must be >= 16, got 8");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"frame", std::string("front")}})),
            "frame: frame: expected common or rear, got \"front\"");
  EXPECT_EQ(first_problem("response", set({{"Vc", std::string("fast")}})),
            "Vc: Vc: expected a dimensionless number, got the text \"fast\"");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}}), "exact"),
            "solver: solver must be partial, coupled or auto, got \"exact\"");
  EXPECT_EQ(first_problem("transient", set({{"Vc", 1.0}})),
            "study: study must be response or design, got \"transient\"");
}

TEST(Params, UnknownKeySuggestsTheClosest) {
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"spn_length", 30.0}})),
            "spn_length: unknown parameter \"spn_length\"; did you mean \"span_length\"?");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"xi_vv", 0.1}})),
            "xi_vv: unknown parameter \"xi_vv\"; did you mean \"xi_v\"?");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"wobble", 1.0}})),
            "wobble: unknown parameter \"wobble\"");
}

TEST(Params, ParameterProblemsListsEveryProblem) {
  const auto problems =
      parameter_problems("response", "partial", set({{"Vc", -1.0}, {"k", 0.0}, {"bogus", 1.0}}));
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].key(), "Vc");
  EXPECT_EQ(problems[1].key(), "bogus");
  EXPECT_EQ(problems[2].key(), "k");
}

TEST(Params, ParseValuesLikeAJobFile) {
  EXPECT_EQ(std::get<double>(parse_parameter_value("span_length", "100 ft")), 30.48);
  EXPECT_EQ(std::get<double>(parse_parameter_value("k", "3")), 3.0);
  // check_speeds: speeds in m/s, canonical JSON; 90 mph = 40.2336 m/s, 100 mph = 44.704 m/s.
  EXPECT_EQ(std::get<std::string>(parse_parameter_value("check_speeds", "[90 mph, 100 mph]")),
            "[40.2336,44.704]");
  EXPECT_EQ(std::get<std::string>(parse_parameter_value("check_speeds", "{from: 10 m/s, to: 30 m/s, step: 10 m/s}")),
            "[10,20,30]");
  EXPECT_EQ(std::get<std::string>(parse_parameter_value("check_speeds", "{linspace: [10 m/s, 20 m/s, 3]}")),
            "[10,15,20]");
  EXPECT_EQ(std::get<std::string>(parse_parameter_value("comfort", "dot-tlv-1975")), "dot-tlv-1975");
  // 0.04 g = 0.392266 m/s^2.
  EXPECT_EQ(std::get<std::string>(
                parse_parameter_value("comfort", "{table: [[2 Hz, 0.04 g], [12 Hz, 0.392266 m/s^2]]}")),
            "{\"table\":[[2,0.392266],[12,0.392266]]}");
  EXPECT_EQ(std::get<std::string>(parse_parameter_value("section", "twin_i_beam")), "twin_i_beam");
  // 1 in^4 = 4.162314256e-7 m^4; 1 in^2 = 6.4516e-4 m^2.
  EXPECT_EQ(std::get<std::string>(parse_parameter_value(
                "section", "{table: [[1 m, 1 in^4, 1 in^2], [2 m, 0.1 m^4, 0.5 m^2]]}")),
            "{\"table\":[[1,4.162314256e-07,0.00064516],[2,0.1,0.5]]}");
  EXPECT_EQ(std::get<std::string>(
                parse_parameter_value("section", "{family: box, web_thickness: 10 in, width: 3 m}")),
            "{\"family\":\"box\",\"web_thickness\":0.254,\"width\":3}");
}

TEST(Params, ParseValueErrorsNameTheKey) {
  auto message = [](std::string_view key, const std::string& text) {
    try {
      parse_parameter_value(key, text);
    } catch (const ParamError& e) {
      return e.key() + ": " + e.what();
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("span_length", "3 Hz"),
            "span_length: expected a length such as \"100 ft\" or \"30 m\", got \"3 Hz\" (\"Hz\" "
            "measures a frequency)");
  EXPECT_EQ(message("span_length", "-3 m"), "span_length: span_length must be > 0 m, got -3 m");
  EXPECT_EQ(message("speeed", "3"), "speeed: unknown parameter \"speeed\"; did you mean \"speed\"?");
  EXPECT_EQ(message("section", "tee"),
            "section: unknown section \"tee\"; expected twin_i_beam, box or single_i or {table: ...}");
  EXPECT_EQ(message("comfort", "{table: [[2 Hz, 0.04 g]]}"),
            "comfort: a table is a list of at least two rows [frequency, rms acceleration], got a list");
  EXPECT_EQ(message("comfort", "{table: [[2 Hz, 0.04 g], [1 Hz, 0.04 g]]}"),
            "comfort: table rows must be in increasing frequency (row 2)");
  EXPECT_EQ(message("check_speeds", "[90 mph, 0]"),
            "check_speeds: speed must be > 0 m/s, got \"0\"");
  EXPECT_EQ(message("Vc", "[1, 2]"),
            "Vc: expected a dimensionless number (a number or a string with a unit), got a list");
}

TEST(Params, CanonicalText) {
  EXPECT_EQ(canonical_text(0.1), "0.1");
  EXPECT_EQ(canonical_text(0.1 + 0.2), "0.30000000000000004");  // exact, not rounded
  EXPECT_EQ(canonical_text(-0.0), "0");
  EXPECT_EQ(canonical_text(3.0), "3");
  EXPECT_EQ(canonical_text(std::string("common")), "common");
}

TEST(Params, GettersCheckTypes) {
  const ParamSet p = set({{"k", 3.0}, {"frame", std::string("rear")}, {"Vc", 0.5}});
  EXPECT_EQ(get_int(p, "k"), 3);
  EXPECT_THROW(get_int(p, "Vc"), ParamError);
  EXPECT_THROW(get_number(p, "frame"), ParamError);
  EXPECT_THROW(get_text(p, "k"), ParamError);
  EXPECT_THROW(get_number(p, "missing"), ParamError);
  EXPECT_FALSE(find_number(p, "frame").has_value());
}

// The schema lists every catalogue key (schemas/job.schema.json is hand-maintained).
TEST(Params, SchemaListsEveryParameter) {
  std::ifstream in(std::string(GUIDEWAY_SOURCE_DIR) + "/schemas/job.schema.json");
  ASSERT_TRUE(in) << "schemas/job.schema.json missing";
  std::stringstream text;
  text << in.rdbuf();
  for (const auto& p : parameter_catalogue())
    EXPECT_NE(text.str().find("\"" + p.name + "\": {"), std::string::npos) << p.name;
}

// ---- the catalogue is the one source of defaults and rules (whole-guideway issue 10, 1a) ------

#include "guideway/constant_force.h"
#include "guideway/coupled.h"
#include "guideway/design.h"
#include "guideway/vehicle.h"

namespace {

double catalogue_default(const char* key) {
  const ParamInfo* p = find_parameter(key);
  EXPECT_NE(p, nullptr) << key;
  EXPECT_TRUE(p != nullptr && p->default_value.has_value()) << key << " has no default";
  return std::get<double>(*p->default_value);
}

}  // namespace

// The physics structs' defaults (constant_force.h, coupled.h, design.h, vehicle.h) are those of
// the catalogue, so a problem built in code and a case from a job file mean the same thing.
TEST(Catalogue, PhysicsStructDefaultsAreTheCatalogues) {
  const PartialProblem pp;
  EXPECT_EQ(pp.k, catalogue_default("k"));
  EXPECT_EQ(pp.La, catalogue_default("La"));
  EXPECT_EQ(pp.Lp, catalogue_default("Lp"));
  EXPECT_EQ(pp.xi_m, catalogue_default("xi_m"));
  EXPECT_EQ(pp.camber, catalogue_default("camber"));
  EXPECT_EQ(pp.steps_per_span, catalogue_default("steps_per_span"));
  EXPECT_EQ(pp.frame == FourierFrame::Common ? "common" : "rear",
            std::get<std::string>(*find_parameter("frame")->default_value));
  // modes = 0 and harmonics = 0 mean the catalogue's rules "k" and "2k".
  EXPECT_EQ(pp.modes, 0);
  EXPECT_EQ(find_parameter("modes")->default_rule, "k");
  EXPECT_EQ(pp.harmonics, 0);
  EXPECT_EQ(find_parameter("harmonics")->default_rule, "2k");
  const VehicleParams v;
  EXPECT_EQ(v.K, catalogue_default("K"));
  EXPECT_EQ(v.Mu, catalogue_default("Mu"));
  EXPECT_EQ(v.Iv, catalogue_default("Iv"));
  EXPECT_EQ(v.xi_v, catalogue_default("xi_v"));
  const CoupledProblem cp;
  EXPECT_EQ(cp.k, catalogue_default("k"));
  EXPECT_EQ(cp.La, catalogue_default("La"));
  EXPECT_EQ(cp.Lp, catalogue_default("Lp"));
  EXPECT_EQ(cp.xi_m, catalogue_default("xi_m"));
  EXPECT_EQ(cp.camber, catalogue_default("camber"));
  EXPECT_EQ(cp.steps_per_span, catalogue_default("steps_per_span"));
  EXPECT_EQ(cp.steady_tol, catalogue_default("steady_tol"));
  EXPECT_EQ(cp.max_crossings, catalogue_default("max_crossings"));
  const DesignProblem dp;
  EXPECT_EQ(dp.k, catalogue_default("k"));
  EXPECT_EQ(dp.xi_m, catalogue_default("xi_m"));
  EXPECT_EQ(dp.camber, catalogue_default("camber"));
  EXPECT_EQ(dp.pad_length, catalogue_default("pad_length"));
  EXPECT_EQ(dp.attachment_length, catalogue_default("attachment_length"));
  EXPECT_EQ(dp.vc_min, catalogue_default("vc_min"));
  EXPECT_EQ(dp.vc_max, catalogue_default("vc_max"));
  EXPECT_EQ(dp.steps_per_span, catalogue_default("steps_per_span"));
}

// Default problems are valid, and so is every value the catalogue admits at its bounds: the
// physics' own checks never refuse what the catalogue lets through.
TEST(Catalogue, DefaultProblemsAreValidAndCatalogueBoundsPassThePhysics) {
  PartialProblem pp;
  EXPECT_NO_THROW(pp.validate());
  CoupledProblem cp;
  cp.Omega = 1.0;
  cp.M = 0.1;
  EXPECT_NO_THROW(cp.validate());
  pp.steps_per_span = cp.steps_per_span = static_cast<int>(find_parameter("steps_per_span")->min);
  pp.xi_m = cp.xi_m = 0.999;  // catalogue: [0, 1)
  pp.camber = cp.camber = find_parameter("camber")->min;
  pp.harmonics = cp.harmonics = static_cast<int>(find_parameter("harmonics")->min);
  cp.max_crossings = static_cast<int>(find_parameter("max_crossings")->min);
  EXPECT_NO_THROW(pp.validate());
  EXPECT_NO_THROW(cp.validate());
}

// Every default obeys its own rule, and every documented line shows the default.
TEST(Catalogue, DefaultsObeyTheirRulesAndAreDocumented) {
  for (const ParamInfo& p : parameter_catalogue()) {
    if (p.default_value) {
      EXPECT_NO_THROW(check_parameter(p, *p.default_value)) << p.name;
      EXPECT_NE(p.doc_line().find("(default " + p.default_text + ")"), std::string::npos) << p.name;
    }
    if (p.default_when == DefaultWhen::Never) {
      EXPECT_FALSE(p.default_value.has_value()) << p.name;
    }
    EXPECT_EQ(p.description.find("default 0.05"), std::string::npos) << "default text duplicated in " << p.name;
  }
  // complete_parameters fills exactly the catalogue's defaults (contract.md "Parameter names").
  const ParamSet r = complete_parameters("response", "partial", set({{"Vc", 1.0}}));
  for (const ParamInfo& p : parameter_catalogue())
    if (p.default_value && (p.studies & kResponse) &&
        (p.default_when == DefaultWhen::Always || p.default_when == DefaultWhen::Response)) {
      EXPECT_EQ(canonical_text(r.at(p.name)), canonical_text(*p.default_value)) << p.name;
    }
  const ParamSet d = complete_parameters(
      "design", "partial",
      set({{"weight", 355857.7}, {"speed", 67.056}, {"span_length", 30.48}, {"fv", 2.0}}));
  for (const ParamInfo& p : parameter_catalogue())
    if (p.default_value && (p.studies & kDesign) && p.default_when != DefaultWhen::Response) {
      EXPECT_EQ(canonical_text(d.at(p.name)), canonical_text(*p.default_value)) << p.name;
    }
}

// Messages print whole numbers as integers (issue 10: "k must be >= 1, got 0.000000").
TEST(Catalogue, MessagesPrintIntegersAsIntegers) {
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"k", 0.0}})), "k: k must be >= 1, got 0");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"steps_per_span", 100000.0}})),
            "steps_per_span: steps_per_span must be <= 65536, got 100000");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"max_crossings", 1.0}})),
            "max_crossings: max_crossings must be >= 2, got 1");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"k", 2.0}, {"modes", 1000.0}})),
            "modes: modes must be <= 50 per span (100 for k = 2), got 1000: beyond, the modal sums "
            "lose their accuracy");
  EXPECT_EQ(display_number(1e6), "1000000");
  EXPECT_EQ(display_number(0.05), "0.05");
  EXPECT_EQ(display_number(-0.0), "0");
}

// Physical bounds where the numerics stop being valid (hardening issue 12, item 4): each of the
// review's probes is refused before any case runs, naming the key.
TEST(Catalogue, PhysicalBoundsRefuseWhatTheNumericsCannotDo) {
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"modes", 40000.0}})),
            "modes: modes must be <= 1000, got 40000");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"La", 1e12}})),
            "La: La must be <= 20, got 1000000000000");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"Lp", 1e6}})),
            "Lp: Lp must be <= 20, got 1000000");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"camber", 1e300}})),
            "camber: camber must be <= 1000, got 1e+300");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"camber", -1e300}})),
            "camber: camber must be >= -1000, got -1e+300");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1e9}})), "Vc: Vc must be <= 100, got 1000000000");
  EXPECT_EQ(first_problem("response", set({{"Vc", 1.0}, {"span_length", 30.0},
                                           {"attachment_length", 1e6}})),
            "attachment_length: attachment_length must be <= 20 span lengths, got 1000000 m for "
            "span_length 30 m");
}

// Canonical numbers: 15 significant digits, the digits case ids hash.
TEST(Catalogue, CanonicalNumbers) {
  EXPECT_EQ(canonical_number(0.07500000000000001), 0.075);
  EXPECT_EQ(canonical_number(1.5000000000000002), 1.5);
  EXPECT_EQ(canonical_number(0.1 + 0.2), 0.3);
  EXPECT_EQ(canonical_number(30.48), 30.48);
  EXPECT_EQ(canonical_number(-0.0), 0.0);
  EXPECT_FALSE(std::signbit(canonical_number(-0.0)));
  EXPECT_EQ(canonical_number(canonical_number(2402.7696)), canonical_number(2402.7696));
}

// The bare-number rule (usability issue 11, item 1): a dimensional key needs a unit, unless SI is
// asked for; the message names the quantity and shows how to write it.
TEST(Catalogue, BareDimensionalNumbersAreRefusedUnlessSI) {
  auto message = [](std::string_view key, const std::string& text) {
    try {
      parse_parameter_value(key, text);
    } catch (const ParamError& e) {
      return e.key() + ": " + e.what();
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("weight", "60000"),
            "weight: bare number 60000 for a force: write \"60000 lb\" or \"60000 N\", or set "
            "units: si (--units si on the command line) to read bare numbers as N");
  EXPECT_EQ(message("span_length", "100"),
            "span_length: bare number 100 for a length: write \"100 ft\" or \"100 m\", or set "
            "units: si (--units si on the command line) to read bare numbers as m");
  EXPECT_NE(message("fv", "2").find("write \"2 Hz\""), std::string::npos);
  EXPECT_NE(message("E", "3e10").find("bare number 3e10 for a pressure"), std::string::npos);
  EXPECT_NE(message("check_speeds", "[90 mph, 100]").find("bare number 100 for a speed"),
            std::string::npos);
  EXPECT_NE(message("comfort", "{table: [[1, 0.04 g], [2 Hz, 0.04 g]]}").find("bare number 1 for a frequency"),
            std::string::npos);
  EXPECT_NE(message("section", "{family: box, width: 3}").find("bare number 3 for a length"),
            std::string::npos);
  EXPECT_NE(message("check_speeds", "{from: 10, to: 20 mph, step: 5 mph}").find("bare number 10"),
            std::string::npos);
  // Zero is zero in every unit; nondimensional keys stay bare.
  EXPECT_EQ(std::get<double>(parse_parameter_value("pad_length", "0")), 0.0);
  EXPECT_EQ(std::get<double>(parse_parameter_value("Vc", "0.66")), 0.66);
  // SI asked for: the bare number is SI.
  EXPECT_EQ(std::get<double>(parse_parameter_value("weight", "60000", BareNumbers::SI)), 60000.0);
  EXPECT_EQ(std::get<double>(parse_parameter_value("span_length", "100ft")), 30.48);
}

// Structured values are checked key by key (usability issue 11, item 2): section families take
// the dimensions of section.cpp only.
TEST(Catalogue, SectionFamiliesTakeTheirOwnDimensions) {
  auto message = [](const std::string& text) {
    try {
      parse_parameter_value("section", text);
    } catch (const ParamError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  EXPECT_EQ(message("{family: box, web: 10 in}"),
            "unknown dimension \"web\" of section family box; expected width, flange_width, "
            "flange_thickness, web_thickness or max_height");
  EXPECT_EQ(message("{family: twin_i_beam, width: 3 m}"),
            "unknown dimension \"width\" of section family twin_i_beam; expected max_height");
  EXPECT_EQ(message("{family: single_i, web_thicknes: 1 in}"),
            "unknown dimension \"web_thicknes\" of section family single_i; expected width, "
            "flange_width, flange_thickness, web_thickness or max_height (did you mean "
            "\"web_thickness\"?)");
  EXPECT_EQ(message("{family: box, width: 0 m}"), "section width must be > 0 m, got \"0 m\"");
  EXPECT_EQ(message("{family: box, width: 3 m, flange_width: 3 m}"),
            "give width or flange_width (the same dimension), not both");
  EXPECT_EQ(message("{family: box, width: 3 m, web_thickness: 10 in, max_height: 6 m}"), "(no error)");
}
