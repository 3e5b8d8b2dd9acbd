// The particle–mesh part of the force stage: for one particle, its touching patches (the
// rule in mesh_contact.h), their history carried over, and the same contact law as
// particle–particle contacts with the body as an infinite-mass partner.
#pragma once

#include "dem/contact_law.h"
#include "dem/mesh_register.h"

#include <limits>
#include <vector>

namespace furrow::dem {

/// Evaluates particle i's mesh contacts, adds their forces and torques to f and t (N, N·m)
/// and leaves them in i's contact block. Writes only i's block: safe in a parallel loop.
/// reach: how far beyond touch an adhesive law keeps a contact, m (0 otherwise); patches
/// within it are handed to the law, and kept only if it reports them touching.
template <class Law>
void particle_mesh_contacts(std::size_t i, const ParticleState& s, const MaterialTable& materials,
                            const MeshScene& m, double dt, double reach,
                            MeshRegister<typename Law::History>& reg, Vec3& f, Vec3& t) {
  using History = typename Law::History;
  const std::uint32_t bi = reg.block_of[i];
  if (bi == MeshRegister<History>::kNoBlock) return;
  MeshContactBlock<History>& block = reg.blocks[bi];
  // What the carry-over needs of the old contacts (not the whole block: it is copied for
  // every particle near a mesh, every step).
  struct Old {
    History history;
    Vec3 point_body;
    std::uint16_t body;
  };
  std::array<Old, kMaxMeshContacts> old;
  const int old_count = block.count;
  for (int q = 0; q < old_count; ++q)
    old[static_cast<std::size_t>(q)] = {block.contact[q].history, block.contact[q].point_body,
                                        block.contact[q].body};
  block.count = 0;
  block.overflow = 0;

  const Vec3 xi = s.position[i];
  const double ri = s.radius[i];
  const double r2 = ri * ri;
  const double cut2 = (ri + reach) * (ri + reach);
  const auto& wv = m.world_vertices();

  struct Candidate {
    ClosestPoint cp;
    double dist2;
    std::uint32_t tri;
  };
  thread_local std::vector<Candidate> cand;
  cand.clear();
  for (std::uint32_t k = reg.cand_start[i]; k < reg.cand_start[i + 1]; ++k) {
    const std::uint32_t g = reg.cand_tri[k];
    const auto& tv = m.triangle(g);
    const ClosestPoint cp = closest_point_on_triangle(xi, wv[tv[0]], wv[tv[1]], wv[tv[2]], tv);
    cand.push_back({cp, (xi - cp.point).squaredNorm(), g});
  }

  std::array<bool, kMaxMeshContacts> used{};
  for (std::size_t k = 0; k < cand.size(); ++k) {
    const Candidate& c = cand[k];
    if (c.dist2 >= cut2) continue;
    const std::uint16_t body = m.triangle_body(c.tri);
    const MeshBodySettings& bs = m.body(body);
    const double dist = std::sqrt(c.dist2);
    const Vec3 normal = dist > 1e-12 * ri
                            ? Vec3((xi - c.cp.point) / dist)
                            : m.triangle_normal(c.tri);  // centre on the surface: the face's side
    // One-sided bodies: the centre must be in front of the surface here — of the face, or,
    // at an edge or vertex, of at least one face sharing it (at a sharp convex edge the
    // edge's normal cone reaches beyond 90° from either face's normal).
    bool front = bs.two_sided || normal.dot(m.triangle_normal(c.tri)) > 0.0;
    // Patch rule (mesh_contact.h): an edge or vertex point is a contact only if every
    // triangle sharing that feature reports it, and only the first such triangle counts.
    // "Reports it": the same feature, or the same point — a centre almost exactly above a
    // vertex may be classed as the end of an edge by one triangle and as the vertex by the
    // others (the duplicate guard below then keeps one of the two).
    if (c.cp.feature.kind != TriangleFeature::kFace) {
      bool keep = true;
      for (std::size_t q = 0; q < cand.size() && keep; ++q) {
        if (q == k || !triangle_has_feature(m.triangle(cand[q].tri), c.cp.feature)) continue;
        const bool same = cand[q].cp.feature == c.cp.feature ||
                          (cand[q].cp.point - c.cp.point).squaredNorm() < 1e-18 * r2;
        if (!same || q < k) keep = false;
        if (normal.dot(m.triangle_normal(cand[q].tri)) > 0.0) front = true;
      }
      if (!keep) continue;
    }
    if (!front) continue;    // behind every face here: inside the solid
    bool duplicate = false;  // rounding guard (mesh_contact.h)
    for (int q = 0; q < block.count; ++q)
      if (block.contact[q].body == body &&
          (block.contact[q].point - c.cp.point).squaredNorm() < 1e-18 * r2)
        duplicate = true;
    if (duplicate) continue;
    if (block.count == kMaxMeshContacts) {
      if (block.overflow < 255) ++block.overflow;  // saturates
      continue;
    }

    MeshContact<History>& mc = block.contact[block.count++];
    const Pose& pose = m.pose(body);
    mc.point_body = pose.to_body(c.cp.point);
    mc.point = c.cp.point;
    mc.triangle = c.tri;
    mc.body = body;
    // History: the nearest old contact of this body, within half a radius, not yet taken.
    mc.history = History{};
    int best = -1;
    double best_d2 = 0.25 * r2;
    for (int q = 0; q < old_count; ++q) {
      const Old& o = old[static_cast<std::size_t>(q)];
      if (used[static_cast<std::size_t>(q)] || o.body != body) continue;
      const double d2 = (o.point_body - mc.point_body).squaredNorm();
      if (d2 < best_d2) {
        best_d2 = d2;
        best = q;
      }
    }
    if (best >= 0) {
      used[static_cast<std::size_t>(best)] = true;
      mc.history = old[static_cast<std::size_t>(best)].history;
    }

    ContactGeometry g;
    g.normal = normal;
    g.overlap = ri - dist;
    g.r_eff = ri;  // a mesh is flat on the particle's scale: 1/R_j = 0
    g.m_eff = s.mass[i];
    g.arm_i = ri - 0.5 * g.overlap;
    g.arm_j = 0.0;
    g.omega_i = s.angular_velocity[i];
    g.omega_j = m.twist(body).angular;
    const Vec3 contact = xi - g.arm_i * normal;
    g.v_rel = s.velocity[i] - m.point_velocity(body, contact) - g.arm_i * g.omega_i.cross(normal);
    g.inertia_i = 1.0 / s.inv_inertia[i];
    g.inertia_j = std::numeric_limits<double>::infinity();
    g.dt = dt;
    const ContactResult r = Law::compute(materials.pair(s.material[i], bs.material), g, mc.history);
    if (!r.touching) {  // an adhesive contact approaching or torn off: not a contact
      --block.count;
      continue;
    }
    mc.force = r.force;
    mc.torque = r.torque_i;
    mc.overlap = g.overlap;
    f += r.force;
    t += r.torque_i;
  }
}

/// The wrench the particles exert on each body, from the contacts the last force stage
/// left: force = −Σ F, torque about the reference point = −Σ [(x_i − ref) × F + τ_i], so
/// it is exactly minus what the body does to the particles. A fixed serial order (the
/// blocks', which is the particles'): the same sums at any thread count.
template <class History>
std::vector<Wrench> mesh_wrenches(const ParticleState& s, const MeshScene& m,
                                  const MeshRegister<History>& reg) {
  std::vector<Wrench> w(m.body_count());
  for (std::size_t b = 0; b < w.size(); ++b) w[b].point = m.reference_point(b);
  // Blocks are laid out in particle order (mesh_register.h): the same order as a walk over
  // the particles, touching only those near a mesh.
  for (const auto& block : reg.blocks) {
    const Vec3& xi = s.position[block.particle];
    for (int q = 0; q < block.count; ++q) {
      const auto& c = block.contact[q];
      Wrench& wb = w[c.body];
      wb.force -= c.force;
      wb.torque -= (xi - wb.point).cross(c.force) + c.torque;
    }
  }
  return w;
}

}  // namespace furrow::dem
