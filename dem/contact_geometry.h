// The kinematics of one contact, as every contact law sees it. Built by forces.cpp for
// particle–particle and particle–wall contacts alike: a wall is a partner of infinite
// radius and mass (1/R = 0, 1/m = 0, ω = its own angular velocity, usually zero).
#pragma once

#include "dem/particle_state.h"

namespace furrow::dem {

struct ContactGeometry {
  Vec3 normal;     ///< unit, from partner j towards particle i, world frame
  double overlap;  ///< δ = R_i + R_j − |x_i − x_j| (wall: R_i − signed distance), m; > 0 in
                   ///< contact; adhesive laws (jkr.h) also see δ < 0 down to their tear-off
  double r_eff;    ///< R* = (1/R_i + 1/R_j)⁻¹, m
  double m_eff;    ///< m* = (1/m_i + 1/m_j)⁻¹, kg
  Vec3 v_rel;      ///< velocity of i's surface point minus j's at the contact point, m/s
  Vec3 omega_i;    ///< ω_i, rad/s
  Vec3 omega_j;    ///< ω_j, rad/s (wall: 0)
  double arm_i;    ///< distance from i's centre to the contact point, m
  double arm_j;    ///< the same for j, m (wall: unused, 0)
  double inertia_i;  ///< I_i, kg·m² (type-C rolling)
  double inertia_j;  ///< I_j, kg·m²; +∞ for a wall
  double dt;         ///< time step, s (incremental laws)
};

/// What a contact law returns for one contact: the force on i (j feels −force) and the
/// torques on i and j about their centres (not opposite in general: lever arms and
/// rolling torques differ).
struct ContactResult {
  Vec3 force = Vec3::Zero();     ///< N, on i
  Vec3 torque_i = Vec3::Zero();  ///< N·m, on i
  Vec3 torque_j = Vec3::Zero();  ///< N·m, on j
  double normal_force = 0.0;     ///< signed normal force, N (> 0 repulsive); diagnostics
  bool touching = false;         ///< false: not in contact (an adhesive law's pair let go)
};

/// Rotates a stored tangential vector into the current tangent plane, keeping its length
/// (the contact frame turns with the particles; without this the spring would gain a
/// normal component).
inline Vec3 project_to_tangent_plane(const Vec3& v, const Vec3& n) {
  const double len2 = v.squaredNorm();
  if (len2 == 0.0) return v;
  Vec3 p = v - v.dot(n) * n;
  const double plen2 = p.squaredNorm();
  if (plen2 == 0.0) return Vec3::Zero();
  return p * std::sqrt(len2 / plen2);
}

}  // namespace furrow::dem
