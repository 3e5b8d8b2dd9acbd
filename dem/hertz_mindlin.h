// Hertz–Mindlin (no slip), as EDEM defines it.
//
// Normal (Hertz with EDEM's damping):
//   F_n = 4/3 E* √R* δ^{3/2},  S_n = 2 E* √(R* δ)  (tangent stiffness dF_n/dδ)
//   F_n^d = 2 √(5/6) β √(S_n m*) v_n,  v_n = v_rel·n (< 0 approaching), β ≤ 0,
// so the damping opposes the relative normal velocity; β = ln e/√(ln²e + π²). With this
// δ^{1/4}-scaled damping the rebound restitution equals e exactly at every impact speed
// (the dimensionless impact depends on β alone; tests/dem/test_chung_ooi.cpp checks it
// against an independent RK4 solve). Peers that measure another e (RESULTS.md: LIGGGHTS
// 0.334 for 0.355) differ in their damping form, not in this law. The total normal force may turn
// slightly attractive near the end of an impact (EDEM does not clamp it); only the limits below use
// max(F_n, 0).
//
// Tangential (Mindlin no-slip):
//   S_t = 8 G* √(R* δ);  δ_t += v_t dt (after turning the stored δ_t into the current
//   tangent plane);  F_t = −S_t δ_t + 2 √(5/6) β √(S_t m*) v_t;  |F_t| ≤ μ_s F_n.
// Choices EDEM leaves open (contact-models.md): the Coulomb cap applies to the total
// tangential force, spring plus damping, with F_n the total normal force clamped at 0.
// In gross sliding the tangential impulse is then μ·∫max(F_n,0)dt — exactly μ times the
// normal impulse for e = 1, and k = ∫max(F_n,0)dt/∫F_n dt times that (k = 1.034 at e = 0.5,
// 1.14 at e = 0.1) when the damped force turns attractive before separation; the
// rigid-body closed forms of Chung & Ooi hold with that factor (tests/dem). On sliding, the spring
// is reset to δ_t = −F_t/S_t (the force stays on the cone, the damping is dropped) — the usual
// choice (LIGGGHTS, LAMMPS). Sources: EDEM Creator help "Hertz-Mindlin (no slip)"; Mindlin &
// Deresiewicz (1953); Tsuji et al. (1992) for the δ^{1/4} damping form.
#pragma once

#include "dem/contact_geometry.h"
#include "dem/material.h"

#include <algorithm>
#include <cmath>

namespace furrow::dem {

inline constexpr double kTwoSqrtFiveSixths = 1.8257418583505538;  // 2√(5/6)

/// Hertz normal force with EDEM damping. No history; called only with δ > 0.
struct HertzNormal {
  static constexpr bool kAdhesive = false;
  struct History {
    template <class Self, class V>
    static void state_fields(Self&, V&) {}  // nothing to save (dem/state_archive.h)
  };
  struct Output {
    double force;           ///< total normal force on i along n, N (> 0 repulsive)
    double stiffness;       ///< S_n, N/m
    double contact_radius;  ///< a = √(R* δ), m
    double limit_force;     ///< max(F_n, 0), N: what friction and rolling resistance scale with
    bool touching;          ///< always true (the caller passes only overlapping pairs)
  };
  /// Reach beyond touch, m: none.
  static double reach(const PairParams&, double) { return 0.0; }
  static Output compute(const PairParams& p, const ContactGeometry& g, History&) {
    const double a = std::sqrt(g.r_eff * g.overlap);
    const double sn = 2.0 * p.e_star * a;
    const double elastic = 4.0 / 3.0 * p.e_star * a * g.overlap;  // 4/3 E* √R* δ^{3/2}
    const double vn = g.v_rel.dot(g.normal);
    const double damping = kTwoSqrtFiveSixths * p.beta * std::sqrt(sn * g.m_eff) * vn;
    const double force = elastic + damping;
    return {force, sn, a, std::max(force, 0.0), true};
  }
};

/// Mindlin no-slip tangential spring with Coulomb cap. History: the tangential spring.
struct MindlinTangential {
  struct History {
    Vec3 displacement = Vec3::Zero();  ///< δ_t, m, in the current tangent plane
    template <class Self, class V>
    static void state_fields(Self& h, V& v) {
      v("displacement", h.displacement);
    }
  };
  /// Returns the tangential force on i. normal_limit_force: max(F_n, 0), N.
  static Vec3 compute(const PairParams& p, const ContactGeometry& g, double contact_radius,
                      double normal_limit_force, History& h) {
    const Vec3& n = g.normal;
    const Vec3 vt = g.v_rel - g.v_rel.dot(n) * n;
    h.displacement = project_to_tangent_plane(h.displacement, n) + vt * g.dt;
    const double st = 8.0 * p.g_star * contact_radius;
    const Vec3 spring = -st * h.displacement;
    const Vec3 damping = kTwoSqrtFiveSixths * p.beta * std::sqrt(st * g.m_eff) * vt;
    Vec3 ft = spring + damping;
    const double limit = p.static_friction * normal_limit_force;
    const double ft2 = ft.squaredNorm();
    if (ft2 > limit * limit) {
      // Gross sliding: force on the Coulomb cone, spring consistent with it.
      ft *= limit / std::sqrt(ft2);
      h.displacement = st > 0.0 ? Vec3(-ft / st) : Vec3::Zero();
    }
    return ft;
  }
};

}  // namespace furrow::dem
