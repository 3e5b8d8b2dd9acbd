#include "coupling/interval_wrench.h"

namespace furrow::coupling {

WrenchAccumulator::WrenchAccumulator(const Eigen::Vector3d& reference_point)
    : reference_point_(reference_point) {}

void WrenchAccumulator::add(double dt, const Eigen::Vector3d& force, const Eigen::Vector3d& torque,
                            const Eigen::Vector3d& point, const Eigen::Vector3d& velocity,
                            const Eigen::Vector3d& angular_velocity) {
  impulse_ += dt * force;
  angular_impulse_ += dt * (torque + (point - reference_point_).cross(force));
  work_ += dt * (force.dot(velocity) + torque.dot(angular_velocity));
  time_ += dt;
  ++substeps_;
}

IntervalWrench WrenchAccumulator::result() const {
  IntervalWrench r;
  r.mean.reference_point = reference_point_;
  if (time_ > 0.0) {
    r.mean.force = impulse_ / time_;
    r.mean.torque = angular_impulse_ / time_;
  }
  r.work = work_;
  r.duration = time_;
  r.substeps = substeps_;
  return r;
}

}  // namespace furrow::coupling
