#include "scenarios/penetrometer_config.h"

#include "scenarios/config_reader.h"

#include <algorithm>
#include <string_view>

namespace furrow::scenarios {

namespace {

constexpr double kMm = 1e-3;

// A cross-key check failed: point at the key if the file has it, else at its section.
[[noreturn]] void fail_at(const ConfigMap& map, std::string_view key, std::string_view problem,
                          std::string_view expected) {
  if (const auto v = map.find(key)) v->fail(problem, expected);
  map.fail(std::string(key) + ": " + std::string(problem), expected);
}

}  // namespace

BoxBedSpec PenetrometerConfig::box() const {
  BoxBedSpec b;
  const double h = 0.5 * tank.width;
  b.lo = {-h, -h, -tank.depth};
  b.hi = {h, h, 0.0};
  b.walls_material = tank.walls_material;
  b.settle_time = tank.settle_time;
  b.relax_time = tank.relax_time;
  b.packing = tank.packing;
  b.overfill = tank.overfill;
  return b;
}

PenetrometerConfig load_penetrometer_config(const std::string& path,
                                            const std::vector<std::string>& overrides) {
  ConfigSource src = load_config_file(path);
  apply_overrides(src, overrides);
  const ConfigReader reader(std::move(src));
  PenetrometerConfig cfg;
  cfg.source_path = path;
  const std::vector<std::string_view> keys =
      lab_root_keys({"kind", "tank", "cone", "measured", "output"});
  const ConfigMap root = reader.root(keys);
  root.choice("kind", {"penetrometer"});
  // Particle scale 3 by default: see docs/calibration-lab.md (cone penetrometer) (resolution).
  cfg.soil = read_lab_soil(root, path, 3.0, true);
  std::vector<std::string> names;
  for (const MaterialSpec& m : cfg.soil.material_set.materials) names.push_back(m.name);
  const std::string default_steel =
      std::find(names.begin(), names.end(), "steel_65Mn") != names.end() ? "steel_65Mn"
                                                                         : names.front();

  // --- the cone and its drive
  const ConfigMap cone = root.map(
      "cone", {"height_mm", "diameter_mm", "shaft_length_mm", "segments", "material", "speed_mps",
               "start_gap_mm", "final_depth_mm", "report_depth_mm", "force_window_mm"});
  PenetrometerCone& c = cfg.cone;
  c.geometry.cone_height = cone.number("height_mm", Range::open_closed(0.0, 1000.0), 125.0) * kMm;
  c.geometry.base_diameter = cone.number("diameter_mm", Range::open_closed(0.0, 200.0), 10.0) * kMm;
  c.geometry.shaft_diameter = c.geometry.base_diameter;
  c.geometry.shaft_length =
      cone.number("shaft_length_mm", Range::open_closed(0.0, 1000.0), 50.0) * kMm;
  c.geometry.segments = static_cast<int>(cone.integer("segments", 3, 1024, 48));
  c.material = cone.one_of("material", names, default_steel);
  c.speed = cone.number("speed_mps", Range::open_closed(0.0, 10.0), 0.06);
  c.start_gap = cone.number("start_gap_mm", Range::open_closed(0.0, 100.0), 5.0) * kMm;
  c.final_depth =
      cone.number("final_depth_mm", Range::open_closed(0.0, 2000.0), c.geometry.cone_height / kMm) *
      kMm;
  c.report_depth = cone.number("report_depth_mm", Range::open_closed(0.0, 2000.0), 50.0) * kMm;
  c.force_window = cone.number("force_window_mm", Range::open_closed(0.0, 100.0), 5.0) * kMm;
  const double mesh_height = c.geometry.cone_height + c.geometry.shaft_length;
  if (c.final_depth >= mesh_height)
    fail_at(cone, "final_depth_mm",
            "the cone would be buried past the top of its shaft (" +
                format_number(mesh_height / kMm) + " mm of cone and shaft)",
            "final_depth_mm < height_mm + shaft_length_mm");
  if (c.report_depth > c.final_depth)
    fail_at(cone, "report_depth_mm",
            "the reading depth lies below where the cone stops (final_depth_mm " +
                format_number(c.final_depth / kMm) + ")",
            "report_depth_mm <= final_depth_mm");
  if (c.force_window >= c.report_depth)
    fail_at(
        cone, "force_window_mm",
        "the averaging window reaches above the surface at the reading depth (report_depth_mm " +
            format_number(c.report_depth / kMm) + ")",
        "force_window_mm < report_depth_mm");

  // --- the tank
  const ConfigMap tank = root.map("tank", {"width_mm", "depth_mm", "walls_material", "settle_s",
                                           "relax_s", "packing", "overfill"});
  PenetrometerTank& t = cfg.tank;
  t.width = tank.number("width_mm", Range::open_closed(0.0, 5000.0), 400.0) * kMm;
  t.depth = tank.number("depth_mm", Range::open_closed(0.0, 5000.0), 300.0) * kMm;
  t.walls_material = tank.one_of("walls_material", names, c.material);
  t.settle_time = tank.number("settle_s", Range::open_closed(0.0, 100.0), 0.3);
  t.relax_time = tank.number("relax_s", Range::closed(0.0, 100.0), 0.02);
  t.packing = tank.number("packing", Range::open(0.2, 0.75), 0.58);
  t.overfill = tank.number("overfill", Range::closed(1.0, 3.0), 1.25);
  const double dmax = 2.0 * cfg.soil.max_radius();
  // The tip must stop at least one largest particle above the floor, and the cone's base
  // must leave at least a largest particle's width on each side.
  if (t.depth < c.final_depth + dmax)
    fail_at(tank, "depth_mm",
            "the tank is too shallow for the cone's final depth " +
                format_number(c.final_depth / kMm) + " mm plus one largest particle (" +
                format_number(dmax / kMm) + " mm)",
            "depth_mm >= " + format_number((c.final_depth + dmax) / kMm) +
                ", or a smaller cone.final_depth_mm or particles.particle_scale");
  if (t.width < c.geometry.base_diameter + 2.0 * dmax)
    fail_at(
        tank, "width_mm",
        "the tank is too narrow for the cone (" + format_number(c.geometry.base_diameter / kMm) +
            " mm) with one largest particle on each side (" + format_number(dmax / kMm) + " mm)",
        "width_mm >= " + format_number((c.geometry.base_diameter + 2.0 * dmax) / kMm));

  cfg.measured = read_measurement(root, "cone_pressure_kPa", "kPa");

  const ConfigMap output = root.map("output", {"series_interval_s", "snapshot_interval_s",
                                               "depth_bin_mm", "hdf5", "vtk", "csv", "plots"});
  cfg.output.series_interval = output.number("series_interval_s", Range::above(0.0), 0.002);
  cfg.output.snapshot_interval = output.number("snapshot_interval_s", Range::above(0.0), 0.05);
  cfg.output.depth_bin = output.number("depth_bin_mm", Range::open_closed(0.0, 100.0), 1.0) * kMm;
  cfg.output.hdf5 = output.boolean("hdf5", true);
  cfg.output.vtk = output.boolean("vtk", true);
  cfg.output.csv = output.boolean("csv", true);
  cfg.output.plots = output.boolean("plots", true);

  cfg.resolved_yaml = lab_resolved_yaml(reader, cfg.soil, "penetrometer", path);
  return cfg;
}

}  // namespace furrow::scenarios
