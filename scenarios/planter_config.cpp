#include "scenarios/planter_config.h"

#include "scenarios/config_reader.h"
#include "scenarios/planter_model_file.h"

#include <filesystem>
#include <numbers>

namespace furrow::scenarios {

namespace fs = std::filesystem;

mbd::PlanterModel resolve_planter_model(const ConfigMap& map, const std::string& path,
                                        std::string& model_path,
                                        std::vector<std::string>& model_set) {
  mbd::PlanterModel model;
  // --- model: a file path (relative to this file) or the model itself, inline.
  if (const auto ms = map.find("model_set")) {
    for (const ConfigValue& v : ms->list(0)) model_set.push_back(v.string());
    // The embedded model already has them applied: recorded empty, so the resolved file
    // loads back as the same run.
    ms->record(YAML::Node(YAML::NodeType::Sequence));
  }
  const ConfigValue mv = map.at("model", "a planter model file path or an inline model map");
  if (mv.is_map()) {
    if (!model_set.empty())
      map.at("model_set", "")
          .fail("model_set with an inline model",
                "edit the inline model instead (or give model as a path)");
    model = read_planter_model(mv);
  } else {
    constexpr const char* kExpected =
        "a path to a planter model file (relative to the scenario file's directory), e.g. "
        "../models/planter/row_unit.yaml, or an inline model map";
    if (!mv.is_scalar() || mv.node().Scalar().empty()) mv.fail("wrong type", kExpected);
    fs::path p(mv.node().Scalar());
    if (p.is_relative()) p = fs::path(path).parent_path() / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      mv.fail("model file not found (looked for '" + p.string() + "')", kExpected);
    YAML::Node resolved;
    model = load_planter_model(p.string(), model_set, &resolved);
    // Embedded, not the path: the resolved config must reproduce the run by itself.
    mv.record(resolved);
    model_path = p.string();
  }

  return model;
}

mbd::TowingProfile read_towing_profile(const ConfigMap& towing, const Range& speed_kmh) {
  mbd::TowingProfile t;
  constexpr double kKmh = 1.0 / 3.6;
  t.speed = towing.number("speed_kmh", speed_kmh, 5.0) * kKmh;
  t.fluctuation_amplitude = towing.number("fluctuation_kmh", Range::closed(0.0, 20.0), 0.0) * kKmh;
  t.fluctuation_frequency = towing.number("fluctuation_hz", Range::closed(0.0, 1e3), 0.0);
  t.ramp_time = towing.number("ramp_s", Range::at_least(0.0), 0.0);
  return t;
}

PlanterConfig load_planter_config(const std::string& path,
                                  const std::vector<std::string>& overrides) {
  ConfigSource src = load_config_file(path);
  apply_overrides(src, overrides);
  const ConfigReader reader(std::move(src));
  PlanterConfig cfg;
  cfg.source_path = path;

  const ConfigMap root = reader.root({"kind", "model", "model_set", "slope_deg", "gravity_mps2",
                                      "time", "towing", "soil", "target_depth_mm", "output"});
  root.choice("kind", {"planter"});

  std::vector<std::string> model_set;
  cfg.model = resolve_planter_model(root, path, cfg.model_path, model_set);
  constexpr double kDeg = std::numbers::pi / 180.0;
  cfg.slope = root.number("slope_deg", Range::open(-45.0, 45.0), 0.0) * kDeg;
  cfg.gravity = root.number("gravity_mps2", Range::above(0.0), 9.80665);

  const ConfigMap time = root.map("time", {"duration_s", "dt_s", "settle_s"});
  cfg.duration = time.number("duration_s", Range::open_closed(0.0, 1e4));
  cfg.dt = time.number("dt_s", Range::open_closed(0.0, 1e-2), 1e-4);
  cfg.settle_time = time.number("settle_s", Range::closed_open(0.0, cfg.duration), 0.0);

  cfg.towing = read_towing_profile(root.map("towing", kTowingKeys), Range::closed(0.0, 50.0));
  const ConfigMap soil = root.map("soil", {"law", "draft_n", "lift_n", "draft_npmm", "lift_npmm"});
  const std::string law = soil.choice("law", {"none", "constant", "depth_proportional"},
                                      std::string_view("depth_proportional"));
  using Law = mbd::PrescribedSoilForce::Law;
  if (law == "none") {
    cfg.soil.law = Law::kNone;
  } else if (law == "constant") {
    cfg.soil.law = Law::kConstant;
    cfg.soil.draft = soil.number("draft_n", Range::at_least(0.0));
    cfg.soil.lift = soil.number("lift_n", Range::at_least(0.0));
  } else {
    cfg.soil.law = Law::kDepthProportional;
    // Defaults (ASSUMED): chosen so the default machine runs near the study's 50 mm on
    // flat ground; real values come from the DEM soil (coupling).
    cfg.soil.draft_per_depth = soil.number("draft_npmm", Range::at_least(0.0), 12.0) * 1e3;
    cfg.soil.lift_per_depth = soil.number("lift_npmm", Range::at_least(0.0), 8.0) * 1e3;
  }
  for (const char* key : {"draft_n", "lift_n"})
    if (law != "constant" && soil.has(key))
      soil.at(key, "").fail("only for law: constant", "draft_npmm / lift_npmm for this law");
  for (const char* key : {"draft_npmm", "lift_npmm"})
    if (law != "depth_proportional" && soil.has(key))
      soil.at(key, "").fail("only for law: depth_proportional", "draft_n / lift_n for this law");

  cfg.target_depth = root.number("target_depth_mm", Range::above(0.0), 50.0) * 1e-3;

  const ConfigMap output = root.map("output", {"series_interval_s", "hdf5", "csv", "plot"});
  cfg.output.series_interval = output.number("series_interval_s", Range::above(0.0), 0.001);
  cfg.output.hdf5 = output.boolean("hdf5", true);
  cfg.output.csv = output.boolean("csv", true);
  cfg.output.plot = output.boolean("plot", true);

  std::vector<std::string> header = {
      "furrowsim resolved planter scenario: every key used, defaults filled in, model embedded",
      "source: " + path};
  if (!cfg.model_path.empty()) header.push_back("model from: " + cfg.model_path);
  for (const auto& set : model_set) header.push_back("model_set " + set + " (applied above)");
  for (const auto& arg : reader.source().overrides.arguments()) header.push_back("--set " + arg);
  cfg.resolved_yaml = reader.resolved_yaml(header);
  return cfg;
}

}  // namespace furrow::scenarios
