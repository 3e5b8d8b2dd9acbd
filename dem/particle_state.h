// Particle state of the DEM soil bin, as a structure of arrays.
//
// Every array has one entry per particle, index i in [0, size()). Indices are not
// stable: the solver may reorder particles (spatial sort) when it rebuilds neighbour
// lists. `id` is the stable identity; contact history is keyed by it.
//
// Stages that write a field (see solver.h):
//   setup      particle generation / scene builders (scenarios/)
//   integrate  integrator.cpp (velocity Verlet half-kicks and drift)
//   forces     forces.cpp (contact forces, gravity)
//   reorder    neighbor_list.cpp (permutes every field together)
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <cstdint>
#include <vector>

namespace furrow::dem {

using Vec3 = Eigen::Vector3d;
using Quat = Eigen::Quaterniond;

struct ParticleState {
  // --- hot data: read and written every step -------------------------------------
  std::vector<Vec3> position;          ///< m, world (bin) frame; N×3; integrate
  std::vector<Vec3> velocity;          ///< m/s, world frame; N×3; integrate
  std::vector<Vec3> angular_velocity;  ///< rad/s, world frame; N×3; integrate
  std::vector<Vec3> force;             ///< N, total force of the last force pass; forces
  std::vector<Vec3> torque;            ///< N·m, about the centre, world frame; forces
  std::vector<double> radius;          ///< m; N; setup
  std::vector<double> inv_mass;        ///< 1/kg; N; setup (0 would mean fixed; not used yet)
  std::vector<double> inv_inertia;     ///< 1/(kg·m²), solid sphere 2/5 m r²; N; setup

  // --- cold data: written at setup, read by output and diagnostics ----------------
  std::vector<Quat> orientation;        ///< unit quaternion body→world; N; integrate
  std::vector<double> mass;             ///< kg; N; setup
  std::vector<std::uint16_t> material;  ///< index into MaterialTable; N; setup
  std::vector<std::uint32_t> id;        ///< stable identity, unique; N; setup

  [[nodiscard]] std::size_t size() const { return position.size(); }

  void reserve(std::size_t n);

  /// Throws std::invalid_argument naming the first field whose length differs from
  /// position's (a state assembled by hand, e.g. by a reader, must pass before use).
  void check_consistent() const;

  /// Appends a solid sphere at rest. radius in m, density in kg/m³.
  /// Returns its index. The stable id is the next unused one.
  std::size_t add_sphere(const Vec3& x, double radius, double density, std::uint16_t material);

  /// Applies a permutation: new index k takes the particle that was at order[k]. `order`
  /// may also be a selection (fewer, distinct indices): the particles not in it are dropped.
  void permute(const std::vector<std::uint32_t>& order);

  std::uint32_t next_id_ = 0;  ///< next stable id to hand out; setup

  /// Every field, for checkpoints and the state hash (dem/state_archive.h).
  template <class Self, class V>
  static void state_fields(Self& s, V& v) {
    v("position", s.position);
    v("velocity", s.velocity);
    v("angular_velocity", s.angular_velocity);
    v("force", s.force);
    v("torque", s.torque);
    v("radius", s.radius);
    v("inv_mass", s.inv_mass);
    v("inv_inertia", s.inv_inertia);
    v("orientation", s.orientation);
    v("mass", s.mass);
    v("material", s.material);
    v("id", s.id);
    v("next_id", s.next_id_);
  }
};

}  // namespace furrow::dem
