// The run journal (journal.h): round trip, torn-tail recovery, mid-file corruption, job mismatch,
// and the output lock. Contract: helper brief item 2 / docs/cube-format.md "Journal".
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "guideway/errors.h"
#include "guideway/journal.h"
#include "sweep_fixtures.h"
// gtest after the engine headers: <signal.h> defines a macro `si_value` that units.h uses.
#include <gtest/gtest.h>

using namespace guideway;
using guideway::testing::ScratchDir;

namespace {

JournalHeader header_of(const std::string& sha = std::string(64, 'a')) {
  return JournalHeader{sha, "0123456789abcdef", 3};
}

CaseRecord record(const std::string& id, double v, CaseStatus status = CaseStatus::Done) {
  CaseRecord r;
  r.case_id = id;
  r.status = status;
  r.solver_used = "partial";
  if (status == CaseStatus::Failed) r.error = "diverged at step " + std::to_string(static_cast<int>(v));
  r.outputs["Ym"] = {v};
  r.outputs["af"] = {v, -v, std::nan("")};
  r.histories["s"] = {0.0, 0.25, 0.5};
  return r;
}

void flip_byte(const std::filesystem::path& p, std::uintmax_t offset) {
  guideway::testing::xor_byte(p, offset, 0x5A);
}

}  // namespace

// The standard CRC-32 check value (IEEE 802.3 / zlib): crc32("123456789") = 0xCBF43926.
TEST(Crc32, MatchesTheStandardCheckValue) {
  const std::string s = "123456789";
  EXPECT_EQ(crc32(s.data(), s.size()), 0xCBF43926u);
  EXPECT_EQ(crc32(s.data() + 4, 5, crc32(s.data(), 4)), 0xCBF43926u);  // chained
  EXPECT_EQ(crc32("", 0), 0u);
  // The 8-byte-at-a-time path agrees with the bit-by-bit definition for every length and split.
  std::string data;
  for (int i = 0; i < 300; ++i) data.push_back(static_cast<char>((i * 131 + 7) & 0xFF));
  auto bitwise = [](const std::string& d) {
    std::uint32_t c = 0xFFFFFFFFu;
    for (unsigned char b : d) {
      c ^= b;
      for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    }
    return c ^ 0xFFFFFFFFu;
  };
  for (std::size_t n : {1u, 7u, 8u, 9u, 15u, 16u, 17u, 63u, 300u}) {
    const std::string part = data.substr(0, n);
    EXPECT_EQ(crc32(part.data(), part.size()), bitwise(part)) << n;
    EXPECT_EQ(crc32(part.data() + n / 3, n - n / 3, crc32(part.data(), n / 3)), bitwise(part)) << n;
  }
}

TEST(Journal, RoundTripsRecordsBitForBit) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  std::ostringstream warnings;
  {
    auto j = Journal::open_for_append(path, header_of(), warnings);
    j->append(record("id-1", 1.5));
    j->append(record("id-2", 2.5, CaseStatus::Failed));
    j->append(record("id-3", -0.0));
  }
  EXPECT_EQ(warnings.str(), "");
  auto j = Journal::open_read(path);
  EXPECT_EQ(j->header().job_sha256, std::string(64, 'a'));
  EXPECT_EQ(j->header().plan_fingerprint, "0123456789abcdef");
  EXPECT_EQ(j->header().planned_cases, 3u);
  ASSERT_EQ(j->record_count(), 3u);
  ASSERT_NE(j->find("id-2"), nullptr);
  EXPECT_EQ(j->find("id-2")->status, CaseStatus::Failed);
  EXPECT_EQ(j->find("nope"), nullptr);
  const CaseRecord r2 = j->read_at(j->find("id-2")->offset);
  EXPECT_EQ(r2.error, "diverged at step 2");
  EXPECT_EQ(r2.solver_used, "partial");
  const CaseRecord r3 = j->read_at(j->find("id-3")->offset);
  ASSERT_EQ(r3.outputs.at("af").size(), 3u);
  EXPECT_TRUE(std::signbit(r3.outputs.at("Ym")[0]));  // -0.0 kept bit for bit
  EXPECT_TRUE(std::isnan(r3.outputs.at("af")[2]));
  EXPECT_EQ(r3.histories.at("s"), (std::vector<double>{0.0, 0.25, 0.5}));
  std::vector<std::string> order;
  j->for_each_record([&](const CaseRecord& r) { order.push_back(r.case_id); });
  EXPECT_EQ(order, (std::vector<std::string>{"id-1", "id-2", "id-3"}));
}

