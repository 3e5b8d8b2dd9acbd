#include "scenarios/rolling_config.h"

#include <cmath>

namespace furrow::scenarios {

double RollingConfig::incline_angle() const {
  return std::asin(ramp.top_height / ramp.incline_length);
}

RollingConfig load_rolling_config(const std::string& path,
                                  const std::vector<std::string>& overrides) {
  ConfigSource src = load_config_file(path);
  apply_overrides(src, overrides);
  const ConfigReader reader(std::move(src));
  const std::vector<std::string_view> keys =
      lab_root_keys({"kind", "ball", "rig", "stop", "measured", "output"});
  const ConfigMap root = reader.root(std::span<const std::string_view>(keys));
  (void)root.choice("kind", {"rolling"});

  RollingConfig c;
  c.source_path = path;
  // One sphere: no coarse-graining, no size distribution, no bonds. The lab-sample keys are
  // still read (materials, contact, time.rayleigh_fraction, seed) so that every lab kind
  // takes the same material-set overrides.
  if (const auto p = root.find("particles"); p && p->is_map()) {
    const ConfigMap particles = p->map({"material", "particle_scale", "size_classes"});
    if (particles.has("size_classes"))
      particles.at("size_classes", "")
          .fail("a rolling test has one ball, no size distribution",
                "no size_classes; the ball's size is ball.radius_mm");
    if (particles.has("particle_scale") &&
        particles.number("particle_scale", Range::open_closed(0.0, 100.0)) != 1.0)
      particles.at("particle_scale", "")
          .fail("a single ball is not coarse-grained", "1 (or leave it out)");
  }
  if (const auto b = root.find("bonds"); b && b->is_map()) {
    const ConfigMap bonds = b->map(
        {"enabled", "disk_radius_ratio", "contact_radius_ratio", "base_contact_while_bonded"});
    if (bonds.has("enabled") && bonds.boolean("enabled"))
      bonds.at("enabled", "").fail("a single ball has nothing to bond to", "false");
  }
  c.soil = read_lab_soil(root, path, 1.0, false);

  const ConfigMap ball = root.map("ball", {"radius_mm", "release_from_top_mm"});
  c.ball_radius = ball.number("radius_mm", Range::open_closed(0.0, 100.0), 5.0) / 1000.0;

  const ConfigMap rig = root.map("rig", {"incline_length_mm", "top_height_mm", "flat_length_mm",
                                         "width_mm", "thickness_mm", "material"});
  c.ramp.incline_length =
      rig.number("incline_length_mm", Range::open_closed(0.0, 1e4), 200.0) / 1e3;
  c.ramp.top_height = rig.number("top_height_mm", Range::open_closed(0.0, 1e4), 29.0) / 1e3;
  if (!(c.ramp.top_height < c.ramp.incline_length))
    rig.at("top_height_mm", "")
        .fail("the top height must be below the incline length",
              "top_height_mm < incline_length_mm");
  c.ramp.flat_length = rig.number("flat_length_mm", Range::open_closed(0.0, 1e5), 700.0) / 1e3;
  c.ramp.width = rig.number("width_mm", Range::open_closed(0.0, 1e4), 100.0) / 1e3;
  c.ramp.thickness = rig.number("thickness_mm", Range::open_closed(0.0, 1e3), 5.0) / 1e3;
  if (!(2.0 * c.ball_radius < c.ramp.width))
    rig.at("width_mm", "")
        .fail("the rig must be wider than the ball", "width_mm > 2 ball.radius_mm");
  std::vector<std::string> names;
  for (const MaterialSpec& m : c.soil.material_set.materials) names.push_back(m.name);
  c.rig_material = rig.one_of("material", names, std::string("steel_65Mn"));
  if (c.soil.material_set.interaction(c.soil.particle_material, c.rig_material) == nullptr)
    rig.at("material", "")
        .fail("the material set has no interaction between the ball and the rig",
              "a material paired with particles.material in interactions");
  c.release_from_top = ball.number("release_from_top_mm",
                                   Range::closed_open(0.0, c.ramp.incline_length * 1e3), 0.0) /
                       1e3;

  const ConfigMap stop = root.map("stop", {"rest_speed_mmps", "rest_hold_s", "max_duration_s"});
  c.rest_speed = stop.number("rest_speed_mmps", Range::open_closed(0.0, 1e3), 1.0) / 1e3;
  c.rest_hold = stop.number("rest_hold_s", Range::open_closed(0.0, 100.0), 0.1);
  c.max_duration = stop.number("max_duration_s", Range::open_closed(0.0, 1e4), 30.0);

  c.measured = read_measurement(root, "rolling_distance_mm", "mm");

  const ConfigMap out =
      root.map("output", {"series_interval_s", "snapshot_interval_s", "hdf5", "vtk", "plots"});
  c.series_interval = out.number("series_interval_s", Range::open_closed(0.0, 10.0), 0.002);
  c.snapshot_interval = out.number("snapshot_interval_s", Range::open_closed(0.0, 100.0), 0.05);
  c.hdf5 = out.boolean("hdf5", true);
  c.vtk = out.boolean("vtk", true);
  c.plots = out.boolean("plots", true);

  c.resolved_yaml = lab_resolved_yaml(reader, c.soil, "rolling", path);
  return c;
}

}  // namespace furrow::scenarios
