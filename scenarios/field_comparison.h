// Simulated furrow depth statistics against field measurements, in the clay furrow study's
// form: per condition (uphill, downhill), rows mean depth / qualified rate / CV, columns
// simulated, field and relative error, beside the study's own simulated values. The field
// values are data (models/field/clay_study_field.yaml, schema in docs/furrow-metrics.md),
// never constants in code.
//
// Relative error, as the study uses it: |simulated − field| / field × 100 %.
#pragma once

#include "coupling/depth_statistics.h"

#include <nlohmann/json.hpp>

#include <cstddef>
#include <filesystem>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace furrow::scenarios {

/// The three statistics as a file states them; absent ones are nullopt.
struct DepthStatValues {
  std::optional<double> depth_mean_mm;       ///< mm, mean depth (eq. 20)
  std::optional<double> qualified_rate_pct;  ///< %, qualified rate (eq. 21)
  std::optional<double> cv_pct;              ///< %, coefficient of variation (eq. 22)
};

/// One field condition of the file.
struct FieldCondition {
  std::string name;                 ///< e.g. "uphill"; unique in the file
  double slope_deg = 0.0;           ///< degrees, + uphill travel, − downhill
  DepthStatValues field;            ///< measured in the field
  DepthStatValues study_simulated;  ///< the study's own co-simulation, for reference
  /// %, relative errors of the study's simulation as the study states them, where it gives
  /// the error but not the values (the downhill mean and qualified rate).
  DepthStatValues study_relative_error_pct;
};

/// A whole field file.
struct FieldData {
  std::string file;                             ///< path as given, for messages and outputs
  std::string study;                            ///< free text naming the source
  double target_depth_mm = 50;                  ///< mm, target of the qualified rate
  double tolerance_mm = 5;                      ///< mm, qualified: |d − target| ≤ tolerance
  std::optional<std::int64_t> sampling_areas;   ///< field sampling areas per condition
  std::optional<std::int64_t> points_per_area;  ///< points measured per area
  std::vector<FieldCondition> conditions;       ///< at least one

  /// The target and tolerance in m, for coupling::depth_statistics (so the simulated
  /// qualified rate uses the field's definition).
  [[nodiscard]] coupling::DepthStatsSettings depth_settings() const;
  /// The condition named `name`, or nullptr.
  [[nodiscard]] const FieldCondition* find(std::string_view name) const;
};

/// Reads a field file. Every problem — missing or unreadable file (the message names the
/// path), YAML syntax, unknown or missing keys, values out of range, duplicate condition
/// names — is a ConfigError naming the file, line, key, value and what is allowed.
FieldData load_field_data(const std::string& path);

/// models/field/clay_study_field.yaml under $FURROW_MODELS_DIR if set, else the source
/// tree's models/.
std::filesystem::path default_field_file();

/// One simulated condition, in the units users compare (mm, %).
struct SimulatedCondition {
  std::string name;                 ///< matches a FieldCondition name
  double slope_deg = 0.0;           ///< degrees, must match the field condition's
  double depth_mean_mm = 0.0;       ///< mm
  double qualified_rate_pct = 0.0;  ///< %
  double cv_pct = 0.0;              ///< %; NaN when undefined (mean ≤ 0)
  std::size_t samples = 0;          ///< depths behind the statistics (h₀)
};

/// From coupling::depth_statistics' SI result (m, fractions) to mm and %.
SimulatedCondition simulated_condition(std::string name, double slope_deg,
                                       const coupling::DepthStats& stats);

/// |simulated − field| / field × 100 (%). field must be > 0 (the file's ranges ensure it).
double relative_error_pct(double simulated, double field);

/// One row of the comparison: a statistic of one condition.
struct ComparisonRow {
  std::string key;                        ///< "depth_mean_mm", "qualified_rate_pct", "cv_pct"
  std::string label;                      ///< "mean depth (mm)", ...
  double simulated = 0.0;                 ///< mm or %
  std::optional<double> field;            ///< mm or %; nullopt: the study gives none
  std::optional<double> relative_error;   ///< %, of simulated against field
  std::optional<double> study_simulated;  ///< mm or %, the study's own simulation
  /// %, the study's simulation against the field: as the study gives it, or computed
  /// from its simulated and field values.
  std::optional<double> study_relative_error;
  bool study_relative_error_given = false;  ///< true: stated by the study, not computed
};

struct ConditionComparison {
  std::string name;
  double slope_deg = 0.0;
  std::size_t samples = 0;
  std::vector<ComparisonRow> rows;  ///< mean depth, qualified rate, CV, in that order
};

struct FieldComparison {
  std::string field_file;
  std::string study;
  double target_depth_mm = 0.0;
  double tolerance_mm = 0.0;
  std::vector<ConditionComparison> conditions;  ///< in the order simulated
};

/// Pairs each simulated condition with the field condition of the same name. A name the
/// file lacks, a slope differing by more than 0.01°, or a repeated name:
/// std::invalid_argument naming the file, the condition and what it holds.
FieldComparison compare_with_field(const FieldData& field,
                                   std::span<const SimulatedCondition> simulated);

/// The comparison as a text table in the study's form (one block per condition; absent
/// field values read "n/a (the study gives no field value)").
std::string comparison_table(const FieldComparison& comparison);

/// The same as JSON: absent values are null; every number names its unit in its key.
nlohmann::json comparison_json(const FieldComparison& comparison);

}  // namespace furrow::scenarios
