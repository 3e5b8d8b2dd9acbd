// The virtual angle-of-repose test (kind: repose; study §1, lifted cylinder). The clay is
// rained into the tube (make_tube) standing on a square plate (make_grid_plate sheet, open
// at its rim so grains leave it freely onto a catch floor 40 mm below), settles, the tube is
// lifted at lift.speed_mmps, the pile comes to rest, and the flanks of a central slab are
// fitted (pile_profile.h). Result `angle_of_repose_deg` in summary.json; outputs: pile.svg/
// .png (side view of the slab with the fitted lines), profile.csv, series.csv, run.h5,
// particles/, meshes/, summary.json, config.yaml.
#pragma once

#include "scenarios/pile_profile.h"
#include "scenarios/repose_config.h"

#include <filesystem>
#include <string>

namespace furrow::scenarios {

struct ReposeSummary {
  PileProfile profile;    ///< the x slab (the study's left and right boundaries)
  PileProfile profile_y;  ///< the same in the orthogonal (y) slab, a spread check
  std::string status;     ///< "rest" | "time_limit" (still moving at max_settle_s)
  /// The grains on the plate reach no further than the tube's inner radius + one largest
  /// diameter: the fill stood as a column; profile.angle_deg is then NaN (null in the JSON).
  bool standing_column = false;
  double spread = 0.0;       ///< m, largest distance of a grain's edge from the axis
  std::size_t inserted = 0;  ///< particles in the tube at the start
  std::size_t on_plate = 0;  ///< at the end: on the plate
  std::size_t fallen = 0;    ///< below the plate surface (left it over its edge)
  std::size_t carried = 0;   ///< held by the lifted tube (within 3 r_max below its rim, or above)
  double mass_inserted = 0.0, mass_on_plate = 0.0, mass_fallen = 0.0, mass_carried = 0.0;  ///< kg
  std::size_t fallen_inside_footprint = 0;  ///< fallen particles within the plate's square (0)
  double fill_top = 0.0;         ///< m, 99th percentile of particle tops after the fill settled
  double lift_distance = 0.0;    ///< m
  double time = 0.0;             ///< s, simulated
  double rest_time = 0.0;        ///< s after the lift ended when the rest criterion held
  double final_rms_speed = 0.0;  ///< m/s, particles on the plate
  double dt = 0.0;               ///< s
  double wall_seconds = 0.0;     ///< s
  std::string json;              ///< summary.json's text
  [[nodiscard]] std::string to_text() const;
};

/// Runs the test, writing outputs into out_dir; a progress line unless quiet.
ReposeSummary run_repose(const ReposeConfig& cfg, const std::filesystem::path& out_dir, bool quiet);

}  // namespace furrow::scenarios
