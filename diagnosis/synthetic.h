// The blinded harness: a generator that makes "recordings" from a truth model with a
// concealed effect (its own scenario, overrides and seeds, run as separate `furrowsim run`
// processes), adds measurement noise and nuisances, and writes only recording files and,
// apart, the truth for the checker; and the checker that scores a diagnosis against that
// truth. The diagnosis never reads the generator's file. docs/diagnosis.md#the-blinded-harness.
#pragma once

#include "diagnosis/bed_seeds.h"

#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace furrow::diagnosis {

struct SyntheticCondition {
  std::string name;
  double slope_deg = 0.0, speed_kmh = 5.0, spring_precompression_mm = 30.0;
};

/// `kind: synthetic_recordings` (docs/diagnosis.md#generator-file).
struct SyntheticConfig {
  std::string source_path;
  std::string scenario;          ///< absolute path of the truth's scenario
  std::vector<std::string> set;  ///< the truth's overrides (the concealed effect among them)
  std::string truth_mechanism;   ///< registry id, or "none"
  double truth_value = 0.0;      ///< its parameter, registry unit
  std::vector<SyntheticCondition> conditions;
  int repeats = 2;
  /// Bed of repeat r of a condition: bed_seed(seed, beds, its condition_rank, r − 1), i.e.
  /// seed + r − 1 when shared, and that plus rank · kConditionBedStride per condition.
  std::uint64_t seed = 101;
  BedSharing beds = BedSharing::per_condition;
  double noise_depth_mm = 1.0, noise_draft_N = 10.0, noise_vertical_N = 10.0;
  double noise_spring_mm = 0.2, noise_profile_mm = 2.0;
  std::uint64_t noise_seed = 7;
  double speed_jitter_kmh = 0.0, speed_jitter_hz = 7.0;  ///< nuisance: a speed ripple
  double travel_offset_mm = 0.0;  ///< nuisance: |registration error| of travel, uniform
  std::string format = "csv";     ///< csv | hdf5
  double spacing_mm = 5.0;        ///< recorded sample spacing along travel
  int jobs = 1;
};

/// Loads and checks a generator file; ConfigError naming the file, key, value and what is
/// allowed.
SyntheticConfig load_synthetic_config(const std::string& path, int default_jobs);

/// The directories of the truth's runs, one per (condition, repeat) in generator order:
/// OUT/truth_runs/run-<hash of the run's identity> (diagnosis/run_store.h: the truth
/// scenario's path, its resolved configuration with the generator's `set`, and the run's own
/// condition, seed and nuisance), so a changed value or seed makes new runs and an edited
/// comment reuses the old ones. Throws ConfigError for a scenario or override the furrow run
/// would refuse.
std::vector<std::filesystem::path> truth_run_dirs(const SyntheticConfig& cfg,
                                                  const std::filesystem::path& out_dir);

/// Runs the truth (OUT/truth_runs/, never read by a diagnosis), writes OUT/recordings/ (the
/// only thing a diagnosis gets) and OUT/truth.json (for the checker). A truth run that fails
/// is a lost pass (said in the progress and in truth.json's `lost_passes`); every run of a
/// condition failing is an error. Resumable: finished runs are kept.
void generate_recordings(const SyntheticConfig& cfg, const std::filesystem::path& out_dir,
                         const std::string& executable, std::ostream& progress);

struct CheckOutcome {
  bool passed = false;
  std::string text;  ///< one line per criterion
  std::string json;
};

/// Scores diagnosis.json against truth.json: the concealed mechanism ranked first (or, for
/// "none", no missing physics supported); the held-out error (RMS z) of every key channel
/// (one whose base-model mismatch in that held-out condition is significant: a scored feature
/// at |z| ≥ located.threshold_sigma, or its scored features' zᵀC⁻¹z, with their bed-to-bed
/// correlation, with a χ²_n tail no larger than that threshold's two-sided normal one:
/// located.channels[].p_correlated, or Σ z²'s tail for a diagnosis.json without it) at most
/// half of the base model's; the truth within the fitted interval.
CheckOutcome check_diagnosis(const std::filesystem::path& truth_json,
                             const std::filesystem::path& diagnosis_json);

}  // namespace furrow::diagnosis
