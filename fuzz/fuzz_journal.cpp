// libFuzzer harness: the journal reader (journal.h) on arbitrary bytes. A finding is a crash, a
// sanitizer report, a hang (-timeout) or an answer other than the contract's (harness.h).
#include <cstdio>
#include <cstdlib>

#include "harness.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::filesystem::path file = guideway::fuzz::scratch_journal();
  const std::string finding = guideway::fuzz::check_journal_bytes(
      std::string(reinterpret_cast<const char*>(data), size), file);
  if (!finding.empty()) {
    std::fprintf(stderr, "fuzz_journal: %s\n", finding.c_str());
    std::abort();
  }
  return 0;
}
