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
  // (The coupled solver needs the vehicle's Omega and M: case_rules.cpp refuses it without.)
  const Job c = parse_job(kHead + "solver: coupled\nfixed:\n  Vc: 0.7\n  Omega: 1\n  M: 0.5\n", "c");
  const Job cp = parse_job(kHead + "fixed:\n  Vc: 0.7\n  Omega: 1\n  M: 0.5\n", "cp");
  const Job e = parse_job(kHead + "fixed:\n  Vc: 0.7\n  k: 3\n", "e");
  EXPECT_NE(c.case_id(0), cp.case_id(0));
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

// ---- hostile inputs (hardening issue 12; usability issue 11) ----------------------------------

#include <sys/stat.h>

#include <chrono>
#include <cmath>
#include <fstream>

namespace {

std::string first_of(const std::string& yaml, const JobLimits& limits = {}) {
  try {
    parse_job(yaml, "job.yaml", limits);
  } catch (const JobError& e) {
    return e.diagnostics().front().to_string();
  }
  return "(valid)";
}

}  // namespace

// Units (issue 11, item 1): bare dimensional numbers are refused wherever they appear, with the
// key and how to write them; `units: si` reads them as SI; nondimensional keys stay bare.
TEST(HostileJob, BareDimensionalNumbers) {
  EXPECT_EQ(first_of(kHead + "study: design\nfixed:\n  weight: 60000\n  speed: 150 mph\n"
                     "  span_length: 100 ft\n  fv: 2 Hz\n"),
            "job.yaml:5:11: fixed.weight: bare number 60000 for a force: write \"60000 lb\" or "
            "\"60000 N\", or set units: si (--units si on the command line) to read bare numbers as N");
  EXPECT_EQ(first_of(kHead + "fixed: {Vc: 1}\nsweep:\n  - grid:\n      span_length: [30 m, 40]\n"),
            "job.yaml:6:27: sweep[0].grid.span_length: bare number 40 for a length: write \"40 ft\" "
            "or \"40 m\", or set units: si (--units si on the command line) to read bare numbers as m");
  EXPECT_NE(first_of(kHead + "fixed: {Vc: 1, span_length: 30 m}\nsweep:\n  - grid:\n"
                     "      pad_length: {from: 1, to: 3 m, step: 1 m}\n")
                .find("bare number 1 for a length"),
            std::string::npos);
  EXPECT_NE(first_of(kHead + "fixed: {Vc: 1, span_length: 30 m}\nsweep:\n  - list:\n"
                     "      - {pad_length: 1 m}\n      - {pad_length: 2}\n")
                .find("sweep[0].list[1].pad_length: bare number 2"),
            std::string::npos);
  EXPECT_NE(first_of(kHead + "study: design\nfixed:\n  weight: 60000 lb\n  speed: 150 mph\n"
                     "  span_length: 100 ft\n  fv: 2 Hz\n  comfort: {table: [[1 Hz, 0.4], [2 Hz, 0.04 g]]}\n")
                .find("bare number 0.4 for an acceleration"),
            std::string::npos);
  // units: si, once, makes the same job valid and the numbers SI.
  const Job si = parse_job(kHead + "units: si\nstudy: design\nfixed:\n  weight: 60000\n"
                           "  speed: 67.056\n  span_length: 30.48\n  fv: 2\n", "si.yaml");
  EXPECT_EQ(si.units, "si");
  EXPECT_EQ(std::get<double>(si.fixed.at("weight")), 60000.0);
  const Job us = parse_job(kHead + "units: us\nfixed: {Vc: 1, span_length: 100 ft}\n", "us.yaml");
  EXPECT_EQ(us.units, "us");
  EXPECT_EQ(std::get<double>(us.fixed.at("span_length")), 30.48);
  EXPECT_NE(first_of(kHead + "units: us\nfixed: {Vc: 1, span_length: 100}\n").find("bare number 100"),
            std::string::npos);
  EXPECT_EQ(first_of(kHead + "units: imperial\nfixed: {Vc: 1}\n"),
            "job.yaml:3:8: units: expected si (bare numbers are SI; output in SI) or us (output in "
            "US customary units), got \"imperial\"");
  // The command line's --units si does what units: si does.
  EXPECT_EQ(std::get<double>(parse_job(kHead + "fixed: {Vc: 1, span_length: 30}\n", "cli.yaml", {},
                                       BareNumbers::SI)
                                 .fixed.at("span_length")),
            30.0);
}

