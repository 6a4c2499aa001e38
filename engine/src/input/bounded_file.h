// Private to guideway_core's input layer (job.cpp, train_input.cpp): reading a file the user
// named without blocking and without reading more than a bound. Not installed.
#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <string>

namespace guideway::detail {

// Why a bounded read stopped; the caller words the message (job files and train files differ in
// their exit codes and hints).
enum class FileProblem { None, Open, Stat, Directory, NotRegular, TooLarge, Read };

struct BoundedFile {
  std::string text;
  FileProblem problem = FileProblem::None;
  int error = 0;            // errno of Open, Stat and Read
  std::uintmax_t size = 0;  // st_size (TooLarge)
};

// Opens without blocking (a FIFO would wait for a writer), insists on a regular file of at most
// `max_bytes` (/dev/zero, a FIFO, a socket or a directory stop at once), then reads it.
inline BoundedFile read_bounded_file(const char* path, std::uintmax_t max_bytes) {
  BoundedFile f;
  const int fd = ::open(path, O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) {
    f.problem = FileProblem::Open;
    f.error = errno;
    return f;
  }
  struct Closer {
    int fd;
    ~Closer() { ::close(fd); }
  } closer{fd};
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    f.problem = FileProblem::Stat;
    f.error = errno;
    return f;
  }
  if (S_ISDIR(st.st_mode)) {
    f.problem = FileProblem::Directory;
    return f;
  }
  if (!S_ISREG(st.st_mode)) {
    f.problem = FileProblem::NotRegular;
    return f;
  }
  f.size = static_cast<std::uintmax_t>(st.st_size);
  if (f.size > max_bytes) {
    f.problem = FileProblem::TooLarge;
    return f;
  }
  f.text.resize(static_cast<std::size_t>(f.size));
  std::size_t got = 0;
  while (got < f.text.size()) {
    const ssize_t n = ::read(fd, f.text.data() + got, f.text.size() - got);
    if (n < 0) {
      if (errno == EINTR) continue;
      f.problem = FileProblem::Read;
      f.error = errno;
      return f;
    }
    if (n == 0) break;
    got += static_cast<std::size_t>(n);
  }
  f.text.resize(got);
  return f;
}

}  // namespace guideway::detail
