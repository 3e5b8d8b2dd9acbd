#include "scenarios/material_set.h"

namespace furrow::scenarios {

dem::MaterialTable make_material_table(const MaterialSetSpec& set, double rolling_damping) {
  dem::MaterialTable table;
  for (const MaterialSpec& m : set.materials)
    table.add({m.name, m.density, m.youngs_modulus, m.poisson, m.shear_modulus});
  for (const InteractionSpec& in : set.interactions)
    table.set_interaction(
        table.index_of(in.a), table.index_of(in.b),
        {in.static_friction, in.rolling_friction, in.restitution, in.surface_energy});
  table.finalize(rolling_damping);
  return table;
}

}  // namespace furrow::scenarios
