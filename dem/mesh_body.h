// A rigid triangulated body of the DEM scene: its geometry, material, pose and twist, and
// an optional prescribed motion. The coupling layer instead sets pose and twist each step
// (Solver::set_mesh_state); a body without a prescribed motion keeps its twist constant.
#pragma once

#include "dem/particle_state.h"
#include "dem/triangle_mesh.h"

#include <cstdint>
#include <limits>
#include <memory>
#include <string>
#include <vector>

namespace furrow::dem {

/// Where a body is: x_world = position + orientation · x_body.
struct Pose {
  Vec3 position = Vec3::Zero();         ///< m, world frame: the body frame's origin
  Quat orientation = Quat::Identity();  ///< unit, body → world
  [[nodiscard]] Vec3 to_world(const Vec3& x_body) const { return position + orientation * x_body; }
  [[nodiscard]] Vec3 to_body(const Vec3& x_world) const {
    return orientation.conjugate() * (x_world - position);
  }
  template <class Self, class V>
  static void state_fields(Self& p, V& v) {  // checkpoints (dem/state_archive.h)
    v("position", p.position);
    v("orientation", p.orientation);
  }
};

/// How a body moves: the velocity of its frame origin and its angular velocity, both in the
/// world frame. A point x moves at linear + angular × (x − pose.position).
struct Twist {
  Vec3 linear = Vec3::Zero();   ///< m/s, world frame, of the body origin
  Vec3 angular = Vec3::Zero();  ///< rad/s, world frame
  [[nodiscard]] Vec3 point_velocity(const Pose& p, const Vec3& x_world) const {
    return linear + angular.cross(x_world - p.position);
  }
};

/// One piece of a prescribed motion: for `duration` the pivot (a point fixed in the body)
/// translates at `velocity` while the body turns about it at `angular_velocity`. A constant
/// velocity is one segment with zero angular velocity; a rotation about a fixed axis, one
/// with zero velocity and the pivot on the axis; a piecewise path, a list of segments.
struct MotionSegment {
  double duration = std::numeric_limits<double>::infinity();  ///< s, > 0
  Vec3 velocity = Vec3::Zero();                               ///< m/s, world frame, of the pivot
  Vec3 angular_velocity = Vec3::Zero();                       ///< rad/s, world frame
  Vec3 pivot_body = Vec3::Zero();                             ///< m, body frame
};

/// A prescribed motion from t = 0: the segments in order, then rest after the last one.
struct MeshMotion {
  std::vector<MotionSegment> segments;
  /// Pose and twist at time t (s) for a body whose pose at t = 0 is `start`. Exact (the
  /// rotation is the exponential map), so it does not drift over long runs.
  void evaluate(const Pose& start, double t, Pose& pose, Twist& twist) const;
};

/// A mesh body's settings (immutable during a run) and its initial state.
struct MeshBodySettings {
  std::string name;                          ///< for output columns and messages
  std::shared_ptr<const TriangleMesh> mesh;  ///< body-frame geometry, m
  std::uint16_t material = 0;                ///< index into MaterialTable
  /// Sheets (open meshes) touch on both sides; closed meshes only on the side their normals
  /// point to, so a particle near a thin wall does not feel the far face.
  bool two_sided = false;
  Vec3 reference_point_body = Vec3::Zero();  ///< m, body frame: the wrench's torque is about it
  Pose pose;                                 ///< at t = 0
  Twist twist;                               ///< at t = 0 (ignored if motion is set)
  bool has_motion = false;                   ///< true: `motion` drives pose and twist
  MeshMotion motion;
};

/// The wrench the particles exert on a body in the last force stage.
struct Wrench {
  Vec3 force = Vec3::Zero();   ///< N, world frame
  Vec3 torque = Vec3::Zero();  ///< N·m, world frame, about `point`
  Vec3 point = Vec3::Zero();   ///< m, world frame: the body's reference point at that time
};

/// Rotation by the vector theta (axis · angle, rad) as a unit quaternion.
Quat rotation_vector_to_quat(const Vec3& theta);

}  // namespace furrow::dem
