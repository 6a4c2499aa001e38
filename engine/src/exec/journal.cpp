// The run journal (journal.h): binary, length-prefixed, CRC-checked, append-only.
#include "guideway/journal.h"

#include <fcntl.h>
#include <sys/file.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <bit>
#include <cerrno>
#include <chrono>
#include <cstring>
#include <ostream>
#include <sstream>

#include "guideway/errors.h"

namespace guideway {

// ---------------------------------------------------------------- CRC-32

namespace {
// Slicing-by-8 tables: kCrc[0] is the byte-wise table of the reflected polynomial 0xEDB88320;
// kCrc[t][n] is the CRC of byte n followed by t zero bytes, so eight bytes fold in one step.
using CrcTables = std::array<std::array<std::uint32_t, 256>, 8>;
constexpr CrcTables make_crc_tables() {
  CrcTables t{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    t[0][n] = c;
  }
  for (std::size_t k = 1; k < 8; ++k)
    for (std::uint32_t n = 0; n < 256; ++n) t[k][n] = (t[k - 1][n] >> 8) ^ t[0][t[k - 1][n] & 0xFFu];
  return t;
}
constexpr CrcTables kCrc = make_crc_tables();

std::uint32_t load_le32(const unsigned char* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}
}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t seed) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint32_t c = seed ^ 0xFFFFFFFFu;
  for (; size >= 8; size -= 8, p += 8) {
    const std::uint32_t lo = load_le32(p) ^ c, hi = load_le32(p + 4);
    c = kCrc[7][lo & 0xFFu] ^ kCrc[6][(lo >> 8) & 0xFFu] ^ kCrc[5][(lo >> 16) & 0xFFu] ^
        kCrc[4][lo >> 24] ^ kCrc[3][hi & 0xFFu] ^ kCrc[2][(hi >> 8) & 0xFFu] ^
        kCrc[1][(hi >> 16) & 0xFFu] ^ kCrc[0][hi >> 24];
  }
  for (; size > 0; --size, ++p) c = kCrc[0][(c ^ *p) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// ---------------------------------------------------------------- encoding

namespace {

constexpr char kMagic[8] = {'G', 'W', 'J', 'O', 'U', 'R', 'N', 'L'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint8_t kKindCase = 1;
constexpr std::uint32_t kMaxPayload = 1u << 30;

// Little-endian on every platform; the bytes of a value are assembled in a small array and
// appended at once.
struct Encoder {
  std::string buf;
  void u8(std::uint8_t v) { buf.push_back(static_cast<char>(v)); }
  template <class U>
  void le(U v) {
    char bytes[sizeof(U)];
    for (std::size_t i = 0; i < sizeof(U); ++i) bytes[i] = static_cast<char>((v >> (8 * i)) & 0xFFu);
    buf.append(bytes, sizeof(U));
  }
  void u32(std::uint32_t v) { le(v); }
  void u64(std::uint64_t v) { le(v); }
  void f64(double v) { u64(std::bit_cast<std::uint64_t>(v)); }
  void str(const std::string& s) {
    u32(static_cast<std::uint32_t>(s.size()));
    buf += s;
  }
  void series(const std::map<std::string, std::vector<double>>& m) {
    u32(static_cast<std::uint32_t>(m.size()));
    for (const auto& [name, values] : m) {
      str(name);
      u32(static_cast<std::uint32_t>(values.size()));
      const std::size_t at = buf.size();
      buf.resize(at + 8 * values.size());
      char* out = buf.data() + at;
      for (double v : values) {
        const auto u = std::bit_cast<std::uint64_t>(v);
        for (int i = 0; i < 8; ++i) *out++ = static_cast<char>((u >> (8 * i)) & 0xFFu);
      }
    }
  }
};

struct Decoder {
  const unsigned char* p;
  const unsigned char* end;
  bool ok = true;
  Decoder(const void* data, std::size_t size)
      : p(static_cast<const unsigned char*>(data)), end(p + size) {}
  bool need(std::size_t n) {
    if (!ok || static_cast<std::size_t>(end - p) < n) ok = false;
    return ok;
  }
  std::uint8_t u8() { return need(1) ? *p++ : 0; }
  std::uint32_t u32() {
    if (!need(4)) return 0;
    std::uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= static_cast<std::uint32_t>(*p++) << (8 * i);
    return v;
  }
  std::uint64_t u64() {
    if (!need(8)) return 0;
    std::uint64_t v = 0;
    for (int i = 0; i < 8; ++i) v |= static_cast<std::uint64_t>(*p++) << (8 * i);
    return v;
  }
  double f64() { return std::bit_cast<double>(u64()); }
  std::string str() {
    const std::uint32_t n = u32();
    if (!need(n)) return {};
    std::string s(reinterpret_cast<const char*>(p), n);
    p += n;
    return s;
  }
  std::map<std::string, std::vector<double>> series() {
    std::map<std::string, std::vector<double>> m;
    const std::uint32_t n = u32();
    for (std::uint32_t i = 0; i < n && ok; ++i) {
      std::string name = str();
      const std::uint32_t count = u32();
      if (!need(static_cast<std::size_t>(count) * 8)) break;
      std::vector<double> values(count);
      for (auto& v : values) v = f64();
      m.emplace(std::move(name), std::move(values));
    }
    return m;
  }
};

std::string encode_payload(const CaseRecord& r) {
  Encoder e;
  e.buf.reserve(1024);
  e.u8(kKindCase);
  e.str(r.case_id);
  e.u8(static_cast<std::uint8_t>(r.status));
  e.str(r.solver_used);
  e.str(r.error);
  e.series(r.outputs);
  e.series(r.histories);
  return std::move(e.buf);
}

bool decode_payload(const void* data, std::size_t size, CaseRecord& r) {
  Decoder d(data, size);
  if (d.u8() != kKindCase) return false;
  r.case_id = d.str();
  const std::uint8_t status = d.u8();
  if (status != 1 && status != 2) return false;
  r.status = static_cast<CaseStatus>(status);
  r.solver_used = d.str();
  r.error = d.str();
  r.outputs = d.series();
  r.histories = d.series();
  return d.ok && d.p == d.end;
}

std::string encode_header(const JournalHeader& h) {
  Encoder e;
  e.buf.append(kMagic, sizeof kMagic);
  e.u32(kVersion);
  e.str(h.job_sha256);
  e.str(h.plan_fingerprint);
  e.u64(h.planned_cases);
  e.u32(crc32(e.buf.data(), e.buf.size()));
  return std::move(e.buf);
}

std::string errno_text() { return std::strerror(errno); }

void write_fully(int fd, const std::string& data, const std::filesystem::path& path) {
  std::size_t done = 0;
  while (done < data.size()) {
    const ssize_t n = ::write(fd, data.data() + done, data.size() - done);
    if (n < 0) {
      if (errno == EINTR) continue;
      throw IoError(path.string() + ": cannot append to the journal: " + errno_text());
    }
    done += static_cast<std::size_t>(n);
  }
}

bool read_fully(int fd, void* out, std::size_t size, std::uint64_t offset) {
  auto* p = static_cast<char*>(out);
  std::size_t done = 0;
  while (done < size) {
    const ssize_t n = ::pread(fd, p + done, size - done, static_cast<off_t>(offset + done));
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return false;
    done += static_cast<std::size_t>(n);
  }
  return true;
}

// Sequential reads through a window of a few MiB: one read(2) per window, not per record.
class WindowReader {
 public:
  WindowReader(int fd, std::uint64_t size) : fd_(fd), size_(size) {}
  // Pointer to [offset, offset + len) or nullptr when the file is shorter.
  const char* get(std::uint64_t offset, std::size_t len) {
    if (offset + len > size_) return nullptr;
    if (offset < start_ || offset + len > start_ + buf_.size()) {
      const std::size_t want = static_cast<std::size_t>(
          std::min<std::uint64_t>(size_ - offset, std::max<std::size_t>(len, kWindow)));
      buf_.resize(want);
      if (!read_fully(fd_, buf_.data(), want, offset)) return nullptr;
      start_ = offset;
    }
    return buf_.data() + (offset - start_);
  }

 private:
  static constexpr std::size_t kWindow = 4u << 20;
  int fd_;
  std::uint64_t size_;
  std::uint64_t start_ = 0;
  std::string buf_;
};

std::int64_t now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

constexpr std::int64_t kSyncIntervalNs = 1'000'000'000;
constexpr std::size_t kPendingLimit = 1u << 20;

}  // namespace

// ---------------------------------------------------------------- Journal

namespace {
// A temporary next to `path`, created exclusively and never through a link (a leftover of a dead
// process with our pid is removed first: we hold the output's lock).
int create_temporary(const std::filesystem::path& tmp) {
  ::unlink(tmp.c_str());
  const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_EXCL | O_NOFOLLOW | O_CLOEXEC, 0644);
  if (fd < 0) throw IoError(tmp.string() + ": cannot create the journal: " + errno_text());
  return fd;
}

// The temporary for an atomic write of `path` (OUT.h5.journal.tmp-PID).
std::filesystem::path temporary_path(const std::filesystem::path& path) {
  return std::filesystem::path(path.string() + ".tmp-" + std::to_string(::getpid()));
}

// Writes the temporary for `path`: created (create_temporary), filled by fill(fd, tmp), synced
// and closed; removed again when any of it fails. Returns its path, for the caller's rename.
template <class Fill>
std::filesystem::path write_temporary(const std::filesystem::path& path, Fill&& fill) {
  const auto tmp = temporary_path(path);
  const int fd = create_temporary(tmp);
  try {
    fill(fd, tmp);
    if (::fsync(fd) != 0) throw IoError(tmp.string() + ": cannot sync the journal: " + errno_text());
  } catch (...) {
    ::close(fd);
    ::unlink(tmp.c_str());
    throw;
  }
  ::close(fd);
  return tmp;
}

int open_journal_file(const std::filesystem::path& path, int flags) {
  const int fd = ::open(path.c_str(), flags | O_NOFOLLOW | O_CLOEXEC);
  if (fd < 0) {
    if (errno == ELOOP)
      throw IoError(path.string() + ": is a symbolic link; refusing to follow it (a journal is a regular file)");
    throw IoError(path.string() + ": cannot open the journal: " + errno_text());
  }
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw IoError(path.string() + ": is not a regular file; refusing to use it as a journal");
  }
  return fd;
}
}  // namespace

