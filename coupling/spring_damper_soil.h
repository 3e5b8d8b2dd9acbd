// A known spring–damper standing in for the soil, to check the coupling scheme: the soil
// pushes the opener tip up in proportion to its depth below the surface z = 0 and to its
// sinking speed, and drags it back in proportion to the lift. With the same law applied
// inside the multibody step (wrench_at, the monolithic reference) the coupled run must
// agree to the scheme's first-order error (tests/coupling/test_co_simulator.cpp).
#pragma once

#include "coupling/soil_side.h"

#include <Eigen/Core>

namespace furrow::coupling {

struct SpringDamperSoilParams {
  double stiffness = 0.0;    ///< N/m, vertical, per metre of tip depth, >= 0
  double damping = 0.0;      ///< N·s/m, vertical, on the tip's sinking speed, >= 0
  double draft_ratio = 0.0;  ///< 1, draft (−x) / lift, >= 0
  Eigen::Vector3d tip = Eigen::Vector3d::Zero();  ///< m, the loaded point in opener coords
  int substeps = 10;                              ///< soil-side steps per coupling interval, >= 1
};

class SpringDamperSoil final : public SoilSide {
 public:
  explicit SpringDamperSoil(const SpringDamperSoilParams& params);

  /// The soil's wrench on an opener at `pose` moving with `twist`, torque about
  /// pose.position; zero while the tip is above the surface. N, N·m.
  [[nodiscard]] mbd::Wrench wrench_at(const mbd::Pose& pose, const mbd::Twist& twist) const;

  /// Substeps the path like the DEM side: the law at each substep's end pose.
  IntervalWrench advance(const OpenerPath& path) override;

 private:
  SpringDamperSoilParams p_;
};

}  // namespace furrow::coupling
