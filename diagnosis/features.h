// Residual features: the numbers a recording and a simulation are compared by. Each is the
// median level of one channel (depth, draft, vertical force, spring deflection) over one
// segment of travel (entry, then the steady region in equal windows), the depth's and draft's
// fluctuation (a robust standard deviation) over the steady region, or a mean surface height
// over one region of the furrow cross-section (floor, walls, ridges). Each carries its noise:
// its standard error, from the channel's own low-frequency variability (batch medians, i.e.
// the spectrum near zero frequency) or, where a condition was recorded more than once, from
// the repeats. Medians, not means: force records carry rare spikes many times their level.
// docs/diagnosis.md#features.
#pragma once

#include "io/recording.h"

#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace furrow::diagnosis {

struct FeatureSettings {
  double steady_start_mm = 280.0;  ///< mm of tip travel where the steady region starts
  double steady_end_mm = 470.0;    ///< mm where it ends
  double entry_mm = 60.0;  ///< mm: the entry segment is the travel just before steady; 0: none
  int windows = 2;         ///< equal windows of the steady region, >= 1
  int batches = 4;         ///< batches per window for the batch-means noise, >= 2
  double floor_half_width_mm = 15.0;  ///< profile: |y| up to this is the floor
  double wall_half_width_mm = 40.0;   ///< then the walls up to this
  double ridge_half_width_mm = 70.0;  ///< then the ridges up to this
};

struct Feature {
  std::string name;       ///< "<condition>.<channel>.<segment>", unique in a set
  std::string condition;  ///< the recording's condition name
  std::string channel;    ///< depth | draft | vertical | spring_deflection | profile
  /// entry | w1…wn | steady (medians over that travel) | fluctuation (IQR / 1.349 over the
  /// steady region) | floor | walls | ridges (profile means)
  std::string segment;
  std::string unit;    ///< mm | N
  double value = 0.0;  ///< in unit
  double se = 0.0;     ///< standard error of value, unit, > 0
  int repeats = 1;     ///< recordings averaged into value
  /// false for summaries (the steady mean) that repeat scored features: reported, but not
  /// counted twice in a χ².
  bool scored = true;
  /// The spread of one realisation (one bed, one pass) about the condition's mean, unit: the
  /// batch-means error scaled by the between-repeat spread (= se × √repeats). What another
  /// single realisation of the same condition may differ by.
  double spread = 0.0;
};

using FeatureSet = std::vector<Feature>;

/// The channels a furrow recording is scored on: (column, channel name, unit).
struct ChannelSpec {
  const char* column;
  const char* channel;
  const char* unit;
};
const std::vector<ChannelSpec>& furrow_channels();

/// The median of v, in v's unit: the mean of the middle two for an even count; 0 for none.
double median_of(std::vector<double> v);

/// Features of one furrow recording (channels it lacks are skipped) or one profile
/// recording. RecordingError if the steady region lies outside its travel.
FeatureSet recording_features(const io::Recording& r, const FeatureSettings& s);

/// Features of a set of recordings: per condition, each feature averaged over the repeats.
/// Its standard error: with one repeat, the batch-means one; with n ≥ 2, the batch-means one
/// scaled by the between-repeat spread (pooled per channel and kind — the windows w1…wn, the
/// entry, the steady median, the fluctuation, each profile region — over all conditions: the
/// windows of two conditions and two repeats give 4 degrees of freedom, the other kinds 2),
/// divided by √n, never below the batch-means one / √n. The batch-means error of n repeats is
/// their median (not mean): one jammed pass must not set every pass's floor.
FeatureSet combine_recordings(const std::vector<io::Recording>& recs, const FeatureSettings& s);

/// The same from each recording's features (recording_features), computed once: for the
/// relabellings of evidence.h, which combine the same recordings many ways.
FeatureSet combine_features(const std::vector<FeatureSet>& per_recording);

/// A finished `furrowsim run` (furrow) directory as a furrow recording: series.csv resampled
/// every `spacing_mm` of tip travel (travel_mm, time_s, depth_mm, draft_N, vertical_N,
/// spring_deflection_mm, speed_kmh), conditions from its summary.json; plus its profile
/// (empty when the run had none).
struct RunRecordings {
  io::Recording furrow;
  std::vector<io::Recording> profile;  ///< 0 or 1
};
RunRecordings run_recordings(const std::filesystem::path& run_dir, const std::string& condition,
                             double spacing_mm = 2.0);

/// name → feature, for matching two sets.
std::map<std::string, const Feature*> by_name(const FeatureSet& f);

/// The bed-to-bed noise of recordings and simulation made one. Under "nothing is missing" the
/// recorded passes and the simulated beds are realisations of one population of beds: with
/// R ≥ 2 recorded and S ≥ 2 simulated realisations of a feature, its per-realisation variance
/// is the two-sample pooled one, v = ((R−1) spread_r² + (S−1) spread_s²) / (R + S − 2), each
/// side's error √(v/R) or √(v/S) and both spreads √v — one side's error may fall below its
/// own estimate when the other side scatters less. (A first version took the larger of the
/// recording's error and the simulation's spread / √R, the maximum of two noisy estimates.)
/// Recorded passes also carry measurement noise, which the pool spreads over both sides:
/// with fewer passes than beds (R < S) the residual's σ is then somewhat understated (small
/// where measurement noise is small next to bed noise, as in the harness). With one recorded pass,
/// which cannot show its own bed noise, the recording's error is at least the simulation's
/// spread and the simulation keeps its own; with one simulated bed the recording keeps its own.
/// Features only one side has are left alone.
void pool_bed_noise(FeatureSet& recorded, FeatureSet& simulated);

}  // namespace furrow::diagnosis
