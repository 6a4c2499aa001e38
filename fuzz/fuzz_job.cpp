// libFuzzer harness: the job-file reader and validator (job.h) on arbitrary text. A finding is a
// crash, a sanitizer report, a hang (-timeout) or an answer other than the contract's (harness.h).
#include <cstdio>
#include <cstdlib>

#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string finding =
      guideway::fuzz::check_job_text(std::string(reinterpret_cast<const char*>(data), size));
  if (!finding.empty()) {
    std::fprintf(stderr, "fuzz_job: %s\n", finding.c_str());
    std::abort();
  }
  return 0;
}
