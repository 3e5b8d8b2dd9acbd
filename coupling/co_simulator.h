// The fixed-step co-simulation of the planter (mbd/) and the soil (dem/, or a stand-in).
//
// The scheme (conventional serial staggered, the multibody side leads):
//   at t_n the machine holds W_{n−½}, the soil's impulse-averaged wrench of the previous
//   interval (zero before the first one);
//   1. the machine steps t_n → t_{n+1} with W_{n−½} held constant (zero-order
//      extrapolation of the soil's wrench: the one step of lag is the scheme's error);
//   2. the opener's poses and twists at t_n and t_{n+1} define its path over the interval
//      (opener_path.h: C¹ in position);
//   3. the soil advances t_n → t_{n+1} along that path in as many substeps as its stable
//      step needs and returns W_{n+½}, averaged over the interval by impulse;
//   4. W_{n+½} is handed to the machine for its next step.
// Nothing else is extrapolated or iterated; both sides are always at the same time after
// a coupling step. The scheme is first order in the coupling step Δt: against a monolithic
// run of the same machine and a known spring–damper soil the error halves when Δt halves
// (tests/coupling/test_co_simulator.cpp; docs/coupling.md).
//
// Energy across the interface: the soil side reports the work its forces did on the opener
// along the path (Σ F·v δt over substeps); the machine side the work of the wrench it was
// given over its own motion (F·Δx + τ·Δθ per step). Their difference is the energy the
// coupling itself created (> 0) or destroyed (< 0), reported so a user can see it is small.
#pragma once

#include "coupling/soil_side.h"
#include "mbd/planter_row_unit.h"

#include <cstdint>

namespace furrow::coupling {

/// Work across the interface since the start, J.
struct InterfaceEnergy {
  double soil_side = 0.0;     ///< J, work of the soil's forces on the opener, soil side
  double machine_side = 0.0;  ///< J, work of the applied wrench on the machine's opener
  /// J, machine_side − soil_side: energy the coupling scheme added (> 0) or removed (< 0).
  [[nodiscard]] double coupling_error() const { return machine_side - soil_side; }
};

class CoSimulator {
 public:
  /// The coupling step is the machine's time step (PlanterRowUnit::time_step(), the study's
  /// 1e-4 s). Both references must outlive the co-simulator.
  CoSimulator(mbd::PlanterRowUnit& machine, SoilSide& soil);

  /// One coupling step of time_step() s (steps 1–4 above).
  void step();

  [[nodiscard]] double time() const { return machine_.time(); }            ///< s
  [[nodiscard]] double time_step() const { return machine_.time_step(); }  ///< s
  [[nodiscard]] std::uint64_t steps() const { return steps_; }
  /// The soil's wrench of the last interval (applied by the machine in its next step).
  [[nodiscard]] const IntervalWrench& last_interval() const { return last_; }
  /// The wrench the machine held during the last step (= the interval before the last).
  [[nodiscard]] const mbd::Wrench& applied_wrench() const { return applied_; }
  [[nodiscard]] const InterfaceEnergy& energy() const { return energy_; }

  /// Checkpoint of the whole coupled state: this layer's held wrenches, energy and count
  /// ("coupling/"), the machine's state ("mbd/") and the soil's (SoilSide::save_state).
  void save_state(dem::StateArchive& archive) const;
  /// Continues from save_state()'s archive; the machine and soil must be built from the
  /// same configuration. Throws dem::ArchiveError naming a missing or mismatched field.
  void restore_state(const dem::StateArchive& archive);

  [[nodiscard]] mbd::PlanterRowUnit& machine() { return machine_; }
  [[nodiscard]] const mbd::PlanterRowUnit& machine() const { return machine_; }

 private:
  // This layer's own evolving fields, one list for saving and restoring.
  template <class Self, class V>
  static void state_fields(Self& s, V& v) {
    v("last_interval", s.last_);
    v("applied", s.applied_);
    v("energy", s.energy_);
    v("steps", s.steps_);
  }

  mbd::PlanterRowUnit& machine_;
  SoilSide& soil_;
  IntervalWrench last_;  // W_{n+½}: held by the machine in the next step
  mbd::Wrench applied_;  // held during the last step
  InterfaceEnergy energy_;
  std::uint64_t steps_ = 0;
};

}  // namespace furrow::coupling
