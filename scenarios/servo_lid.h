// The normal-pressure servo of the direct-shear lid: each step, the lid's speed along its
// loading direction follows the error between the target normal force and the measured
// one (a proportional velocity servo, the control law of PFC's and LIGGGHTS' servo walls),
// clamped to a speed limit so that the lid never outruns the sample's response. A
// first-order low-pass filter on the measured force damps the DEM contact noise before it
// reaches the command.
//
//   v = clamp(gain · (F_target − F̄) / F_target, −max_speed, +max_speed),
//   F̄ ← F̄ + (F − F̄) · dt / (filter_time + dt)
//
// v > 0 compresses (moves the lid into the sample). For a sample of stiffness k (N/m) the
// discrete loop e ← e (1 − dt · gain · k / F_target) converges without overshoot while
// dt · gain · k / F_target < 1. The filter adds lag: linearised, the loop is a damped
// oscillator of damping ratio ζ = 1 / (2 √(filter_time · gain · k / F_target)), free of
// overshoot only for filter_time ≤ F_target / (4 gain k).
#pragma once

namespace furrow::scenarios {

struct ServoLidSettings {
  double target_force = 0.0;  ///< N, > 0: the normal force to hold
  /// m/s per unit relative force error: the lid speed when the measured force is zero.
  double gain = 2.0;
  double max_speed = 0.3;     ///< m/s, > 0: limit of |v| either way
  double filter_time = 5e-5;  ///< s, ≥ 0: time constant of the force filter; 0 = none
};

class ServoLid {
 public:
  /// Throws std::invalid_argument naming the setting for non-positive target, gain or
  /// speed limit, or a negative filter time.
  explicit ServoLid(ServoLidSettings settings);

  /// The lid speed for the next step, m/s (> 0 compresses), from the force the sample
  /// exerts on the lid now (N, along the loading direction, > 0 in compression) and the
  /// step dt (s, > 0).
  double update(double measured_force, double dt);

  /// The filtered force of the last update, N (the measured one without a filter).
  [[nodiscard]] double filtered_force() const { return filtered_; }
  /// Relative error (F̄ − F_target) / F_target of the last update, 1.
  [[nodiscard]] double relative_error() const;
  [[nodiscard]] const ServoLidSettings& settings() const { return settings_; }

 private:
  ServoLidSettings settings_;
  double filtered_ = 0.0;
  bool started_ = false;
};

}  // namespace furrow::scenarios
