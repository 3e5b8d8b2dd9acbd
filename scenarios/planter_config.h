// Configuration of the "planter" scenario: the row unit alone (no DEM soil) towed along a
// slope against a prescribed soil force, to explore the machine. Keys are documented in
// docs/scenario-schema.md; every field here is in SI units.
#pragma once

#include "mbd/planter_model.h"
#include "mbd/prescribed_soil_force.h"
#include "mbd/towing_profile.h"

#include <initializer_list>
#include <string>
#include <string_view>
#include <vector>

namespace furrow::scenarios {

struct PlanterOutputSpec {
  double series_interval = 0.001;  ///< s, between time-series rows
  bool hdf5 = true;
  bool csv = true;
  bool plot = true;  ///< plot.svg, plot.png: depth, spring force and towing force against time
};

struct PlanterConfig {
  mbd::PlanterModel model;
  std::string model_path;  ///< model file as resolved (empty if given inline)

  double slope = 0.0;        ///< rad, signed: + travel uphill (mbd/slope_gravity.h)
  double gravity = 9.80665;  ///< m/s², magnitude
  double duration = 0.0;     ///< s, simulated
  double dt = 1e-4;          ///< s, multibody step
  double settle_time = 0.0;  ///< s, start of the window the summary statistics use
  mbd::TowingProfile towing;
  mbd::PrescribedSoilForce soil;
  double target_depth = 0.05;  ///< m, for the qualified rate (±5 mm) and the plot
  PlanterOutputSpec output;

  std::string resolved_yaml;  ///< every key used with its final value; model embedded
  std::string source_path;    ///< scenario file as given
};

class ConfigMap;

/// The `model:` (and optional `model_set:`) keys of `map`: a planter model file path
/// (relative to the directory of the scenario file `path`) or an inline model, with the
/// `model_set` overrides applied. The model is embedded into the resolved YAML;
/// `model_path` receives the file used, `model_set` the overrides applied.
mbd::PlanterModel resolve_planter_model(const ConfigMap& map, const std::string& path,
                                        std::string& model_path,
                                        std::vector<std::string>& model_set);

struct Range;

/// The keys of a `towing:` section.
inline const std::initializer_list<std::string_view> kTowingKeys = {"speed_kmh", "fluctuation_kmh",
                                                                    "fluctuation_hz", "ramp_s"};

/// Reads a `towing:` section: speed_kmh (within `speed_kmh`, default 5), fluctuation_kmh,
/// fluctuation_hz, ramp_s; SI result.
mbd::TowingProfile read_towing_profile(const ConfigMap& towing, const Range& speed_kmh);

/// Loads a planter scenario: parses `path`, applies `overrides`, checks every key, loads
/// the model (`model:` a path relative to the scenario file, or an inline map;
/// `model_set:` a list of `key=value` overrides applied to it). Throws ConfigError.
PlanterConfig load_planter_config(const std::string& path,
                                  const std::vector<std::string>& overrides = {});

}  // namespace furrow::scenarios
