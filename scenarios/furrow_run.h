// Runs the "furrow" scenario: prepares (or reads) the soil bin, couples the DART planter to
// the DEM bin (coupling/co_simulator.h) and draws the opener from its start to the end of
// the steady region. Writes into the output directory as it goes: run.h5 (time series with
// units, particle snapshots, resolved config, summary), series.csv, particles/ and
// meshes/opener.pvd (ParaView), depth, forces and profile plots (.svg and .png), profile.csv,
// depth_samples.csv, summary.json and config.yaml.
#pragma once

#include "scenarios/furrow_config.h"

#include <cstdint>
#include <filesystem>
#include <string>

namespace furrow::scenarios {

/// Results over the steady region. Depths are the opener tip's below the undisturbed
/// surface (z = 0; on an undulating field its local height s(x), SurfaceUndulationSpec),
/// sampled every sample_spacing of tip travel (the study's eqs. 20–22).
struct FurrowSummary {
  double slope_deg = 0.0;
  double speed_kmh = 0.0;
  double spring_precompression_mm = 0.0;
  std::size_t depth_samples = 0;
  double depth_mean_mm = 0.0, qualified_rate_pct = 0.0, cv_pct = 0.0;
  double depth_min_mm = 0.0, depth_max_mm = 0.0;
  double draft_mean_N = 0.0, draft_std_N = 0.0;        ///< soil force against travel
  double vertical_mean_N = 0.0, vertical_std_N = 0.0;  ///< soil force out of the soil (+z)
  double spring_force_mean_N = 0.0;
  double furrow_width_mm = 0.0, furrow_depth_mm = 0.0;  ///< from the cross-section profile
  double ridge_height_mm = 0.0, ridge_left_mm = 0.0, ridge_right_mm = 0.0;
  std::string profile_note;  ///< why the profile could not be taken (its fields NaN), or ""
  double interface_work_soil_J = 0.0, interface_work_machine_J = 0.0;
  std::size_t particles = 0, bonds_formed = 0, bonds_broken = 0;
  std::size_t undulation_removed = 0;  ///< particles cut away by bin.undulation_* (0: off)
  std::size_t pan_bonds = 0;           ///< bonds strengthened by the plough pan, bin.pan_* (0: off)
  double dem_dt_s = 0.0;
  int substeps = 0;
  double coupling_step_s = 0.0;
  double simulated_s = 0.0;
  double wall_s = 0.0;      ///< the coupled run
  double bed_wall_s = 0.0;  ///< preparing or reading the bed
  bool bed_from_cache = false;
  std::string bed_file;
  int threads = 1;

  [[nodiscard]] std::string to_json() const;
  [[nodiscard]] std::string to_text() const;
};

/// Runs cfg into out_dir (progress line unless quiet). Throws ConfigError for bad input,
/// dem::InstabilityError (after flushing outputs) when the DEM blows up, and
/// std::runtime_error when the machine does (non-finite state, the linkage loop opening) or
/// the opener does not reach the end of the steady region in time.
///
/// Checkpoints (cfg.checkpoint) go to out_dir/checkpoints/. With `resume`, the run continues
/// from the newest valid checkpoint there (outputs are cut to it and appended to), bit for bit
/// as if never interrupted; without a valid one it starts from the beginning. A checkpoint of
/// another configuration is refused (std::runtime_error naming the first differing line).
FurrowSummary run_furrow(const FurrowConfig& cfg, const std::filesystem::path& out_dir, bool quiet,
                         bool resume = false);

}  // namespace furrow::scenarios
