// Recordings: what users measure in the field or the lab, in a documented file format
// (docs/recordings.md), read by `furrowsim diagnose` and written by the synthetic-recording
// generator. Two encodings of the same content:
//
// - CSV: one recording per file. '#' header lines `# key: value` carry the metadata (format,
//   kind, condition, slope_deg, …), then a header row and numeric columns.
// - HDF5: any number of recordings in one file, one group each under /recordings/<id>, the
//   metadata as attributes of the group, each column a 1-D float64 dataset with a `units`
//   attribute.
//
// Kinds: `furrow` (series along travel or time: depth, draft, vertical force, spring
// deflection, speed), `profile` (the furrow cross-section: y and surface height) and `lab`
// (a lab test's curve, e.g. a direct-shear stress–displacement, or its scalar results as
// metadata `result.<name>_<unit>`). Units are in the column names (depth_mm, draft_N) as
// users write them; values stay in those units here — the diagnosis converts.
#pragma once

#include <filesystem>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

namespace furrow::io {

/// Bad recording input; the message names the file (and line, key or column) and what is
/// allowed.
class RecordingError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// The conditions a recording was made under, so it maps to a scenario.
struct RecordingConditions {
  std::string condition;                  ///< a name shared by repeats, e.g. "uphill"
  double slope_deg = 0.0;                 ///< deg, + uphill (the scenario's slope_deg)
  double speed_kmh = 0.0;                 ///< km/h, mean travel speed, > 0 for furrow
  double spring_precompression_mm = 0.0;  ///< mm, the down-force spring's pre-compression
  std::string soil_set;                   ///< the material set the soil is described by
  int repeat = 1;                         ///< 1, 2, …: repeated runs of one condition
};

struct RecordingColumn {
  std::string name;            ///< with its unit, e.g. "depth_mm"
  std::vector<double> values;  ///< finite numbers, one per row
};

struct Recording {
  std::string source;  ///< file (and group) it came from, for messages
  std::string id;      ///< unique within a set: the CSV file stem or the HDF5 group name
  std::string kind;    ///< furrow | profile | lab
  std::string test;    ///< lab only: angle_of_repose | rolling | cone | direct_shear
  RecordingConditions conditions;
  /// Other metadata as written (e.g. result.peak_shear_kPa, note, instrument).
  std::map<std::string, std::string> metadata;
  std::vector<RecordingColumn> columns;

  /// The column called `name`, or nullptr.
  [[nodiscard]] const RecordingColumn* find(const std::string& name) const;
  /// The column called `name`; RecordingError naming the source and the columns present.
  [[nodiscard]] const std::vector<double>& column(const std::string& name) const;
  [[nodiscard]] std::size_t rows() const { return columns.empty() ? 0 : columns[0].values.size(); }
};

/// The recording format version written and read (the `format` key).
inline constexpr int kRecordingFormat = 1;

/// Checks a recording: kind known, columns of equal length with finite values, the axis
/// column (travel_mm or time_s for furrow, y_mm for profile) present and increasing, speed > 0
/// and |slope| < 45° for furrow. RecordingError naming the source, key or column, the value
/// and what is allowed.
void validate_recording(const Recording& r);

/// Reads one CSV recording (validated).
Recording read_recording_csv(const std::filesystem::path& path);
/// Writes one CSV recording (17 significant digits).
void write_recording_csv(const Recording& r, const std::filesystem::path& path);

/// Reads every recording of an HDF5 file (validated), in group-name order.
std::vector<Recording> read_recordings_hdf5(const std::filesystem::path& path);
/// Writes recordings to one HDF5 file (replacing it), each with units attributes.
void write_recordings_hdf5(const std::vector<Recording>& recs, const std::filesystem::path& path);

/// Reads the recordings named by `paths`: files (.csv, .h5/.hdf5) or directories (every such
/// file directly in them, sorted). Ids must be unique. RecordingError when nothing is found.
std::vector<Recording> load_recordings(const std::vector<std::filesystem::path>& paths);

/// The unit part of a column name: "depth_mm" → "mm", "draft_N" → "N", "time_s" → "s".
std::string column_unit(const std::string& name);

}  // namespace furrow::io
