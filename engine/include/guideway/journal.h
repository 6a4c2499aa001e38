// The run journal: an append-only record of every finished case of a sweep, next to its output
// (`OUT.h5.journal`). It is what makes a sweep resumable after Ctrl-C, a crash or SIGKILL: the
// cube is rebuilt from it, and finished cases are never recomputed. Format (docs/cube-format.md,
// "Journal"), all integers little-endian:
//
//   header:  "GWJOURNL" | u32 version (1) | str job_sha256 | str plan_fingerprint |
//            u64 planned_cases | u32 crc32(all preceding header bytes)
//   record:  u32 payload_length | u32 crc32(payload) | payload
//   payload: u8 kind (1 = case) | str case_id | u8 status (1 done, 2 failed) | str solver_used |
//            str error | u32 n | n x (str name, u32 m, m x f64 value)  outputs |
//            u32 n | n x (str name, u32 m, m x f64 value)  histories
//   str:     u32 length | bytes (UTF-8)
//
// Durability: records are written with one write(2) each (so a killed process loses at most the
// record being written) and fsync(2)ed at most ~1 s apart and on close. On open, a torn or
// corrupt *last* record is truncated away with a warning; a corrupt record followed by valid
// data is an IoError (the file was damaged, not interrupted). When a case id has several records
// (a failed case retried), the last one wins.
//
// Memory is flat in the number of cases' outputs: the index keeps id -> (status, offset) only;
// outputs are read back from the file when the cube is built.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <iosfwd>
#include <map>
#include <memory>
#include <mutex>
#include <string>
#include <string_view>
#include <thread>
#include <unordered_map>
#include <vector>

#include "guideway/study.h"

namespace guideway {

struct Job;

// CRC-32 (IEEE 802.3, reflected polynomial 0xEDB88320), as zlib's crc32(); `seed` chains calls.
std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t seed = 0);

// One finished case as the journal stores it.
struct CaseRecord {
  std::string case_id;
  CaseStatus status = CaseStatus::Done;
  std::string solver_used;
  std::string error;
  std::map<std::string, std::vector<double>> outputs;
  std::map<std::string, std::vector<double>> histories;
};

struct JournalHeader {
  std::string job_sha256;
  std::string plan_fingerprint;  // see sweep.h plan_fingerprint(): the planned ids and the shard
  std::uint64_t planned_cases = 0;
};

// Hash for std::string keys that also looks up std::string_view without a temporary.
struct StringKeyHash {
  using is_transparent = void;
  std::size_t operator()(std::string_view s) const { return std::hash<std::string_view>{}(s); }
};

class Journal {
 public:
  struct Entry {
    CaseStatus status = CaseStatus::Pending;
    std::uint64_t offset = 0;  // of the record's length prefix
  };

  // Opens `path` for appending, creating it with `expected` as header when absent. A journal of
  // another version of the job (or another plan) keeps its records - they are keyed by the
  // physical case id - and is rewritten behind `expected` (atomically), with a note on
  // `warnings`; a torn tail is truncated with a warning; damage in the middle is an IoError.
  static std::unique_ptr<Journal> open_for_append(const std::filesystem::path& path,
                                                  const JournalHeader& expected,
                                                  std::ostream& warnings);
  // Opens read-only (another run may be appending): a torn tail is ignored, not truncated.
  // Damage in the middle is skipped (and reported on `warnings` when given), as on append.
  static std::unique_ptr<Journal> open_read(const std::filesystem::path& path,
                                            std::ostream* warnings = nullptr);

  Journal(const Journal&) = delete;
  Journal& operator=(const Journal&) = delete;
  ~Journal();

  const JournalHeader& header() const { return header_; }
  const std::filesystem::path& path() const { return path_; }
  // Latest entry of a case id, or nullptr.
  const Entry* find(const std::string& case_id) const;
  std::size_t record_count() const { return records_; }
  using Index = std::unordered_map<std::string, Entry, StringKeyHash, std::equal_to<>>;
  const Index& index() const { return index_; }
  // Offset after the last valid record: with the job hash, identifies the journal a cube was
  // assembled from (the cube records it as `journal_end`).
  std::uint64_t end_offset() const { return end_; }
  // Damaged byte ranges skipped when the journal was read, [from, to), in file order.
  struct Skipped {
    std::uint64_t from = 0, to = 0;
  };
  const std::vector<Skipped>& skipped() const { return skipped_; }

