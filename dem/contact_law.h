// Composition of contact laws: normal + tangential + rolling, chosen once per run.
//
// A ContactLaw is a type; the solver instantiates its force loop for the chosen
// composition (solver.cpp), so no contact branches on the model. Particle–particle and
// particle–wall contacts call the same compute(): a wall is an infinite-mass partner.
// Later parts (JKR cohesion, bonds) add further template slots.
#pragma once

#include "dem/contact_geometry.h"
#include "dem/hertz_mindlin.h"
#include "dem/material.h"
#include "dem/rolling_friction.h"

#include <algorithm>

namespace furrow::dem {

template <class Normal, class Tangential, class Rolling>
struct ContactLaw {
  /// Fixed-size per-contact history, zero for a fresh contact.
  struct History {
    typename Tangential::History tangential;
    typename Rolling::History rolling;
  };

  /// Force and torques for a contact with overlap > 0. Pure but for the history update.
  static ContactResult compute(const PairParams& p, const ContactGeometry& g, History& h) {
    const auto normal = Normal::compute(p, g);
    const double fn_limit = std::max(normal.force, 0.0);
    const Vec3 ft = Tangential::compute(p, g, normal.contact_radius, fn_limit, h.tangential);
    ContactResult r;
    r.force = normal.force * g.normal + ft;
    r.normal_force = normal.force;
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

}  // namespace furrow::dem
