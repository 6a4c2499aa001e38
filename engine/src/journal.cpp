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
constexpr std::array<std::uint32_t, 256> make_crc_table() {
  std::array<std::uint32_t, 256> table{};
  for (std::uint32_t n = 0; n < 256; ++n) {
    std::uint32_t c = n;
    for (int k = 0; k < 8; ++k) c = (c & 1u) ? 0xEDB88320u ^ (c >> 1) : c >> 1;
    table[n] = c;
  }
  return table;
}
constexpr auto kCrcTable = make_crc_table();
}  // namespace

std::uint32_t crc32(const void* data, std::size_t size, std::uint32_t seed) {
  const auto* p = static_cast<const unsigned char*>(data);
  std::uint32_t c = seed ^ 0xFFFFFFFFu;
  for (std::size_t i = 0; i < size; ++i) c = kCrcTable[(c ^ p[i]) & 0xFFu] ^ (c >> 8);
  return c ^ 0xFFFFFFFFu;
}

// ---------------------------------------------------------------- encoding

namespace {

constexpr char kMagic[8] = {'G', 'W', 'J', 'O', 'U', 'R', 'N', 'L'};
constexpr std::uint32_t kVersion = 1;
constexpr std::uint8_t kKindCase = 1;
constexpr std::uint32_t kMaxPayload = 1u << 30;

struct Encoder {
  std::string buf;
  void u8(std::uint8_t v) { buf.push_back(static_cast<char>(v)); }
  void u32(std::uint32_t v) {
    for (int i = 0; i < 4; ++i) buf.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  }
  void u64(std::uint64_t v) {
    for (int i = 0; i < 8; ++i) buf.push_back(static_cast<char>((v >> (8 * i)) & 0xFFu));
  }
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
      for (double v : values) f64(v);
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

}  // namespace

// ---------------------------------------------------------------- Journal

std::unique_ptr<Journal> Journal::open_for_append(const std::filesystem::path& path,
                                                  const JournalHeader& expected,
                                                  std::ostream& warnings) {
  std::unique_ptr<Journal> j(new Journal());
  j->path_ = path;
  j->writable_ = true;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) || std::filesystem::file_size(path, ec) == 0) {
    // Create atomically: header into a temporary file, fsync, rename.
    const auto tmp = std::filesystem::path(path.string() + ".tmp-" + std::to_string(::getpid()));
    const int fd = ::open(tmp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) throw IoError(tmp.string() + ": cannot create the journal: " + errno_text());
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
  j->fd_ = ::open(path.c_str(), O_RDWR | O_CLOEXEC);
  if (j->fd_ < 0) throw IoError(path.string() + ": cannot open the journal: " + errno_text());
  j->load(true, &warnings, path.string());
  if (j->header_.job_sha256 != expected.job_sha256)
    throw UsageError(path.string() + " belongs to another job (job sha256 " +
                     j->header_.job_sha256.substr(0, 12) + "..., this job " +
                     expected.job_sha256.substr(0, 12) +
                     "...): use --fresh to discard it, or -o for another output");
  if (j->header_.plan_fingerprint != expected.plan_fingerprint)
    throw UsageError(path.string() +
                     " was written for another plan (another --shard or engine version): "
                     "use --fresh to discard it, or -o for another output");
  if (::lseek(j->fd_, static_cast<off_t>(j->end_), SEEK_SET) < 0)
    throw IoError(path.string() + ": cannot seek in the journal: " + errno_text());
  j->last_sync_ns_ = now_ns();
  j->start_flusher();
  return j;
}

std::unique_ptr<Journal> Journal::open_read(const std::filesystem::path& path) {
  std::unique_ptr<Journal> j(new Journal());
  j->path_ = path;
  j->fd_ = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (j->fd_ < 0) throw IoError(path.string() + ": cannot open the journal: " + errno_text());
  j->load(false, nullptr, path.string());
  return j;
}

