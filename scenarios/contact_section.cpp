#include "scenarios/contact_section.h"

namespace furrow::scenarios {

std::string_view cohesion_implied_by(const MaterialSetSpec& set) {
  for (const InteractionSpec& in : set.interactions)
    if (in.surface_energy > 0.0) return "jkr";
  return "none";
}

ContactSection read_contact_section(const ConfigMap& root, std::string_view default_cohesion) {
  const ConfigMap contact = root.map(
      "contact", {"rolling_model", "epsd_viscous_damping", "cohesion", "jkr_friction_load"});
  ContactSection c;
  const std::string rolling =
      contact.choice("rolling_model", {"none", "standard", "epsd"}, "standard");
  c.rolling_model = rolling == "none"       ? RollingModel::kNone
                    : rolling == "standard" ? RollingModel::kStandard
                                            : RollingModel::kEpsd;
  c.epsd_viscous_damping = contact.number("epsd_viscous_damping", Range::closed(0.0, 1.0), 0.3);
  c.normal_model =
      contact.choice("cohesion", {"none", "jkr"}, std::string(default_cohesion)) == "jkr"
          ? dem::NormalModel::kJkr
          : dem::NormalModel::kHertz;
  c.jkr_friction_load =
      contact.choice("jkr_friction_load", {"repulsive", "net"}, "repulsive") == "net"
          ? dem::JkrFrictionLoad::kNet
          : dem::JkrFrictionLoad::kRepulsive;
  return c;
}

SettleConfig::Bonds read_bond_options(const ConfigMap& bonds) {
  SettleConfig::Bonds b;
  b.disk_radius_ratio = bonds.number("disk_radius_ratio", Range::open_closed(0.0, 10.0), 1.1);
  b.contact_radius_ratio = bonds.number("contact_radius_ratio", Range::closed(1.0, 2.0), 1.0);
  b.base_contact_while_bonded = bonds.boolean("base_contact_while_bonded", true);
  return b;
}

void require_bond_parameters(const ConfigMap& bonds, const MaterialSetSpec& set,
                             const std::string& material) {
  const InteractionSpec* self = set.interaction(material, material);
  if (self == nullptr || !self->bond)
    bonds.fail("bonds requested, but the material set gives no bond parameters for the pair [" +
                   material + ", " + material + "]",
               "interactions[...].bond {normal_stiffness_npm3, shear_stiffness_npm3, "
               "normal_strength_pa, shear_strength_pa} for that pair, or no bonds");
}

}  // namespace furrow::scenarios