void Journal::rewrite(const JournalHeader& header, bool keep_damaged) {
  // Atomically: temporary file, fsync, rename. Only the valid records are copied, byte for byte.
  const auto tmp = write_temporary(path_, [&](int fd, const std::filesystem::path& tmp_path) {
    write_fully(fd, encode_header(header), tmp_path);
    std::string chunk;
    for (const auto& [from, to] : valid_spans()) {
      for (std::uint64_t at = from; at < to;) {
        const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(to - at, 1u << 20));
        chunk.resize(n);
        if (!read_fully(fd_, chunk.data(), n, at))
          throw IoError(path_.string() + ": cannot read the journal: " + errno_text());
        write_fully(fd, chunk, tmp_path);
        at += n;
      }
    }
  });
  if (keep_damaged) {
    // The damaged original stays beside it for inspection (OUT.h5.journal.damaged).
    const std::string damaged = path_.string() + ".damaged";
    ::unlink(damaged.c_str());
    if (::link(path_.c_str(), damaged.c_str()) != 0) { /* best effort: the records are safe */ }
  }
  if (::rename(tmp.c_str(), path_.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw IoError(path_.string() + ": cannot replace the journal: " + errno_text());
  }
  ::close(fd_);
  fd_ = open_journal_file(path_, O_RDWR);
  index_.clear();
  skipped_.clear();
  records_ = 0;
  load(true, nullptr, path_.string());
}