  // Appends one record (thread-safe; one writer in practice). Records are written and
  // fdatasync'ed together when the last sync is more than ~1 s old (or a MiB is pending); a
  // background thread writes and syncs a pending tail within ~1 s too, so at most about a second
  // of results is at risk.
  void append(const CaseRecord& record);
  // The same in two halves, so workers can encode in parallel and the one writer only appends:
  // encode() gives the record's bytes (length, CRC, payload); append_encoded() stores them.
  static std::string encode(const CaseRecord& record);
  void append_encoded(const std::string& bytes, const std::string& case_id, CaseStatus status);
  void sync();  // fsync now

  CaseRecord read_at(std::uint64_t offset) const;
  // The encoded bytes (length, CRC, payload) of the record at `offset`, CRC-checked.
  std::string read_raw_at(std::uint64_t offset) const;
  // Walks records in encoded bytes (a cube's embedded journal): visit(case_id, bytes of one
  // record). Malformed bytes are an IoError naming `label`.
  static void for_each_encoded(std::string_view records, const std::string& label,
                               const std::function<void(std::string_view, std::string_view)>& visit);
  // Creates the journal `path` from a header and encoded records (atomically); the records are
  // checked first. For resuming from a cube whose journal is gone.
  static void create_from_records(const std::filesystem::path& path, const JournalHeader& header,
                                  std::string_view records);
  // Every record in file order (duplicates included), without keeping them; sequential reads.
  void for_each_record(const std::function<void(const CaseRecord&)>& visit) const;
  // Only the latest record of each id, in file order.
  void for_each_latest(const std::function<void(const CaseRecord&)>& visit) const;

  // A record read in place, without allocating: the strings view the read buffer and the
  // series are walked on demand. Valid only during the visit. (Cube assembly reads every record
  // of a large sweep this way.)
  struct RecordView {
    std::string_view case_id, solver_used, error;
    CaseStatus status = CaseStatus::Pending;
    // visit(name, count, bytes): `count` little-endian doubles starting at `bytes`.
    void for_each_output(const std::function<void(std::string_view, std::size_t, const unsigned char*)>& visit) const;
    void for_each_history(const std::function<void(std::string_view, std::size_t, const unsigned char*)>& visit) const;
    const unsigned char* outputs = nullptr;    // start of the outputs series
    const unsigned char* histories = nullptr;  // start of the histories series
    const unsigned char* end = nullptr;
  };
  void for_each_latest_view(const std::function<void(const RecordView&)>& visit) const;
  // A view of bytes made by encode() (valid while `bytes` lives); throws IoError if malformed.
  static RecordView view_encoded(const std::string& bytes);

 private:
  Journal() = default;
  void load(bool writable, std::ostream* warnings, const std::string& label);
  // Replaces the file by `header` and the valid records (atomically); reloads.
  void rewrite(const JournalHeader& header, bool keep_damaged);
  std::vector<std::pair<std::uint64_t, std::uint64_t>> valid_spans() const;
  void start_flusher();
  void stop_flusher();
  // Appends pending_ to the file (and fdatasyncs when asked); takes io_mutex_, then mutex_.
  void write_pending(bool sync_data) const;
  void flush_pending() const;  // readers of a journal being written see every record

  std::filesystem::path path_;
  int fd_ = -1;
  bool writable_ = false;
  JournalHeader header_;
  std::uint64_t begin_ = 0;  // offset of the first record
  std::uint64_t end_ = 0;  // offset after the last valid record
  std::size_t records_ = 0;
  Index index_;
  std::vector<Skipped> skipped_;

  mutable std::string pending_;  // appended records not yet written
  mutable std::mutex io_mutex_;  // serialises writes to the file, in append order
  std::string io_error_;         // a write failure of the flusher, reported to the writer
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool dirty_ = false;
  bool stopping_ = false;
  std::int64_t last_sync_ns_ = 0;
  std::thread flusher_;
};

// `OUT.journal`-style sibling paths of an output file.
std::filesystem::path journal_path_for(const std::filesystem::path& output);  // OUT.h5.journal
std::filesystem::path lock_path_for(const std::filesystem::path& output);     // OUT.h5.lock

// An exclusive flock(2) on OUT.h5.lock held for the lifetime of the object; the file holds the
// owner's pid, is opened with O_NOFOLLOW (a symbolic link is refused), and is removed when the
// lock is released. A second run on the same output gets an IoError (exit 3):
// "another guideway run holds OUT.h5.lock (pid N)".
class OutputLock {
 public:
  explicit OutputLock(const std::filesystem::path& output);
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock();

 private:
  std::filesystem::path path_;
  int fd_ = -1;
};

// Cases of `job` already finished (done or failed) in `output`: from its journal when present,
// else from its cube; 0 when neither exists or they belong to another job. For `guideway plan`.
std::size_t count_finished(const Job& job, const std::filesystem::path& output);

}  // namespace guideway
