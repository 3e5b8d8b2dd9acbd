// The parallel bond between two particles (Potyondy & Cundall 2004, Int. J. Rock Mech.
// Min. Sci. 41:1329; EDEM "Bonding V2"), as a contact law: a cylinder of cement of radius
// R_b glued across the contact, acting in addition to the base contact model until it
// breaks. Sources and where they disagree: /work/shared/reference/contact-models.md, "Bonds".
//
// Disk: R_b = λ min(R_i, R_j); A = πR_b²; I = πR_b⁴/4; J = πR_b⁴/2.
// Incremental, from zero at creation (the bond is unstressed in whatever configuration it
// formed, overlapping or not):
//   ΔF_n = −S_n A v_n dt          (v_n = v_rel·n > 0 separating, so F_n < 0 is tension)
//   ΔF_t = −S_t A v_t dt          (v_t the tangential part of v_rel)
//   ΔM_n = −S_t J (ω_rel·n) dt    (twist, ω_rel = ω_i − ω_j)
//   ΔM_t = −S_n I ω_rel,t dt      (bending; I = J/2)
// The study prints S_n in the twist term; S_t J is the standard form (clay-furrow-study.md).
//
// Breakage, checked after the increment, on the elastic parts only:
//   σ = −F_n/A + |M_t| R_b/I ≥ σ_c   (tension plus bending: tension-bending mode), or
//   τ = |F_t|/A + |M_n| R_b/J ≥ τ_c   (shear plus twist: shear-twist mode).
// σ is the largest tensile stress on the disk's rim, as in Potyondy–Cundall: a compressive
// F_n lowers it, so compression alone never breaks a bond (the disk is assumed to crush no
// more than the grains do). An open LIGGGHTS bond fork uses |F_n| instead, so its bonds also
// break in compression; we follow Potyondy–Cundall and EDEM's V2 description. The reference
// writes "exceeds"; we break at equality too (≥), which differs only on a set of measure zero.
// A broken bond exerts no force from the step it breaks on.
//
// Optional damping (our choice: EDEM V2 does not document bond damping; off by default):
// dashpots in parallel with each spring, F_d = −2ζ√(m* k) v with k = S_n A (normal) or S_t A
// (shear), and M_d = −2ζ√(I* k_rot) ω_rel with k_rot = S_t J (twist) or S_n I (bending),
// I* = (1/I_i + 1/I_j)⁻¹. ζ is then the damping ratio of each mode of a pair whose other
// modes are held. Damping is not stored in the history and does not count towards breakage.
//
// Signs (n from j to i, contact point c = x_i − arm_i n = x_j + arm_j n):
//   force on i   F = (F_n + F_n^d) n + F_t + F_t^d, force on j −F;
//   torque on i  −arm_i n × (F_t + F_t^d) + M,   M = (M_n + M_n^d) n + M_t + M_t^d;
//   torque on j  −arm_j n × (F_t + F_t^d) − M.
// The tangential force acts at c: on i, (c − x_i) × F_t = −arm_i n × F_t; on j,
// (c − x_j) × (−F_t) = arm_j n × (−F_t) (as in contact_law.h). The moment M is a couple the
// disk exerts on i; j feels −M. Total angular momentum is conserved: (x_i − x_j) × F_t =
// (arm_i + arm_j) n × F_t cancels the two lever torques.
#pragma once

#include "dem/contact_geometry.h"

#include <cmath>
#include <cstdint>
#include <numbers>

namespace furrow::dem {

/// Why a bond broke.
enum class BondBreakMode : std::uint8_t {
  kNone,            ///< intact
  kTensionBending,  ///< σ = −F_n/A + |M_t| R_b/I reached σ_c
  kShearTwist,      ///< τ = |F_t|/A + |M_n| R_b/J reached τ_c
};

/// Turns v by the minimal rotation taking unit `from` to unit `to` (Rodrigues, with the axis
/// from × to left unnormalised: v' = c v + a × v + (a·v) a/(1 + c), c = from·to). An
/// antiparallel pair (c ≈ −1: the bond axis flipped within a step, which no physical motion
/// does) has no unique rotation; v is then only projected onto the plane normal to `to`.
inline Vec3 rotate_between(const Vec3& v, const Vec3& from, const Vec3& to) {
  const double c = from.dot(to);
  if (1.0 + c < 1e-12) return project_to_tangent_plane(v, to);
  const Vec3 a = from.cross(to);
  return c * v + a.cross(v) + (a.dot(v) / (1.0 + c)) * a;
}

/// Turns v about the unit axis n (right-handed) by the angle whose cosine and sine are c, s.
inline Vec3 rotate_about(const Vec3& v, const Vec3& n, double c, double s) {
  return c * v + s * n.cross(v) + ((1.0 - c) * n.dot(v)) * n;
}

struct BondLaw {
  /// Per bond, fixed at creation.
  struct Params {
    double normal_stiffness = 0.0;  ///< S_n, N/m³ (force per unit area per unit displacement)
    double shear_stiffness = 0.0;   ///< S_t, N/m³
    double normal_strength = 0.0;   ///< σ_c, Pa (+∞: never breaks in tension-bending)
    double shear_strength = 0.0;    ///< τ_c, Pa (+∞: never breaks in shear-twist)
    double radius = 0.0;            ///< R_b = λ min(R_i, R_j), m
    double damping_ratio = 0.0;     ///< ζ, 1; 0 = off (default)
  };

