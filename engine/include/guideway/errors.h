// Typed errors at the boundaries and the exit codes they map to (mapped in one place: cli/main).
//   0 all cases done; 1 finished but some cases failed; 2 bad job file or usage;
//   3 input/output failure; 130 interrupted (resumable).
#pragma once

#include <stdexcept>
#include <string>

namespace guideway {

enum ExitCode : int {
  kExitOk = 0,
  kExitCasesFailed = 1,
  kExitUsage = 2,
  kExitIo = 3,
  kExitInterrupted = 130,
};

// A usage or input problem that is the user's to fix (exit 2).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// A file or HDF5 operation that failed (exit 3).
class IoError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace guideway