// Messages (issue 12, item 9): non-finite numbers name the key and say so.
TEST(HostileJob, NonFiniteNumbersAreNamed) {
  for (const char* v : {".nan", ".NaN", "-.inf", ".inf", "1e400", "-1e999", "nan"}) {
    const std::string d = first_of(kHead + "fixed: {Vc: " + std::string(v) + "}\n");
    EXPECT_NE(d.find("fixed.Vc: "), std::string::npos) << v << ": " << d;
    EXPECT_NE(d.find("not a finite number"), std::string::npos) << v << ": " << d;
  }
  EXPECT_NE(first_of(kHead + "fixed: {Vc: 1, span_length: 1e400 m}\n").find("not a finite number"),
            std::string::npos);
  EXPECT_NE(first_of(kHead + "fixed: {Vc: 1e-400}\n").find("too small to represent"), std::string::npos);
}

// Bytes and documents (issue 12, item 9): NUL, non-UTF-8 and a second document are refused with
// their line:column.
TEST(HostileJob, BytesAndDocuments) {
  EXPECT_EQ(first_of(kHead + "description: ab" + std::string(1, '\0') + "cd\nfixed: {Vc: 1}\n"),
            "job.yaml:3:16: NUL byte in the job file: a job file is UTF-8 text");
  EXPECT_EQ(first_of(kHead + "description: caf\xe9\nfixed: {Vc: 1}\n"),
            "job.yaml:3:17: byte 0xE9 is not UTF-8: a job file is UTF-8 text");
  EXPECT_EQ(first_of(kHead + "fixed: {Vc: 1}\n# \xc0\x80 overlong\n"),
            "job.yaml:4:3: byte 0xC0 is not UTF-8: a job file is UTF-8 text");
  EXPECT_EQ(first_of(kHead + "fixed: {Vc: 1}\n# \xed\xa0\x80 surrogate\n"),
            "job.yaml:4:3: byte 0xED is not UTF-8: a job file is UTF-8 text");
  EXPECT_EQ(first_of(kHead + "fixed: {Vc: 1}\n# cut \xe2\x82"),
            "job.yaml:4:7: byte 0xE2 is not UTF-8: a job file is UTF-8 text");
  EXPECT_EQ(first_of(kHead + "description: caf\xc3\xa9 \xe2\x80\x94 ok\nfixed: {Vc: 1}\n"), "(valid)");
  EXPECT_EQ(first_of(kHead + "fixed: {Vc: 1}\n---\nguideway: 1\nname: u\n"),
            "job.yaml:4:1: a second YAML document: a job file holds one document (remove the --- "
            "line and what follows, or split the file)");
  EXPECT_EQ(first_of("---\n" + kHead + "fixed: {Vc: 1}\n...\n"), "(valid)");
}

// Alias bombs (issue 12, item 4) are refused before expansion, fast.
TEST(HostileJob, AliasBombIsRefusedFast) {
  std::string bomb = "a0: &a0 [x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i <= 9; ++i) {
    bomb += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 9; ++j) bomb += (j ? ", *a" : "*a") + std::to_string(i - 1);
    bomb += "]\n";
  }
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_NE(first_of(kHead + bomb + "fixed: {Vc: 1}\nsweep:\n  - grid:\n      Vc: *a9\n")
                .find("would expand to more than 2000000 nodes"),
            std::string::npos);
  EXPECT_NE(first_of(bomb + kHead).find("would expand to more than"), std::string::npos);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 2.0);
  // Ordinary anchors still work.
  EXPECT_EQ(first_of(kHead + "fixed: {Vc: 1}\nsweep:\n  - grid:\n      k: &ks [1, 2]\n"
                     "  - zip:\n      harmonics: *ks\n      modes: [3, 4]\n"),
            "(valid)");
}

