// Runs the "planter" scenario: the row unit towed against the prescribed soil force, with
// outputs written as it goes: run.h5 (time series with units, resolved config, summary),
// series.csv, plot.svg and plot.png (depth, spring force and towing force against time),
// summary.json and config.yaml.
#pragma once

#include "scenarios/planter_config.h"

#include <cstdint>
#include <filesystem>
#include <string>

namespace furrow::scenarios {

/// Statistics over the window t >= settle_time, sampled at the series rows.
struct PlanterSummary {
  double simulated_time = 0.0;  ///< s
  std::uint64_t steps = 0;
  double wall_seconds = 0.0;                ///< s
  std::size_t samples = 0;                  ///< series rows in the statistics window
  double mean_depth = 0.0;                  ///< m, tip below the soil surface
  double depth_cv = 0.0;                    ///< 1, std / mean (population std, as the study)
  double qualified_rate = 0.0;              ///< 1, share of samples within ±5 mm of target_depth
  double min_depth = 0.0, max_depth = 0.0;  ///< m
  double mean_spring_force = 0.0;           ///< N
  double mean_towing_force = 0.0;           ///< N along travel
  double mean_soil_draft = 0.0;             ///< N, against travel
  double mean_soil_lift = 0.0;              ///< N, out of the soil
  double mean_linkage_angle = 0.0;          ///< rad
  double max_loop_closure_error = 0.0;      ///< m, over the whole run
  double max_opener_pitch = 0.0;            ///< rad, |pitch| over the whole run

  [[nodiscard]] std::string to_json() const;
  [[nodiscard]] std::string to_text() const;
};

/// Runs to cfg.duration writing into out_dir; progress line unless quiet. If the model
/// goes non-finite or the loop opens (error > 1 mm) it stops with std::runtime_error
/// naming the time and state; files written so far stay readable.
PlanterSummary run_planter(const PlanterConfig& cfg, const std::filesystem::path& out_dir,
                           bool quiet);

}  // namespace furrow::scenarios
