// The mesh bodies of a run and their geometry in the world frame. It owns one invariant —
// the world-frame vertices and normals match each body's current pose — so it is a class.
//
// All bodies' vertices and triangles are laid end to end: global vertex ids are unique
// across bodies (two bodies never share a feature) and global triangle g belongs to body
// tri_body[g]. Written by the walls stage of a step (advance / set_state), read by the
// broad phase and the force stage.
#pragma once

#include "dem/mesh_body.h"

#include <array>
#include <cstdint>
#include <vector>

namespace furrow::dem {

class MeshScene {
 public:
  MeshScene() = default;
  /// Throws std::invalid_argument if a body has no mesh, no triangles, a non-finite vertex,
  /// a degenerate triangle (repeated vertex or zero area), or there are more bodies than
  /// 65,535.
  explicit MeshScene(std::vector<MeshBodySettings> bodies);

  [[nodiscard]] std::size_t body_count() const { return bodies_.size(); }
  [[nodiscard]] const MeshBodySettings& body(std::size_t b) const { return bodies_[b]; }
  [[nodiscard]] const Pose& pose(std::size_t b) const { return pose_[b]; }
  [[nodiscard]] const Twist& twist(std::size_t b) const { return twist_[b]; }
  /// The body's reference point (the wrench's torque point) in the world frame, m.
  [[nodiscard]] Vec3 reference_point(std::size_t b) const {
    return pose_[b].to_world(bodies_[b].reference_point_body);
  }

  /// Sets body b's pose and twist now; from then on it moves with that twist (a prescribed
  /// motion of the body is dropped: the caller drives it). m, quaternion, m/s, rad/s.
  void set_state(std::size_t b, const Pose& pose, const Twist& twist);
  /// Places body b at `pose` with `twist` as its state at the end of the next advance():
  /// that advance leaves it where it is (the caller has moved it), later ones move it with
  /// the twist. The coupling layer places the opener at each substep's end pose this way,
  /// so the forces of the substep are computed at the pose the multibody path gives.
  void place(std::size_t b, const Pose& pose, const Twist& twist);
  /// Moves every body from time t to t + dt (s): prescribed bodies to their motion's pose
  /// at t + dt, the others by their constant twist (exact for a constant twist).
  void advance(double t, double dt);

  // --- world geometry, all bodies end to end ---
  [[nodiscard]] std::size_t triangle_count() const { return tri_vertex_.size(); }
  [[nodiscard]] const std::vector<Vec3>& world_vertices() const { return world_vertex_; }  ///< m
  [[nodiscard]] const std::array<std::uint32_t, 3>& triangle(std::size_t g) const {
    return tri_vertex_[g];  ///< global vertex ids
  }
  [[nodiscard]] std::uint16_t triangle_body(std::size_t g) const { return tri_body_[g]; }
  [[nodiscard]] const Vec3& triangle_normal(std::size_t g) const { return tri_normal_[g]; }
  /// First global triangle of body b (its triangles are [first(b), first(b+1))).
  [[nodiscard]] std::uint32_t first_triangle(std::size_t b) const { return tri_offset_[b]; }
  [[nodiscard]] std::uint32_t first_vertex(std::size_t b) const { return vertex_offset_[b]; }
  /// Velocity of the point x (world, m) of body b, m/s.
  [[nodiscard]] Vec3 point_velocity(std::size_t b, const Vec3& x) const {
    return twist_[b].point_velocity(pose_[b], x);
  }
  /// Counts changes of the world geometry (any body's pose): equal values mean nothing moved.
  [[nodiscard]] std::uint64_t geometry_version() const { return version_; }
  /// Largest speed any vertex of any body has now, m/s (for the energy bound).
  [[nodiscard]] double max_vertex_speed() const;

  /// The bodies' motion state, for checkpoints (dem/state_archive.h); the geometry and the
  /// prescribed motions come from the settings the scene is built with.
  template <class Self, class V>
  static void state_fields(Self& s, V& v) {
    v("pose", s.pose_);
    v("twist", s.twist_);
    v("driven", s.driven_);
    v("placed", s.placed_);
    v("world_vertex", s.world_vertex_);
    v("tri_normal", s.tri_normal_);
    v("version", s.version_);
  }

 private:
  void update_world(std::size_t b);

  std::vector<MeshBodySettings> bodies_;
  std::vector<Pose> pose_;
  std::vector<Twist> twist_;
  std::vector<bool> driven_;  // true: follows its prescribed motion
  std::vector<bool> placed_;  // true: the next advance() leaves it in place (see place())
  std::vector<Vec3> world_vertex_;
  std::vector<std::array<std::uint32_t, 3>> tri_vertex_;
  std::vector<std::uint16_t> tri_body_;
  std::vector<Vec3> tri_normal_;
  std::vector<std::uint32_t> tri_offset_;     // per body + 1
  std::vector<std::uint32_t> vertex_offset_;  // per body + 1
  std::uint64_t version_ = 0;
};

}  // namespace furrow::dem
