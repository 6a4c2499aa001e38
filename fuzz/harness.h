// The checks behind the libFuzzer harnesses (fuzz_job.cpp, fuzz_journal.cpp), shared with the unit
// test that replays every kept finding (tests/unit/test_fuzz_regressions.cpp). Each returns an
// empty string when the input was handled as the contract says (accepted, or refused with the
// documented error type and a message), and otherwise a one-line description of the finding.
// Crashes, sanitizer reports and hangs are caught by the fuzzer itself.
#pragma once

#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <typeinfo>

#include "guideway/errors.h"
#include "guideway/job.h"
#include "guideway/journal.h"

namespace guideway::fuzz {

inline std::string unexpected(const std::exception& e) {
  return std::string("unexpected ") + typeid(e).name() + ": " + e.what();
}

// The job-file reader and validator (parse_job): a JobError with at least one diagnostic is the
// answer to bad input. On a job that validates, the expansion is exercised on its first and last
// cases (shape, unravel, case_spec, case_id), as `validate` and `run` would.
inline std::string check_job_text(const std::string& text) {
  try {
    const Job job = parse_job(text, "fuzz.yaml");
    const std::size_t n = job.case_count();
    (void)job.shape();
    if (n > 0) {
      for (std::size_t flat : {std::size_t{0}, n - 1}) {
        (void)job.unravel(flat);
        (void)job.case_spec(flat);
        (void)job.case_id(flat);
      }
    }
  } catch (const JobError& e) {
    if (e.diagnostics().empty()) return "JobError without a diagnostic";
    for (const auto& d : e.diagnostics())
      if (d.to_string().empty()) return "empty diagnostic";
  } catch (const IoError&) {
  } catch (const std::exception& e) {
    return unexpected(e);
  }
  return "";
}

// The journal reader: the bytes as one encoded record (view_encoded), then as a whole journal file
// opened read-only with every record, every latest record and every index entry read back, as
// `status` and cube assembly do. An IoError is the answer to damage.
inline std::string check_journal_bytes(const std::string& bytes, const std::filesystem::path& file) {
  try {
    const auto view = Journal::view_encoded(bytes);
    view.for_each_output([](std::string_view, std::size_t, const unsigned char*) {});
    view.for_each_history([](std::string_view, std::size_t, const unsigned char*) {});
  } catch (const IoError&) {
  } catch (const std::exception& e) {
    return unexpected(e);
  }
  {
    std::ofstream out(file, std::ios::binary | std::ios::trunc);
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  }
  std::string finding;
  try {
    const auto journal = Journal::open_read(file);
    journal->for_each_record([](const CaseRecord&) {});
    journal->for_each_latest([&](const CaseRecord& r) { (void)journal->find(r.case_id); });
    journal->for_each_latest_view([](const Journal::RecordView& v) {
      v.for_each_output([](std::string_view, std::size_t, const unsigned char*) {});
      v.for_each_history([](std::string_view, std::size_t, const unsigned char*) {});
    });
    for (const auto& [id, entry] : journal->index()) (void)journal->read_at(entry.offset);
  } catch (const IoError&) {
  } catch (const std::exception& e) {
    finding = unexpected(e);
  }
  std::error_code ec;
  std::filesystem::remove(file, ec);
  return finding;
}

// A private scratch file for the journal checks (one per process).
inline std::filesystem::path scratch_journal() {
  const char* dir = std::getenv("TMPDIR");
  return std::filesystem::path(dir ? dir : "/tmp") /
         ("guideway-fuzz-" + std::to_string(::getpid()) + ".journal");
}

}  // namespace guideway::fuzz
