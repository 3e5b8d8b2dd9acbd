// From a parsed material-set file to the DEM's material table.
#pragma once

#include "dem/material.h"
#include "scenarios/settle_config.h"

namespace furrow::scenarios {

/// Builds and finalises the table; every pair the file lists is set. rolling_damping: η_r, 1.
dem::MaterialTable make_material_table(const MaterialSetSpec& set, double rolling_damping);

}  // namespace furrow::scenarios
