// The force stage: contact forces from the register, plus gravity, into state.force and
// state.torque. One instantiation per contact-law composition.
//
// Two passes, both parallel over particles with no shared writes:
//   1. each particle i evaluates the pairs in its own row, its wall candidates and its mesh
//      contacts (mesh_forces.h), stores
//      each pair's force and j-torque, and writes its own partial sum;
//   2. each particle j adds the reactions of its incoming pairs, in pair order.
// Every particle's sum thus has a fixed order, whatever the number of threads.
#pragma once

#include "dem/bond_set.h"
#include "dem/contact_law.h"
#include "dem/contact_register.h"
#include "dem/domain.h"
#include "dem/material.h"
#include "dem/mesh_forces.h"

#include <limits>

namespace furrow::dem {

struct ForceSettings {
  Vec3 gravity = Vec3(0, 0, -9.81);  ///< m/s², world frame (a slope tilts it)
  double dt = 0.0;                   ///< s
  /// How far beyond touch a contact can persist, m: the adhesive law's largest tear-off gap
  /// over the run's material pairs and radii (0 for non-adhesive laws). Pairs, walls and
  /// meshes within it are handed to the law, which decides whether they touch.
  double reach = 0.0;
};

/// SkipBonded: pairs sharing an intact bond of `bonds` get no base contact (the solver's
/// base_contact_while_bonded = false). With `bonds` and advance_bonds, the bonds are
/// advanced over this step in the same two passes (bond_set.h: each particle updates the
/// bonds it owns in pass 1, gathers the others' in pass 2); the caller then records the
/// breaks (BondSet::finish_step). `bonds` may be null.
template <class Law, bool SkipBonded = false>
void compute_forces(const ForceSettings& fs, const MaterialTable& materials,
                    const std::vector<Plane>& walls, const MeshScene& meshes, const Domain& domain,
                    ContactRegister<typename Law::History>& reg,
                    MeshRegister<typename Law::History>& mesh_reg, ParticleState& s,
                    BondSet* bonds = nullptr, bool advance_bonds = false) {
  const bool with_meshes = !mesh_reg.empty();
  const std::size_t n = s.size();
  constexpr double kInf = std::numeric_limits<double>::infinity();
  const double reach = Law::kAdhesive ? fs.reach : 0.0;

  const bool with_bonds = bonds != nullptr && advance_bonds && bonds->size() > 0;
  // create() and reorder() leave the bonds sorted by endpoint: the owned ranges are valid.
  if (with_bonds) bonds->check_state_size(s, "compute_forces");
  int stale = 0;

#pragma omp parallel for schedule(static) reduction(| : stale)
  for (std::size_t i = 0; i < n; ++i) {
    const Vec3 xi = s.position[i];
    const Vec3 vi = s.velocity[i];
    const Vec3 wi = s.angular_velocity[i];
    const double ri = s.radius[i];
    const double inv_mi = s.inv_mass[i];
    const double ii = 1.0 / s.inv_inertia[i];
    const std::uint16_t mat_i = s.material[i];
    Vec3 f = s.mass[i] * fs.gravity;
    Vec3 t = Vec3::Zero();

    for (std::uint32_t k = reg.row_start[i]; k < reg.row_start[i + 1]; ++k) {
      const std::uint32_t j = reg.partner[k];
      const Vec3 dx = domain.minimum_image(xi - s.position[j]);
      const double rsum = ri + s.radius[j];
      const double dist2 = dx.squaredNorm();
      const double cut = rsum + reach;
      bool skip = dist2 >= cut * cut;
      if constexpr (SkipBonded) skip = skip || bonds->bonded(static_cast<std::uint32_t>(i), j);
      if (skip) {
        reg.history[k] = {};
        reg.pair_force[k].setZero();
        reg.pair_torque_j[k].setZero();
        continue;
      }
      const double dist = std::sqrt(dist2);
      ContactGeometry g;
      g.normal = dx / dist;
      g.overlap = rsum - dist;
      const double rj = s.radius[j];
      g.r_eff = ri * rj / rsum;
      g.m_eff = 1.0 / (inv_mi + s.inv_mass[j]);
      g.arm_i = ri - 0.5 * g.overlap;
      g.arm_j = rj - 0.5 * g.overlap;
      g.omega_i = wi;
      g.omega_j = s.angular_velocity[j];
      g.v_rel = vi - s.velocity[j] - (g.arm_i * wi + g.arm_j * g.omega_j).cross(g.normal);
      g.inertia_i = ii;
      g.inertia_j = 1.0 / s.inv_inertia[j];
      g.dt = fs.dt;
      const ContactResult r = Law::compute(materials.pair(mat_i, s.material[j]), g, reg.history[k]);
      // A pair that does not touch returns zeros (and its law reset its history).
      f += r.force;
      t += r.torque_i;
      reg.pair_force[k] = r.force;
      reg.pair_torque_j[k] = r.torque_j;
    }

    for (std::uint32_t k = reg.wall_start[i]; k < reg.wall_start[i + 1]; ++k) {
      const Plane& w = walls[reg.wall_index[k]];
      const double dist = w.distance(xi);
      if (dist >= ri + reach) {
        reg.wall_history[k] = {};
        reg.wall_force[k].setZero();
        continue;
      }
      ContactGeometry g;
      g.normal = w.normal;
      g.overlap = ri - dist;
      g.r_eff = ri;  // wall: 1/R_j = 0
      g.m_eff = s.mass[i];
      g.arm_i = ri - 0.5 * g.overlap;
      g.arm_j = 0.0;
      g.omega_i = wi;
      g.omega_j = Vec3::Zero();
      g.v_rel = vi - w.velocity - g.arm_i * wi.cross(g.normal);
      g.inertia_i = ii;
      g.inertia_j = kInf;
      g.dt = fs.dt;
      const ContactResult r =
          Law::compute(materials.pair(mat_i, w.material), g, reg.wall_history[k]);
      f += r.force;
      t += r.torque_i;
      reg.wall_force[k] = r.force;
    }
    if (with_meshes)
      particle_mesh_contacts<Law>(i, s, materials, meshes, fs.dt, reach, mesh_reg, f, t);
    if (with_bonds)
      stale |= bonds->owner_forces(static_cast<std::uint32_t>(i), s, domain, fs.dt, f, t);
    s.force[i] = f;
    s.torque[i] = t;
  }

#pragma omp parallel for schedule(static)
  for (std::size_t j = 0; j < n; ++j) {
    Vec3 f = s.force[j];
    Vec3 t = s.torque[j];
    for (std::uint32_t m = reg.in_start[j]; m < reg.in_start[j + 1]; ++m) {
      const std::uint32_t k = reg.incoming[m];
      f -= reg.pair_force[k];
      t += reg.pair_torque_j[k];
    }
    if (with_bonds) bonds->partner_forces(static_cast<std::uint32_t>(j), f, t);
    s.force[j] = f;
    s.torque[j] = t;
  }
  if (stale != 0) BondSet::throw_stale();
}

}  // namespace furrow::dem
