#include "scenarios/repose_config.h"

namespace furrow::scenarios {

ReposeConfig load_repose_config(const std::string& path,
                                const std::vector<std::string>& overrides) {
  ConfigSource src = load_config_file(path);
  apply_overrides(src, overrides);
  const ConfigReader reader(std::move(src));
  const std::vector<std::string_view> keys = lab_root_keys(
      {"kind", "tube", "plate", "fill", "lift", "stop", "profile", "measured", "output"});
  const ConfigMap root = reader.root(std::span<const std::string_view>(keys));
  (void)root.choice("kind", {"repose"});

  ReposeConfig c;
  c.source_path = path;
  c.soil = read_lab_soil(root, path, 1.0, false);
  if (c.soil.bonds)
    root.map("bonds",
             {"enabled", "disk_radius_ratio", "contact_radius_ratio", "base_contact_while_bonded"})
        .at("enabled", "")
        .fail(
            "the angle-of-repose test runs without bonds (the study calibrates the JKR "
            "parameters on it; bonds are for the penetrometer)",
            "false");
  std::vector<std::string> names;
  for (const MaterialSpec& m : c.soil.material_set.materials) names.push_back(m.name);
  const auto rig_material = [&](const ConfigMap& m) {
    const std::string name = m.one_of("material", names, std::string("steel_65Mn"));
    if (c.soil.material_set.interaction(c.soil.particle_material, name) == nullptr)
      m.at("material", "")
          .fail("the material set has no interaction between the clay and it",
                "a material paired with particles.material in interactions");
    return name;
  };

  const ConfigMap tube = root.map(
      "tube", {"inner_diameter_mm", "height_mm", "wall_thickness_mm", "segments", "material"});
  c.tube.inner_diameter =
      tube.number("inner_diameter_mm", Range::open_closed(0.0, 1e4), 70.0) / 1e3;
  c.tube.height = tube.number("height_mm", Range::open_closed(0.0, 1e4), 210.0) / 1e3;
  c.tube.wall_thickness = tube.number("wall_thickness_mm", Range::open_closed(0.0, 1e3), 3.0) / 1e3;
  c.tube.segments = static_cast<int>(tube.integer("segments", 8, 4096, 64));
  c.tube_material = rig_material(tube);
  if (!(2.0 * c.soil.max_radius() < 0.5 * c.tube.inner_diameter))
    tube.at("inner_diameter_mm", "")
        .fail("the tube must be wider than four of the largest particles' radii",
              "inner_diameter_mm > 4 × the largest scaled radius (particles.*)");

  const ConfigMap plate = root.map("plate", {"side_mm", "cell_mm", "material"});
  c.plate_side = plate.number("side_mm", Range::open_closed(0.0, 1e4), 250.0) / 1e3;
  if (!(c.plate_side > c.tube.inner_diameter + 2.0 * c.tube.wall_thickness))
    plate.at("side_mm", "")
        .fail("the plate must be wider than the tube",
              "side_mm > tube inner diameter + 2 wall thicknesses");
  c.plate_cell = plate.number("cell_mm", Range::open_closed(0.0, 1e3), 10.0) / 1e3;
  c.plate_material = rig_material(plate);

  const ConfigMap fill = root.map("fill", {"height_mm", "packing", "settle_s", "cohesion"});
  c.fill_height = fill.number("height_mm", Range::open_closed(0.0, 1e4), 70.0) / 1e3;
  if (!(c.fill_height < 0.45 * c.tube.height))
    fill.at("height_mm", "")
        .fail("the loose fill must fit in the tube before it settles",
              "height_mm < 0.45 × tube.height_mm");
  if (!(c.fill_height > 4.0 * c.soil.max_radius()))
    fill.at("height_mm", "")
        .fail("the fill must be several particles deep",
              "height_mm > 4 × the largest scaled radius");
  c.fill_packing = fill.number("packing", Range::closed(0.3, 0.74), 0.58);
  c.fill_settle = fill.number("settle_s", Range::open_closed(0.0, 100.0), 0.5);
  c.fill_cohesion = fill.boolean("cohesion", false);

  const ConfigMap lift = root.map("lift", {"speed_mmps", "distance_mm"});
  c.lift_speed = lift.number("speed_mmps", Range::open_closed(0.0, 1e4), 8.33) / 1e3;
  if (const auto d =
          lift.number_or_keyword("distance_mm", "auto", Range::open_closed(0.0, 1e4), true))
    c.lift_distance = *d / 1e3;

  const ConfigMap stop = root.map("stop", {"rest_speed_mmps", "max_settle_s"});
  c.rest_speed = stop.number("rest_speed_mmps", Range::open_closed(0.0, 1e4), 2.0) / 1e3;
  c.max_settle = stop.number("max_settle_s", Range::open_closed(0.0, 1e3), 3.0);

  const ConfigMap prof =
      root.map("profile", {"slab_half_width_mm", "bin_mm", "fit_from", "fit_to", "toe_mm"});
  if (const auto w =
          prof.number_or_keyword("slab_half_width_mm", "auto", Range::open_closed(0.0, 1e3), true))
    c.slab_half_width = *w / 1e3;
  if (const auto b = prof.number_or_keyword("bin_mm", "auto", Range::open_closed(0.0, 1e3), true))
    c.bin_width = *b / 1e3;
  if (const auto t = prof.number_or_keyword("toe_mm", "auto", Range::closed(0.0, 1e3), true))
    c.toe_height = *t / 1e3;
  c.fit_from = prof.number("fit_from", Range::closed_open(0.0, 1.0), 0.2);
  c.fit_to = prof.number("fit_to", Range::open_closed(0.0, 1.0), 0.8);
  if (!(c.fit_from < c.fit_to))
    prof.at("fit_to", "").fail("the fit band is empty", "fit_to > fit_from");

  c.measured = read_measurement(root, "angle_of_repose_deg", "deg");

  const ConfigMap out =
      root.map("output", {"series_interval_s", "snapshot_interval_s", "hdf5", "vtk", "plots"});
  c.series_interval = out.number("series_interval_s", Range::open_closed(0.0, 10.0), 0.01);
  c.snapshot_interval = out.number("snapshot_interval_s", Range::open_closed(0.0, 100.0), 0.25);
  c.hdf5 = out.boolean("hdf5", true);
  c.vtk = out.boolean("vtk", true);
  c.plots = out.boolean("plots", true);

  c.resolved_yaml = lab_resolved_yaml(reader, c.soil, "repose", path);
  return c;
}

}  // namespace furrow::scenarios
