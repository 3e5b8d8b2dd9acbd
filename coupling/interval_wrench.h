// What the soil side hands back for one coupling interval, and the accumulator that builds
// it from the substeps. Impulse-averaged, not the last substep's value: the multibody side
// holds this wrench through its next step, so the impulse it applies equals the impulse the
// soil exerted (the sum of the substep forces times their steps).
#pragma once

#include "mbd/body_state.h"

#include <Eigen/Core>

namespace furrow::coupling {

struct IntervalWrench {
  /// Impulse average over the interval: (1/Δt) Σ_k F_k δt_k, and the moments of the substep
  /// forces about `mean.reference_point` likewise averaged. Bin frame; N, N·m, m.
  mbd::Wrench mean;
  double work = 0.0;      ///< J, work the soil did on the opener over the interval, Σ P_k δt_k
  double duration = 0.0;  ///< s, Δt
  int substeps = 0;       ///< soil-side steps taken
  template <class Self, class V>
  static void state_fields(Self& w, V& v) {  // checkpoints (dem/state_archive.h)
    v("mean", w.mean);
    v("work", w.work);
    v("duration", w.duration);
    v("substeps", w.substeps);
  }
};

/// Sums substep wrenches, each about its own (moving) point, into one IntervalWrench
/// about a fixed point. Forces and moments are in the bin frame.
class WrenchAccumulator {
 public:
  /// `reference_point`: m, bin frame, the point the averaged torque is taken about.
  explicit WrenchAccumulator(const Eigen::Vector3d& reference_point);

  /// Adds one substep of `dt` s: force `force` (N) and torque `torque` (N·m) about `point`
  /// (m), on a body whose point `point` moves at `velocity` (m/s) and which turns at
  /// `angular_velocity` (rad/s) — for the work.
  void add(double dt, const Eigen::Vector3d& force, const Eigen::Vector3d& torque,
           const Eigen::Vector3d& point, const Eigen::Vector3d& velocity,
           const Eigen::Vector3d& angular_velocity);

  /// The average over the time added so far (zero wrench if none).
  [[nodiscard]] IntervalWrench result() const;

 private:
  Eigen::Vector3d reference_point_;
  Eigen::Vector3d impulse_ = Eigen::Vector3d::Zero();          // N·s
  Eigen::Vector3d angular_impulse_ = Eigen::Vector3d::Zero();  // N·m·s, about reference_point_
  double work_ = 0.0;                                          // J
  double time_ = 0.0;                                          // s
  int substeps_ = 0;
};

}  // namespace furrow::coupling
