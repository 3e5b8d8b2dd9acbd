// The cone-penetrometer scenario (kind: penetrometer; study §4): a steel cone driven down
// at a constant speed into a levelled, bonded clay tank; the pressure P = F / A with F the
// vertical force on the cone and A its cross-section level with the surface. Keys:
// docs/scenario-schema.md#cone-penetrometer; procedure and choices:
// docs/calibration-lab.md (cone penetrometer).
#pragma once

#include "scenarios/lab_bed.h"
#include "scenarios/lab_measurement.h"
#include "scenarios/lab_soil.h"
#include "scenarios/mesh_generators.h"

#include <optional>
#include <string>
#include <vector>

namespace furrow::scenarios {

/// The tank (`tank` section): square in plan, centred on the z axis, the levelled surface
/// at z = 0 and the floor at z = −depth.
struct PenetrometerTank {
  double width = 0.400;        ///< m, inner side (x and y) (study: 400 mm)
  double depth = 0.300;        ///< m, levelled clay depth (study: 300 mm)
  std::string walls_material;  ///< default the cone's material
  double settle_time = 0.3;    ///< s of cohesionless settling before levelling
  double relax_time = 0.02;    ///< s of settling after levelling
  double packing = 0.58;       ///< expected solid fraction, for the particle count
  double overfill = 1.25;      ///< fill for overfill × depth so that levelling cuts
};

/// The cone and its drive (`cone` section).
struct PenetrometerCone {
  ConePenetrometerSettings geometry;  ///< m: height 125 mm, diameter 10 mm (study)
  std::string material;               ///< default steel_65Mn (the study gives no other steel)
  double speed = 0.06;                ///< m/s, downward (study)
  double start_gap = 0.005;           ///< m, tip above the surface at t = 0
  double final_depth = 0.125;         ///< m, tip depth where the cone stops (default: its height)
  double report_depth = 0.050;        ///< m, the second reading's tip depth (study: "5 cm")
  double force_window = 0.005;        ///< m of tip travel the force is averaged over, up to a depth
};

struct PenetrometerOutput {
  double series_interval = 0.002;   ///< s
  double snapshot_interval = 0.05;  ///< s
  double depth_bin = 0.001;         ///< m, bin of the force–depth table and plots
  bool hdf5 = true;
  bool vtk = true;
  bool csv = true;
  bool plots = true;
};

struct PenetrometerConfig {
  LabSoilSpec soil;
  PenetrometerTank tank;
  PenetrometerCone cone;
  std::optional<Measurement> measured;  ///< quantity cone_pressure_kPa, unit kPa
  PenetrometerOutput output;
  std::string resolved_yaml;  ///< every key used with its final value; loads back as-is
  std::string source_path;    ///< scenario file as given

  /// The tank as a lab_bed container: floor at −depth, levelled at 0, walls of the tank.
  [[nodiscard]] BoxBedSpec box() const;
};

/// Loads a penetrometer scenario (`path`, then the `--set` overrides). Throws ConfigError.
PenetrometerConfig load_penetrometer_config(const std::string& path,
                                            const std::vector<std::string>& overrides = {});

}  // namespace furrow::scenarios
