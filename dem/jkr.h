// JKR adhesion as a normal-force part (EDEM "Hertz–Mindlin with JKR", version 2).
//
// With a the contact radius, γ the surface energy (J/m²), E* and R* as for Hertz:
//   F(a) = 4E*a³/(3R*) − 4√(πγE*a³),   δ(a) = a²/R* − √(4πγa/E*).
// This is EDEM's (and LAMMPS' `jkr`) form; γ is the surface energy of EDEM's input, the work
// of adhesion being 2γ. Some codes (Lethe) write √(2πγa/E*), i.e. their γ is our 2γ: halve
// such a value before using it here. Characteristic points of this law (tests/dem/test_jkr.cpp
// checks each against the simulated curve):
//   first touch   δ = 0:    F = −(8/3)πγR*   (a₀ = (4πγR*²/E*)^{1/3})
//   force minimum           F = −3πγR*       at δ = −a²/(3R*), a = (9πγR*²/(4E*))^{1/3}
//                           (the load-controlled pull-off force)
//   tear-off      δ_c = −(27π²γ²R*/(16E*²))^{1/3}: F = −(5/3)πγR*, a_c = (πγR*²/(4E*))^{1/3}
//                           (displacement control: where dδ/da = 0 and the contact snaps off)
// The study (its eq. 14) and EDEM's help quote −(3/2)πγR* as the pull-off force; no point of
// this F(a) has that value (the minimum is twice it). We keep EDEM's F(a) and δ(a), which is
// what EDEM integrates, so a γ calibrated in EDEM reproduces EDEM's forces; the −(3/2)πγR*
// figure is a documentation error, not a different law (docs/dem-physics.md#jkr).
//
// Version-2 hysteresis (History::touching): no force while approaching (δ ≤ 0, not touching);
// at first touch (δ > 0) the force jumps onto the curve, F(0) = −(8/3)πγR*; it follows the
// curve on loading and unloading and into negative overlap until δ < δ_c, where the pair lets
// go and is free until it touches again. EDEM does not document its tear-off rule; δ_c is the
// classical displacement-controlled one (LAMMPS uses a smaller gap, where F = −3πγR*; we
// follow the physics of a rigid-displacement pull).
//
// Damping and the limits: the Hertz damping of hertz_mindlin.h with the JKR tangent
// stiffness S_n = 2E*a (also for δ < 0, where √(R*δ) does not exist; LAMMPS does the same).
// Coulomb friction and rolling resistance are limited by the repulsive part of the normal
// force, F_H = 4E*a³/(3R*) plus the damping, clamped at 0 — EDEM's description. The
// alternative, Thornton's |F + 2·3πγR*|, lets friction grow with the adhesion itself; we keep
// EDEM's so that friction coefficients calibrated in EDEM (the study's) mean the same here.
// A run may instead limit them by the net normal force (elastic + adhesive + damping,
// clamped at 0; JkrFrictionLoad::kNet): a ball resting on a plate then resists rolling with
// μ_r m g R as without cohesion, which is what the study's rolling runs on 65Mn imply
// (docs/dem-physics.md#jkr). With γ = 0 every term reduces exactly to Hertz–Mindlin.
#pragma once

#include "dem/contact_geometry.h"
#include "dem/hertz_mindlin.h"
#include "dem/material.h"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace furrow::dem {

/// The JKR contact radius a (m) on the stable branch for an overlap δ (m, may be negative),
/// with R* (m), E* (Pa), γ (J/m²). Defined for δ ≥ δ_c (jkr_tear_off_overlap); below it the
/// tear-off radius a_c is returned. Never NaN for finite inputs with R*, E* > 0, γ ≥ 0.
///
/// In units a₀ = (4πγR*²/E*)^{1/3} and a₀²/R*, with y² = a/a₀ and d = δR*/a₀², the relation
/// δ(a) becomes the depressed quartic y⁴ − y − d = 0, whose largest real root is wanted. It is
/// solved in closed form (Ferrari; its resolvent cubic m³ + dm − 1/8 = 0 has one real root
/// exactly when d > d_c = −(27/256)^{1/3}, i.e. δ > δ_c) and polished by Newton steps on the
/// quartic (convex, so the step from the right never overshoots); for d > 10⁴ the asymptotic
/// root y = d^{1/4} + d^{−1/2}/4 replaces the closed form, whose cubic root then loses digits.
double jkr_contact_radius(double delta, double r_eff, double e_star, double gamma);

/// Overlap at which a JKR contact tears off, m (< 0): δ_c = −(27π²γ²R*/(16E*²))^{1/3}.
inline double jkr_tear_off_overlap(double r_eff, double e_star, double gamma) {
  constexpr double kPi2 = std::numbers::pi * std::numbers::pi;
  return -std::cbrt(27.0 * kPi2 * gamma * gamma * r_eff / (16.0 * e_star * e_star));
}

/// The undamped JKR force for contact radius a, N (> 0 repulsive).
inline double jkr_elastic_force(double a, double r_eff, double e_star, double gamma) {
  return 4.0 * e_star * a * a * a / (3.0 * r_eff) -
         4.0 * std::sqrt(std::numbers::pi * gamma * e_star * a * a * a);
}

/// Which normal force limits Coulomb friction and rolling resistance of a JKR contact
/// (chosen once per run: SolverSettings::jkr_friction_load).
enum class JkrFrictionLoad : std::uint8_t {
  kRepulsive,  ///< the repulsive (Hertzian) part 4E*a³/(3R*) + damping, ≥ 0 (default)
  kNet,        ///< the net normal force, elastic + adhesive + damping, ≥ 0
};

