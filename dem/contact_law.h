// Composition of contact laws: normal + tangential + rolling, chosen once per run.
//
// A ContactLaw is a type; the solver instantiates its force loop for the chosen
// composition (solver.cpp), so no contact branches on the model. Particle–particle and
// particle–wall contacts call the same compute(): a wall is an infinite-mass partner.
// The normal part is Hertz or JKR (jkr.h); bonds (bond_law.h) act in parallel, over their own
// list, not as a slot here: a bond can outlive the contact by far.
#pragma once

#include "dem/contact_geometry.h"
#include "dem/hertz_mindlin.h"
#include "dem/jkr.h"
#include "dem/material.h"
#include "dem/rolling_friction.h"

#include <algorithm>
#include <cstdint>

namespace furrow::dem {

/// Which normal part a run uses (chosen once, at solver construction).
enum class NormalModel : std::uint8_t {
  kHertz,  ///< Hertz–Mindlin (no slip): HertzNormal
  kJkr,    ///< Hertz–Mindlin with JKR cohesion, EDEM's version 2: JkrNormal (jkr.h)
};

template <class Normal, class Tangential, class Rolling>
struct ContactLaw {
  /// Whether pairs stay in contact at negative overlap (the force loops then test pairs out
  /// to reach() beyond touch and let the law decide).
  static constexpr bool kAdhesive = Normal::kAdhesive;

  /// Fixed-size per-contact history, zero for a fresh contact.
  struct History {
    [[no_unique_address]] typename Normal::History normal;
    typename Tangential::History tangential;
    [[no_unique_address]] typename Rolling::History rolling;
    template <class Self, class V>
    static void state_fields(Self& h, V& v) {
      v("normal", h.normal);
      v("tangential", h.tangential);
      v("rolling", h.rolling);
    }
  };

  /// How far beyond touch a pair of R* = r_eff (m) can still be in contact, m (0 unless
  /// adhesive).
  static double reach(const PairParams& p, double r_eff) { return Normal::reach(p, r_eff); }

  /// Force and torques for a contact (overlap > 0, or ≥ −reach for an adhesive law). Pure but
  /// for the history update; a pair not in contact gets touching = false, zero force and a
  /// fresh history.
  static ContactResult compute(const PairParams& p, const ContactGeometry& g, History& h) {
    const auto normal = Normal::compute(p, g, h.normal);
    if constexpr (Normal::kAdhesive) {
      if (!normal.touching) {
        h = History{};
        return ContactResult{};
      }
    }
    const double fn_limit = normal.limit_force;
    const Vec3 ft = Tangential::compute(p, g, normal.contact_radius, fn_limit, h.tangential);
    ContactResult r;
    r.force = normal.force * g.normal + ft;
    r.normal_force = normal.force;
    r.touching = true;
    // Tangential force acts at the contact point: τ = (c − x) × F; c − x_i = −arm_i n.
    const Vec3 nxf = g.normal.cross(ft);
    r.torque_i = -g.arm_i * nxf;
    r.torque_j = -g.arm_j * nxf;  // j feels −F at c − x_j = +arm_j n: arm_j n × (−F)
    Rolling::compute(p, g, fn_limit, normal.stiffness, h.rolling, r.torque_i, r.torque_j);
    return r;
  }
};

using HertzMindlinNoRolling = ContactLaw<HertzNormal, MindlinTangential, RollingNone>;
using HertzMindlinStandardRolling = ContactLaw<HertzNormal, MindlinTangential, RollingStandard>;
using HertzMindlinEpsdRolling = ContactLaw<HertzNormal, MindlinTangential, RollingEpsd>;
using JkrNoRolling = ContactLaw<JkrNormal, MindlinTangential, RollingNone>;
using JkrStandardRolling = ContactLaw<JkrNormal, MindlinTangential, RollingStandard>;
using JkrEpsdRolling = ContactLaw<JkrNormal, MindlinTangential, RollingEpsd>;
// The same with friction and rolling limited by the net normal force (JkrFrictionLoad::kNet).
using JkrNetNoRolling = ContactLaw<JkrNormalNetLoad, MindlinTangential, RollingNone>;
using JkrNetStandardRolling = ContactLaw<JkrNormalNetLoad, MindlinTangential, RollingStandard>;
using JkrNetEpsdRolling = ContactLaw<JkrNormalNetLoad, MindlinTangential, RollingEpsd>;

}  // namespace furrow::dem
