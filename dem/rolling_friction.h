// Rolling friction models, EDEM's two forms. Each returns the rolling torques on i and j.
#pragma once

#include "dem/contact_geometry.h"
#include "dem/material.h"

#include <cmath>
#include <cstdint>

namespace furrow::dem {

/// Which rolling model a run uses (chosen once, at solver construction).
enum class RollingModel : std::uint8_t {
  kNone,      ///< no rolling resistance
  kStandard,  ///< EDEM standard, constant directional torque (type A): RollingStandard
  kEpsd,      ///< elastic–plastic spring–dashpot (type C): RollingEpsd
};

/// No rolling resistance.
struct RollingNone {
  struct History {
    template <class Self, class V>
    static void state_fields(Self&, V&) {}  // nothing to save (dem/state_archive.h)
  };
  static void compute(const PairParams&, const ContactGeometry&, double, double, History&, Vec3&,
                      Vec3&) {}
};

/// EDEM "standard" rolling friction (type A, constant directional torque):
///   τ_i = −μ_r F_n R_i ω̂_i,  τ_j = −μ_r F_n R_j ω̂_j,
/// with R the distance from each centre to the contact point and ω̂ the unit angular
/// velocity of that particle itself (not the relative one; EDEM help "Rolling Friction").
/// F_n is the normal force clamped at 0. A wall partner gets no torque. The torque does
/// not vanish as ω → 0 (the model's known chatter: ω dithers around 0 with amplitude
/// ~ τ dt / I, which is what EDEM does too).
struct RollingStandard {
  struct History {
    template <class Self, class V>
    static void state_fields(Self&, V&) {}  // nothing to save (dem/state_archive.h)
  };
  static void compute(const PairParams& p, const ContactGeometry& g, double normal_limit_force,
                      double /*normal_stiffness*/, History&, Vec3& torque_i, Vec3& torque_j) {
    const double m = p.rolling_friction * normal_limit_force;
    const double wi = g.omega_i.norm();
    if (wi > 0.0) torque_i -= (m * g.arm_i / wi) * g.omega_i;
    const double wj = g.omega_j.norm();
    if (wj > 0.0 && g.arm_j > 0.0) torque_j -= (m * g.arm_j / wj) * g.omega_j;
  }
};

/// Elastic–plastic spring–dashpot rolling resistance (type C; Ai, Chen, Rotter & Ooi 2011,
/// Powder Technol. 206:269, their model C; LIGGGHTS "epsd"):
///   ω_r = tangential part of (ω_i − ω_j);  M^k ← M^k − k_r ω_r dt,  k_r = 2.25 S_n μ_r² R*²,
///   |M^k| ≤ μ_r R* F_n (full mobilisation: the spring slips);
///   M^d = −η_r 2√(I_r k_r) ω_r while not at the cap, 0 at it;
///   I_r = [1/(I_i + m_i R_i²) + 1/(I_j + m_j R_j²)]⁻¹ = [1/(1.4 m_i R_i²) + …]⁻¹.
/// k_n is taken as the Hertz tangent stiffness S_n (Ai et al. use a linear k_n; EDEM's
/// choice is undocumented). The torque on i is M = M^k + M^d, on j −M.
struct RollingEpsd {
  struct History {
    Vec3 spring_torque = Vec3::Zero();  ///< M^k, N·m, in the current tangent plane
    template <class Self, class V>
    static void state_fields(Self& h, V& v) {
      v("spring_torque", h.spring_torque);
    }
  };
  static void compute(const PairParams& p, const ContactGeometry& g, double normal_limit_force,
                      double normal_stiffness, History& h, Vec3& torque_i, Vec3& torque_j) {
    const Vec3& n = g.normal;
    const Vec3 w = g.omega_i - g.omega_j;
    const Vec3 wr = w - w.dot(n) * n;
    const double kr =
        2.25 * normal_stiffness * p.rolling_friction * p.rolling_friction * g.r_eff * g.r_eff;
    h.spring_torque = project_to_tangent_plane(h.spring_torque, n) - kr * g.dt * wr;
    const double limit = p.rolling_friction * g.r_eff * normal_limit_force;
    const double mk2 = h.spring_torque.squaredNorm();
    Vec3 m = h.spring_torque;
    if (mk2 > limit * limit) {
      h.spring_torque *= limit / std::sqrt(mk2);
      m = h.spring_torque;
    } else {
      // Rolling inertia of the pair about the contact point: I + m R² = 1.4 m R² per sphere.
      const double inv_i = 1.0 / (g.inertia_i * 3.5) + 1.0 / (g.inertia_j * 3.5);
      const double ir = 1.0 / inv_i;
      m -= p.rolling_damping * 2.0 * std::sqrt(ir * kr) * wr;
    }
    torque_i += m;
    torque_j -= m;
  }
};

}  // namespace furrow::dem
