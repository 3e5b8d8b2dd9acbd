// Configuration of the direct-shear test (kind `direct_shear`, the study's §5): a square
// shear box of two halves filled with the clay sample, consolidated under a servo-held
// normal stress, then sheared by moving the lower half at a constant speed. Keys:
// docs/scenario-schema.md#direct-shear; procedure and choices:
// docs/calibration-lab.md (direct shear). Every field is in SI units whatever the input used.
#pragma once

#include "scenarios/lab_measurement.h"
#include "scenarios/lab_soil.h"
#include "scenarios/servo_lid.h"
#include "scenarios/settle_config.h"

#include <optional>
#include <string>
#include <vector>

namespace furrow::scenarios {

struct DirectShearConfig {
  LabSoilSpec soil;

  // shear_box: the rig (scenarios/mesh_generators.h make_shear_box_half)
  double inner_side = 0.060;      ///< m, square cavity side (the study gives none)
  double lower_depth = 0.020;     ///< m, lower half's cavity depth below the shear plane
  double upper_height = 0.080;    ///< m, upper ring height; above the sample it is the fill collar
  double wall_thickness = 0.010;  ///< m, > the shear displacement, so the halves' faces overlap
  std::string box_material;       ///< a material of the set: the box halves and the lid

  // sample
  double sample_height = 0.036;  ///< m, floor to lid after consolidation (sets the count)
  double solid_fraction = 0.58;  ///< expected solid fraction at that height, (0, 0.74]
  double settle_time = 0.12;     ///< s, gravity settling of the loose fill, lid raised

  // consolidation
  double normal_stress = 2.0e5;    ///< Pa, held on the lid by the servo
  ServoLidSettings servo;          ///< target_force filled from normal_stress × side²
  double band = 0.05;              ///< relative band |σ − σ_target| / σ_target, (0, 0.5]
  double hold_time = 0.01;         ///< s the stress must stay in the band to end consolidation
  double max_consolidation = 0.3;  ///< s, consolidation fails with an error beyond this
  bool bonds_after_consolidation = true;  ///< bonds form at the end of consolidation (fixed)

  // shearing
  double shear_speed = 0.05;          ///< m/s, lower half along +x
  double shear_displacement = 0.006;  ///< m, total travel of the lower half
  double smoothing = 3e-4;            ///< m, moving-average window of the curve for the peak

  std::optional<Measurement> measured;  ///< peak_shear_stress_kPa, in kPa
  OutputSpec output;
  std::string resolved_yaml;
  std::string source_path;

  [[nodiscard]] double area() const { return inner_side * inner_side; }  ///< m², nominal
};

/// Loads a direct_shear scenario (`overrides` as `key.path=value`). Throws ConfigError.
DirectShearConfig load_direct_shear_config(const std::string& path,
                                           const std::vector<std::string>& overrides = {});

}  // namespace furrow::scenarios