// Appends are batched (at most ~1 s or 1 MiB pending): sync() and closing write them, and a
// reader of the same Journal sees every appended record.
TEST(Journal, BatchedAppendsReachTheFileOnSyncAndClose) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  std::ostringstream w;
  auto j = Journal::open_for_append(path, header_of(), w);
  const auto header_size = std::filesystem::file_size(path);
  j->append(record("a", 1));
  j->append(record("b", 2));
  EXPECT_EQ(j->read_at(j->find("b")->offset).outputs.at("Ym")[0], 2.0);
  j->sync();
  EXPECT_GT(std::filesystem::file_size(path), header_size);
  EXPECT_EQ(Journal::open_read(path)->record_count(), 2u);
  j->append(record("c", 3));
  j.reset();
  EXPECT_EQ(Journal::open_read(path)->record_count(), 3u);
}

TEST(Journal, AppendingResumesAfterReopen) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  std::ostringstream w;
  { Journal::open_for_append(path, header_of(), w)->append(record("a", 1)); }
  { Journal::open_for_append(path, header_of(), w)->append(record("b", 2)); }
  auto j = Journal::open_read(path);
  EXPECT_EQ(j->record_count(), 2u);
  EXPECT_EQ(j->read_at(j->find("b")->offset).outputs.at("Ym")[0], 2.0);
}

// A failed case retried: the later record of the id wins.
TEST(Journal, LastRecordOfAnIdWins) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  std::ostringstream w;
  auto j = Journal::open_for_append(path, header_of(), w);
  j->append(record("a", 1, CaseStatus::Failed));
  j->append(record("a", 4, CaseStatus::Done));
  EXPECT_EQ(j->find("a")->status, CaseStatus::Done);
  EXPECT_EQ(j->index().size(), 1u);
  EXPECT_EQ(j->record_count(), 2u);
}

// Killed while writing: the torn last record is cut away with a warning, the rest is kept.
TEST(Journal, TornLastRecordIsTruncatedWithAWarning) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  std::ostringstream w;
  std::uintmax_t after_two = 0;
  {
    auto j = Journal::open_for_append(path, header_of(), w);
    j->append(record("a", 1));
    j->append(record("b", 2));
    j->sync();  // records are written in batches; make these two reach the file
    after_two = std::filesystem::file_size(path);
    j->append(record("c", 3));
  }
  std::filesystem::resize_file(path, std::filesystem::file_size(path) - 7);
  std::ostringstream warnings;
  auto j = Journal::open_for_append(path, header_of(), warnings);
  EXPECT_NE(warnings.str().find("dropped a torn last record"), std::string::npos) << warnings.str();
  EXPECT_NE(warnings.str().find("its case will run again"), std::string::npos);
  EXPECT_EQ(j->record_count(), 2u);
  EXPECT_EQ(j->find("c"), nullptr);
  EXPECT_EQ(std::filesystem::file_size(path), after_two);
  j->append(record("c", 3));  // and appending continues cleanly after the cut
  j.reset();
  EXPECT_EQ(Journal::open_read(path)->record_count(), 3u);
}

TEST(Journal, CorruptLastRecordIsDroppedToo) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  std::ostringstream w;
  {
    auto j = Journal::open_for_append(path, header_of(), w);
    j->append(record("a", 1));
    j->append(record("b", 2));
  }
  flip_byte(path, std::filesystem::file_size(path) - 3);  // inside b's payload: CRC mismatch
  std::ostringstream warnings;
  auto j = Journal::open_for_append(path, header_of(), warnings);
  EXPECT_NE(warnings.str().find("dropped a torn last record"), std::string::npos);
  EXPECT_EQ(j->record_count(), 1u);
}

