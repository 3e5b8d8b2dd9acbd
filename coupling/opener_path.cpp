#include "coupling/opener_path.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <stdexcept>

namespace furrow::coupling {

void OpenerPath::at(double tau, mbd::Pose& pose, mbd::Twist& twist) const {
  if (!(duration > 0.0)) throw std::invalid_argument("OpenerPath: duration must be > 0 s");
  const double h = duration;
  const double s = std::clamp(tau / h, 0.0, 1.0);
  // Cubic Hermite basis on s in [0, 1] and its derivative (d/dτ = d/ds / h).
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s;
  const double h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1;
  const double d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  const Eigen::Vector3d& p0 = start.position;
  const Eigen::Vector3d& p1 = end.position;
  const Eigen::Vector3d m0 = h * start_twist.linear, m1 = h * end_twist.linear;
  pose.position = h00 * p0 + h10 * m0 + h01 * p1 + h11 * m1;
  twist.linear = (d00 * p0 + d10 * m0 + d01 * p1 + d11 * m1) / h;

  Eigen::Quaterniond q0 = start.orientation.normalized();
  Eigen::Quaterniond q1 = end.orientation.normalized();
  if (q0.dot(q1) < 0.0) q1.coeffs() *= -1.0;  // the short way round
  pose.orientation = q0.slerp(s, q1);
  const Eigen::AngleAxisd rel(q1 * q0.conjugate());
  twist.angular = rel.angle() * rel.axis() / h;
}

}  // namespace furrow::coupling