std::vector<std::pair<std::uint64_t, std::uint64_t>> Journal::valid_spans() const {
  std::vector<std::pair<std::uint64_t, std::uint64_t>> spans;
  std::uint64_t at = begin_;
  for (const auto& s : skipped_) {
    if (s.from > at) spans.emplace_back(at, s.from);
    at = s.to;
  }
  if (end_ > at) spans.emplace_back(at, end_);
  return spans;
}

std::unique_ptr<Journal> Journal::open_for_append(const std::filesystem::path& path,
                                                  const JournalHeader& expected,
                                                  std::ostream& warnings) {
  std::unique_ptr<Journal> j(new Journal());
  j->path_ = path;
  j->writable_ = true;
  struct stat st {};
  const bool exists = ::lstat(path.c_str(), &st) == 0;
  if (!exists || (S_ISREG(st.st_mode) && st.st_size == 0)) {
    // Create atomically: header into a temporary file, fsync, rename.
    const auto tmp = temporary_path(path);
    const int fd = create_temporary(tmp);
    try {
      write_fully(fd, encode_header(expected), tmp);
    } catch (...) {
      ::close(fd);
      ::unlink(tmp.c_str());
      throw;
    }
    const bool synced = ::fsync(fd) == 0;
    ::close(fd);
    if (!synced || ::rename(tmp.c_str(), path.c_str()) != 0) {
      ::unlink(tmp.c_str());
      throw IoError(path.string() + ": cannot create the journal: " + errno_text());
    }
  }
  j->fd_ = open_journal_file(path, O_RDWR);
  j->load(true, &warnings, path.string());
  if (!j->skipped_.empty()) {
    // Damage in the middle: the valid records on both sides are kept, the journal is rewritten
    // without the damaged bytes (the original kept as OUT.h5.journal.damaged).
    j->rewrite(j->header_, true);
  }
  if (j->header_.job_sha256 != expected.job_sha256 ||
      j->header_.plan_fingerprint != expected.plan_fingerprint) {
    // The job was edited (a range extended, a value added, units respelled) or re-sharded.
    // Records are keyed by the physical case id, so they stay valid: carry them over, byte for
    // byte, behind this job's header, and resume.
    const std::size_t reused = j->index_.size();
    j->rewrite(expected, false);
    warnings << "guideway: " << path.string() << ": the job changed since this journal was started; "
             << reused << " finished cases are reused by case id\n";
  }
  if (::lseek(j->fd_, static_cast<off_t>(j->end_), SEEK_SET) < 0)
    throw IoError(path.string() + ": cannot seek in the journal: " + errno_text());
  j->last_sync_ns_ = now_ns();
  j->start_flusher();
  return j;
}