// Work bounds (issue 12, item 4): case counts with overflow checks, --max-cases, --max-memory.
TEST(HostileJob, CaseCountsAreBounded) {
  std::string grid = kHead + "sweep:\n  - grid:\n";
  for (const char* key : {"Vc", "La", "Lp", "camber", "xi_v"})
    grid += std::string("      ") + key + ": {linspace: [0.01, 1, 65536]}\n";
  const auto t0 = std::chrono::steady_clock::now();
  EXPECT_EQ(first_of(grid),
            "job.yaml:4:3: sweep: the sweep gives about 2^80 cases (65536 x 65536 x 65536 x 65536 x "
            "65536): more than 2^64; at most 10000000 (--max-cases raises the limit)");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
  EXPECT_EQ(first_of(kHead + "sweep:\n  - grid:\n      Vc: {linspace: [0.01, 1, 10000]}\n"
                     "      La: {linspace: [0, 1, 10000]}\n"),
            "job.yaml:4:3: sweep: the sweep gives 100000000 cases (10000 x 10000); at most "
            "10000000 (--max-cases raises the limit)");
  JobLimits few;
  few.max_cases = 10;
  EXPECT_EQ(first_of(kHead + "sweep:\n  - grid:\n      Vc: {from: 0.1, to: 1.1, step: 0.1}\n", few),
            "job.yaml:4:3: sweep: the sweep gives 11 cases (11); at most 10 (--max-cases raises the limit)");
  // Histories: 1000 cases of k = 20, 16384 steps, La = 20 are ~ 2.5e11 bytes (each case under
  // the 2 GB a case of case_rules.h; 65536 steps would be refused case by case).
  const std::string big = kHead + "fixed: {k: 20, steps_per_span: 16384, La: 20}\noutputs: [Ym, histories]\n"
                                  "sweep:\n  - grid:\n      Vc: {linspace: [0.1, 2, 1000]}\n";
  const std::string d = first_of(big);
  EXPECT_EQ(d.rfind("job.yaml:6:3: sweep: the job would need about ", 0), 0u) << d;
  EXPECT_NE(d.find("histories included); at most 16 GB (--max-memory raises the limit)"),
            std::string::npos) << d;
  JobLimits roomy;
  roomy.max_memory = 1e15;
  EXPECT_EQ(first_of(big, roomy), "(valid)");
  // Explicit lists are capped like ranges, before the tree is built.
  std::string list = kHead + "sweep:\n  - grid:\n      Vc: [";
  for (int i = 0; i < 1000001; ++i) list += i ? ",1" : "1";
  list += "]\n";
  const auto t1 = std::chrono::steady_clock::now();
  EXPECT_EQ(first_of(list),
            "job.yaml:5:11: sweep[0].grid.Vc: a list of more than 1000000 entries; lists are "
            "capped at 1000000 "
            "values, as ranges are");
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t1).count(), 8.0);
}

// Canonical values once (issue 12, item 5; issue 11, item 5): the swept number is the canonical
// one, the one hashed, run and stored; duplicate values are refused.
TEST(HostileJob, CanonicalValuesAndDuplicates) {
  const Job a = parse_job(kHead + "sweep:\n  - grid:\n      Vc: {from: 0.05, to: 1.5, step: 0.025}\n", "a");
  for (const auto& v : a.dims[0].values[0]) {
    const double x = std::get<double>(v);
    EXPECT_EQ(x, canonical_number(x));
  }
  EXPECT_EQ(std::get<double>(a.dims[0].values[0][1]), 0.075);  // not 0.07500000000000001
  EXPECT_EQ(std::get<double>(a.dims[0].values[0].back()), 1.5);
  // A range end spelled two ways: the same ids and bit-identical values.
  const Job b = parse_job(kHead + "sweep:\n  - grid:\n      Vc: {from: 0.05, to: 1.5000000000000002, step: 0.025}\n", "b");
  const Job c = parse_job(kHead + "sweep:\n  - grid:\n      Vc: {linspace: [0.05, 1.5, 59]}\n", "c");
  ASSERT_EQ(a.case_count(), b.case_count());
  ASSERT_EQ(a.case_count(), c.case_count());
  for (std::size_t i = 0; i < a.case_count(); ++i) {
    EXPECT_EQ(a.case_id(i), b.case_id(i)) << i;
    EXPECT_EQ(a.case_id(i), c.case_id(i)) << i;
    EXPECT_EQ(std::get<double>(a.dims[0].values[0][i]), std::get<double>(c.dims[0].values[0][i])) << i;
  }
  // Units spelled differently give the same canonical double.
  const Job ft = parse_job(kHead + "fixed: {Vc: 1, span_length: 100 ft}\n", "ft");
  const Job m = parse_job(kHead + "fixed: {Vc: 1, span_length: 30.48 m}\n", "m");
  EXPECT_EQ(std::get<double>(ft.fixed.at("span_length")), std::get<double>(m.fixed.at("span_length")));
  // Duplicates: by canonical value, in grids, zips and lists.
  EXPECT_EQ(first_of(kHead + "sweep:\n  - grid:\n      Vc: [0.5, 1, 0.5]\n"),
            "job.yaml:5:11: sweep[0].grid.Vc: value Vc = 0.5 is given twice (positions 0 and 2, "
            "counting from 0); give each value once");
  EXPECT_NE(first_of(kHead + "fixed: {Vc: 1}\nsweep:\n  - grid:\n      span_length: [100 ft, 30.48 m]\n")
                .find("value span_length = 30.48 is given twice (positions 0 and 1, counting from 0, in SI m)"),
            std::string::npos);
  EXPECT_NE(first_of(kHead + "sweep:\n  - grid:\n      Vc: [0.30000000000000004, 0.3]\n").find("given twice"),
            std::string::npos);
  EXPECT_EQ(first_of(kHead + "sweep:\n  - zip:\n      Vc: [1, 2, 1]\n      k: [1, 2, 1]\n"),
            "job.yaml:5:7: sweep[0].zip: case (Vc = 1, k = 1) is given twice (positions 0 and 2, "
            "counting from 0); give each value once");
  EXPECT_EQ(first_of(kHead + "sweep:\n  - zip:\n      Vc: [1, 2, 1]\n      k: [1, 2, 3]\n"), "(valid)");
  EXPECT_NE(first_of(kHead + "sweep:\n  - list:\n      - {Vc: 1, k: 2}\n      - {Vc: 1, k: 2}\n")
                .find("sweep[0].list: case (Vc = 1, k = 2) is given twice"),
            std::string::npos);
}

