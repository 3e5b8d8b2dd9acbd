// A progress line for long runs: fraction done, simulated time, elapsed and remaining
// wall time. On a terminal it redraws one line; otherwise it prints a line every 30 s.
#pragma once

#include <chrono>
#include <cstdio>
#include <string>

namespace furrow::scenarios {

class Progress {
 public:
  /// total: simulated seconds to run; quiet: print nothing.
  Progress(double total_s, bool quiet);
  /// Called often; prints at most every `interval` of wall time. now_s: simulated time, s.
  void update(double now_s, std::uint64_t step);
  /// Ends the line (on a terminal).
  void finish();
  /// Wall seconds since construction.
  [[nodiscard]] double elapsed() const;

 private:
  std::chrono::steady_clock::time_point start_;
  std::chrono::steady_clock::time_point last_;
  double total_;
  bool quiet_;
  bool tty_;
  bool printed_ = false;
};

/// "1h02m03s" style duration.
std::string format_duration(double seconds);

}  // namespace furrow::scenarios
