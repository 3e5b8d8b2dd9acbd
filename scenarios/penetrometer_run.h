// The cone-penetrometer run (kind: penetrometer): prepares the tank's bed (lab_bed.h), forms
// the bonds, switches JKR on, drives the cone down at constant speed from just above the
// surface (a prescribed dem::MeshMotion) to its final depth, and records the vertical force
// on it against the tip depth. The readings: P = F / A, F the force averaged over the last
// force_window of travel up to a depth, A the cone's cross-section level with the surface
// there. docs/calibration-lab.md (cone penetrometer) gives the procedure and its choices.
#pragma once

#include "dem/bond_set.h"
#include "dem/particle_state.h"
#include "scenarios/penetrometer_config.h"

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

namespace furrow::scenarios {

/// The cone's cross-section level with the surface when its tip is `tip_depth` m below it,
/// m²: 0 above the surface, π (R d / h)² along the cone (R its base radius, h its height),
/// the shaft's section π R_s² once the cone is buried. Analytic circle (the 48-sided mesh's
/// section is 0.3 % smaller).
double cone_section_area(const ConePenetrometerSettings& cone, double tip_depth);

/// The mean of `force` over the samples whose `depth` lies in [d − window, d] (m; the
/// trailing window of travel up to d), N. Throws std::invalid_argument if the lengths
/// differ, window <= 0, or no sample lies in the window.
double force_at_depth(const std::vector<double>& depth, const std::vector<double>& force, double d,
                      double window);

/// Mean of `force` in bins of `bin` m of depth from 0 to `max_depth` (bin k covers
/// [k bin, (k+1) bin)); bins without samples are NaN. `centres` gets the bin centres, m.
std::vector<double> bin_by_depth(const std::vector<double>& depth, const std::vector<double>& force,
                                 double bin, double max_depth, std::vector<double>& centres);

/// Bonds near the cone's axis and far from it: their counts and how many of them broke.
/// A bond's place is the midpoint of its two particles now (plan distance to the axis).
struct BondBreakZones {
  double split_radius = 0.0;  ///< m, plan distance from the axis dividing near from far
  std::size_t near_bonds = 0, near_broken = 0;
  std::size_t far_bonds = 0, far_broken = 0;
  [[nodiscard]] double near_fraction() const;  ///< broken / bonds near the axis (0 if none)
  [[nodiscard]] double far_fraction() const;   ///< broken / bonds far from it (0 if none)
};
BondBreakZones bond_break_zones(const dem::BondSet& bonds, const dem::ParticleState& s,
                                double axis_x, double axis_y, double split_radius);

struct PenetrometerSummary {
  double cone_pressure_kPa = 0.0;  ///< P at the final depth (the study's reading)
  double final_depth_mm = 0.0;
  double final_force_N = 0.0;   ///< F at the final depth
  double final_area_mm2 = 0.0;  ///< A at the final depth
  double report_depth_mm = 0.0;
  double report_pressure_kPa = 0.0;  ///< P with the tip at report_depth
  double report_force_N = 0.0;
  double report_area_mm2 = 0.0;
  double peak_force_N = 0.0;  ///< largest binned force
  double force_window_mm = 0.0;
  std::size_t particles = 0;
  std::size_t particles_end = 0;  ///< particles in the tank at the end (none is lost)
  double particle_scale = 1.0;
  double min_radius_mm = 0.0, max_radius_mm = 0.0;
  double shear_modulus_pa = 0.0;  ///< of the clay used
  double solid_fraction = 0.0;    ///< of the levelled bed
  double tank_width_mm = 0.0, tank_depth_mm = 0.0;
  std::size_t bonds_formed = 0, bonds_broken = 0;
  BondBreakZones zones;
  double dt_s = 0.0;
  double simulated_s = 0.0;
  double bed_wall_time_s = 0.0;
  double wall_time_s = 0.0;  ///< bed preparation and penetration
  int threads = 1;
  std::optional<Measurement> measured;

  [[nodiscard]] std::string to_json() const;
  [[nodiscard]] std::string to_text() const;
};

/// Runs the test, writing into out_dir: summary.json, config.yaml, series.csv, run.h5,
/// particles/ and meshes/ (ParaView), force_depth.csv, force_depth and pressure_depth
/// .svg/.png. Progress on stderr unless quiet. Throws ConfigError, dem::InstabilityError.
PenetrometerSummary run_penetrometer(const PenetrometerConfig& cfg,
                                     const std::filesystem::path& out_dir, bool quiet);

}  // namespace furrow::scenarios