std::unique_ptr<Journal> Journal::open_read(const std::filesystem::path& path,
                                            std::ostream* warnings) {
  std::unique_ptr<Journal> j(new Journal());
  j->path_ = path;
  j->fd_ = open_journal_file(path, O_RDONLY);
  j->load(false, warnings, path.string());
  return j;
}

Journal::~Journal() {
  stop_flusher();
  if (fd_ >= 0) {
    if (writable_) {
      try {
        write_pending(false);
      } catch (const IoError&) {
      }
      ::fsync(fd_);
    }
    ::close(fd_);
  }
}

void Journal::load(bool writable, std::ostream* warnings, const std::string& label) {
  struct stat st {};
  if (::fstat(fd_, &st) != 0) throw IoError(label + ": cannot stat the journal: " + errno_text());
  const auto size = static_cast<std::uint64_t>(st.st_size);

  // Header: magic, version, two strings, count, crc. The strings are short (hex digests).
  std::string head(static_cast<std::size_t>(std::min<std::uint64_t>(size, 4096)), '\0');
  if (!read_fully(fd_, head.data(), head.size(), 0))
    throw IoError(label + ": cannot read the journal header");
  if (head.size() < sizeof kMagic + 4 || std::memcmp(head.data(), kMagic, sizeof kMagic) != 0)
    throw IoError(label + ": not a guideway journal (bad magic)");
  Decoder d(head.data() + sizeof kMagic, head.size() - sizeof kMagic);
  const std::uint32_t version = d.u32();
  if (d.ok && version != kVersion)
    throw IoError(label + ": journal version " + std::to_string(version) +
                  " is not supported by this engine (version 1)");
  header_.job_sha256 = d.str();
  header_.plan_fingerprint = d.str();
  header_.planned_cases = d.u64();
  const auto header_len = static_cast<std::size_t>(d.p - reinterpret_cast<const unsigned char*>(head.data()));
  const std::uint32_t stored_crc = d.u32();
  if (!d.ok || crc32(head.data(), header_len) != stored_crc)
    throw IoError(label + ": damaged journal header; move the file away to resume from the cube "
                  "(its records are embedded there)");
  begin_ = header_len + 4;

  // Records. A record that does not check (length, CRC, kind, status) is either a torn tail
  // (nothing valid follows: an interrupted write, or the zero-filled tail a power loss leaves)
  // or damage in the middle: then the reader resynchronises on the next valid record, keeps
  // everything from there, and reports the skipped bytes by position.
  WindowReader reader(fd_, size);
  auto record_at = [&](std::uint64_t at, std::uint32_t& len, CaseRecord& r) {
    if (size - at < 8) return false;
    const char* prefix = reader.get(at, 8);
    if (prefix == nullptr) return false;
    Decoder pd(prefix, 8);
    len = pd.u32();
    const std::uint32_t crc = pd.u32();
    if (len == 0 || len > kMaxPayload || static_cast<std::uint64_t>(len) > size - at - 8) return false;
    const char* payload = reader.get(at + 8, len);
    if (payload == nullptr || static_cast<unsigned char>(payload[0]) != kKindCase) return false;
    if (crc32(payload, len) != crc) return false;
    // The index needs id and status only; the rest is checked by the CRC.
    Decoder rd(payload, len);
    rd.u8();
    r.case_id = rd.str();
    const std::uint8_t status = rd.u8();
    if (!rd.ok || (status != 1 && status != 2)) return false;
    r.status = static_cast<CaseStatus>(status);
    return true;
  };
  auto zeros_from = [&](std::uint64_t at) {
    for (; at < size;) {
      const auto n = static_cast<std::size_t>(std::min<std::uint64_t>(size - at, 1u << 16));
      const char* p = reader.get(at, n);
      if (p == nullptr) return false;
      for (std::size_t i = 0; i < n; ++i)
        if (p[i] != 0) return false;
      at += n;
    }
    return true;
  };
  std::uint64_t offset = begin_;
  bool zero_tail = false;
  while (offset < size) {
    std::uint32_t len = 0;
    CaseRecord r;
    if (record_at(offset, len, r)) {
      index_[r.case_id] = Entry{r.status, offset};
      ++records_;
      offset += 8 + len;
      continue;
    }
    if (zeros_from(offset)) {
      zero_tail = true;
      break;
    }
    std::uint64_t next = offset + 1;
    std::uint32_t next_len = 0;
    CaseRecord next_record;
    while (next + 8 < size && !record_at(next, next_len, next_record)) ++next;
    if (next + 8 >= size) break;  // nothing valid follows: a torn tail
    skipped_.push_back(Skipped{offset, next});
    if (warnings != nullptr)
      *warnings << "warning: " << label << ": skipped " << (next - offset)
                << " damaged bytes at byte " << offset << " to " << next
                << " (a damaged record between valid ones); every valid record is kept and the "
                   "damaged record's case runs again\n";
    offset = next;
  }
  end_ = offset;
  if (end_ < size) {
    if (writable) {
      if (::ftruncate(fd_, static_cast<off_t>(end_)) != 0)
        throw IoError(label + ": cannot truncate a torn journal record: " + errno_text());
      ::fsync(fd_);
      if (warnings != nullptr)
        *warnings << "warning: " << label << ": dropped " << (zero_tail ? "a zero-filled tail" : "a torn last record")
                  << " (" << (size - end_) << " bytes at byte " << end_ << ")"
                  << (zero_tail ? "" : "; its case will run again") << "\n";
    }
  }
}

