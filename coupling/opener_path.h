// The opener's motion over one coupling interval, as the multibody side gives it: its pose
// and twist at both ends. The soil side moves the opener mesh along this path through its
// substeps, so the mesh moves smoothly from one multibody pose to the next.
//
// In between the ends: the position of the opener frame's origin follows the cubic Hermite
// curve through both end positions with both end velocities (so the path is C¹ across
// interval boundaries: no velocity jump at a coupling step); the orientation follows the
// slerp between the end orientations, which turns at the constant angular velocity
// ω = log(q₁ q₀⁻¹)/Δt. The end angular velocities are not matched: the parallelogram
// linkage keeps the opener's attitude, so its rotation over a 1e-4 s interval is tiny.
#pragma once

#include "mbd/body_state.h"

namespace furrow::coupling {

struct OpenerPath {
  mbd::Pose start;         ///< opener frame at the interval's start, bin frame
  mbd::Twist start_twist;  ///< m/s, rad/s, bin frame, at the start
  mbd::Pose end;           ///< at the end
  mbd::Twist end_twist;    ///< at the end
  double duration = 0.0;   ///< s, the coupling interval Δt, > 0

  /// Pose and twist at `tau` s after the start, tau in [0, duration] (clamped).
  void at(double tau, mbd::Pose& pose, mbd::Twist& twist) const;
};

}  // namespace furrow::coupling
