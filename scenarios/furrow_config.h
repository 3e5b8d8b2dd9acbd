// Configuration of the "furrow" scenario: the DART planter drawing the meshed 65Mn opener
// through a prepared, bonded, cohesive clay bin on a slope (the co-simulation, issue 7).
// Keys are documented in docs/scenario-schema.md#furrow; every field here is SI.
//
// Frames: the bin frame of mbd/slope_gravity.h — x along the slope in the direction of
// travel, y across, z normal to the soil, the undisturbed (levelled) surface at z = 0. The
// bin spans x in [0, length], y in [−width/2, width/2], z from −depth up.
#pragma once

#include "dem/contact_law.h"
#include "mbd/planter_model.h"
#include "mbd/towing_profile.h"
#include "scenarios/mesh_spec.h"
#include "scenarios/settle_config.h"

#include <cstdint>
#include <string>
#include <vector>

namespace furrow::scenarios {

/// How the soil bin is made: filled under the slope's gravity, settled, levelled at z = 0.
/// Everything here (and the material set) keys the prepared-bed cache.
struct SoilBinSpec {
  double length = 0.5;                  ///< m, along travel (x)
  double width = 0.16;                  ///< m, across (y)
  double depth = 0.09;                  ///< m, soil depth below the levelled surface
  bool periodic_y = true;               ///< y periodic (no side walls); false: steel side walls
  std::string particle_material;        ///< e.g. clay
  std::string walls_material;           ///< floor and end walls, e.g. bin_steel (not the opener's)
  double particle_scale = 3.0;          ///< coarse-graining factor on every radius, (0, 100]
  std::vector<SizeClass> size_classes;  ///< before particle_scale; mass fractions sum to 1
  double settle_time = 0.3;             ///< s of settling before levelling
  double relax_time = 0.02;             ///< s of settling after levelling
  double packing = 0.58;                ///< solid fraction expected after settling, for the count
  double overfill = 1.25;               ///< particles for overfill × depth, so levelling cuts
  double rayleigh_fraction = 0.2;       ///< DEM step / Rayleigh step, (0, 1]
  std::uint64_t seed = 1;
  std::string cache_dir;  ///< where prepared beds are kept; "" = no cache
};

/// A sinusoidal undulation of the field surface along travel (a candidate missing physics
/// for the diagnosis; off by default). Cut into the prepared, levelled bed at the run's
/// start — it is not part of the bed's cache key, so one flat bed serves every undulation:
/// every particle whose centre lies above s(x) is removed, with
///   s(x) = −A (1 − cos(2π x / λ + φ)) / 2   (crests on the levelled surface z = 0, troughs A
///   below). The recorded depth is the tip's below the local surface s(x), as a field
///   engineer's ruler measures it from the ground beside the furrow; until 2026-12-25 it was
///   below z = 0, the crests' plane (`depth_from_crests`, kept to reproduce those runs), which
///   hid most of the undulation from the depth (docs/diagnosis.md, the twentieth look).
struct SurfaceUndulationSpec {
  double amplitude = 0.0;   ///< m, A: troughs below crests, [0, bin depth / 2); 0: off
  double wavelength = 0.2;  ///< m, λ, > 0
  double phase = 0.0;       ///< rad, φ at x = 0 (0: a crest at the bin's start)
  /// bin.undulation_depth_from: false (`local_surface`, the default) records the depth below
  /// s(x); true (`crests`) below z = 0. Read only with A > 0 (or when stated): on a flat
  /// field the two are one.
  bool depth_from_crests = false;