const Journal::Entry* Journal::find(const std::string& case_id) const {
  auto it = index_.find(case_id);
  return it == index_.end() ? nullptr : &it->second;
}

std::string Journal::encode(const CaseRecord& record) {
  const std::string payload = encode_payload(record);
  Encoder e;
  e.u32(static_cast<std::uint32_t>(payload.size()));
  e.u32(crc32(payload.data(), payload.size()));
  e.buf += payload;
  return std::move(e.buf);
}

void Journal::append(const CaseRecord& record) {
  append_encoded(encode(record), record.case_id, record.status);
}

void Journal::append_encoded(const std::string& bytes, const std::string& case_id, CaseStatus status) {
  std::lock_guard lock(mutex_);
  if (!writable_) throw IoError(path_.string() + ": journal opened read-only");
  if (!io_error_.empty()) throw IoError(io_error_);
  // Records are gathered here and written (and fdatasync'ed) by the flusher thread about once a
  // second, or per MiB: at most ~1 s of results is at risk, a 100,000-case sweep makes a few
  // dozen writes, and the writer never waits for the disk.
  pending_ += bytes;
  index_[case_id] = Entry{status, end_};
  end_ += bytes.size();
  ++records_;
  dirty_ = true;
  if (pending_.size() >= kPendingLimit) wake_.notify_one();
}

