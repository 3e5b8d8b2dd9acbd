// Furrow depth statistics as the clay furrow study defines them (its eqs. 20–22; see
// docs/furrow-metrics.md): the opener tip's depth below the undisturbed surface, sampled at
// regular travel distances in the steady region, reduced to its mean, qualified rate and
// coefficient of variation; plus plain mean/std/min/max of force series (draft, vertical
// force) for their means and fluctuations. Pure functions; all lengths in m.
//
// Errors (empty input, non-finite values, travel going backwards, a sampling range outside
// the data, bad settings) throw std::invalid_argument naming the function, the argument,
// the offending value and what is allowed.
#pragma once

#include <cstddef>
#include <span>
#include <vector>

namespace furrow::coupling {

/// What counts as a qualified depth: |d − target| ≤ tolerance (the boundary counts).
struct DepthStatsSettings {
  double target = 0.05;      ///< target depth, m (the study: 50 mm); finite
  double tolerance = 0.005;  ///< half-width of the qualified band, m (the study: ±5 mm); ≥ 0
};

/// The study's depth statistics over h₀ = samples depths d_i.
struct DepthStats {
  std::size_t samples = 0;  ///< h₀, number of depths
  double mean = 0.0;        ///< d̄ = Σ d_i / h₀, m (eq. 20)
  double std = 0.0;         ///< population std √(Σ (d_i − d̄)² / h₀), m (divides by h₀)
  double cv = 0.0;          ///< std / d̄, 1 (eq. 22 without the ×100 %); NaN if d̄ ≤ 0
  double qualified_rate = 0;  ///< h₁ / h₀, 1 (eq. 21 without the ×100 %)
  std::size_t qualified = 0;  ///< h₁, depths with |d_i − target| ≤ tolerance
  double min = 0.0;           ///< smallest depth, m
  double max = 0.0;           ///< largest depth, m
};

/// Mean, population std, min and max of a series (draft N, vertical force N, ...): the
/// "fluctuation" of a force is its std about the mean. Units are those of the values.
struct SeriesStats {
  std::size_t samples = 0;  ///< number of values
  double mean = 0.0;        ///< Σ v_i / n
  double std = 0.0;         ///< √(Σ (v_i − mean)² / n), population (as the depth CV)
  double min = 0.0;
  double max = 0.0;
};

/// The study's statistics of `depths` (m). A depth is qualified when
/// |d − target| ≤ tolerance, boundary included ("within ±5 mm"), with a round-off allowance
/// of a few ulps so that 55 mm read back from metres still counts. cv is NaN when the mean
/// depth is ≤ 0 (the opener never entered the soil: a CV is meaningless there), not an error.
/// Empty or non-finite depths, a non-finite target or a negative/non-finite tolerance:
/// std::invalid_argument.
DepthStats depth_statistics(std::span<const double> depths,
                            const DepthStatsSettings& settings = {});

/// `values` (any unit) linearly interpolated in `travel` (m, non-decreasing, same length, at
/// least one point) at start, start + spacing, start + 2·spacing, … ≤ end (m): the regular
/// sampling points the field measurements use. end itself is included when it is a whole
/// number of spacings from start (to 1e-9 of a spacing). Where the travel stands still
/// (equal consecutive values) the value when the travel first reached that point is taken.
/// Errors: sizes differ, travel decreasing or non-finite, values non-finite, spacing ≤ 0,
/// end < start, or [start, end] not inside [travel.front(), travel.back()].
std::vector<double> sample_at_travel(std::span<const double> travel, std::span<const double> values,
                                     double start, double end, double spacing);

/// Mean, std, min, max of `values`. Empty or non-finite values: std::invalid_argument.
SeriesStats series_statistics(std::span<const double> values);

/// series_statistics of the values whose travel (m, same length; need not be monotonic)
/// lies in [start, end] (m): a force's mean and fluctuation over the steady region.
/// No value in the window: std::invalid_argument naming the window and the travel's range.
SeriesStats series_statistics(std::span<const double> travel, std::span<const double> values,
                              double start, double end);

}  // namespace furrow::coupling