// Damage followed by valid records is not an interruption: every valid record on both sides is
// kept (issue 12 item 2), the damaged one is reported by byte position, and the advice is not
// --fresh (which would discard them all).
TEST(Journal, DamageInTheMiddleKeepsEveryValidRecordAndSaysWhere) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  std::ostringstream w;
  std::uintmax_t first_end = 0;
  {
    auto j = Journal::open_for_append(path, header_of(), w);
    j->append(record("a", 1));
    j->sync();  // records are written in batches; make this one reach the file
    first_end = std::filesystem::file_size(path);
    j->append(record("b", 2));
    j->append(record("c", 3));
  }
  flip_byte(path, first_end - 2);  // inside record a
  {
    std::ostringstream reading;
    auto r = Journal::open_read(path, &reading);  // read-only: skipped, not rewritten
    EXPECT_EQ(r->record_count(), 2u);
    ASSERT_EQ(r->skipped().size(), 1u);
    EXPECT_NE(reading.str().find("skipped"), std::string::npos) << reading.str();
    std::size_t visited = 0;
    r->for_each_record([&](const CaseRecord&) { ++visited; });
    EXPECT_EQ(visited, 2u);
  }
  std::ostringstream warnings;
  auto j = Journal::open_for_append(path, header_of(), warnings);
  EXPECT_EQ(j->record_count(), 2u);
  EXPECT_EQ(j->find("a"), nullptr);
  ASSERT_NE(j->find("b"), nullptr);
  ASSERT_NE(j->find("c"), nullptr);
  EXPECT_NE(warnings.str().find("damaged bytes at byte "), std::string::npos) << warnings.str();
  EXPECT_EQ(warnings.str().find("--fresh"), std::string::npos) << warnings.str();
  EXPECT_TRUE(std::filesystem::exists(path.string() + ".damaged"));  // the original, kept
  EXPECT_DOUBLE_EQ(j->read_at(j->find("c")->offset).outputs.at("Ym").at(0), 3.0);
  j.reset();
  // The rewritten journal is clean: a second open skips nothing.
  std::ostringstream again;
  EXPECT_EQ(Journal::open_for_append(path, header_of(), again)->record_count(), 2u);
  EXPECT_EQ(again.str().find("skipped"), std::string::npos) << again.str();
}

namespace {
// A journal of `n` records with ids r0..r(n-1); returns the offset of each record.
std::vector<std::uint64_t> write_records(const std::filesystem::path& path, std::size_t n) {
  std::ostringstream w;
  std::vector<std::uint64_t> offsets;
  auto j = Journal::open_for_append(path, header_of(), w);
  for (std::size_t i = 0; i < n; ++i) j->append(record("r" + std::to_string(i), static_cast<double>(i)));
  j->sync();
  for (std::size_t i = 0; i < n; ++i) offsets.push_back(j->find("r" + std::to_string(i))->offset);
  return offsets;
}

void set_byte(const std::filesystem::path& p, std::uintmax_t offset, char value) {
  std::fstream f(p, std::ios::in | std::ios::out | std::ios::binary);
  f.seekp(static_cast<std::streamoff>(offset));
  f.write(&value, 1);
}
}  // namespace

// The hostile review's case (issue 12): one high bit flipped in the length of a record in the
// middle of 6000 made the reader take it for a torn tail and drop the 3000 after it.
TEST(Journal, HighBitFlippedInAMiddleLengthLosesOnlyThatRecord) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  const auto offsets = write_records(path, 6000);
  const std::uint64_t at = offsets[3000];
  set_byte(path, at + 3, static_cast<char>(0x80));  // length's high byte: ~2 GiB, past the file
  std::ostringstream warnings;
  auto j = Journal::open_for_append(path, header_of(), warnings);
  EXPECT_EQ(j->record_count(), 5999u);
  EXPECT_EQ(j->find("r3000"), nullptr);
  EXPECT_NE(j->find("r2999"), nullptr);
  EXPECT_NE(j->find("r3001"), nullptr);
  EXPECT_NE(j->find("r5999"), nullptr);
  EXPECT_NE(warnings.str().find("at byte " + std::to_string(at)), std::string::npos) << warnings.str();
}

// A power loss typically leaves the file extended with zeros: a torn tail, not damage.
TEST(Journal, ZeroFilledTailIsTruncatedWithoutLosingRecords) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  write_records(path, 50);
  const auto size = std::filesystem::file_size(path);
  {
    std::ofstream f(path, std::ios::app | std::ios::binary);
    const std::string zeros(1000, '\0');
    f.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
  }
  std::ostringstream warnings;
  auto j = Journal::open_for_append(path, header_of(), warnings);
  EXPECT_EQ(j->record_count(), 50u);
  EXPECT_NE(warnings.str().find("zero-filled tail (1000 bytes at byte " + std::to_string(size)),
            std::string::npos) << warnings.str();
  EXPECT_EQ(warnings.str().find("--fresh"), std::string::npos);
  j.reset();
  EXPECT_EQ(std::filesystem::file_size(path), size);
}

