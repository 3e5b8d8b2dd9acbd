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

dem::BondSettings make_bond_settings(const MaterialSetSpec& set, double disk_radius_ratio,
                                     double contact_radius_ratio) {
  dem::BondSettings b;
  b.disk_radius_ratio = disk_radius_ratio;
  b.contact_radius_ratio = contact_radius_ratio;
  const std::size_t n = set.materials.size();
  b.material_count = n;
  b.pairs.assign(n * n, dem::BondPairSettings{});
  for (const InteractionSpec& in : set.interactions) {
    if (!in.bond) continue;
    const auto ia = static_cast<std::size_t>(set.index_of(in.a));
    const auto ib = static_cast<std::size_t>(set.index_of(in.b));
    dem::BondPairSettings p;
    p.enabled = true;
    p.normal_stiffness = in.bond->normal_stiffness;
    p.shear_stiffness = in.bond->shear_stiffness;
    p.normal_strength = in.bond->normal_strength;
    p.shear_strength = in.bond->shear_strength;
    p.damping_ratio = in.bond->damping_ratio;
    b.pairs[ia * n + ib] = b.pairs[ib * n + ia] = p;
  }
  return b;
}

}  // namespace furrow::scenarios
