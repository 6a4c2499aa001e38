// Progress of a long sweep on a terminal: one line on stderr, rewritten in place ("\r"), at most
// ~5 times a second: done/total, failed, rate (cases/s over the run) and ETA. Nothing is drawn
// when disabled (not a TTY, or --quiet); the final summary line is the runner's.
#pragma once

#include <chrono>
#include <cstddef>
#include <iosfwd>
#include <string>

namespace guideway {

class Progress {
 public:
  // `total` cells of this run, `already` of them finished before it started.
  Progress(std::ostream& out, bool enabled, std::size_t total, std::size_t already);
  void update(std::size_t done, std::size_t failed);  // throttled
  void finish();                                      // clears the line
  // The text of one update (exposed for tests): "  1200/5000 done, 3 failed, 410 cases/s, ETA 9s".
  static std::string format(std::size_t done, std::size_t total, std::size_t failed,
                            double rate, double eta_seconds);

 private:
  std::ostream& out_;
  bool enabled_;
  std::size_t total_;
  std::size_t already_;
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  bool drawn_ = false;
};

}  // namespace guideway