/// JKR normal force with EDEM's damping. History: whether the pair is touching (V2), and
/// the contact's JKR scale and last contact radius, for a warm-started solve.
///
/// Per step, in the units of jkr_contact_radius (a = a₀y², δ = (a₀²/R*) d, y⁴ − y − d = 0):
/// Newton from the last step's y, which changes little in a step, converges in one or two
/// iterations; the closed form takes over where Newton would be slow (near tear-off, where
/// the root is double) or has not converged. In these units the force needs no root at all:
/// with a₀³ = 4πγR*²/E*, F = πγR* (16/3 y⁶ − 8 y³), and S_n = 2E*a₀y².
template <JkrFrictionLoad Load>
struct JkrNormalPart {
  static constexpr bool kAdhesive = true;
  struct History {
    double a0 = 0.0;        ///< a₀ = (4πγR*²/E*)^{1/3}, m; set at first touch (R* is fixed)
    double y = 1.0;         ///< √(a/a₀) of the last step, 1
    bool touching = false;  ///< on the JKR curve since first touch, until tear-off
    template <class Self, class V>
    static void state_fields(Self& h, V& v) {
      v("a0", h.a0);
      v("y", h.y);
      v("touching", h.touching);
    }
  };
  struct Output {
    double force;           ///< total normal force on i along n, N (> 0 repulsive)
    double stiffness;       ///< S_n = 2E*a, N/m
    double contact_radius;  ///< a, m
    double limit_force;     ///< per Load: repulsive part or net force, + damping, ≥ 0, N
    bool touching;          ///< false: no contact, every output is 0
  };
  /// How far beyond touch (|δ_c|, m) a pair of R* = r_eff can still be in contact.
  static double reach(const PairParams& p, double r_eff) {
    return p.surface_energy > 0.0 ? -jkr_tear_off_overlap(r_eff, p.e_star, p.surface_energy) : 0.0;
  }
  static Output compute(const PairParams& p, const ContactGeometry& g, History& h) {
    constexpr double kDc = -0.47247039570001;  // tear-off d = −(27/256)^{1/3}
    constexpr double kYc = 0.62996052494744;   // tear-off y = 4^{−1/3}
    const double gamma = p.surface_energy;
    if (!h.touching) {
      if (!(g.overlap > 0.0)) return {0.0, 0.0, 0.0, 0.0, false};  // approach: no attraction
      h.touching = true;
      h.y = 1.0;  // δ = 0
    }
    // Once per contact (R* and the pair are fixed); also for a history made elsewhere.
    // A JKR scale below 10⁻⁹ R* (γ ≲ 10⁻²⁰ J/m² for clay) is Hertz to every digit, and its
    // y⁶ would overflow: such a pair takes the Hertz branch.
    if (gamma > 0.0 && !(h.a0 > 0.0)) {
      const double a0 = std::cbrt(4.0 * std::numbers::pi * gamma * g.r_eff * g.r_eff / p.e_star);
      if (a0 > 1e-9 * g.r_eff) h.a0 = a0;
    }
    const double vn = g.v_rel.dot(g.normal);
    double a, elastic, hertz;
    if (h.a0 > 0.0) {
      const double d = g.overlap * g.r_eff / (h.a0 * h.a0);
      if (d < kDc) {
        h = History{};  // torn off: free until the next touch
        return {0.0, 0.0, 0.0, 0.0, false};
      }
      double y = h.y;
      bool converged = false;
      for (int it = 0; it < 6; ++it) {
        const double y3 = y * y * y;
        const double dh = 4.0 * y3 - 1.0;
        if (!(dh > 0.5)) break;  // near tear-off (4y³ → 1): the closed form is better there
        const double step = (y3 * y - y - d) / dh;
        y -= step;
        // Quadratic convergence: after a step of s the error is ~ s²·h''/(2h') < 1e-16 y.
        if (std::abs(step) <= 1e-8 * y) {
          converged = true;
          break;
        }
      }
      if (!converged || !(y >= kYc))
        y = std::sqrt(jkr_contact_radius(g.overlap, g.r_eff, p.e_star, gamma) / h.a0);
      h.y = y;
      const double y3 = y * y * y;
      const double scale = std::numbers::pi * gamma * g.r_eff;
      hertz = scale * (16.0 / 3.0) * y3 * y3;
      elastic = hertz - scale * 8.0 * y3;
      a = h.a0 * y * y;
    } else {  // γ = 0 for this pair: Hertz
      if (!(g.overlap > 0.0)) {
        h = History{};
        return {0.0, 0.0, 0.0, 0.0, false};
      }
      a = std::sqrt(g.r_eff * g.overlap);
      hertz = elastic = 4.0 / 3.0 * p.e_star * a * g.overlap;
    }
    const double sn = 2.0 * p.e_star * a;
    const double damping = kTwoSqrtFiveSixths * p.beta * std::sqrt(sn * g.m_eff) * vn;
    const double load = Load == JkrFrictionLoad::kNet ? elastic : hertz;
    return {elastic + damping, sn, a, std::max(load + damping, 0.0), true};
  }
};

/// EDEM's composition: friction and rolling limited by the repulsive part.
using JkrNormal = JkrNormalPart<JkrFrictionLoad::kRepulsive>;
/// Friction and rolling limited by the net normal force.
using JkrNormalNetLoad = JkrNormalPart<JkrFrictionLoad::kNet>;

}  // namespace furrow::dem
