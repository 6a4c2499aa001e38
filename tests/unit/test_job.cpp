// Job files (job.h; contract.md "Job file"): expansion order, value forms, case ids,
// diagnostics with file:line:column, and SHA-256 against the FIPS 180-4 / NIST CAVS vectors.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "guideway/errors.h"
#include "guideway/job.h"
#include "guideway/sha256.h"

using namespace guideway;

namespace {

std::vector<std::string> diagnostics_of(const std::string& yaml) {
  try {
    parse_job(yaml, "job.yaml");
  } catch (const JobError& e) {
    std::vector<std::string> out;
    for (const auto& d : e.diagnostics()) out.push_back(d.to_string());
    return out;
  }
  return {"(valid)"};
}

std::string only_diagnostic(const std::string& yaml) {
  const auto d = diagnostics_of(yaml);
  EXPECT_EQ(d.size(), 1u);
  return d.empty() ? std::string() : d.front();
}

const std::string kHead = "guideway: 1\nname: t\n";

}  // namespace

// FIPS 180-4 examples (NIST "SHA256.pdf" example values) and the one-million-'a' vector.
TEST(Sha256, StandardVectors) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(sha256_hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(sha256_hex(std::string(1000000, 'a')),
            "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
  Sha256 split;  // the same bytes fed in pieces across block boundaries
  split.update("abcdbcdecdefdefgefghfghighijhijkijkl");
  split.update("jklmklmnlmnomnopnopq");
  const auto d = split.digest();
  EXPECT_EQ(d[0], 0x24);
  EXPECT_EQ(d[31], 0xc1);
}

TEST(Job, ContractExampleExpandsInCOrder) {
  const Job job = parse_job(kHead + R"(study: response
solver: partial
sweep:
  - grid:
      k: [1, 3]
      Vc: {from: 0.05, to: 2.5, step: 0.05}
  - zip:
      span_length: [50 ft, 100 ft, 150 ft]
      pad_length: [15 ft, 30 ft, 45 ft]
outputs: [Ym, Mtm]
)",
                            "fig.yaml");
  ASSERT_EQ(job.dims.size(), 3u);
  EXPECT_EQ(job.dims[0].name, "k");
  EXPECT_EQ(job.dims[1].name, "Vc");
  EXPECT_EQ(job.dims[2].name, "zip1");
  EXPECT_EQ(job.dims[2].members, (std::vector<std::string>{"span_length", "pad_length"}));
  EXPECT_EQ(job.shape(), (std::vector<std::size_t>{2, 50, 3}));
  EXPECT_EQ(job.case_count(), 300u);
  // from/to/step is inclusive: 0.05 + 49 * 0.05 lands on 2.5 within rounding and is kept.
  EXPECT_EQ(std::get<double>(job.dims[1].values[0].back()), 2.5);
  // C order: the last dimension varies fastest.
  EXPECT_EQ(job.unravel(0), (std::vector<std::size_t>{0, 0, 0}));
  EXPECT_EQ(job.unravel(1), (std::vector<std::size_t>{0, 0, 1}));
  EXPECT_EQ(job.unravel(3), (std::vector<std::size_t>{0, 1, 0}));
  EXPECT_EQ(job.unravel(150), (std::vector<std::size_t>{1, 0, 0}));
  const CaseSpec c = job.case_spec(151);
  EXPECT_EQ(std::get<double>(c.params.at("k")), 3.0);
  EXPECT_EQ(std::get<double>(c.params.at("Vc")), 0.05);
  EXPECT_EQ(std::get<double>(c.params.at("span_length")), 30.48);  // 100 ft
  EXPECT_NEAR(std::get<double>(c.params.at("pad_length")), 9.144, 1e-12);
  EXPECT_EQ(job.outputs, (std::vector<std::string>{"Ym", "Mtm"}));
  EXPECT_EQ(job.study, "response");
  EXPECT_EQ(job.name, "t");
  EXPECT_EQ(job.sha256.size(), 64u);
}