// Takes io_mutex_ before mutex_ (every path that writes does), so chunks reach the file in the
// order they were appended.
void Journal::write_pending(bool sync_data) const {
  std::lock_guard io(io_mutex_);
  std::string chunk;
  {
    std::lock_guard lock(mutex_);
    chunk.swap(pending_);
  }
  if (!chunk.empty()) write_fully(fd_, chunk, path_);
  if (sync_data && ::fdatasync(fd_) != 0)
    throw IoError(path_.string() + ": fsync failed: " + errno_text());
}

void Journal::flush_pending() const {
  if (writable_) write_pending(false);
}

void Journal::sync() {
  if (fd_ < 0 || !writable_) return;
  {
    std::lock_guard lock(mutex_);
    if (!io_error_.empty()) throw IoError(io_error_);
  }
  write_pending(true);
  std::lock_guard lock(mutex_);
  dirty_ = false;
  last_sync_ns_ = now_ns();
}

void Journal::start_flusher() {
  flusher_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      wake_.wait_for(lock, std::chrono::milliseconds(250));
      const bool due = dirty_ && now_ns() - last_sync_ns_ >= kSyncIntervalNs;
      if (!due && pending_.size() < kPendingLimit) continue;
      lock.unlock();
      try {
        write_pending(due);
        lock.lock();
        if (due) {
          dirty_ = false;
          last_sync_ns_ = now_ns();
        }
      } catch (const IoError& e) {
        lock.lock();
        io_error_ = e.what();  // the writer's next append or sync reports it
      }
    }
  });
}

void Journal::stop_flusher() {
  if (!flusher_.joinable()) return;
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  flusher_.join();
}

namespace {
// The 8-byte prefix of the journal record at `offset`: payload length and CRC-32.
struct RecordPrefix {
  unsigned char bytes[8];
  std::uint32_t len = 0, crc = 0;
};
RecordPrefix read_prefix(int fd, const std::filesystem::path& path, std::uint64_t offset) {
  RecordPrefix p;
  if (!read_fully(fd, p.bytes, 8, offset))
    throw IoError(path.string() + ": cannot read journal record at byte " + std::to_string(offset));
  Decoder pd(p.bytes, 8);
  p.len = pd.u32();
  p.crc = pd.u32();
  return p;
}
}  // namespace

CaseRecord Journal::read_at(std::uint64_t offset) const {
  flush_pending();
  const RecordPrefix prefix = read_prefix(fd_, path_, offset);
  const std::uint32_t len = prefix.len, crc = prefix.crc;
  std::string payload(len, '\0');
  CaseRecord r;
  if (len > kMaxPayload || !read_fully(fd_, payload.data(), len, offset + 8) ||
      crc32(payload.data(), len) != crc || !decode_payload(payload.data(), len, r))
    throw IoError(path_.string() + ": corrupt journal record at byte " + std::to_string(offset));
  return r;
}

std::string Journal::read_raw_at(std::uint64_t offset) const {
  flush_pending();
  const RecordPrefix prefix = read_prefix(fd_, path_, offset);
  const std::uint32_t len = prefix.len, crc = prefix.crc;
  if (len > kMaxPayload)
    throw IoError(path_.string() + ": corrupt journal record at byte " + std::to_string(offset));
  std::string bytes(8 + static_cast<std::size_t>(len), '\0');
  std::memcpy(bytes.data(), prefix.bytes, 8);
  if (!read_fully(fd_, bytes.data() + 8, len, offset + 8) || crc32(bytes.data() + 8, len) != crc)
    throw IoError(path_.string() + ": corrupt journal record at byte " + std::to_string(offset));
  return bytes;
}

