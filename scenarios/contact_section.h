// The contact and bond options every DEM scenario kind shares (settle, furrow, the
// calibration lab): the `contact` section (rolling model, its damping, cohesion) and the
// keys of a `bonds` section that say how bonds are made. Keys: docs/scenario-schema.md.
#pragma once

#include "dem/contact_law.h"
#include "dem/rolling_friction.h"
#include "scenarios/config_reader.h"
#include "scenarios/settle_config.h"

#include <string>
#include <string_view>

namespace furrow::scenarios {

/// The parsed `contact` section.
struct ContactSection {
  RollingModel rolling_model = RollingModel::kStandard;  ///< none | standard | epsd
  double epsd_viscous_damping = 0.3;                     ///< η_r of the type-C model, 1, [0, 1]
  dem::NormalModel normal_model = dem::NormalModel::kHertz;  ///< cohesion: none | jkr
  /// jkr_friction_load: repulsive (EDEM's description, default) | net (dem/jkr.h)
  dem::JkrFrictionLoad jkr_friction_load = dem::JkrFrictionLoad::kRepulsive;
};

/// "jkr" when any interaction of `set` has a surface energy > 0, else "none": the cohesion a
/// scenario gets when its `contact.cohesion` is absent and the kind has no opinion.
std::string_view cohesion_implied_by(const MaterialSetSpec& set);

/// Reads `root.contact` {rolling_model, epsd_viscous_damping, cohesion, jkr_friction_load};
/// `default_cohesion`
/// ("none" | "jkr") applies when `cohesion` is absent. Throws ConfigError.
ContactSection read_contact_section(const ConfigMap& root, std::string_view default_cohesion);

/// Reads the bond-making keys of a `bonds` map: disk_radius_ratio (λ, (0, 10], 1.1),
/// contact_radius_ratio ([1, 2], 1.0), base_contact_while_bonded (true). The map must allow
/// those keys; form_at is left 0 (the caller's own key, if it has one).
SettleConfig::Bonds read_bond_options(const ConfigMap& bonds);

/// Throws ConfigError at `bonds` (the section that asked for bonds) unless the pair
/// [material, material] of `set` has bond parameters.
void require_bond_parameters(const ConfigMap& bonds, const MaterialSetSpec& set,
                             const std::string& material);

}  // namespace furrow::scenarios
