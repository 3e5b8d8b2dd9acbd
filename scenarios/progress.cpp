#include "scenarios/progress.h"

#include <unistd.h>

#include <cmath>

namespace furrow::scenarios {

std::string format_duration(double s) {
  if (!std::isfinite(s) || s < 0) return "--";
  const long t = std::lround(s);
  char buf[32];
  if (t >= 3600)
    std::snprintf(buf, sizeof buf, "%ldh%02ldm%02lds", t / 3600, (t / 60) % 60, t % 60);
  else if (t >= 60)
    std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  else
    std::snprintf(buf, sizeof buf, "%lds", t);
  return buf;
}

Progress::Progress(double total_s, bool quiet)
    : start_(std::chrono::steady_clock::now()),
      last_(start_),
      total_(total_s),
      quiet_(quiet),
      tty_(isatty(fileno(stderr)) != 0) {}

double Progress::elapsed() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void Progress::update(double now_s, std::uint64_t step) {
  if (quiet_) return;
  const auto now = std::chrono::steady_clock::now();
  const double since = std::chrono::duration<double>(now - last_).count();
  if (since < (tty_ ? 1.0 : 30.0)) return;
  last_ = now;
  const double el = elapsed();
  const double frac = total_ > 0 ? std::min(1.0, now_s / total_) : 1.0;
  const double remaining = frac > 0 ? el * (1.0 - frac) / frac : NAN;
  std::fprintf(stderr, "%s[%5.1f%%] t = %.4f / %.4f s  step %llu  elapsed %s  remaining %s%s",
               tty_ ? "\r" : "", 100.0 * frac, now_s, total_, static_cast<unsigned long long>(step),
               format_duration(el).c_str(), format_duration(remaining).c_str(),
               tty_ ? "   " : "\n");
  std::fflush(stderr);
  printed_ = true;
}

void Progress::finish() {
  if (!quiet_ && tty_ && printed_) std::fprintf(stderr, "\n");
}

}  // namespace furrow::scenarios