void Journal::for_each_encoded(std::string_view records, const std::string& label,
                               const std::function<void(std::string_view, std::string_view)>& visit) {
  std::size_t at = 0;
  while (at < records.size()) {
    Decoder pd(records.data() + at, records.size() - at);
    const std::uint32_t len = pd.u32();
    const std::uint32_t crc = pd.u32();
    if (!pd.ok || len == 0 || len > records.size() - at - 8 ||
        crc32(records.data() + at + 8, len) != crc)
      throw IoError(label + ": damaged journal record at byte " + std::to_string(at));
    Decoder rd(records.data() + at + 8, len);
    if (rd.u8() != kKindCase) throw IoError(label + ": damaged journal record at byte " + std::to_string(at));
    const std::uint32_t id_len = rd.u32();
    if (!rd.need(id_len)) throw IoError(label + ": damaged journal record at byte " + std::to_string(at));
    const std::string_view id(reinterpret_cast<const char*>(rd.p), id_len);
    visit(id, records.substr(at, 8 + static_cast<std::size_t>(len)));
    at += 8 + static_cast<std::size_t>(len);
  }
}

void Journal::create_from_records(const std::filesystem::path& path, const JournalHeader& header,
                                  std::string_view records) {
  for_each_encoded(records, path.string(), [](std::string_view, std::string_view) {});
  const auto tmp = write_temporary(path, [&](int fd, const std::filesystem::path& tmp_path) {
    write_fully(fd, encode_header(header) + std::string(records), tmp_path);
  });
  if (::rename(tmp.c_str(), path.c_str()) != 0) {
    ::unlink(tmp.c_str());
    throw IoError(path.string() + ": cannot create the journal: " + errno_text());
  }
}

namespace {
// The record framing, once: every CRC-checked payload in [begin, end), in file order;
// visit(payload, length, offset) returns false when the payload does not decode.
void walk_payloads(int fd, const std::vector<std::pair<std::uint64_t, std::uint64_t>>& spans,
                   std::uint64_t end, const std::filesystem::path& path,
                   const std::function<bool(const char*, std::uint32_t, std::uint64_t)>& visit) {
  WindowReader reader(fd, end);
  for (const auto& [begin, span_end] : spans)
  for (std::uint64_t offset = begin; offset < span_end;) {
    const char* prefix = reader.get(offset, 8);
    if (prefix == nullptr) break;
    Decoder pd(prefix, 8);
    const std::uint32_t len = pd.u32();
    const std::uint32_t crc = pd.u32();
    const char* payload = reader.get(offset + 8, len);
    if (payload == nullptr || crc32(payload, len) != crc || !visit(payload, len, offset))
      throw IoError(path.string() + ": corrupt journal record at byte " + std::to_string(offset));
    offset += 8 + len;
  }
}

void walk(int fd, const std::vector<std::pair<std::uint64_t, std::uint64_t>>& spans, std::uint64_t end,
          const std::filesystem::path& path,
          const std::function<void(const CaseRecord&, std::uint64_t)>& visit) {
  walk_payloads(fd, spans, end, path, [&](const char* payload, std::uint32_t len, std::uint64_t offset) {
    CaseRecord r;
    if (!decode_payload(payload, len, r)) return false;
    visit(r, offset);
    return true;
  });
}
}  // namespace

void Journal::for_each_record(const std::function<void(const CaseRecord&)>& visit) const {
  flush_pending();
  walk(fd_, valid_spans(), end_, path_, [&](const CaseRecord& r, std::uint64_t) { visit(r); });
}

namespace {
// Reads a u32-counted series without allocating; returns the position after it (nullptr if the
// bytes are malformed).
const unsigned char* walk_series(
    const unsigned char* p, const unsigned char* end,
    const std::function<void(std::string_view, std::size_t, const unsigned char*)>* visit) {
  Decoder d(p, static_cast<std::size_t>(end - p));
  const std::uint32_t n = d.u32();
  for (std::uint32_t i = 0; i < n && d.ok; ++i) {
    const std::uint32_t len = d.u32();
    if (!d.need(len)) break;
    const std::string_view name(reinterpret_cast<const char*>(d.p), len);
    d.p += len;
    const std::uint32_t count = d.u32();
    if (!d.need(static_cast<std::size_t>(count) * 8)) break;
    if (visit != nullptr) (*visit)(name, count, d.p);
    d.p += static_cast<std::size_t>(count) * 8;
  }
  return d.ok ? d.p : nullptr;
}

std::string_view view_str(Decoder& d) {
  const std::uint32_t n = d.u32();
  if (!d.need(n)) return {};
  const std::string_view s(reinterpret_cast<const char*>(d.p), n);
  d.p += n;
  return s;
}
}  // namespace

