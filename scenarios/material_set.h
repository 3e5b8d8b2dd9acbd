// From a parsed material-set file to the DEM's material table.
#pragma once

#include "dem/bond_set.h"
#include "dem/material.h"
#include "scenarios/settle_config.h"

namespace furrow::scenarios {

/// Builds and finalises the table; every pair the file lists is set. rolling_damping: η_r, 1.
dem::MaterialTable make_material_table(const MaterialSetSpec& set, double rolling_damping);

/// The bond table of the set (pairs with a `bond` entry are enabled), indexed like the
/// material table make_material_table builds; λ and the formation ratio from the scenario.
dem::BondSettings make_bond_settings(const MaterialSetSpec& set, double disk_radius_ratio,
                                     double contact_radius_ratio);

}  // namespace furrow::scenarios
