// HDF5 result file of one run: resolved config, particle snapshots and scalar time series.
//
// Layout (every dataset carries a `units` string attribute; "1" means dimensionless):
//   /                     attrs furrowsim_version (string), seed (uint64), format_version (int)
//   /config               scalar string dataset: the resolved YAML configuration
//   /snapshots/NNNNNN     group per snapshot, attrs time (double) and time_units = "s"
//       position N×3 m, velocity N×3 m/s, angular_velocity N×3 rad/s, force N×3 N,
//       orientation N×4 "1" (w,x,y,z), radius N m, mass N kg, id N uint32, material N uint16
//   /timeseries/time      extendible 1-D double dataset, s
//   /timeseries/<name>    extendible 1-D double dataset, in the unit given to add_series()
//   /summary              scalar string dataset (JSON text), written by write_summary_json()
//
// Crash safety: time-series rows are buffered in memory and written in blocks; every call
// that modifies the file ends with H5Fflush, so a process that dies leaves a file that
// holds everything up to the last flushed call (rows since then are lost, at most
// rows_per_flush - 1 of them). The file uses the default (1.8-compatible) format on
// purpose: the 1.10 "latest" format marks files as open-for-write in the superblock and
// then refuses to open a crashed file until `h5clear -s` is run.
//
// Strings (attributes and /config, /summary) are variable-length UTF-8, the same as h5py
// writes, so Python reads them as str.
//
// All HDF5 failures throw std::runtime_error naming the file; HDF5's own error-stack
// printing is silenced while this class calls into the library. Not thread-safe.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <string_view>

#include "dem/particle_state.h"

namespace furrow::io {

class Hdf5Output {
 public:
  /// Default number of buffered time-series rows written per block (then H5Fflush).
  static constexpr std::size_t kDefaultRowsPerFlush = 100;

  /// Creates (truncates) `path`, creating missing parent directories, and writes the root
  /// attributes and /config. `seed` is the run's RNG seed (dimensionless).
  Hdf5Output(const std::filesystem::path& path, std::string_view resolved_config_yaml,
             std::string_view code_version, std::uint64_t seed);
  ~Hdf5Output();  ///< Writes buffered rows, flushes, closes; reports errors to stderr.

  /// Where the file stands (after flush()), for checkpoints.
  struct Cursor {
    std::uint64_t rows = 0;       ///< time-series rows
    std::uint64_t snapshots = 0;  ///< snapshot groups
  };
  /// Flushes, then the cursor.
  [[nodiscard]] Cursor cursor();
  /// Continues a file an earlier process wrote up to `at`: rows and snapshots written after
  /// it are removed, and writing goes on from there. Register the same series with
  /// add_series() as the first time (they are reopened, not created). Throws
  /// std::runtime_error naming the file if it is missing, not ours, or shorter than `at`.
  static Hdf5Output resume(const std::filesystem::path& path, Cursor at);

  Hdf5Output(Hdf5Output&&) noexcept;
  Hdf5Output& operator=(Hdf5Output&&) noexcept;
  Hdf5Output(const Hdf5Output&) = delete;
  Hdf5Output& operator=(const Hdf5Output&) = delete;

  /// Writes /snapshots/NNNNNN (counter from 000000) at simulation time `time_s` (s), then
  /// flushes (buffered rows included). Throws std::invalid_argument if the state's arrays
  /// differ in length.
  void write_snapshot(double time_s, const dem::ParticleState& state);

  /// Registers a time-series column `name` with unit string `unit` (e.g. "N", "m/s", "1").
  /// Only before the first append_row(); names must be unique, non-empty, not "time" or
  /// ".", and free of '/'.
  void add_series(const std::string& name, const std::string& unit);

  /// Appends one row: `time_s` in s, `values` in the registered order and units (one per
  /// add_series() call). Rows are written and flushed every rows_per_flush() rows.
  void append_row(double time_s, std::span<const double> values);

  /// Attaches the final run summary (JSON text) as scalar string dataset /summary
  /// (replaced if it exists), then flushes.
  void write_summary_json(std::string_view json_text);

  /// Sets (replaces) attribute `name` on the existing group or dataset `object_path`
  /// ("/" for the root), then flushes. The value's unit is the caller's business: put it
  /// into the name or into a companion "<name>_units" attribute.
  void write_attribute(const std::string& object_path, const std::string& name,
                       std::string_view value);
  void write_attribute(const std::string& object_path, const std::string& name, double value);
  void write_attribute(const std::string& object_path, const std::string& name, std::int64_t value);

  /// Writes buffered rows and calls H5Fflush.
  void flush();

  /// Writes buffered rows, flushes and closes the file; throws on failure. Afterwards only
  /// destruction, assignment and the accessors below are valid. Idempotent.
  void close();

  /// Rows buffered before each block write + flush (>= 1). Takes effect from the next row.
  void set_rows_per_flush(std::size_t rows);
  [[nodiscard]] std::size_t rows_per_flush() const;

  [[nodiscard]] const std::filesystem::path& path() const;
  [[nodiscard]] std::size_t snapshot_count() const;  ///< snapshots written so far
  [[nodiscard]] std::size_t row_count() const;       ///< rows appended (buffered included)

 private:
  Hdf5Output() = default;
  struct Impl;         // pimpl keeps <hdf5.h> out of this header and makes moves trivial
  Impl& live() const;  // throws std::logic_error on a moved-from object
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow::io
