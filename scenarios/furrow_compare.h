// The main job's last step: furrow runs (their summary.json and profile.csv) compared with
// the field file, as the study's table, and the runs' cross-section profiles in one plot.
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace furrow::scenarios {

/// Reads each run directory's summary.json, matches it to the field condition with the
/// same slope (±0.01°), prints the comparison table to `table` and writes comparison.json
/// and profiles.svg (every run's profile.csv) into out_dir. Throws ConfigError for a bad
/// or missing field file, std::runtime_error naming the file for a missing run output.
void compare_furrow_runs(const std::vector<std::filesystem::path>& run_dirs,
                         const std::string& field_file, const std::filesystem::path& out_dir,
                         std::string& table);

}  // namespace furrow::scenarios
