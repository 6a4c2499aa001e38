// Replays every input the fuzzers (fuzz/) ever flagged, kept in fuzz/regressions/{job,journal}/,
// and the seed corpus, through the same checks as the harnesses (fuzz/harness.h): each must be
// accepted or refused with the documented error (JobError / IoError), never crash or throw
// anything else (issue 12, item 7). Under the asan preset this also replays them with the
// sanitizers on. A kept input whose fix is still pending lives in fuzz/regressions/*/pending/ and
// is replayed by the DISABLED_ test below (run with --gtest_also_run_disabled_tests).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <vector>

#include "../../fuzz/harness.h"

namespace guideway {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> files_in(const fs::path& dir) {
  std::vector<fs::path> out;
  if (!fs::is_directory(dir)) return out;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.is_regular_file() && e.path().filename().string()[0] != '.') out.push_back(e.path());
  std::sort(out.begin(), out.end());
  return out;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

const fs::path kFuzz = fs::path(GUIDEWAY_SOURCE_DIR) / "fuzz";

void replay(const std::vector<std::string>& dirs) {
  std::size_t n = 0;
  for (const auto& sub : dirs) {
    const bool journal = sub.find("journal") != std::string::npos;
    for (const auto& f : files_in(kFuzz / sub)) {
      ++n;
      const std::string bytes = slurp(f);
      const std::string finding =
          journal ? fuzz::check_journal_bytes(bytes, fuzz::scratch_journal()) : fuzz::check_job_text(bytes);
      EXPECT_EQ(finding, "") << f;
    }
  }
  std::printf("replayed %zu inputs\n", n);
}

TEST(FuzzRegressions, SeedCorpusIsHandledAsDocumented) {
  ASSERT_GE(files_in(kFuzz / "corpus/job").size(), 10u);
  ASSERT_GE(files_in(kFuzz / "corpus/journal").size(), 3u);
  replay({"corpus/job", "corpus/journal"});
}

TEST(FuzzRegressions, KeptFindingsAreHandledAsDocumented) {
  replay({"regressions/job", "regressions/journal"});
}

TEST(FuzzRegressions, DISABLED_PendingFindings) {
  replay({"regressions/job/pending", "regressions/journal/pending"});
}

}  // namespace
}  // namespace guideway
