// The planter row unit in motion: the DART 6.12 multibody model behind a plain interface
// (no DART type appears here), for the coupling layer, the standalone scenario and tests.
//
// Bodies: the frame on a velocity-driven prismatic joint along the slope (bin x); the
// lower link, revolute on the frame at pin B, carrying the travel stops as joint limits and the
// linkage friction and damping (PlanterModel::linkage_friction) as joint friction and damping;
// the shank with the opener (one rigid body), revolute on the lower link at pin D; the
// upper link, revolute on the frame at pin A. The loop A–C–D–B is closed by a DART
// BallJointConstraint at pin C between the upper link and the shank. Two degrees of
// freedom remain: travel (prescribed) and the linkage angle φ.
//
// Each step, before World::step (which clears external forces): the frame's speed
// command, the spring force along the line between its attachment points (equal and
// opposite on frame and shank), the held external wrench on the opener and the gauge
// wheel contact are applied. All vectors are in the bin frame (mbd/slope_gravity.h).
#pragma once

#include "mbd/body_state.h"
#include "mbd/planter_model.h"
#include "mbd/towing_profile.h"

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <memory>
#include <vector>

namespace furrow::mbd {

struct PlanterSimSettings {
  double time_step = 1e-4;                      ///< s, > 0; the study's co-simulation step
  Eigen::Vector3d gravity{0.0, 0.0, -9.80665};  ///< m/s², bin frame; see bin_gravity()
  TowingProfile towing;                         ///< frame speed along +x over time
  double start_x = 0.0;                         ///< m, frame origin's x at t = 0
};

/// Everything that evolves in a PlanterRowUnit, for checkpoints: with the same model and
/// settings, a unit given this state goes on bit for bit as the one it was taken from.
struct PlanterRowUnitState {
  double time = 0.0;               ///< s, the DART world's time
  std::uint64_t steps = 0;         ///< steps taken
  std::vector<double> positions;   ///< generalized coordinates (DART order), m and rad
  std::vector<double> velocities;  ///< their rates, m/s and rad/s
  double lower_stop = 0.0;         ///< rad, the lower travel stop (set_lower_stop)
  Wrench wrench;                   ///< the held opener wrench
  bool has_wrench = false;         ///< whether one is held
  double towing_force = 0.0;       ///< N, of the last step
  Eigen::Vector3d gauge_force = Eigen::Vector3d::Zero();  ///< N, of the last step
  /// The loop-closure joint's last impulse, N·s: DART warm-starts the next step's LCP from it.
  std::array<double, 3> closure_impulse{0.0, 0.0, 0.0};
};

class PlanterRowUnit {
 public:
  /// Validates `model` (ModelError on bad input) and assembles the skeleton at
  /// model.initial_angle, at rest relative to the frame, the frame at towing.speed_at(0).
  PlanterRowUnit(const PlanterModel& model, const PlanterSimSettings& settings);
  ~PlanterRowUnit();
  PlanterRowUnit(PlanterRowUnit&&) noexcept;
  PlanterRowUnit& operator=(PlanterRowUnit&&) noexcept;
  PlanterRowUnit(const PlanterRowUnit&) = delete;
  PlanterRowUnit& operator=(const PlanterRowUnit&) = delete;

  /// One time step of time_step() s.
  void step();
  /// Steps for `duration` s, which must be a whole number of time steps (to 1e-9 of a
  /// step); throws std::invalid_argument otherwise.
  void advance(double duration);

  /// The external wrench on the opener body (e.g. the soil's, from DEM), bin frame, about
  /// wrench.reference_point. Held (applied every step) until replaced or cleared.
  void set_opener_wrench(const Wrench& wrench);
  void clear_opener_wrench();
  [[nodiscard]] const Wrench& opener_wrench() const;

  /// Moves the lower travel stop (the largest linkage angle, the opener's lowest position)
  /// to `phi` rad, clamped to [model.min_angle, model.max_angle]: a hitch being lowered
  /// lowers this stop over time, so the opener enters the soil at the hitch's rate instead
  /// of being thrown in by the spring.
  void set_lower_stop(double phi);
  [[nodiscard]] double lower_stop() const;  ///< rad

  [[nodiscard]] double time() const;       ///< s, simulated
  [[nodiscard]] double time_step() const;  ///< s
  [[nodiscard]] std::uint64_t steps() const;

  /// Opener body frame (origin at shank pin D, axes = shank coords), bin frame.
  [[nodiscard]] Pose opener_pose() const;
  /// Velocity of the opener body-frame origin and its angular velocity, bin frame.
  [[nodiscard]] Twist opener_twist() const;
  /// A point fixed on the opener given in shank coords (m) → bin frame (m).
  [[nodiscard]] Eigen::Vector3d opener_point(const Eigen::Vector3d& shank_coords) const;
  [[nodiscard]] Eigen::Vector3d tip_position() const;  ///< m, bin frame
  [[nodiscard]] Eigen::Vector3d tip_velocity() const;  ///< m/s, bin frame
  [[nodiscard]] double tip_depth() const;  ///< m below the soil surface (−tip z); < 0 above

  [[nodiscard]] double linkage_angle() const;  ///< φ, rad (+ lowers the opener)
  [[nodiscard]] double linkage_rate() const;   ///< dφ/dt, rad/s
  /// Opener pitch relative to the frame, rad (0 as built; a parallelogram keeps it 0).
  [[nodiscard]] double opener_pitch() const;
  /// Distance between pin C as carried by the upper link and by the shank, m.
  [[nodiscard]] double loop_closure_error() const;

  [[nodiscard]] double spring_force() const;        ///< N, pushing the attachments apart, >= 0
  [[nodiscard]] double spring_compression() const;  ///< m, + shortens the coil
  [[nodiscard]] double spring_length() const;       ///< m, coil length

  /// Towing reaction: the force along +x (travel) the tow applied to the frame during the
  /// last step to hold the prescribed speed (0 before the first step), N; from the
  /// machine's momentum balance over the step. In steady state = total weight · sin θ
  /// (uphill) + soil draft.
  [[nodiscard]] double towing_force() const;
  [[nodiscard]] double frame_position() const;  ///< m, frame origin x
  [[nodiscard]] double frame_speed() const;     ///< m/s along +x
  /// Contact force of the gauge wheel on the shank during the last step, N (zero if off).
  [[nodiscard]] Eigen::Vector3d gauge_wheel_force() const;

  /// The evolving state, and a unit set to one (std::invalid_argument if its sizes do not
  /// match this model's skeleton).
  [[nodiscard]] PlanterRowUnitState state() const;
  void set_state(const PlanterRowUnitState& state);

  [[nodiscard]] const PlanterModel& model() const;
  [[nodiscard]] const PlanterSimSettings& settings() const;

 private:
  struct Impl;  // the DART world and skeleton; keeps DART headers inside mbd/
  std::unique_ptr<Impl> impl_;
};

}  // namespace furrow::mbd
