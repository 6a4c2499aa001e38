// Job files: parsing, validation and expansion into cases (job.h).
#include "guideway/job.h"

#include <sstream>

namespace guideway {

std::string JobDiagnostic::to_string() const {
  std::ostringstream out;
  out << file << ":" << line << ":" << column << ": ";
  if (!key.empty()) out << key << ": ";
  out << message;
  return out.str();
}

namespace {
std::string first_message(const std::vector<JobDiagnostic>& d) {
  return d.empty() ? std::string("invalid job file") : d.front().to_string();
}
}  // namespace

JobError::JobError(std::vector<JobDiagnostic> diagnostics)
    : std::runtime_error(first_message(diagnostics)), diagnostics_(std::move(diagnostics)) {}

}  // namespace guideway