  /// The bond's elastic state. Zero at creation.
  struct History {
    double normal_force = 0.0;        ///< F_n, N, along n (> 0 compressive, < 0 tensile)
    Vec3 shear_force = Vec3::Zero();  ///< F_t, N, on i, in the tangent plane
    double twist_moment = 0.0;        ///< M_n, N·m, on i, about n
    Vec3 bend_moment = Vec3::Zero();  ///< M_t, N·m, on i, in the tangent plane
    Vec3 normal = Vec3::Zero();       ///< n at the last update, unit; zero before the first
  };

  struct Result {
    Vec3 force = Vec3::Zero();     ///< N, on i (j feels −force); zero once broken
    Vec3 torque_i = Vec3::Zero();  ///< N·m, on i about its centre; zero once broken
    Vec3 torque_j = Vec3::Zero();  ///< N·m, on j about its centre; zero once broken
    double normal_stress = 0.0;    ///< σ = −F_n/A + |M_t| R_b/I, Pa, if broken (else 0)
    double shear_stress = 0.0;     ///< τ = |F_t|/A + |M_n| R_b/J, Pa, if broken (else 0)
    bool broken = false;           ///< the bond broke in this update
    BondBreakMode mode = BondBreakMode::kNone;  ///< which criterion, if broken
  };

  /// A = πR_b², m².
  static double area(const Params& p) { return std::numbers::pi * p.radius * p.radius; }
  /// I = πR_b⁴/4 (second moment of the disk about a diameter), m⁴.
  static double bending_inertia(const Params& p) {
    const double r2 = p.radius * p.radius;
    return 0.25 * std::numbers::pi * r2 * r2;
  }
  /// J = πR_b⁴/2 (polar moment), m⁴.
  static double polar_inertia(const Params& p) { return 2.0 * bending_inertia(p); }
  /// σ = −F_n/A + |M_t| R_b/I of a bond state, Pa (> 0: tensile stress on the disk's rim).
  static double normal_stress(const Params& p, const History& h) {
    return (-h.normal_force + 4.0 * h.bend_moment.norm() / p.radius) / area(p);
  }
  /// τ = |F_t|/A + |M_n| R_b/J of a bond state, Pa.
  static double shear_stress(const Params& p, const History& h) {
    return (h.shear_force.norm() + 2.0 * std::abs(h.twist_moment) / p.radius) / area(p);
  }