TEST(Job, ValueForms) {
  const Job job = parse_job(kHead + R"(fixed:
  Vc: 1
sweep:
  - grid:
      xi_m: {linspace: [0, 0.1, 3]}
      k: {from: 1, to: 5, step: 2}
      Lp: 0.3
      La: {from: 1.0, to: 0.0, step: -0.5}
)",
                            "x");
  ASSERT_EQ(job.dims.size(), 4u);
  EXPECT_EQ(job.dims[0].size(), 3u);
  EXPECT_EQ(std::get<double>(job.dims[0].values[0][1]), 0.05);
  EXPECT_EQ(std::get<double>(job.dims[0].values[0][2]), 0.1);
  EXPECT_EQ(job.dims[1].size(), 3u);  // 1, 3, 5
  EXPECT_EQ(std::get<double>(job.dims[1].values[0][2]), 5.0);
  EXPECT_EQ(job.dims[2].size(), 1u);  // a scalar is a one-value dimension
  EXPECT_EQ(job.dims[3].size(), 3u);  // descending steps are fine
  EXPECT_EQ(std::get<double>(job.dims[3].values[0][2]), 0.0);
}

TEST(Job, ListBlockIsOneDimension) {
  const Job job = parse_job(kHead + R"(sweep:
  - list:
      - {Vc: 0.5, k: 1}
      - {Vc: 1.0, k: 3}
  - grid:
      xi_m: [0, 0.05]
  - list:
      - {Lp: 0.1}
)",
                            "x");
  ASSERT_EQ(job.dims.size(), 3u);
  EXPECT_EQ(job.dims[0].name, "list1");
  EXPECT_EQ(job.dims[0].members, (std::vector<std::string>{"Vc", "k"}));
  EXPECT_EQ(job.dims[0].size(), 2u);
  EXPECT_EQ(job.dims[2].name, "list2");
  EXPECT_EQ(job.case_count(), 4u);
  EXPECT_EQ(std::get<double>(job.case_spec(2).params.at("k")), 3.0);
}

TEST(Job, StructuredValuesAreNotSweptElementWise) {
  const Job job = parse_job(kHead + R"(study: design
fixed:
  weight: 80000 lb
  speed: 150 mph
  span_length: 100 ft
  fv: 2 Hz
  check_speeds: [90 mph, 100 mph]
sweep:
  - grid:
      comfort: [dot-tlv-1975, {table: [[1 Hz, 0.05 g], [10 Hz, 0.05 g]]}]
)",
                            "x");
  EXPECT_EQ(std::get<std::string>(job.fixed.at("check_speeds")), "[40.2336,44.704]");
  ASSERT_EQ(job.dims.size(), 1u);
  EXPECT_EQ(job.dims[0].size(), 2u);
  EXPECT_EQ(std::get<std::string>(job.dims[0].values[0][0]), "dot-tlv-1975");
}

TEST(Job, CaseIdIgnoresSpellingOrderAndDefaults) {
  const Job a = parse_job(kHead + R"(fixed:
  speed: 150 mph
  span_length: 100 ft
  height: 6 ft
)",
                          "a");
  const Job b = parse_job(kHead + R"(units: si
fixed:
  height: 1.8288
  span_length: 30.48
  speed: 67.056
  section: twin_i_beam
  E: 5e6 psi
  density: 150 lb/ft^3
  k: 1
  xi_v: 0.25
  frame: common
)",
                          "b");
  EXPECT_EQ(a.case_id(0), b.case_id(0));
  EXPECT_EQ(a.case_id(0).size(), 16u);
  // A range's accumulated steps give the same id as the value typed directly.
  const Job r = parse_job(kHead + "sweep:\n  - grid:\n      Vc: {from: 0.1, to: 0.7, step: 0.3}\n", "r");
  const Job d = parse_job(kHead + "fixed:\n  Vc: 0.7\n", "d");
  EXPECT_EQ(r.case_id(2), d.case_id(0));
  // A different physical case, study or solver has a different id.
  const Job c = parse_job(kHead + "solver: coupled\nfixed:\n  Vc: 0.7\n", "c");
  const Job e = parse_job(kHead + "fixed:\n  Vc: 0.7\n  k: 3\n", "e");
  EXPECT_NE(c.case_id(0), d.case_id(0));
  EXPECT_NE(e.case_id(0), d.case_id(0));
}

