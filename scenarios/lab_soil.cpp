#include "scenarios/lab_soil.h"

#include <algorithm>

namespace furrow::scenarios {

double LabSoilSpec::min_radius() const {
  double r = size_classes.at(0).radius;
  for (const SizeClass& c : size_classes) r = std::min(r, c.radius);
  return r * particle_scale;
}

double LabSoilSpec::max_radius() const {
  double r = 0.0;
  for (const SizeClass& c : size_classes) r = std::max(r, c.radius);
  return r * particle_scale;
}

std::vector<std::string_view> lab_root_keys(std::initializer_list<std::string_view> own) {
  std::vector<std::string_view> keys(kLabSoilKeys.begin(), kLabSoilKeys.end());
  keys.insert(keys.end(), own.begin(), own.end());
  return keys;
}

LabSoilSpec read_lab_soil(const ConfigMap& root, const std::string& path, double default_scale,
                          bool default_bonds) {
  LabSoilSpec s;
  s.seed = root.uint64("seed", 1);
  // materials_set: overrides of the material-set file, recorded empty since the embedded
  // set has them applied (as in the furrow scenario).
  std::vector<std::string> overrides;
  if (const auto ms = root.find("materials_set")) {
    for (const ConfigValue& v : ms->list(0)) overrides.push_back(v.string());
    ms->record(YAML::Node(YAML::NodeType::Sequence));
  }
  s.material_set = resolve_material_set(root, path, s.materials_path, overrides);
  s.materials_set = overrides;
  std::vector<std::string> names;
  for (const MaterialSpec& m : s.material_set.materials) names.push_back(m.name);

  const ConfigMap particles = root.map("particles", {"material", "particle_scale", "size_classes"});
  s.particle_material = particles.one_of("material", names, std::string("clay"));
  s.particle_scale =
      particles.number("particle_scale", Range::open_closed(0.0, 100.0), default_scale);
  s.size_classes =
      particles.has("size_classes") ? read_size_classes(particles) : study_size_classes();

  s.rayleigh_fraction = root.map("time", {"rayleigh_fraction"})
                            .number("rayleigh_fraction", Range::open_closed(0.0, 1.0), 0.2);
  s.contact = read_contact_section(root, cohesion_implied_by(s.material_set));

  const InteractionSpec* self =
      s.material_set.interaction(s.particle_material, s.particle_material);
  const bool available = self != nullptr && self->bond.has_value();
  const ConfigMap bonds = root.map("bonds", {"enabled", "disk_radius_ratio", "contact_radius_ratio",
                                             "base_contact_while_bonded"});
  if (bonds.boolean("enabled", default_bonds && available)) {
    require_bond_parameters(bonds, s.material_set, s.particle_material);
    s.bonds = read_bond_options(bonds);
  }
  s.skin_fraction = root.map("neighbor", {"skin_fraction"})
                        .number("skin_fraction", Range::open_closed(0.0, 2.0), 0.3);
  return s;
}

std::string lab_resolved_yaml(const ConfigReader& reader, const LabSoilSpec& soil,
                              std::string_view kind, const std::string& path) {
  std::vector<std::string> header = {"furrowsim resolved " + std::string(kind) +
                                         " scenario: every key used, defaults filled in, "
                                         "materials embedded",
                                     "source: " + path};
  if (!soil.materials_path.empty()) header.push_back("materials from: " + soil.materials_path);
  for (const std::string& set : soil.materials_set)
    header.push_back("materials_set " + set + " (applied above)");
  for (const auto& arg : reader.source().overrides.arguments()) header.push_back("--set " + arg);
  return reader.resolved_yaml(header);
}

SettleConfig lab_settle_base(const LabSoilSpec& soil, const std::string& source_path) {
  SettleConfig c;
  c.seed = soil.seed;
  c.material_set = soil.material_set;
  c.materials_path = soil.materials_path;
  c.rayleigh_fraction = soil.rayleigh_fraction;
  c.particle_material = soil.particle_material;
  c.radius_scale = soil.particle_scale;
  c.size_classes = soil.size_classes;
  c.rolling_model = soil.contact.rolling_model;
  c.epsd_viscous_damping = soil.contact.epsd_viscous_damping;
  c.normal_model = soil.contact.normal_model;
  c.jkr_friction_load = soil.contact.jkr_friction_load;
  c.skin_fraction = soil.skin_fraction;
  c.source_path = source_path;
  return c;
}

}  // namespace furrow::scenarios
