// Terminal progress line (progress.h).
#include "guideway/progress.h"

#include <cmath>
#include <cstdio>
#include <ostream>

namespace guideway {

Progress::Progress(std::ostream& out, bool enabled, std::size_t total, std::size_t already)
    : out_(out),
      enabled_(enabled),
      total_(total),
      already_(already),
      start_(std::chrono::steady_clock::now()),
      last_(start_ - std::chrono::seconds(1)) {}

std::string Progress::format(std::size_t done, std::size_t total, std::size_t failed, double rate,
                             double eta_seconds) {
  char eta[32] = "--";
  if (std::isfinite(eta_seconds) && eta_seconds >= 0) {
    const auto s = static_cast<long>(std::lround(eta_seconds));
    if (s >= 3600)
      std::snprintf(eta, sizeof eta, "%ldh%02ldm", s / 3600, (s / 60) % 60);
    else if (s >= 60)
      std::snprintf(eta, sizeof eta, "%ldm%02lds", s / 60, s % 60);
    else
      std::snprintf(eta, sizeof eta, "%lds", s);
  }
  char line[160];
  std::snprintf(line, sizeof line, "  %zu/%zu done, %zu failed, %.1f cases/s, ETA %s", done, total,
                failed, rate, eta);
  return line;
}

void Progress::update(std::size_t done, std::size_t failed) {
  if (!enabled_) return;
  const auto now = std::chrono::steady_clock::now();
  if (now - last_ < std::chrono::milliseconds(200) && done < total_) return;
  last_ = now;
  const double elapsed = std::chrono::duration<double>(now - start_).count();
  const double new_done = static_cast<double>(done - std::min(done, already_));
  const double rate = elapsed > 0 ? new_done / elapsed : 0.0;
  const double eta = rate > 0 ? static_cast<double>(total_ - std::min(done, total_)) / rate : NAN;
  out_ << "\r" << format(done, total_, failed, rate, eta) << "\x1b[K" << std::flush;
  drawn_ = true;
}

void Progress::finish() {
  if (enabled_ && drawn_) out_ << "\r\x1b[K" << std::flush;
  drawn_ = false;
}

}  // namespace guideway