  /// Advances an intact bond over g.dt: turns the stored vectors with the bond frame,
  /// increments, checks breakage, and returns the force and torques. g is built as for a
  /// particle pair (contact_geometry.h); its overlap may be negative (a stretched bond) and
  /// its arms are then longer than the radii (c stays mid-gap). Uses g.normal, v_rel,
  /// omega_i/j, arm_i/j, dt, and for damping m_eff, inertia_i/j (+∞ for a fixed particle).
  static Result compute(const Params& p, const ContactGeometry& g, History& h) {
    const Vec3& n = g.normal;
    const double a = area(p);
    const double ib = bending_inertia(p);
    const double jp = 2.0 * ib;

    // 1. Turn the stored tangential vectors with the bond. F_t and M_t are world vectors
    // tied to the bond's material frame; a rigid rotation of the pair produces no relative
    // motion (so no increments) but turns that frame, and the stored vectors must turn with
    // it (frame indifference) or they would gain a normal part and stop resisting the right
    // way. The tilt of the axis is the minimal rotation taking the old n to the new one; the
    // spin about the axis is invisible in n, so it is taken from the particles' mean spin
    // ½(ω_i + ω_j)·n dt (Potyondy–Cundall). For a rigid rotation by w = Ω dt, w·n is the
    // same at the old and new n, and the composite equals the true rotation to O(|w|³).
    if (h.normal.squaredNorm() > 0.0) {
      h.shear_force = rotate_between(h.shear_force, h.normal, n);
      h.bend_moment = rotate_between(h.bend_moment, h.normal, n);
    }
    const double spin = 0.5 * (g.omega_i + g.omega_j).dot(n) * g.dt;
    if (spin != 0.0) {
      // The spin per step is tiny at any stable step (|ω dt| ≪ 0.01): Taylor terms to the
      // sixth order are exact to rounding there and cost no libm call; larger angles (never
      // in a stable run) take the library functions.
      double c, s;
      const double s2 = spin * spin;
      if (std::abs(spin) < 1e-2) {
        c = 1.0 - 0.5 * s2 * (1.0 - s2 / 12.0 * (1.0 - s2 / 30.0));
        s = spin * (1.0 - s2 / 6.0 * (1.0 - s2 / 20.0));
      } else {
        c = std::cos(spin);
        s = std::sin(spin);
      }
      h.shear_force = rotate_about(h.shear_force, n, c, s);
      h.bend_moment = rotate_about(h.bend_moment, n, c, s);
    }
    // Rounding leaves a normal part of order 1e-16 |F_t|: drop it (the length changes by
    // 1e-32 relative, so no renormalisation is needed).
    h.shear_force -= h.shear_force.dot(n) * n;
    h.bend_moment -= h.bend_moment.dot(n) * n;
    h.normal = n;

    // 2. Increments of the elastic springs.
    const double vn = g.v_rel.dot(n);
    const Vec3 vt = g.v_rel - vn * n;
    const Vec3 w = g.omega_i - g.omega_j;
    const double wn = w.dot(n);
    const Vec3 wt = w - wn * n;
    h.normal_force -= p.normal_stiffness * a * vn * g.dt;
    h.shear_force -= (p.shear_stiffness * a * g.dt) * vt;
    h.twist_moment -= p.shear_stiffness * jp * wn * g.dt;
    h.bend_moment -= (p.normal_stiffness * ib * g.dt) * wt;

    // 3. Breakage (see the header comment: compression does not break), tested without a
    // root or a division (R_b/I = 4/(A R_b), R_b/J = 2/(A R_b)):
    //   σ ≥ σ_c ⟺ 4|M_t| ≥ x R_b,  x = σ_c A + F_n;   τ ≥ τ_c ⟺ |F_t| R_b ≥ y,  y = τ_c A R_b −
    //   2|M_n|.
    // The stresses themselves are computed only for a bond that breaks (normal_stress()).
    Result r;
    const double rb = p.radius;
    const double x = p.normal_strength * a + h.normal_force;
    const double y = p.shear_strength * a * rb - 2.0 * std::abs(h.twist_moment);
    const bool tension = x <= 0.0 || 16.0 * h.bend_moment.squaredNorm() >= x * x * rb * rb;
    const bool shear = y <= 0.0 || h.shear_force.squaredNorm() * rb * rb >= y * y;
    if (tension || shear) {
      r.normal_stress = normal_stress(p, h);
      r.shear_stress = shear_stress(p, h);
      r.broken = true;
      // Both reached in one step: report the criterion exceeded by more.
      r.mode = r.normal_stress / p.normal_strength >= r.shear_stress / p.shear_strength
                   ? BondBreakMode::kTensionBending
                   : BondBreakMode::kShearTwist;
      return r;
    }

    // 4. Dashpots (not stored, not counted in breakage).
    double fn = h.normal_force;
    Vec3 ft = h.shear_force;
    Vec3 m = h.twist_moment * n + h.bend_moment;
    if (p.damping_ratio > 0.0) {
      const double two_zeta = 2.0 * p.damping_ratio;
      // Two fixed partners (m* or I* infinite) have nothing to damp.
      if (std::isfinite(g.m_eff)) {
        fn -= two_zeta * std::sqrt(g.m_eff * p.normal_stiffness * a) * vn;
        ft -= (two_zeta * std::sqrt(g.m_eff * p.shear_stiffness * a)) * vt;
      }
      const double i_eff = 1.0 / (1.0 / g.inertia_i + 1.0 / g.inertia_j);
      if (std::isfinite(i_eff)) {
        m -= (two_zeta * std::sqrt(i_eff * p.shear_stiffness * jp) * wn) * n;
        m -= (two_zeta * std::sqrt(i_eff * p.normal_stiffness * ib)) * wt;
      }
    }

    // 5. Force and torques (signs in the header comment).
    r.force = fn * n + ft;
    const Vec3 nxf = n.cross(ft);
    r.torque_i = -g.arm_i * nxf + m;
    r.torque_j = -g.arm_j * nxf - m;
    return r;
  }
};

}  // namespace furrow::dem