TEST(Job, DiagnosticsNameLineColumnAndKey) {
  EXPECT_EQ(only_diagnostic(kHead + "fixed:\n  Vc: 1\n  spn_length: 100 ft\n"),
            "job.yaml:5:3: fixed.spn_length: unknown parameter \"spn_length\"; did you mean "
            "\"span_length\"?");
  EXPECT_EQ(only_diagnostic(kHead + "fixed:\n  Vc: 1\n  Lp: 0.1\n  Lp: 0.2\n"),
            "job.yaml:6:3: fixed.Lp: duplicate key (first given at line 5); each key may appear once");
  EXPECT_EQ(only_diagnostic(kHead + "fixed:\n  Vc: 1\n  span_length: 3 Hz\n  pad_length: 0\n"),
            "job.yaml:5:16: fixed.span_length: expected a length such as \"100 ft\" or \"30 m\", got "
            "\"3 Hz\" (\"Hz\" measures a frequency)");
  EXPECT_EQ(only_diagnostic(kHead + "fixed:\n  Vc: 1\nsweep:\n  - grid:\n      La: []\n"),
            "job.yaml:7:11: sweep[0].grid.La: empty list: a swept key needs at least one value");
  EXPECT_EQ(only_diagnostic(kHead + "fixed:\n  Vc: 1\n  span_length: 30 m\nsweep:\n  - grid:\n"
                                    "      pad_length: [1 m, -2 m]\n"),
            "job.yaml:8:25: sweep[0].grid.pad_length: pad_length must be >= 0 m, got -2 m");
  EXPECT_EQ(only_diagnostic(kHead + "fixed:\n  span_length: 30 m\nsweep:\n  - zip:\n"
                                    "      Vc: [1, 2]\n      pad_length: [1 m, 2 m, 3 m]\n"),
            "job.yaml:8:7: sweep[0].zip.pad_length: zip lists must have equal lengths: Vc has 2 "
            "values, pad_length has 3");
  EXPECT_EQ(only_diagnostic(kHead + "fixed:\n  Vc: 1\nsweep:\n  - grid:\n      Vc: [1, 2]\n"),
            "job.yaml:7:7: sweep[0].grid.Vc: \"Vc\" is both fixed (fixed.Vc at line 4); give each "
            "parameter once");
  EXPECT_EQ(only_diagnostic(kHead + "sweep:\n  - grid:\n      Vc: [1, 2]\n  - grid:\n      Vc: [3]\n"),
            "job.yaml:7:7: sweep[1].grid.Vc: \"Vc\" is swept twice (also sweep[0].grid.Vc at line 5); "
            "give each parameter once");
  EXPECT_EQ(only_diagnostic(kHead + "fixed:\n  Vc: {from: 1, to: 0, step: 0.1}\n"),
            "job.yaml:4:7: fixed.Vc: fixed parameters take one value; move lists and ranges under sweep");
  EXPECT_EQ(only_diagnostic(kHead + "sweep:\n  - grid:\n      Vc: {from: 1, to: 0, step: 0.1}\n"),
            "job.yaml:5:11: sweep[0].grid.Vc: empty range: from 1 to 0 in steps of 0.1 gives no value");
  EXPECT_EQ(only_diagnostic(kHead + "fixed:\n  k: 2\n"),
            "job.yaml:4:3: Vc: missing: a response study needs Vc (crossing frequency ratio) or "
            "speed (with span_length and EI + mass_per_length or height); add it under fixed: or "
            "sweep:");
  EXPECT_EQ(only_diagnostic(kHead + "study: design\nfixed:\n  weight: 80000 lb\n  speed: 150 mph\n"
                                    "  span_length: 100 ft\n  fv: 2 Hz\n  Vc: 1\n"),
            "job.yaml:9:3: fixed.Vc: \"Vc\" is a response-study parameter; this is a design study");
  EXPECT_EQ(only_diagnostic("guideway: 1\nname: t\nfixed: {Vc: [1\n"),
            "job.yaml:4:1: malformed YAML: end of sequence flow not found");
  EXPECT_EQ(only_diagnostic("guideway: 2\nname: t\nfixed: {Vc: 1}\n"),
            "job.yaml:1:11: guideway: expected format version 1, got \"2\"");
  EXPECT_EQ(only_diagnostic("guideway: 1\nfixed: {Vc: 1}\n"),
            "job.yaml:1:1: name: missing: a job needs a name (letters, digits, _ . -), which names "
            "results/<name>.h5");
  EXPECT_EQ(only_diagnostic(kHead + "fixed: {Vc: 1}\noutputs: [Ym, Mtmm]\n"),
            "job.yaml:4:15: outputs[1]: unknown output \"Mtmm\" of a response study; did you mean "
            "\"Mtm\"?");
  EXPECT_EQ(only_diagnostic(kHead + "fixd: {Vc: 1}\n"),
            "job.yaml:3:1: fixd: unknown key \"fixd\"; a job file has guideway, name, study, solver, "
            "units, fixed, sweep, outputs and description (did you mean \"fixed\"?)");
}

