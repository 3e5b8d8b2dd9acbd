#include "scenarios/direct_shear_config.h"

namespace furrow::scenarios {

namespace {
constexpr double kMm = 1e-3;
}

DirectShearConfig load_direct_shear_config(const std::string& path,
                                           const std::vector<std::string>& overrides) {
  ConfigSource src = load_config_file(path);
  apply_overrides(src, overrides);
  const ConfigReader reader(std::move(src));
  DirectShearConfig cfg;
  cfg.source_path = path;
  const auto keys = lab_root_keys(
      {"kind", "shear_box", "sample", "consolidation", "shearing", "measured", "output"});
  const ConfigMap root = reader.root(std::span<const std::string_view>(keys));
  root.choice("kind", {"direct_shear"});
  // Bonds on by default: the study's validated model is Bond + JKR.
  cfg.soil = read_lab_soil(root, path, 1.5, true);
  std::vector<std::string> names;
  for (const MaterialSpec& m : cfg.soil.material_set.materials) names.push_back(m.name);

  const ConfigMap box = root.map("shear_box", {"inner_side_mm", "lower_depth_mm", "upper_height_mm",
                                               "wall_thickness_mm", "material"});
  cfg.inner_side = box.number("inner_side_mm", Range::closed(10.0, 500.0), 60.0) * kMm;
  cfg.lower_depth = box.number("lower_depth_mm", Range::closed(2.0, 500.0), 20.0) * kMm;
  cfg.upper_height = box.number("upper_height_mm", Range::closed(2.0, 1000.0), 80.0) * kMm;
  cfg.wall_thickness = box.number("wall_thickness_mm", Range::closed(1.0, 100.0), 10.0) * kMm;
  const std::string steel = cfg.soil.material_set.index_of("steel_65Mn") >= 0 ? "steel_65Mn" : "";
  cfg.box_material =
      steel.empty() ? box.one_of("material", names) : box.one_of("material", names, steel);

  const ConfigMap sample = root.map("sample", {"height_mm", "solid_fraction", "settle_s"});
  cfg.sample_height = sample.number("height_mm", Range::above(0.0), 36.0) * kMm;
  cfg.solid_fraction = sample.number("solid_fraction", Range::open_closed(0.0, 0.74), 0.58);
  cfg.settle_time = sample.number("settle_s", Range::closed(0.0, 10.0), 0.12);
  const double top = cfg.lower_depth + cfg.upper_height;
  if (!(cfg.sample_height > cfg.lower_depth + 2.0 * cfg.soil.max_radius() &&
        cfg.sample_height < top))
    sample.at("height_mm", "")
        .fail(
            "the sample must reach above the shear plane by two largest radii and stay inside the "
            "box",
            "a height in (" + format_number((cfg.lower_depth + 2.0 * cfg.soil.max_radius()) / kMm) +
                ", " + format_number(top / kMm) +
                ") mm: shear_box.lower_depth_mm + 2 r_max to lower_depth_mm + upper_height_mm");

  const ConfigMap cons =
      root.map("consolidation", {"normal_stress_kpa", "servo_gain_mps", "servo_max_speed_mps",
                                 "servo_filter_s", "band_fraction", "hold_s", "max_s"});
  cfg.normal_stress = cons.number("normal_stress_kpa", Range::open_closed(0.0, 1e5), 200.0) * 1e3;
  cfg.servo.gain = cons.number("servo_gain_mps", Range::open_closed(0.0, 100.0), 2.0);
  cfg.servo.max_speed = cons.number("servo_max_speed_mps", Range::open_closed(0.0, 100.0), 0.3);
  cfg.servo.filter_time = cons.number("servo_filter_s", Range::closed(0.0, 1.0), 5e-5);
  cfg.servo.target_force = cfg.normal_stress * cfg.area();
  cfg.band = cons.number("band_fraction", Range::open_closed(0.0, 0.5), 0.05);
  cfg.hold_time = cons.number("hold_s", Range::closed(0.0, 10.0), 0.01);
  cfg.max_consolidation = cons.number("max_s", Range::open_closed(0.0, 100.0), 0.3);

  const ConfigMap shear = root.map("shearing", {"speed_mm_s", "displacement_mm", "smoothing_mm"});
  cfg.shear_speed = shear.number("speed_mm_s", Range::open_closed(0.0, 1e4), 50.0) * kMm;
  cfg.shear_displacement =
      shear.number("displacement_mm", Range::open_closed(0.0, 1000.0), 6.0) * kMm;
  cfg.smoothing = shear.number("smoothing_mm", Range::closed(0.0, 100.0), 0.3) * kMm;
  if (!(cfg.shear_displacement < cfg.wall_thickness))
    shear.at("displacement_mm", "")
        .fail("the halves' rims would no longer overlap, opening a gap the sample escapes through",
              "less than shear_box.wall_thickness_mm = " + format_number(cfg.wall_thickness / kMm));

  cfg.measured = read_measurement(root, "peak_shear_stress_kPa", "kpa");

  const ConfigMap output =
      root.map("output", {"series_interval_s", "snapshot_interval_s", "hdf5", "vtk", "csv"});
  cfg.output.series_interval = output.number("series_interval_s", Range::above(0.0), 5e-4);
  cfg.output.snapshot_interval = output.number("snapshot_interval_s", Range::above(0.0), 0.02);
  cfg.output.hdf5 = output.boolean("hdf5", false);
  cfg.output.vtk = output.boolean("vtk", true);
  cfg.output.csv = output.boolean("csv", true);

  cfg.resolved_yaml = lab_resolved_yaml(reader, cfg.soil, "direct_shear", path);
  return cfg;
}

}  // namespace furrow::scenarios