// Files (issue 12, item 4): only regular files of bounded size are read; devices and FIFOs are
// refused at once (exit 3), never read forever or waited on.
TEST(HostileJob, OnlyRegularFilesOfBoundedSize) {
  const auto t0 = std::chrono::steady_clock::now();
  auto io_message = [](const std::filesystem::path& p) {
    try {
      load_job(p);
    } catch (const IoError& e) {
      return std::string(e.what());
    } catch (const std::exception& e) {
      return std::string("not an IoError: ") + e.what();
    }
    return std::string("(read)");
  };
  EXPECT_EQ(io_message("/dev/zero"),
            "cannot read job file /dev/zero: not a regular file (a device, FIFO or socket); give "
            "the path of a YAML file");
  const auto dir = std::filesystem::temp_directory_path() / ("gw-hostile-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const auto fifo = dir / "job.fifo";
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(io_message(fifo).find("not a regular file"), std::string::npos);
  EXPECT_EQ(io_message(dir), "cannot read job file " + dir.string() + ": it is a directory");
  EXPECT_EQ(io_message(dir / "absent.yaml"), "cannot read job file " + (dir / "absent.yaml").string() +
                                                 ": no such file");
  const auto huge = dir / "huge.yaml";
  {
    std::ofstream out(huge);
    out << kHead << "description: " << std::string(kMaxJobFileBytes, 'x') << "\n";
  }
  // Too large is a job error (exit 2, UsageError) naming the limit, not an I/O failure (exit 3).
  try {
    load_job(huge);
    ADD_FAILURE() << "a job file over the limit was read";
  } catch (const UsageError& e) {
    EXPECT_NE(std::string(e.what()).find("a job file is at most 8388608 bytes (8 MiB)"),
              std::string::npos) << e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "not a UsageError: " << e.what();
  }
  std::filesystem::remove_all(dir);
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 5.0);
}

namespace guideway {
namespace {

// headway takes a distance or a time (contract: "when a headway (time or distance) is given"): a
// time is kept as "<seconds> s", a distance as metres (SI), a bare number is refused (units
// rule), and one list may not mix the two (the cube's coordinate is numbers or texts).
TEST(JobHeadway, DistanceOrTime) {
  // A time headway needs the speed (here Vc with the span: f* = 2.51 Hz, v = 76.5 m/s).
  const std::string head = kHead + "fixed: {k: 3, Vc: 1, span_length: 100 ft, EI: 1e10 N*m^2, "
                                   "mass_per_length: 1000 kg/m}\n";
  const Job a = parse_job(head + "sweep:\n  - grid:\n      headway: [2 s, 1 min]\n", "job.yaml");
  ASSERT_EQ(a.dims.size(), 1u);
  EXPECT_EQ(std::get<std::string>(a.dims[0].values[0][0]), "2 s");
  EXPECT_EQ(std::get<std::string>(a.dims[0].values[0][1]), "60 s");
  const Job b = parse_job(head + "sweep:\n  - grid:\n      headway: [400 ft]\n", "job.yaml");
  EXPECT_DOUBLE_EQ(std::get<double>(b.dims[0].values[0][0]), 121.92);
  EXPECT_EQ(first_of(head + "sweep:\n  - grid:\n      headway: [400 ft, 2 s]\n"),
            "job.yaml:6:16: sweep[0].grid.headway: a list mixes values of two kinds (a length, a "
            "time); give all of one kind");
  const std::string bare = first_of(kHead + "fixed: {k: 3, Vc: 1, headway: 30}\n");
  EXPECT_NE(bare.find("fixed.headway: bare number 30 for a length"), std::string::npos) << bare;
  EXPECT_NE(bare.find("(or a time such as \"30 s\")"), std::string::npos) << bare;
  EXPECT_NE(first_of(kHead + "fixed: {k: 3, Vc: 1, headway: 0 s}\n").find("headway must be > 0 s"),
            std::string::npos);
}

}  // namespace
}  // namespace guideway