  /// s(x), m: the cut surface's height at bin x (m); 0 everywhere when A = 0.
  [[nodiscard]] double surface(double x) const;
  /// m: how deep a point at bin (x, z) (m) is recorded, below s(x) or, with
  /// depth_from_crests, below z = 0; < 0 above it. −z exactly when A = 0.
  [[nodiscard]] double recorded_depth(double x, double z) const;
};

/// A compacted layer (plough pan) below a depth (a candidate missing physics for the
/// diagnosis; off by default): the bonds formed at the run's start whose midpoint lies below
/// z = −depth get their normal and shear strengths multiplied by strength_factor. Not part
/// of the bed's cache key (bonds form in the run).
struct PloughPanSpec {
  double depth = 0.06;           ///< m, the pan's top below the levelled surface, > 0
  double strength_factor = 1.0;  ///< >= 1; 1: off
};

/// Periodic checkpoints of the whole coupled state (docs/reliability.md); they do not change
/// the results.
struct CheckpointSpec {
  double interval = 0.05;        ///< s of simulated time between checkpoints; 0: none
  double wall_interval = 600.0;  ///< s of wall time between checkpoints; 0: none
  int keep = 2;                  ///< newest checkpoints kept, ≥ 1
};

struct FurrowOutputSpec {
  double series_interval = 0.002;   ///< s
  double snapshot_interval = 0.02;  ///< s
  bool hdf5 = true;
  bool vtk = true;
  bool csv = true;
  bool plots = true;
};

struct FurrowConfig {
  MaterialSetSpec material_set;
  std::string materials_path;
  double slope = 0.0;        ///< rad, + uphill (mbd/slope_gravity.h), |θ| < 45°
  double gravity = 9.80665;  ///< m/s², magnitude

  mbd::PlanterModel model;  ///< opener mass properties replaced by the mesh's (65Mn density)
  std::string model_path;
  double start_clearance = 0.0;  ///< m, the tip's height above the surface at t = 0
  /// m/s, how fast the hitch lowers the opener's lower travel stop from the start (the tip
  /// may descend no faster than this until the stop reaches the model's own), > 0.
  double lowering_speed = 0.3;
  mbd::TowingProfile towing;  ///< speed > 0

  MeshSpec opener;  ///< the opener mesh; its body frame origin is mounted at model.tip
  SoilBinSpec bin;
  SurfaceUndulationSpec undulation;  ///< bin.undulation_*: cut at the run's start, not cached
  PloughPanSpec pan;                 ///< bin.pan_*: applied to the bonds at the run's start

  double start_x = 0.0;          ///< m, tip x at t = 0, inside the bin
  double steady_start = 0.0;     ///< m, tip x where the steady region (statistics) begins
  double steady_end = 0.0;       ///< m, tip x where it ends (and the run stops)
  double sample_spacing = 0.01;  ///< m, depth samples along travel in the steady region

  double target_depth = 0.05;      ///< m
  double depth_tolerance = 0.005;  ///< m, the qualified band ±
  double profile_cell = 0.01;      ///< m, grid cell of the cross-section profile

  double coupling_step = 1e-4;  ///< s, the co-simulation step (= the multibody step)
  /// s, a fixed DEM step (rounded down to a whole number per coupling step); 0: automatic
  /// (bin.rayleigh_fraction of the stable step).
  double dem_dt = 0.0;
  bool allow_unstable_dem_dt = false;  ///< run a dem_dt above the stable limit (with a warning)
  RollingModel rolling_model = RollingModel::kStandard;
  dem::NormalModel normal_model = dem::NormalModel::kJkr;
  /// contact.jkr_friction_load (dem/jkr.h): repulsive (default) | net
  dem::JkrFrictionLoad jkr_friction_load = dem::JkrFrictionLoad::kRepulsive;
  std::optional<SettleConfig::Bonds> bonds;  ///< formed at the run's start; absent: none
  double skin_fraction = 0.3;
  double epsd_viscous_damping = 0.3;
  FurrowOutputSpec output;
  CheckpointSpec checkpoint;

  std::string resolved_yaml;
  std::string source_path;
};

/// Loads a furrow scenario (overrides `key.path=value` as for every scenario). Throws
/// ConfigError naming file, key, value and what is allowed: an opener start or steady
/// region outside the bin, speed ≤ 0, slope beyond ±45°, unknown keys, …
FurrowConfig load_furrow_config(const std::string& path,
                                const std::vector<std::string>& overrides = {});

/// The linkage angle φ (rad) at which the tip sits `clearance` m above the surface, from
/// the model's geometry: tip z = B_z − L sin φ + tip_z. Throws ConfigError (key
/// `planter.start_clearance_mm`) if the stops do not allow it.
double start_angle_for_clearance(const mbd::PlanterModel& model, double clearance,
                                 const std::string& source_path);

}  // namespace furrow::scenarios
