// The DEM soil bin as the co-simulator's soil side: one mesh body of a dem::Solver (the
// opener) is moved along the multibody path through as many DEM steps as the interval holds.
#pragma once

#include "coupling/soil_side.h"
#include "dem/solver.h"

#include <cstddef>

namespace furrow::coupling {

class DemSoil final : public SoilSide {
 public:
  /// `solver` owns the particles and the mesh body `body` (the opener); `mesh_in_opener` is
  /// the mesh's body frame in the opener frame of the multibody side (m, rotation). The
  /// solver's DEM step must divide every interval it is asked to advance.
  DemSoil(dem::Solver& solver, std::size_t body, const dem::Pose& mesh_in_opener);

  /// Steps the solver n = Δt / dt_DEM times (n must be a whole number to 1e-6, else
  /// std::invalid_argument): before substep k the mesh is placed at the path's pose and
  /// twist at the substep's end (Solver::place_mesh), so every contact force of that
  /// substep acts on the pose the multibody path gives. The wrench of each substep is the
  /// solver's mesh_wrench (minus the sum of the contact forces on the particles).
  IntervalWrench advance(const OpenerPath& path) override;

  /// The mesh's pose for an opener pose, and its twist (the velocity of the mesh origin).
  [[nodiscard]] dem::Pose mesh_pose(const mbd::Pose& opener) const;
  [[nodiscard]] dem::Twist mesh_twist(const mbd::Pose& opener, const mbd::Twist& twist) const;

  /// The DEM solver's whole state, under "dem/" (dem::Solver::save_state).
  void save_state(dem::StateArchive& archive) const override { solver_.save_state(archive); }
  void restore_state(const dem::StateArchive& archive) override { solver_.restore_state(archive); }

  [[nodiscard]] dem::Solver& solver() { return solver_; }
  [[nodiscard]] std::size_t body() const { return body_; }

 private:
  dem::Solver& solver_;
  std::size_t body_;
  dem::Pose mount_;  // mesh frame in the opener frame
};

}  // namespace furrow::coupling
