// Hostile inputs of the whole-guideway features (issue 10 review), at the engine's layers: the
// rules parameter_problems applies before any case runs (engine/src/input/case_rules.cpp), the
// train file reader (train_input.cpp) and the irregularity's canonical text (spec_text.cpp).
// Each case here ran and failed, ran for minutes, or was read wrongly before; the whole catalogue
// through the binary is tests/python/test_hostile_inputs.py.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "guideway/job.h"
#include "guideway/params.h"
#include "guideway/spec_text.h"
#include "guideway/train_input.h"

namespace guideway {
namespace {

// The first problem parameter_problems finds, as "key: message", or "(none)".
std::string first(std::string_view study, std::string_view solver, const ParamSet& p) {
  const auto problems = parameter_problems(study, solver, p);
  return problems.empty() ? "(none)" : problems.front().key() + ": " + problems.front().what();
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

// The seed's Table 4.4 guideway and Table 4.3 vehicle, in SI.
ParamSet table44() {
  return {{"k", 3.0},          {"span_length", 30.48}, {"EI", 27062352218.3528},
          {"mass_per_length", 3853.0}, {"speed", 67.056}, {"weight", 355857.729},
          {"fv", 2.0},         {"attachment_length", 15.24}, {"pad_length", 9.144}};
}

TEST(HostileRules, CombinationsThatEveryCaseWouldFailOn) {
  const ParamSet span20 = {{"span_length", 20.0}, {"Vc", 0.5}};
  auto with = [](ParamSet p, std::initializer_list<std::pair<const char*, ParamValue>> more) {
    for (const auto& [k, v] : more) p[k] = v;
    return p;
  };
  // study.cpp solve_response: "a train runs with solver partial or coupled".
  EXPECT_TRUE(has(first("response", "auto", with(span20, {{"train", std::string("HSLM-A1")}})),
                  "train: solver auto does not take trains yet"));
  // set_coupled_train: an HSLM train's cars have 4 or 2 axles, no body.
  EXPECT_TRUE(has(first("response", "coupled",
                        with(span20, {{"train", std::string("HSLM-A3")}, {"Omega", 1.0}, {"M", 0.5}})),
                  "HSLM-A3 is an axle train"));
  // coupled_problem: the single vehicle needs Omega and M.
  EXPECT_TRUE(has(first("response", "coupled", {{"Vc", 1.0}}), "Omega: the fully coupled solver"));
  EXPECT_EQ(first("response", "coupled", {{"Vc", 1.0}, {"Omega", 1.0}, {"M", 0.5}}), "(none)");
  // run_train had no pier model: pier_height was ignored and the case marked done.
  ParamSet beam = table44();
  beam.erase("attachment_length");
  beam.erase("pad_length");
  EXPECT_TRUE(has(first("response", "partial",
                        with(beam, {{"train", std::string("HSLM-A1")}, {"pier_height", 10.0}})),
                  "pier_height: the pier model with a train runs with solver coupled only"));
  EXPECT_TRUE(has(first("response", "partial", with(table44(), {{"pier_area", 1.0}})),
                  "pier_area needs pier_height"));
  EXPECT_TRUE(has(first("response", "partial", with(span20, {{"modes_up_to", 30.0}})),
                  "modes_up_to needs the span's first frequency"));
  EXPECT_TRUE(has(first("response", "partial", with(table44(), {{"modes_up_to", 30.0}, {"modes", 3.0}})),
                  "give modes or modes_up_to, not both"));
  EXPECT_TRUE(has(first("response", "partial", {{"k", 3.0}, {"Vc", 1.0}, {"headway", std::string("2 s")}}),
                  "headway as a time needs the case's speed"));
  // design_case.cpp: total_wk is a response check; irregularity acts through total only.
  ParamSet design = {{"weight", 355857.729}, {"speed", 67.056}, {"span_length", 30.48}, {"fv", 2.0}};
  EXPECT_TRUE(has(first("design", "partial", with(design, {{"comfort_measure", std::string("total_wk")}})),
                  "a design study takes harmonic or total"));
  EXPECT_TRUE(has(first("design", "partial",
                        with(design, {{"irregularity", std::string("{\"psd\":\"german-low\"}")}})),
                  "irregularity in a design study acts through comfort_measure: total"));
  EXPECT_EQ(first("response", "partial", table44()), "(none)");
}

TEST(HostileRules, HeadwayMustExceedTheUnitPlusTheVehicle) {
  // constant_force.cpp: headway > k + La + Lp spans: 3 + 0.5 + 0.3 = 3.8 spans = 115.824 m.
  ParamSet p = table44();
  p["headway"] = 115.0;
  EXPECT_TRUE(has(first("response", "partial", p), "headway: headway must be longer than the unit "
                                                    "plus the vehicle (3.8 spans, 115.824 m"));
  p["headway"] = 116.0;
  EXPECT_EQ(first("response", "partial", p), "(none)");
  // A time at the case's speed: 1.7 s x 67.056 m/s = 114 m (refused), 1.8 s = 120.7 m (kept).
  p["headway"] = std::string("1.7 s");
  EXPECT_TRUE(has(first("response", "partial", p), "(1.7 s at 67.056 m/s)"));
  p["headway"] = std::string("1.8 s");
  EXPECT_EQ(first("response", "partial", p), "(none)");
  // HSLM-A1: 397.525 m of axles on a 20 m span, k = 1: 20.876 spans (train_passage.cpp extent).
  const ParamSet train = {{"span_length", 20.0}, {"Vc", 0.5}, {"train", std::string("HSLM-A1")},
                          {"headway", 417.0}};
  EXPECT_TRUE(has(first("response", "partial", train), "plus the train (20.8762 spans"));
}

TEST(HostileRules, ModeCutoffAndMemoryAreBoundedBeforeTheCaseRuns) {
  ParamSet p = table44();  // f* = 4.481 Hz
  p["modes_up_to"] = 1e6;
  EXPECT_TRUE(has(first("response", "partial", p), "more than the 150 modes allowed"));
  p["modes_up_to"] = 30.0;
  EXPECT_EQ(first("response", "partial", p), "(none)");
  // 61 spans of travel x 65536 steps, 401 stations, 20 modes: about 9 GB (ended in bad_alloc).
  const ParamSet big = {{"Vc", 1.0}, {"k", 20.0}, {"La", 20.0}, {"Lp", 20.0}, {"steps_per_span", 65536.0}};
  EXPECT_TRUE(has(first("response", "partial", big), "steps_per_span: the case would need about 9.06 GB"));
  // A train of 1000 cars 1000 km apart on a 20 m span: refused, not std::bad_alloc.
  const ParamSet cars = {{"span_length", 20.0}, {"Vc", 0.5}, {"cars", 1000.0}, {"car_spacing", 1e6}};
  EXPECT_TRUE(has(first("response", "partial", cars), "car_spacing: the case would need about"));
  // The report's cases stay far below the 2 GB (docs/job-files.md, "Limits").
  EXPECT_EQ(first("response", "partial", {{"Vc", 1.0}, {"k", 3.0}, {"La", 0.5}, {"Lp", 0.3}}), "(none)");
}

TEST(HostileRules, IrregularityBandIsBoundedForTheQuadrature) {
  auto irr = [](const std::string& text) { return parse_parameter_value("irregularity", text); };
  EXPECT_THROW(irr("{psd: german-low, wavelengths: [1 mm, 1 m]}"), ParamError);
  EXPECT_THROW(irr("{psd: german-low, wavelengths: [1 m, 1e6 km]}"), ParamError);
  EXPECT_THROW(irr("{psd: german-low, scale: 1e308}"), ParamError);
  EXPECT_THROW(irr("{psd: {table: [[1, 1e300], [2, 1e300]]}}"), ParamError);
  ParamSet p = table44();
  // Short wavelengths against a long attachment are no longer refused (the quadrature's tolerance
  // is relative to the whole band: Irregularity.ManyPiecesOfTheBand).
  p["irregularity"] = irr("{psd: german-low, wavelengths: [2 cm, 1 m]}");
  EXPECT_EQ(first("response", "partial", p), "(none)");
  // Whole numbers of 100000 and more are written "1e+05": read back as numbers (was: yaml-cpp
  // "bad conversion" when the case ran).
  const IrregularitySpec s = irregularity_from_text(std::get<std::string>(
      irr("{psd: german-low, components: 100000, seed: 4000000000}")));
  EXPECT_EQ(s.components, 100000);
  EXPECT_EQ(s.seed, 4000000000ull);
}

// A scratch directory for train files, removed afterwards.
struct Dir {
  std::filesystem::path dir;
  Dir() {
    dir = std::filesystem::temp_directory_path() /
          ("guideway-hostile-" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    std::filesystem::create_directories(dir);
  }
  ~Dir() { std::filesystem::remove_all(dir); }
  std::string read(const std::string& name, const std::string& bytes) const {
    std::ofstream(dir / name, std::ios::binary) << bytes;
    const std::string job = "guideway: 1\nname: t\nfixed:\n  span_length: 20 m\n  Vc: 0.5\n  train: {file: " +
                            name + "}\n";
    std::ofstream(dir / "job.yaml") << job;
    try {
      const Job j = load_job(dir / "job.yaml");
      return get_text(j.fixed, "train");
    } catch (const JobError& e) {
      return "error: " + e.diagnostics().front().message;
    }
  }
};

TEST(HostileTrainFiles, BytesNumbersColumnsAndDocumentsAreChecked) {
  Dir d;
  const std::string rows = "car,position [m],load [kN]\ncoach,0,170\ncoach,2.5,170\n";
  const std::string ok = d.read("a.csv", rows);
  EXPECT_EQ(ok.rfind("{\"name\":\"a\"", 0), 0u) << ok;
  // A byte order mark (spreadsheets write one) is not part of the first column's name.
  EXPECT_EQ(d.read("a.csv", "\xEF\xBB\xBF" + rows), ok);
  EXPECT_TRUE(has(d.read("b.csv", "car,position [m],load [kN]\ncaf\xE9,0,170\n"), "b.csv:2:4: byte 0xE9 is not UTF-8"));
  EXPECT_TRUE(has(d.read("c.csv", std::string("car,position [m],load [kN]\nc\0a,0,170\n", 36)), "NUL byte"));
  EXPECT_TRUE(has(d.read("e.csv", "car,position [m],load [kN],load [kN]\nc,0,170,1\n"), "column \"load\" is given twice"));
  EXPECT_TRUE(has(d.read("f.csv", "car,position [m],load [kN]\nc,0x10,170\n"), "got \"0x10\""));
  EXPECT_TRUE(has(d.read("g.csv", "car,position [m],load [kN]\nc,0,inf\n"), "expected a finite decimal number"));
  EXPECT_TRUE(has(d.read("h.yaml", "cars:\n  - loads: [[0 m, 170 kN]]\n---\ncars: []\n"), "a second YAML document"));
  EXPECT_TRUE(has(d.read("i.yaml", "name: [a]\ncars:\n  - loads: [[0 m, 170 kN]]\n"), "name: expected text, got a list"));
  // An anchored list of 1000 loads repeated by 200 aliases: counted as read, refused at once.
  std::string alias = "cars:\n  - &C {loads: [";
  for (int i = 0; i < 1000; ++i) alias += (i ? ", [" : "[") + std::to_string(i) + " m, 1 kN]";
  alias += "]}\n";
  for (int i = 0; i < 200; ++i) alias += "  - *C\n";
  EXPECT_TRUE(has(d.read("j.yaml", alias), "more than 100000 loads"));
  std::string many = "car,position [m],load [kN]\n";
  for (int i = 0; i < 1001; ++i) many += "c" + std::to_string(i) + "," + std::to_string(i) + ",1\n";
  EXPECT_TRUE(has(d.read("k.csv", many), "more than 1000 cars"));
  EXPECT_TRUE(has(d.read("l.csv", "car,position [m],load [kN]\n"), "no loads"));
}

TEST(HostileTrainFiles, HslmBValuesThatAreNotScalarsAreJobErrors) {
  // Was "internal error" (exit 3): the value's Scalar() of a list is "".
  EXPECT_THROW(parse_parameter_value("train", "{HSLM-B: {N: [1], d: 3 m}}"), ParamError);
  EXPECT_THROW(parse_parameter_value("train", "{HSLM-B: {N: abc, d: 3 m}}"), ParamError);
  EXPECT_THROW(parse_parameter_value("train", "{HSLM-B: {N: 10, d: {a: 1}}}"), ParamError);
}

}  // namespace
}  // namespace guideway
