// The direct-shear test run (kind `direct_shear`): fill the two aligned halves of the shear
// box with the loose clay sample (the lid raised), settle it under gravity, consolidate it
// to the normal stress with the servo lid (ServoLid on the lid plane), form the bonds, then
// move the lower half along +x at a constant speed while the upper half and the lid are
// held horizontally and the servo holds the normal stress. The shear force is the
// horizontal force the sample exerts on everything held (the upper ring plus the lid's
// friction share); the lower half's reaction is recorded as an equilibrium check.
// Procedure, choices and results: docs/calibration-lab.md (direct shear).
#pragma once

#include "scenarios/direct_shear_config.h"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace furrow::scenarios {

/// The peak of a shear stress–displacement curve.
struct ShearPeak {
  double value = 0.0;         ///< the curve's unit: largest value of the smoothed curve
  double displacement = 0.0;  ///< the abscissa's unit, where it occurs
  std::size_t index = 0;      ///< sample index of the peak
  /// Whether the smoothed curve later falls below (1 − drop) × peak: a peak followed by
  /// softening, rather than a curve still rising (or on its plateau) at the end.
  bool past_peak = false;
};

/// The peak of `stress` over `displacement` (same length, ≥ 1 sample, displacement
/// non-decreasing) after a centred moving average over `window` (abscissa units, ≥ 0; 0:
/// no smoothing): DEM forces are noisy, and the maximum of raw samples is biased upwards by
/// the noise. `drop` ∈ [0, 1) defines past_peak. Throws std::invalid_argument on bad input.
ShearPeak find_shear_peak(const std::vector<double>& displacement,
                          const std::vector<double>& stress, double window, double drop = 0.02);

/// The centred moving average used by find_shear_peak (same length as the input).
std::vector<double> moving_average(const std::vector<double>& x, const std::vector<double>& y,
                                   double window);

/// One sample of the shear curve: means over one output interval.
struct ShearSample {
  double time = 0.0;                    ///< s
  double displacement = 0.0;            ///< m, of the lower half
  double shear_force = 0.0;             ///< N, upper ring + lid, along +x
  double upper_force = 0.0;             ///< N, on the upper ring, along +x
  double lid_force = 0.0;               ///< N, friction on the lid, along +x
  double lower_force = 0.0;             ///< N, on the lower half, along +x (≈ −shear_force)
  double shear_stress = 0.0;            ///< Pa, shear force / nominal area L²
  double shear_stress_corrected = 0.0;  ///< Pa, shear force / L (L − displacement)
  double normal_stress = 0.0;           ///< Pa, lid force / nominal area
  double lid_height = 0.0;              ///< m, lid above the shear plane
  double dilation = 0.0;                ///< m, lid height − lid height at the start of shearing
  std::size_t bonds_intact = 0;
};

struct DirectShearSummary {
  std::string model;  ///< "bonds+jkr" | "bonds" | "jkr" | "none"
  std::size_t particles = 0;
  std::size_t particles_lost = 0;  ///< outside the box cavity at the end (must be 0)
  double particle_scale = 1.0;
  double shear_modulus = 0.0;         ///< Pa, of the clay used
  double dt = 0.0;                    ///< s
  double wall_seconds = 0.0;          ///< s
  double box_side = 0.0;              ///< m
  double particles_across_min = 0.0;  ///< box side / largest diameter
  double particles_across_max = 0.0;  ///< box side / smallest diameter
  double normal_stress_target = 0.0;  ///< Pa
  double band = 0.0;                  ///< relative band of the normal stress
  double consolidation_time = 0.0;    ///< s the servo took
  double settled_height = 0.0;        ///< m, floor to the highest particle after settling
  double sample_height = 0.0;         ///< m, floor to lid after consolidation
  double solid_fraction = 0.0;        ///< after consolidation
  double mean_overlap = 0.0;          ///< mean particle–particle overlap / smaller radius
  double max_overlap = 0.0;           ///< largest overlap / smaller radius (walls included)
  double shear_speed = 0.0;           ///< m/s
  double inertial_number = 0.0;       ///< v / (10 d) · d √(ρ/σ): shear band 10 d assumed
  double peak_shear_stress = 0.0;     ///< Pa, nominal area (the result)
  double peak_displacement = 0.0;     ///< m
  bool past_peak = false;
  double peak_shear_stress_corrected = 0.0;  ///< Pa, corrected area
  double stress_ratio_at_peak = 0.0;         ///< τ_peak / σ_n at the peak
  double final_shear_stress = 0.0;           ///< Pa, smoothed, at the end
  double normal_stress_mean = 0.0;           ///< Pa, during shearing
  double normal_stress_max_deviation = 0.0;  ///< max |σ − σ_t| / σ_t during shearing, 1
  double dilation_at_peak = 0.0;             ///< m
  double dilation_final = 0.0;               ///< m
  double lid_share_at_peak = 0.0;            ///< lid friction / shear force at the peak
  double equilibrium_error = 0.0;  ///< max |F_lower + F_shear| / max F_shear over the curve
  std::size_t bonds_formed = 0;
  std::size_t bonds_broken = 0;
  std::vector<ShearSample> curve;
  std::string json;  ///< summary.json as written

  [[nodiscard]] std::string to_text() const;
};

/// Runs the test, writing into out_dir: summary.json, config.yaml, series.csv (the solver's
/// series with the test's columns), shear_curve.csv, shear_curve.svg/.png,
/// consolidation.svg/.png, particles/ and meshes/ (VTK) unless switched off. Progress on
/// stderr unless quiet. Throws ConfigError (a sample that does not fit, a servo that does
/// not reach the stress in consolidation.max_s) and dem::InstabilityError.
DirectShearSummary run_direct_shear(const DirectShearConfig& cfg,
                                    const std::filesystem::path& out_dir, bool quiet);

}  // namespace furrow::scenarios
