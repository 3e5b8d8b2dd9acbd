// The soil as the co-simulator sees it: something that, given the opener's path over one
// coupling interval, advances itself through that interval and returns the wrench it
// exerted on the opener. The DEM soil bin (dem_soil.h) is one; a known spring–damper
// (spring_damper_soil.h) stands in for it to check the coupling against a monolithic run.
// One virtual call per coupling interval (1e-4 s), never per contact.
#pragma once

#include "coupling/interval_wrench.h"
#include "coupling/opener_path.h"
#include "dem/state_archive.h"

namespace furrow::coupling {

class SoilSide {
 public:
  virtual ~SoilSide() = default;
  /// Advances the soil from the path's start time to its end with the opener moving along
  /// `path`; returns the impulse-averaged wrench on the opener, torque about
  /// path.end.position (the opener frame's origin at the interval's end).
  virtual IntervalWrench advance(const OpenerPath& path) = 0;
  /// Checkpoints (CoSimulator::save_state): what evolves in the soil. A soil without state
  /// of its own (a pure function of the path, like the spring–damper) saves nothing.
  virtual void save_state(dem::StateArchive& /*archive*/) const {}
  virtual void restore_state(const dem::StateArchive& /*archive*/) {}
};

}  // namespace furrow::coupling
