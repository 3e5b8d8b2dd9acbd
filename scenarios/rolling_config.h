// Configuration of the virtual rolling test on 65Mn (kind: rolling; study §3): a clay ball
// released at rest at the top of a 65Mn incline runs onto a flat 65Mn plate; the result is
// the horizontal distance it rolls on the flat before it comes to rest. Keys:
// docs/scenario-schema.md#kind-rolling; procedure and choices: docs/calibration-lab.md.
#pragma once

#include "scenarios/lab_measurement.h"
#include "scenarios/lab_soil.h"
#include "scenarios/mesh_generators.h"

#include <optional>
#include <string>
#include <vector>

namespace furrow::scenarios {

struct RollingConfig {
  /// Materials, contact options, seed and step fraction (`particles.material` names the
  /// ball's material; a single sphere is never coarse-grained and has no bonds).
  LabSoilSpec soil;
  double ball_radius = 0.005;  ///< m (ball.radius_mm; study: R = 5 mm)
  /// m, distance along the slope from the incline's top edge down to the ball's contact
  /// point at release (ball.release_from_top_mm; 0: the contact point on the top edge).
  double release_from_top = 0.0;
  RampSettings ramp;                        ///< rig.* (m); incline 200 mm, top H = 29 mm
  std::string rig_material = "steel_65Mn";  ///< rig.material
  // stop criteria
  double rest_speed = 1e-3;    ///< m/s (stop.rest_speed_mmps): centre speed and |ω|R below it
  double rest_hold = 0.1;      ///< s (stop.rest_hold_s): for this long → at rest
  double max_duration = 30.0;  ///< s (stop.max_duration_s): time limit
  // output
  double series_interval = 0.002;   ///< s, trajectory rows
  double snapshot_interval = 0.05;  ///< s, HDF5 / ParaView snapshots
  bool hdf5 = true;
  bool vtk = true;
  bool plots = true;
  std::optional<Measurement> measured;  ///< `measured: {value_mm, sd_mm, source}`
  std::string resolved_yaml;
  std::string source_path;

  /// Incline angle θ = asin(H / L), rad.
  [[nodiscard]] double incline_angle() const;
};

/// Loads a rolling scenario (`path`, then `overrides` key.path=value). Throws ConfigError.
RollingConfig load_rolling_config(const std::string& path,
                                  const std::vector<std::string>& overrides = {});

}  // namespace furrow::scenarios