TEST(Job, ProblemsOfSomeCasesAreCountedOnce) {
  const auto d = diagnostics_of(kHead + R"(study: design
fixed:
  weight: 80000 lb
  speed: 150 mph
  span_length: 100 ft
  fv: 2 Hz
  camber_max: 0.5
sweep:
  - grid:
      camber_min: [0, 0.6, 0.2]
)");
  ASSERT_EQ(d.size(), 1u);
  EXPECT_EQ(d[0],
            "job.yaml:12:7: sweep[0].grid.camber_min: camber_min (0.6) must not exceed camber_max "
            "(0.5) (in 1 of 3 cases, the first being case 1)");
}

TEST(Job, EveryProblemIsReportedTogether) {
  const auto d = diagnostics_of(kHead + "fixed:\n  Vc: 0\n  k: 0\n  wobble: 1\n");
  ASSERT_EQ(d.size(), 3u);
  EXPECT_EQ(d[0], "job.yaml:4:7: fixed.Vc: Vc must be > 0, got 0");
  EXPECT_EQ(d[1], "job.yaml:5:6: fixed.k: k must be >= 1, got 0");
  EXPECT_EQ(d[2], "job.yaml:6:3: fixed.wobble: unknown parameter \"wobble\"");
}

TEST(Job, UnreadableFileIsAnIoError) {
  EXPECT_THROW(load_job("/nonexistent/job.yaml"), IoError);
  EXPECT_THROW(load_job(GUIDEWAY_TEST_DATA_DIR), IoError);
}

// Every example job in tests/data/jobs: good-* parse, bad-* fail (the messages are asserted by
// tests/python/test_schema.py through the CLI).
TEST(Job, ExampleFiles) {
  const std::filesystem::path dir = std::filesystem::path(GUIDEWAY_TEST_DATA_DIR) / "jobs";
  int good = 0, bad = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.rfind("good-", 0) == 0) {
      EXPECT_NO_THROW(load_job(entry.path())) << name;
      ++good;
    } else if (name.rfind("bad-", 0) == 0) {
      EXPECT_THROW(load_job(entry.path()), JobError) << name;
      ++bad;
    }
  }
  EXPECT_GE(good, 3);
  EXPECT_GE(bad, 8);
}
