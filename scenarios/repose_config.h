// Configuration of the virtual angle-of-repose test (kind: repose; study §1, lifted
// cylinder): a steel tube standing on a steel plate is filled with clay, the clay settles,
// the tube is lifted vertically at a constant speed, the pile comes to rest and its flanks
// are fitted (pile_profile.h). Keys: docs/scenario-schema.md#kind-repose; procedure and
// choices: docs/calibration-lab.md#angle-of-repose.
#pragma once

#include "scenarios/lab_measurement.h"
#include "scenarios/lab_soil.h"
#include "scenarios/mesh_generators.h"

#include <optional>
#include <string>
#include <vector>

namespace furrow::scenarios {

struct ReposeConfig {
  LabSoilSpec soil;   ///< the clay sample: materials, particles, contact, seed, step fraction
  TubeSettings tube;  ///< tube.* (m); study: 70 mm ID × 210 mm
  std::string tube_material = "steel_65Mn";
  double plate_side = 0.250;  ///< m, square plate (study: 250 × 250 mm)
  double plate_cell = 0.010;  ///< m, grid cell of the plate mesh
  std::string plate_material = "steel_65Mn";
  // fill
  double fill_height = 0.070;  ///< m, target height of the settled fill in the tube
  double fill_packing = 0.58;  ///< solid fraction assumed to size the particle count, 1
  double fill_settle = 0.5;    ///< s, settling time of the fill before the lift
  /// fill.cohesion: whether the fill is rained in with the run's JKR cohesion (true) or
  /// without it, cohesion switched on for the lift (false, the default: docs).
  bool fill_cohesion = false;
  // lift
  double lift_speed = 0.00833;          ///< m/s (lift.speed_mmps; study 8.33 mm/s)
  std::optional<double> lift_distance;  ///< m; nullopt = auto: fill top + 6 largest radii
  // rest
  double rest_speed = 0.002;  ///< m/s: rms speed of the particles on the plate below it → rest
  double max_settle = 3.0;    ///< s after the lift: time limit
  // profile
  std::optional<double> slab_half_width;  ///< m; nullopt = 2 largest radii
  std::optional<double> bin_width;        ///< m; nullopt = half the largest radius
  double fit_from = 0.2, fit_to = 0.8;    ///< fractions of the pile height for the flank fits
  std::optional<double> toe_height;       ///< m; nullopt = 3 largest radii (pile_profile.h)
  // output
  double series_interval = 0.01;    ///< s
  double snapshot_interval = 0.25;  ///< s
  bool hdf5 = true, vtk = true, plots = true;
  std::optional<Measurement> measured;  ///< `measured: {value_deg, sd_deg, source}`
  std::string resolved_yaml;
  std::string source_path;
};

/// Loads a repose scenario (`path`, then `overrides` key.path=value). Throws ConfigError.
ReposeConfig load_repose_config(const std::string& path,
                                const std::vector<std::string>& overrides = {});

}  // namespace furrow::scenarios