// A zeroed block in the middle (a lost page) and a second damaged record further on: both are
// skipped, each reported by position, every record outside them kept.
TEST(Journal, TwoDamagedRegionsAreEachSkippedAndReported) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  const auto offsets = write_records(path, 200);
  {
    std::fstream f(path, std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(static_cast<std::streamoff>(offsets[20]));
    const std::string zeros(offsets[23] - offsets[20], '\0');  // records 20, 21, 22 zeroed
    f.write(zeros.data(), static_cast<std::streamsize>(zeros.size()));
  }
  flip_byte(path, offsets[150] + 20);  // inside record 150's payload
  std::ostringstream warnings;
  auto j = Journal::open_read(path, &warnings);
  EXPECT_EQ(j->record_count(), 196u);
  ASSERT_EQ(j->skipped().size(), 2u);
  EXPECT_EQ(j->skipped()[0].from, offsets[20]);
  EXPECT_EQ(j->skipped()[0].to, offsets[23]);
  EXPECT_EQ(j->skipped()[1].from, offsets[150]);
  EXPECT_EQ(j->skipped()[1].to, offsets[151]);
  for (int id : {19, 23, 149, 151, 199}) EXPECT_NE(j->find("r" + std::to_string(id)), nullptr) << id;
  for (int id : {20, 21, 22, 150}) EXPECT_EQ(j->find("r" + std::to_string(id)), nullptr) << id;
}

// A planted symbolic link in place of the journal or the lock is refused, its target untouched.
TEST(Journal, SymbolicLinksAreNeverFollowed) {
  ScratchDir dir("journal");
  const auto target = dir / "precious.txt";
  { std::ofstream(target) << "keep me\n"; }
  std::filesystem::create_symlink(target, dir / "out.h5.journal");
  std::filesystem::create_symlink(target, dir / "out.h5.lock");
  std::ostringstream w;
  EXPECT_THROW(Journal::open_for_append(dir / "out.h5.journal", header_of(), w), IoError);
  try {
    OutputLock lock(dir / "out.h5");
    FAIL() << "expected an IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("symbolic link"), std::string::npos) << e.what();
  }
  std::ifstream in(target);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "keep me");
}

// No stray lock file after a clean exit (issue 11 item 7).
TEST(Journal, LockFileIsRemovedWhenReleased) {
  ScratchDir dir("journal");
  { OutputLock lock(dir / "out.h5"); EXPECT_TRUE(std::filesystem::exists(dir / "out.h5.lock")); }
  EXPECT_FALSE(std::filesystem::exists(dir / "out.h5.lock"));
  OutputLock again(dir / "out.h5");  // and it can be taken again
}

// Issue 5: an edited job reuses every finished case. Records are keyed by the physical case id,
// so a journal started by another version of the job is carried over behind the new header.
TEST(Journal, CarriesTheRecordsOfAnEditedJobOver) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  std::ostringstream w;
  {
    auto j = Journal::open_for_append(path, header_of(std::string(64, 'a')), w);
    j->append(record("id-1", 1.5));
    j->append(record("id-2", 2.5, CaseStatus::Failed));
  }
  {
    auto j = Journal::open_for_append(path, header_of(std::string(64, 'b')), w);
    EXPECT_EQ(j->header().job_sha256, std::string(64, 'b'));
    ASSERT_NE(j->find("id-1"), nullptr);
    ASSERT_NE(j->find("id-2"), nullptr);
    EXPECT_EQ(j->find("id-2")->status, CaseStatus::Failed);
    EXPECT_EQ(j->read_at(j->find("id-1")->offset).outputs.at("Ym").at(0), 1.5);
    j->append(record("id-3", 3.5));
  }
  EXPECT_NE(w.str().find("2 finished cases are reused by case id"), std::string::npos) << w.str();
  auto j = Journal::open_read(path);
  EXPECT_EQ(j->header().job_sha256, std::string(64, 'b'));
  EXPECT_EQ(j->index().size(), 3u);
}

TEST(Journal, NotAJournalIsAnIoError) {
  ScratchDir dir("journal");
  const auto path = dir / "out.h5.journal";
  std::ofstream(path) << "hello, this is not a journal";
  try {
    Journal::open_read(path);
    FAIL();
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("not a guideway journal"), std::string::npos);
  }
}

// Two runs on one output: the second is refused with the holder's pid (contract: exit 3).
TEST(OutputLock, SecondHolderIsRefusedNamingThePid) {
  ScratchDir dir("lock");
  const auto out = dir / "out.h5";
  OutputLock first(out);
  try {
    OutputLock second(out);
    FAIL() << "expected an IoError";
  } catch (const IoError& e) {
    const std::string expected = "another guideway run holds " + (dir / "out.h5.lock").string() +
                                 " (pid " + std::to_string(::getpid()) + ")";
    EXPECT_EQ(std::string(e.what()), expected);
  }
}

TEST(OutputLock, IsReleasedWithItsOwner) {
  ScratchDir dir("lock");
  const auto out = dir / "out.h5";
  { OutputLock first(out); }
  EXPECT_NO_THROW(OutputLock again(out));
}
