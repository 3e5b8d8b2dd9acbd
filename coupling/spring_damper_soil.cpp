#include "coupling/spring_damper_soil.h"

#include <algorithm>
#include <stdexcept>

namespace furrow::coupling {

SpringDamperSoil::SpringDamperSoil(const SpringDamperSoilParams& params) : p_(params) {
  if (!(p_.stiffness >= 0.0) || !(p_.damping >= 0.0) || !(p_.draft_ratio >= 0.0) ||
      p_.substeps < 1 || !p_.tip.allFinite())
    throw std::invalid_argument(
        "SpringDamperSoil: stiffness, damping and draft ratio must be >= 0, substeps >= 1");
}

mbd::Wrench SpringDamperSoil::wrench_at(const mbd::Pose& pose, const mbd::Twist& twist) const {
  mbd::Wrench w;
  w.reference_point = pose.position;
  const Eigen::Vector3d arm = pose.orientation * p_.tip;
  const Eigen::Vector3d tip = pose.position + arm;
  const double depth = -tip.z();
  if (depth <= 0.0) return w;
  const double sink_rate = -(twist.linear + twist.angular.cross(arm)).z();
  const double lift = std::max(0.0, p_.stiffness * depth + p_.damping * sink_rate);
  w.force = Eigen::Vector3d(-p_.draft_ratio * lift, 0.0, lift);
  w.torque = arm.cross(w.force);
  return w;
}

IntervalWrench SpringDamperSoil::advance(const OpenerPath& path) {
  WrenchAccumulator acc(path.end.position);
  const double dt = path.duration / p_.substeps;
  mbd::Pose pose;
  mbd::Twist twist;
  for (int k = 1; k <= p_.substeps; ++k) {
    path.at(dt * k, pose, twist);
    const mbd::Wrench w = wrench_at(pose, twist);
    acc.add(dt, w.force, w.torque, w.reference_point, twist.linear, twist.angular);
  }
  return acc.result();
}

}  // namespace furrow::coupling