void Journal::RecordView::for_each_output(
    const std::function<void(std::string_view, std::size_t, const unsigned char*)>& visit) const {
  walk_series(outputs, end, &visit);
}

void Journal::RecordView::for_each_history(
    const std::function<void(std::string_view, std::size_t, const unsigned char*)>& visit) const {
  walk_series(histories, end, &visit);
}

namespace {
// Parses a payload in place; false when malformed.
bool parse_view(const char* payload, std::size_t len, Journal::RecordView& v) {
  Decoder d(payload, len);
  if (d.u8() != kKindCase) return false;
  v.case_id = view_str(d);
  const std::uint8_t status = d.u8();
  if (status != 1 && status != 2) return false;
  v.status = static_cast<CaseStatus>(status);
  v.solver_used = view_str(d);
  v.error = view_str(d);
  v.end = d.end;
  v.outputs = d.p;
  v.histories = d.ok ? walk_series(v.outputs, v.end, nullptr) : nullptr;
  return d.ok && v.histories != nullptr && walk_series(v.histories, v.end, nullptr) == v.end;
}
}  // namespace

Journal::RecordView Journal::view_encoded(const std::string& bytes) {
  RecordView v;
  if (bytes.size() < 8 || !parse_view(bytes.data() + 8, bytes.size() - 8, v))
    throw IoError("malformed journal record");
  return v;
}

void Journal::for_each_latest_view(const std::function<void(const RecordView&)>& visit) const {
  flush_pending();
  walk_payloads(fd_, valid_spans(), end_, path_, [&](const char* payload, std::uint32_t len, std::uint64_t offset) {
    RecordView v;
    if (!parse_view(payload, len, v)) return false;
    const auto it = index_.find(v.case_id);
    if (it != index_.end() && it->second.offset == offset) visit(v);
    return true;
  });
}

void Journal::for_each_latest(const std::function<void(const CaseRecord&)>& visit) const {
  flush_pending();
  walk(fd_, valid_spans(), end_, path_, [&](const CaseRecord& r, std::uint64_t offset) {
    const Entry* e = find(r.case_id);
    if (e != nullptr && e->offset == offset) visit(r);
  });
}

// ---------------------------------------------------------------- paths and lock

std::filesystem::path journal_path_for(const std::filesystem::path& output) {
  return output.string() + ".journal";
}

std::filesystem::path lock_path_for(const std::filesystem::path& output) {
  return output.string() + ".lock";
}

OutputLock::OutputLock(const std::filesystem::path& output) : path_(lock_path_for(output)) {
  for (int attempt = 0;; ++attempt) {
    // Never through a link (O_NOFOLLOW): a planted OUT.lock -> file must not get our pid.
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_NOFOLLOW | O_CLOEXEC, 0644);
    if (fd_ < 0) {
      if (errno == ELOOP)
        throw IoError(path_.string() + ": is a symbolic link; refusing to follow it (remove it: "
                      "guideway creates its own lock file)");
      throw IoError(path_.string() + ": cannot create the lock file: " + errno_text());
    }
    struct stat st {};
    if (::fstat(fd_, &st) != 0 || !S_ISREG(st.st_mode)) {
      ::close(fd_);
      fd_ = -1;
      throw IoError(path_.string() + ": is not a regular file; refusing to use it as the lock");
    }
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      char buf[32] = {};
      const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
      std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "?";
      while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
      ::close(fd_);
      fd_ = -1;
      throw IoError("another guideway run holds " + path_.string() + " (pid " + pid + ")");
    }
    // The holder before us removes the file when it finishes: the lock is ours only if the
    // path still names the file we locked.
    struct stat now {};
    if (::lstat(path_.c_str(), &now) == 0 && now.st_ino == st.st_ino && now.st_dev == st.st_dev) break;
    ::close(fd_);
    fd_ = -1;
    if (attempt >= 100) throw IoError(path_.string() + ": the lock file keeps changing; is another run starting?");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The lock is held; the pid is only informative.
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) {
    // No lock file after a clean exit: removed while still held (a waiting run re-checks).
    ::unlink(path_.c_str());
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
}

}  // namespace guideway
