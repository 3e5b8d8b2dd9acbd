// Writes a run's outputs as it goes: HDF5 (snapshots + time series + config + summary),
// ParaView .vtp/.pvd series of the particles and of each mesh body (its pose over time,
// optionally per-triangle force and pressure), a CSV time series (with each mesh body's
// wrench), and config.yaml. Reused by
// every scenario runner. Checks the solver's health at every series row, so a blow-up
// stops the run with a diagnosis while what was written stays readable (every writer
// flushes as it goes).
#pragma once

#include "dem/solver.h"
#include "io/csv_series.h"
#include "io/hdf5_output.h"
#include "io/vtk_output.h"

#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

namespace furrow::scenarios {

struct RecorderSettings {
  std::filesystem::path directory;  ///< created if missing
  std::string resolved_yaml;        ///< full resolved configuration
  std::uint64_t seed = 0;
  double snapshot_interval = 0.05;  ///< s
  double series_interval = 0.001;   ///< s
  bool hdf5 = true;
  bool vtk = true;
  bool csv = true;
  std::vector<std::string> wall_names;  ///< one per solver wall, for series column names
  struct Mesh {
    std::string name;              ///< series columns mesh_<name>_fx … _tz; meshes/<name>.pvd
    bool triangle_forces = false;  ///< per-triangle force and pressure in its .vtp files
  };
  std::vector<Mesh> meshes;  ///< one per solver mesh body, in order
  /// Series columns bonds_intact, bonds_broken, and bond_breaks.csv (one row per breakage:
  /// time, bond centre, the two particles' stable ids, the mode and the stresses), appended
  /// at every series row so a crash loses none already written.
  bool bonds = false;
  /// Further series columns (name, unit) the runner supplies at every record() call, after
  /// the solver's own: e.g. the co-simulation's machine state.
  std::vector<std::pair<std::string, std::string>> extra_columns;
};

class RunRecorder {
 public:
  explicit RunRecorder(RecorderSettings settings);
  /// Continues the outputs an earlier process wrote, from a checkpoint's "output/" state
  /// (save_state): each file is cut to where it stood then, and written on from there, so
  /// nothing is lost or written twice. Throws if a file is missing or shorter.
  RunRecorder(RecorderSettings settings, const dem::StateArchive& resume_from);

  /// Flushes every file and saves where each stands under "output/", for a checkpoint.
  void save_state(dem::StateArchive& archive);

  /// Call after every step (and once before the first): writes what is due. Throws
  /// dem::InstabilityError (after flushing) if the state has gone non-physical.
  void record(const dem::Solver& solver);
  /// The same, with the current values of settings().extra_columns (in their order and
  /// units; std::invalid_argument if the count differs). Only used when a row is due.
  void record(const dem::Solver& solver, std::span<const double> extra);
  /// Writes the final snapshot and the summary (JSON text) and closes the files.
  void finish(const dem::Solver& solver, const std::string& summary_json);

  [[nodiscard]] const RecorderSettings& settings() const { return settings_; }

 private:
  void open(const dem::StateArchive* resume_from);
  void write_snapshot(const dem::Solver& solver);
  void write_row(const dem::Solver& solver, const dem::Solver::Health& health,
                 std::span<const double> extra);

  RecorderSettings settings_;
  std::optional<io::Hdf5Output> hdf5_;
  std::optional<io::VtpSeries> vtp_;
  std::vector<io::VtpSeries> mesh_vtp_;  // one per mesh body
  std::optional<io::CsvSeries> csv_;
  double next_snapshot_ = 0.0;
  double next_row_ = 0.0;
  double last_snapshot_time_ = -1.0;
  std::optional<std::ofstream> breaks_;  // bond_breaks.csv
  std::size_t breaks_written_ = 0;
  void write_breaks(const dem::Solver& solver);
};

}  // namespace furrow::scenarios
