// The measurement a virtual lab test is compared with (the `measured` section of a lab
// scenario): the value users measured on the physical rig, its spread, and where it comes
// from. Every lab summary reports its simulated value next to it with the relative error,
// so a calibration or a reader sees at once how far the model is from the lab.
#pragma once

#include "scenarios/config_reader.h"

#include <nlohmann/json.hpp>

#include <optional>
#include <string>
#include <string_view>

namespace furrow::scenarios {

struct Measurement {
  std::string quantity;      ///< summary key of the simulated value, e.g. "angle_of_repose_deg"
  std::string unit;          ///< as the user writes it, e.g. "deg", "mm", "kPa"
  double value = 0.0;        ///< in `unit`
  std::optional<double> sd;  ///< standard deviation of repeats, in `unit`
  std::string source;        ///< free text: where the value comes from
};

/// Reads `root.measured` {value_<unit>, sd_<unit>, source}, e.g. value_deg: 34.85. Absent
/// section: nullopt. Throws ConfigError for a missing value or a negative sd.
std::optional<Measurement> read_measurement(const ConfigMap& root, std::string quantity,
                                            std::string unit);

/// Adds to `summary`: "measured" {value, sd, unit, source}, and "relative_error" =
/// (simulated − measured) / measured (null for a zero measurement), "error_in_sd" =
/// (simulated − measured) / sd when sd > 0. Does nothing without a measurement.
void add_measurement(nlohmann::json& summary, const std::optional<Measurement>& m,
                     double simulated);

/// One line for the console: "angle_of_repose_deg 33.1 deg vs measured 34.85 deg (−5.0 %)".
std::string measurement_line(const std::optional<Measurement>& m, std::string_view quantity,
                             std::string_view unit, double simulated);

}  // namespace furrow::scenarios
