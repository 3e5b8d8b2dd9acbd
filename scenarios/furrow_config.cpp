#include "scenarios/furrow_config.h"

#include "scenarios/config_reader.h"
#include "scenarios/contact_section.h"
#include "scenarios/planter_config.h"

#include <cmath>
#include <cstdlib>
#include <numbers>

namespace furrow::scenarios {

namespace {

constexpr double kDeg = std::numbers::pi / 180.0;
constexpr double kMm = 1e-3;

}  // namespace

double SurfaceUndulationSpec::surface(double x) const {
  if (amplitude == 0.0) return 0.0;
  return -0.5 * amplitude * (1.0 - std::cos(2.0 * std::numbers::pi * x / wavelength + phase));
}

double SurfaceUndulationSpec::recorded_depth(double x, double z) const {
  return (depth_from_crests ? 0.0 : surface(x)) - z;
}

double start_angle_for_clearance(const mbd::PlanterModel& model, double clearance,
                                 const std::string& source_path) {
  const double s =
      (model.lower_frame_pin.z() + model.tip.z() - clearance) / model.lower_link.length;
  const double phi = std::abs(s) <= 1.0 ? std::asin(s) : std::nan("");
  if (!(phi >= model.min_angle && phi <= model.max_angle))
    throw ConfigError(source_path +
                          ": planter.start_clearance_mm = " + format_number(clearance / kMm) +
                          ": the linkage cannot hold the tip there within its travel stops (" +
                          format_number(model.min_angle / kDeg) + "° to " +
                          format_number(model.max_angle / kDeg) + "°)",
                      source_path, 0, 0, "planter.start_clearance_mm");
  return phi;
}

FurrowConfig load_furrow_config(const std::string& path,
                                const std::vector<std::string>& overrides) {
  ConfigSource src = load_config_file(path);
  apply_overrides(src, overrides);
  const ConfigReader reader(std::move(src));
  FurrowConfig cfg;
  cfg.source_path = path;
  const ConfigMap root =
      reader.root({"kind", "seed", "materials", "materials_set", "slope_deg", "gravity_mps2",
                   "planter", "towing", "opener", "bin", "travel", "depth", "profile", "coupling",
                   "contact", "bonds", "neighbor", "output", "checkpoint"});
  root.choice("kind", {"furrow"});
  cfg.bin.seed = root.uint64("seed", 1);
  // materials_set: overrides of the material-set file (e.g. a stiffer clay for coarse
  // particles), recorded empty since the embedded set has them applied.
  std::vector<std::string> materials_set;
  if (const auto ms = root.find("materials_set")) {
    for (const ConfigValue& v : ms->list(0)) materials_set.push_back(v.string());
    ms->record(YAML::Node(YAML::NodeType::Sequence));
  }
  cfg.material_set = resolve_material_set(root, path, cfg.materials_path, materials_set);
  std::vector<std::string> names;
  for (const auto& m : cfg.material_set.materials) names.push_back(m.name);

  cfg.slope = root.number("slope_deg", Range::open(-45.0, 45.0), 15.0) * kDeg;
  cfg.gravity = root.number("gravity_mps2", Range::above(0.0), 9.80665);

  // --- the machine
  const ConfigMap planter =
      root.map("planter", {"model", "model_set", "spring_precompression_mm", "start_clearance_mm",
                           "lowering_mps", "linkage_friction_nm", "linkage_damping_nms"});
  std::vector<std::string> model_set;
  cfg.model = resolve_planter_model(planter, path, cfg.model_path, model_set);
  if (planter.has("spring_precompression_mm"))
    cfg.model.spring.precompression =
        planter.number("spring_precompression_mm", Range::closed(0.0, 500.0)) * kMm;
  cfg.start_clearance =
      planter.number("start_clearance_mm", Range::closed(-50.0, 200.0), 5.0) * kMm;
  cfg.lowering_speed = planter.number("lowering_mps", Range::open_closed(0.0, 10.0), 0.3);
  // Friction and damping at the linkage's lower frame pin B (mbd::LinkageFrictionParams):
  // candidate missing physics for the diagnosis, off by default.
  cfg.model.linkage_friction.coulomb_torque =
      planter.number("linkage_friction_nm", Range::at_least(0.0), 0.0);
  cfg.model.linkage_friction.viscous =
      planter.number("linkage_damping_nms", Range::at_least(0.0), 0.0);
  cfg.towing = read_towing_profile(root.map("towing", kTowingKeys), Range::open_closed(0.0, 50.0));

  // --- the opener mesh: its body frame origin goes on the model's tip
  const ConfigMap opener = root.map("opener", {"file", "generator", "unit", "material", "sides",
                                               "orient_outward", "triangle_forces"});
  cfg.opener.name = "opener";
  cfg.opener.key_path = "opener";
  read_mesh_shape(opener, path, names, cfg.opener);

  // --- the soil bin
  const ConfigMap bin = root.map("bin", {"length_mm",
                                         "width_mm",
                                         "depth_mm",
                                         "periodic_y",
                                         "particle_material",
                                         "walls_material",
                                         "particle_scale",
                                         "size_classes",
                                         "settle_s",
                                         "relax_s",
                                         "packing",
                                         "overfill",
                                         "rayleigh_fraction",
                                         "cache_dir",
                                         "undulation_amplitude_mm",
                                         "undulation_wavelength_mm",
                                         "undulation_phase_deg",
                                         "undulation_depth_from",
                                         "pan_depth_mm",
                                         "pan_strength_factor"});
  SoilBinSpec& b = cfg.bin;
  b.length = bin.number("length_mm", Range::open_closed(0.0, 1e5), 500.0) * kMm;
  b.width = bin.number("width_mm", Range::open_closed(0.0, 1e5), 160.0) * kMm;
  b.depth = bin.number("depth_mm", Range::open_closed(0.0, 1e4), 90.0) * kMm;
  b.periodic_y = bin.boolean("periodic_y", true);
  b.particle_material = bin.one_of("particle_material", names);
  b.walls_material = bin.one_of("walls_material", names);
  for (const std::string& other : {b.particle_material, b.walls_material, cfg.opener.material})
    if (cfg.material_set.interaction(b.particle_material, other) == nullptr)
      bin.at("particle_material", "")
          .fail("the material set has no interaction [" + b.particle_material + ", " + other + "]",
                "a material whose pairs with itself, the walls and the opener are listed");
  b.particle_scale = bin.number("particle_scale", Range::open_closed(0.0, 100.0), 3.0);
  if (bin.has("size_classes")) {
    b.size_classes = read_size_classes(bin);
  } else {
    b.size_classes = study_size_classes();
  }
  b.settle_time = bin.number("settle_s", Range::open_closed(0.0, 100.0), 0.3);
  b.relax_time = bin.number("relax_s", Range::closed(0.0, 100.0), 0.02);
  b.packing = bin.number("packing", Range::open(0.2, 0.75), 0.58);
  b.overfill = bin.number("overfill", Range::closed(1.0, 3.0), 1.25);
  b.rayleigh_fraction = bin.number("rayleigh_fraction", Range::open_closed(0.0, 1.0), 0.2);
  {
    const char* env = std::getenv("FURROW_BED_CACHE");
    const std::string fallback = env != nullptr && *env != '\0' ? env : "out/beds";
    b.cache_dir = bin.string("cache_dir", fallback);
  }
  double rmax = 0.0;
  for (const SizeClass& c : b.size_classes) rmax = std::max(rmax, c.radius * b.particle_scale);
  if (b.depth < 4.0 * rmax)
    bin.at("depth_mm", "")
        .fail("the bin is shallower than four of its largest particles (radius " +
                  format_number(rmax / kMm) + " mm)",
              "depth_mm >= " + format_number(4.0 * rmax / kMm) + ", or a smaller particle_scale");

  // The field's undulation, cut into the prepared bed at the run's start (not cached).
  {
    SurfaceUndulationSpec& u = cfg.undulation;
    u.amplitude = bin.number("undulation_amplitude_mm", Range::at_least(0.0), 0.0) * kMm;
    if (!(u.amplitude < 0.5 * b.depth))
      bin.at("undulation_amplitude_mm", "")
          .fail("troughs this deep would cut through half the bin",
                "a value in [0, " + format_number(0.5 * b.depth / kMm) +
                    ") mm (half of bin.depth_mm)");
    u.wavelength = bin.number("undulation_wavelength_mm", Range::above(0.0), 200.0) * kMm;
    u.phase = bin.number("undulation_phase_deg", Range::any(), 0.0) * kDeg;
    // Read only where it matters (or is stated), so a flat field's resolved configuration,
    // which keys every stored diagnosis run, does not change with it.
    if (u.amplitude > 0.0 || bin.has("undulation_depth_from"))
      u.depth_from_crests = bin.choice("undulation_depth_from", {"local_surface", "crests"},
                                       "local_surface") == "crests";
  }

  // A compacted layer below pan_depth_mm: stronger bonds there (applied when they form).
  cfg.pan.depth = bin.number("pan_depth_mm", Range::above(0.0), 60.0) * kMm;
  cfg.pan.strength_factor = bin.number("pan_strength_factor", Range::at_least(1.0), 1.0);
  if (cfg.pan.strength_factor > 1.0 && !(cfg.pan.depth < b.depth))
    bin.at("pan_depth_mm", "")
        .fail("the pan lies below the bin's floor",
              "a value in (0, " + format_number(b.depth / kMm) + ") mm (bin.depth_mm)");

  // --- travel: where the tip starts, and the steady region along x
  const ConfigMap travel =
      root.map("travel", {"start_mm", "steady_start_mm", "steady_end_mm", "sample_spacing_mm"});
  const double len_mm = b.length / kMm;
  cfg.start_x = travel.number("start_mm", Range::any(), 0.1 * len_mm) * kMm;
  if (!(cfg.start_x >= 0.0 && cfg.start_x < b.length))
    travel.at("start_mm", "")
        .fail("the opener starts outside the bin",
              "a tip x within the bin, [0, " + format_number(len_mm) + ") mm");
  cfg.steady_start = travel.number("steady_start_mm", Range::any(), 0.4 * len_mm) * kMm;
  cfg.steady_end = travel.number("steady_end_mm", Range::any(), 0.85 * len_mm) * kMm;
  if (!(cfg.steady_start > cfg.start_x))
    travel.at("steady_start_mm", "")
        .fail("the steady region starts before the opener does",
              "a value > start_mm = " + format_number(cfg.start_x / kMm));
  if (!(cfg.steady_end > cfg.steady_start && cfg.steady_end < b.length))
    travel.at("steady_end_mm", "")
        .fail("the steady region must end after it starts and inside the bin",
              "a value in (" + format_number(cfg.steady_start / kMm) + ", " +
                  format_number(len_mm) + ") mm");
  cfg.sample_spacing = travel.number("sample_spacing_mm", Range::above(0.0), 10.0) * kMm;
  if (cfg.sample_spacing > cfg.steady_end - cfg.steady_start)
    travel.at("sample_spacing_mm", "")
        .fail("longer than the steady region",
              "at most " + format_number((cfg.steady_end - cfg.steady_start) / kMm) + " mm");

  const ConfigMap depth = root.map("depth", {"target_mm", "tolerance_mm"});
  cfg.target_depth = depth.number("target_mm", Range::above(0.0), 50.0) * kMm;
  cfg.depth_tolerance = depth.number("tolerance_mm", Range::above(0.0), 5.0) * kMm;
  const ConfigMap profile = root.map("profile", {"cell_mm"});
  cfg.profile_cell = profile.number("cell_mm", Range::above(0.0), 10.0) * kMm;

  const ConfigMap coupling = root.map("coupling", {"step_s", "dem_dt_s", "allow_unstable_dem_dt"});
  cfg.coupling_step = coupling.number("step_s", Range::open_closed(0.0, 1e-2), 1e-4);
  // A fixed DEM step instead of the automatic one (0): checked against the stable limit at
  // the run's start; above it only with allow_unstable_dem_dt (stress tests of the
  // instability diagnosis, as EDEM and LIGGGHTS let a user run a step they warn about).
  cfg.dem_dt = coupling.number("dem_dt_s", Range::closed(0.0, 1e-2), 0.0);
  cfg.allow_unstable_dem_dt = coupling.boolean("allow_unstable_dem_dt", false);

  {
    const ContactSection c = read_contact_section(root, "jkr");
    cfg.rolling_model = c.rolling_model;
    cfg.epsd_viscous_damping = c.epsd_viscous_damping;
    cfg.normal_model = c.normal_model;
    cfg.jkr_friction_load = c.jkr_friction_load;
  }
  {
    const InteractionSpec* self =
        cfg.material_set.interaction(b.particle_material, b.particle_material);
    const bool available = self != nullptr && self->bond.has_value();
    const ConfigMap bonds = root.map(
        "bonds",
        {"enabled", "disk_radius_ratio", "contact_radius_ratio", "base_contact_while_bonded"});
    if (bonds.boolean("enabled", available)) {
      require_bond_parameters(bonds, cfg.material_set, b.particle_material);
      cfg.bonds = read_bond_options(bonds);
    }
  }
  if (cfg.pan.strength_factor > 1.0 && !cfg.bonds)
    bin.at("pan_strength_factor", "")
        .fail("a plough pan strengthens bonds, and this run has none",
              "1 (off), or bonds.enabled: true with bond parameters for the clay pair");
  cfg.skin_fraction = root.map("neighbor", {"skin_fraction"})
                          .number("skin_fraction", Range::open_closed(0.0, 2.0), 0.3);

  const ConfigMap output = root.map(
      "output", {"series_interval_s", "snapshot_interval_s", "hdf5", "vtk", "csv", "plots"});
  cfg.output.series_interval = output.number("series_interval_s", Range::above(0.0), 0.002);
  cfg.output.snapshot_interval = output.number("snapshot_interval_s", Range::above(0.0), 0.02);
  cfg.output.hdf5 = output.boolean("hdf5", true);
  cfg.output.vtk = output.boolean("vtk", true);
  cfg.output.csv = output.boolean("csv", true);
  cfg.output.plots = output.boolean("plots", true);
  const ConfigMap checkpoint = root.map("checkpoint", {"interval_s", "wall_interval_s", "keep"});
  cfg.checkpoint.interval = checkpoint.number("interval_s", Range::at_least(0.0), 0.05);
  cfg.checkpoint.wall_interval = checkpoint.number("wall_interval_s", Range::at_least(0.0), 600.0);
  cfg.checkpoint.keep = static_cast<int>(checkpoint.integer("keep", 1, 1000, 2));

  // Checked last, after every key has been read, so the message can quote the model.
  (void)start_angle_for_clearance(cfg.model, cfg.start_clearance, path);

  std::vector<std::string> header = {
      "furrowsim resolved furrow scenario: every key used, defaults filled in, model and "
      "materials embedded",
      "source: " + path};
  if (!cfg.materials_path.empty()) header.push_back("materials from: " + cfg.materials_path);
  for (const auto& set : materials_set)
    header.push_back("materials_set " + set + " (applied above)");
  if (!cfg.model_path.empty()) header.push_back("model from: " + cfg.model_path);
  for (const auto& set : model_set) header.push_back("model_set " + set + " (applied above)");
  for (const auto& arg : reader.source().overrides.arguments()) header.push_back("--set " + arg);
  cfg.resolved_yaml = reader.resolved_yaml(header);
  return cfg;
}

}  // namespace furrow::scenarios
