// Shared fixtures of the journal, cube and sweep tests: a small job built directly (no YAML), a
// cheap deterministic case function with harmonic and span outputs of varying length, a failing
// corner, a scratch directory, and a byte of a file damaged in place.
#pragma once

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <random>
#include <string>

#include "guideway/job.h"
#include "guideway/study.h"

namespace guideway::testing {

class ScratchDir {
 public:
  explicit ScratchDir(const std::string& tag) {
    path_ = std::filesystem::temp_directory_path() /
            ("guideway-" + tag + "-" + std::to_string(::getpid()) + "-" + std::to_string(counter()++));
    std::filesystem::remove_all(path_);
    std::filesystem::create_directories(path_);
  }
  ~ScratchDir() {
    std::error_code ec;
    std::filesystem::remove_all(path_, ec);
  }
  const std::filesystem::path& path() const { return path_; }
  std::filesystem::path operator/(const std::string& name) const { return path_ / name; }

 private:
  static int& counter() {
    static int c = 0;
    return c;
  }
  std::filesystem::path path_;
};

// fixed {k: 2, La: 0, Lp: 0}; grid Vc (n values 0.1, 0.2, ...); zip1 {xi_m, camber} of 3.
inline Job make_test_job(std::size_t n_vc = 7) {
  Job job;
  job.path = "test.yaml";
  job.name = "test-sweep";
  job.study = "response";
  job.solver = "partial";
  job.yaml_text = "guideway: 1\nname: test-sweep\n# built in the tests\n";
  job.sha256 = "5f1c0ffee0ddba11c0ffee0ddba11c0ffee0ddba11c0ffee0ddba11c0ffee0dd";
  job.fixed["k"] = 2.0;
  job.fixed["La"] = 0.0;
  job.fixed["Lp"] = 0.0;
  SweepDim vc;
  vc.name = "Vc";
  vc.members = {"Vc"};
  std::vector<double> speeds;
  for (std::size_t i = 0; i < n_vc; ++i) speeds.push_back(0.1 * static_cast<double>(i + 1));
  vc.values.emplace_back(speeds.begin(), speeds.end());
  SweepDim zip;
  zip.name = "zip1";
  zip.members = {"xi_m", "camber"};
  const std::vector<double> xi{0.0, 0.01, 0.02}, camber{0.0, 0.1, 0.2};
  zip.values.emplace_back(xi.begin(), xi.end());
  zip.values.emplace_back(camber.begin(), camber.end());
  job.dims.push_back(std::move(vc));
  job.dims.push_back(std::move(zip));
  return job;
}

inline double number(const CaseSpec& spec, const char* key) {
  return std::get<double>(spec.params.at(key));
}

// Cheap, deterministic, with outputs whose trailing lengths vary between cases (so the cube
// pads with NaN) and a failing corner (Vc = 0.3 with camber 0.2).
inline CaseResult cheap_case(const CaseSpec& spec) {
  const double vc = number(spec, "Vc");
  const double xi = number(spec, "xi_m");
  const double camber = number(spec, "camber");
  CaseResult r;
  r.solver_used = "partial";
  if (std::abs(vc - 0.3) < 1e-12 && std::abs(camber - 0.2) < 1e-12) {
    r.status = CaseStatus::Failed;
    r.error = "test: this corner fails on purpose";
    return r;
  }
  r.status = CaseStatus::Done;
  r.outputs["Ym"] = {std::sin(vc) / (1.0 + xi) + camber};
  const std::size_t harmonics = 2 + static_cast<std::size_t>(std::lround(vc * 10)) % 3;
  std::vector<double> af;
  for (std::size_t n = 1; n <= harmonics; ++n) af.push_back(vc / static_cast<double>(n) + xi);
  r.outputs["af"] = af;
  r.outputs["Ym_span"] = {vc, 2 * vc};
  if (spec.histories) {
    r.histories["s"] = {0.0, 0.5, 1.0};
    r.histories["y_front"] = {0.0, vc, 0.0};
  }
  return r;
}

inline std::vector<OutputInfo> test_catalogue() {
  return {{"Ym", "1", "maximum midspan deflection", Trailing::None, false},
          {"af", "1", "front pad acceleration, cosine coefficient", Trailing::Harmonic, false},
          {"Ym_span", "1", "maximum deflection of each span", Trailing::Span, false},
          {"Yof_max", "1", "largest front pad deflection", Trailing::None, true}};
}

// Damages a file in place: the byte at `offset` XORed with `mask`.
inline void xor_byte(const std::filesystem::path& p, std::uintmax_t offset, char mask) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekg(static_cast<std::streamoff>(offset));
  char c = 0;
  f.read(&c, 1);
  c = static_cast<char>(c ^ mask);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(&c, 1);
}

}  // namespace guideway::testing
