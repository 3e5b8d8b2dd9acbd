#include "coupling/depth_statistics.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace furrow::coupling {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

[[noreturn]] void fail(const std::string& function, const std::string& text) {
  throw std::invalid_argument(function + ": " + text);
}

void require_finite(const char* function, const char* name, std::span<const double> v) {
  for (std::size_t i = 0; i < v.size(); ++i)
    if (!std::isfinite(v[i]))
      fail(function, std::string(name) + "[" + std::to_string(i) + "] is " + num(v[i]) +
                         "; expected finite values");
}

// Two-pass mean and population std (no cancellation for depths ≈ 0.05 ± 0.003 m).
SeriesStats stats_of(std::span<const double> v) {
  SeriesStats s;
  s.samples = v.size();
  double sum = 0.0;
  s.min = std::numeric_limits<double>::infinity();
  s.max = -std::numeric_limits<double>::infinity();
  for (double x : v) {
    sum += x;
    s.min = std::min(s.min, x);
    s.max = std::max(s.max, x);
  }
  s.mean = sum / static_cast<double>(v.size());
  double ss = 0.0;
  for (double x : v) ss += (x - s.mean) * (x - s.mean);
  s.std = std::sqrt(ss / static_cast<double>(v.size()));
  return s;
}

}  // namespace

DepthStats depth_statistics(std::span<const double> depths, const DepthStatsSettings& settings) {
  const char* fn = "depth_statistics";
  if (!std::isfinite(settings.target))
    fail(fn, "settings.target is " + num(settings.target) + " m; expected a finite depth");
  if (!std::isfinite(settings.tolerance) || settings.tolerance < 0.0)
    fail(fn,
         "settings.tolerance is " + num(settings.tolerance) + " m; expected a finite value >= 0");
  if (depths.empty()) fail(fn, "depths is empty; expected at least one depth (m)");
  require_finite(fn, "depths", depths);

  const SeriesStats s = stats_of(depths);
  DepthStats d;
  d.samples = s.samples;
  d.mean = s.mean;
  d.std = s.std;
  d.min = s.min;
  d.max = s.max;
  d.cv = d.mean > 0.0 ? d.std / d.mean : std::numeric_limits<double>::quiet_NaN();
  constexpr double kUlps = 8.0 * std::numeric_limits<double>::epsilon();
  for (double x : depths) {
    const double slack = kUlps * (std::abs(x) + std::abs(settings.target) + settings.tolerance);
    if (std::abs(x - settings.target) <= settings.tolerance + slack) ++d.qualified;
  }
  d.qualified_rate = static_cast<double>(d.qualified) / static_cast<double>(d.samples);
  return d;
}

std::vector<double> sample_at_travel(std::span<const double> travel, std::span<const double> values,
                                     double start, double end, double spacing) {
  const char* fn = "sample_at_travel";
  if (travel.size() != values.size())
    fail(fn, "travel has " + std::to_string(travel.size()) + " points, values has " +
                 std::to_string(values.size()) + "; expected the same length");
  if (travel.empty()) fail(fn, "travel is empty; expected at least one point");
  require_finite(fn, "travel", travel);
  require_finite(fn, "values", values);
  for (std::size_t i = 1; i < travel.size(); ++i)
    if (travel[i] < travel[i - 1])
      fail(fn, "travel decreases at index " + std::to_string(i) + " (" + num(travel[i - 1]) +
                   " m then " + num(travel[i]) + " m); expected non-decreasing travel");
  if (!std::isfinite(spacing) || spacing <= 0.0)
    fail(fn, "spacing is " + num(spacing) + " m; expected a finite value > 0");
  if (!std::isfinite(start) || !std::isfinite(end) || end < start)
    fail(fn,
         "sampling range [" + num(start) + ", " + num(end) + "] m; expected finite start <= end");
  if (start < travel.front() || end > travel.back())
    fail(fn, "sampling range [" + num(start) + ", " + num(end) +
                 "] m is outside the data's travel [" + num(travel.front()) + ", " +
                 num(travel.back()) + "] m; expected a range inside it");

  const auto count = static_cast<std::size_t>(std::floor((end - start) / spacing + 1e-9)) + 1;
  std::vector<double> out;
  out.reserve(count);
  for (std::size_t k = 0; k < count; ++k) {
    // Multiples of spacing, not a running sum; the last point may round past end.
    const double q = std::min(end, start + static_cast<double>(k) * spacing);
    const auto it = std::lower_bound(travel.begin(), travel.end(), q);  // first travel >= q
    const auto j = static_cast<std::size_t>(it - travel.begin());
    if (travel[j] == q) {
      out.push_back(values[j]);  // exact hit: the first time the travel got there
      continue;
    }
    // j > 0 and travel[j-1] < q < travel[j], so the segment has non-zero length.
    const double t = (q - travel[j - 1]) / (travel[j] - travel[j - 1]);
    out.push_back(values[j - 1] + t * (values[j] - values[j - 1]));
  }
  return out;
}

SeriesStats series_statistics(std::span<const double> values) {
  if (values.empty()) fail("series_statistics", "values is empty; expected at least one value");
  require_finite("series_statistics", "values", values);
  return stats_of(values);
}

SeriesStats series_statistics(std::span<const double> travel, std::span<const double> values,
                              double start, double end) {
  const char* fn = "series_statistics";
  if (travel.size() != values.size())
    fail(fn, "travel has " + std::to_string(travel.size()) + " points, values has " +
                 std::to_string(values.size()) + "; expected the same length");
  if (!std::isfinite(start) || !std::isfinite(end) || end < start)
    fail(fn, "window [" + num(start) + ", " + num(end) + "] m; expected finite start <= end");
  require_finite(fn, "travel", travel);
  std::vector<double> window;
  for (std::size_t i = 0; i < travel.size(); ++i)
    if (travel[i] >= start && travel[i] <= end) window.push_back(values[i]);
  if (window.empty()) {
    const auto [lo, hi] = std::minmax_element(travel.begin(), travel.end());
    fail(fn, "no value with travel in the window [" + num(start) + ", " + num(end) + "] m" +
                 (travel.empty() ? std::string(" (travel is empty)")
                                 : " (the travel spans [" + num(*lo) + ", " + num(*hi) + "] m)") +
                 "; expected a window that holds at least one sample");
  }
  return series_statistics(window);
}

}  // namespace furrow::coupling