Journal::~Journal() {
  stop_flusher();
  if (fd_ >= 0) {
    if (writable_) ::fsync(fd_);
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
    throw IoError(label + ": damaged journal header");
  std::uint64_t offset = header_len + 4;
  begin_ = offset;

  // Records.
  WindowReader reader(fd_, size);
  while (offset < size) {
    const std::uint64_t remaining = size - offset;
    const char* prefix = remaining < 8 ? nullptr : reader.get(offset, 8);
    if (prefix == nullptr) break;  // torn prefix
    Decoder pd(prefix, 8);
    const std::uint32_t len = pd.u32();
    const std::uint32_t crc = pd.u32();
    if (static_cast<std::uint64_t>(len) > remaining - 8) break;  // torn payload
    const bool last = offset + 8 + len == size;
    bool good = len > 0 && len <= kMaxPayload;
    const char* payload = good ? reader.get(offset + 8, len) : nullptr;
    good = good && payload != nullptr && crc32(payload, len) == crc;
    CaseRecord r;
    if (good) {
      // The index needs id and status only; the rest is checked by the CRC.
      Decoder rd(payload, len);
      good = rd.u8() == kKindCase;
      r.case_id = rd.str();
      const std::uint8_t status = rd.u8();
      good = good && rd.ok && (status == 1 || status == 2);
      r.status = static_cast<CaseStatus>(status);
    }
    if (!good) {
      if (last) break;  // a corrupt last record: treated as torn
      throw IoError(label + ": corrupt journal record at byte " + std::to_string(offset) +
                    " followed by more data (the file was damaged, not interrupted); "
                    "move it away or use --fresh");
    }
    index_[r.case_id] = Entry{r.status, offset};
    ++records_;
    offset += 8 + len;
  }
  end_ = offset;
  if (end_ < size) {
    if (writable) {
      if (::ftruncate(fd_, static_cast<off_t>(end_)) != 0)
        throw IoError(label + ": cannot truncate a torn journal record: " + errno_text());
      ::fsync(fd_);
      if (warnings != nullptr)
        *warnings << "warning: " << label << ": dropped a torn last record (" << (size - end_)
                  << " bytes at byte " << end_ << "); its case will run again\n";
    }
  }
}

const Journal::Entry* Journal::find(const std::string& case_id) const {
  auto it = index_.find(case_id);
  return it == index_.end() ? nullptr : &it->second;
}

void Journal::append(const CaseRecord& record) {
  const std::string payload = encode_payload(record);
  Encoder e;
  e.u32(static_cast<std::uint32_t>(payload.size()));
  e.u32(crc32(payload.data(), payload.size()));
  e.buf += payload;
  std::lock_guard lock(mutex_);
  if (!writable_) throw IoError(path_.string() + ": journal opened read-only");
  write_fully(fd_, e.buf, path_);
  index_[record.case_id] = Entry{record.status, end_};
  end_ += e.buf.size();
  ++records_;
  dirty_ = true;
  const std::int64_t t = now_ns();
  if (t - last_sync_ns_ >= kSyncIntervalNs) {
    if (::fdatasync(fd_) != 0) throw IoError(path_.string() + ": fsync failed: " + errno_text());
    last_sync_ns_ = t;
    dirty_ = false;
  }
}

void Journal::sync() {
  std::lock_guard lock(mutex_);
  if (fd_ >= 0 && writable_ && ::fsync(fd_) != 0)
    throw IoError(path_.string() + ": fsync failed: " + errno_text());
  dirty_ = false;
  last_sync_ns_ = now_ns();
}

void Journal::start_flusher() {
  flusher_ = std::thread([this] {
    std::unique_lock lock(mutex_);
    while (!stopping_) {
      wake_.wait_for(lock, std::chrono::milliseconds(250));
      if (dirty_ && now_ns() - last_sync_ns_ >= kSyncIntervalNs) {
        ::fdatasync(fd_);
        dirty_ = false;
        last_sync_ns_ = now_ns();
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

CaseRecord Journal::read_at(std::uint64_t offset) const {
  unsigned char prefix[8];
  if (!read_fully(fd_, prefix, 8, offset))
    throw IoError(path_.string() + ": cannot read journal record at byte " + std::to_string(offset));
  Decoder pd(prefix, 8);
  const std::uint32_t len = pd.u32();
  const std::uint32_t crc = pd.u32();
  std::string payload(len, '\0');
  CaseRecord r;
  if (len > kMaxPayload || !read_fully(fd_, payload.data(), len, offset + 8) ||
      crc32(payload.data(), len) != crc || !decode_payload(payload.data(), len, r))
    throw IoError(path_.string() + ": corrupt journal record at byte " + std::to_string(offset));
  return r;
}

namespace {
void walk(int fd, std::uint64_t begin, std::uint64_t end, const std::filesystem::path& path,
          const std::function<void(const CaseRecord&, std::uint64_t)>& visit) {
  WindowReader reader(fd, end);
  for (std::uint64_t offset = begin; offset < end;) {
    const char* prefix = reader.get(offset, 8);
    if (prefix == nullptr) break;
    Decoder pd(prefix, 8);
    const std::uint32_t len = pd.u32();
    const std::uint32_t crc = pd.u32();
    const char* payload = reader.get(offset + 8, len);
    CaseRecord r;
    if (payload == nullptr || crc32(payload, len) != crc || !decode_payload(payload, len, r))
      throw IoError(path.string() + ": corrupt journal record at byte " + std::to_string(offset));
    visit(r, offset);
    offset += 8 + len;
  }
}
}  // namespace

void Journal::for_each_record(const std::function<void(const CaseRecord&)>& visit) const {
  walk(fd_, begin_, end_, path_, [&](const CaseRecord& r, std::uint64_t) { visit(r); });
}

void Journal::for_each_latest(const std::function<void(const CaseRecord&)>& visit) const {
  walk(fd_, begin_, end_, path_, [&](const CaseRecord& r, std::uint64_t offset) {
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

OutputLock::OutputLock(const std::filesystem::path& output) {
  const auto path = lock_path_for(output);
  fd_ = ::open(path.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
  if (fd_ < 0) throw IoError(path.string() + ": cannot create the lock file: " + errno_text());
  if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
    char buf[32] = {};
    const ssize_t n = ::pread(fd_, buf, sizeof buf - 1, 0);
    std::string pid = n > 0 ? std::string(buf, static_cast<std::size_t>(n)) : "?";
    while (!pid.empty() && (pid.back() == '\n' || pid.back() == ' ')) pid.pop_back();
    ::close(fd_);
    fd_ = -1;
    throw IoError("another guideway run holds " + path.string() + " (pid " + pid + ")");
  }
  const std::string pid = std::to_string(::getpid()) + "\n";
  if (::ftruncate(fd_, 0) != 0 || ::pwrite(fd_, pid.data(), pid.size(), 0) < 0) {
    // The lock is held; the pid is only informative.
  }
}

OutputLock::~OutputLock() {
  if (fd_ >= 0) {
    ::flock(fd_, LOCK_UN);
    ::close(fd_);
  }
}

}  // namespace guideway
