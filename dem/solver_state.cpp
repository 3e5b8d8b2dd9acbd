// Solver::save_state / restore_state: the checkpoint of the DEM side.
#include "dem/solver.h"

namespace furrow::dem {

namespace {

// The solver's own scalars and the pieces it owns, in one list for both directions.
template <class Visitor>
void scalar_fields(Visitor& v, double& time, std::uint64_t& steps, bool& bonds_formed,
                   double& energy_bound, double& total_mass, double& max_mesh_speed,
                   double& reach) {
  v("time", time);
  v("steps", steps);
  v("bonds_formed", bonds_formed);
  v("energy_bound", energy_bound);
  v("total_mass", total_mass);
  v("max_mesh_speed", max_mesh_speed);
  v("reach", reach);
}

}  // namespace

void Solver::save_state(StateArchive& archive, const std::string& prefix) const {
  ArchiveWriter w(archive, prefix);
  auto time = time_;
  auto steps = steps_;
  auto formed = bonds_formed_;
  auto bound = energy_bound_;
  auto mass = total_mass_;
  auto speed = max_mesh_speed_;
  auto reach = reach_;
  scalar_fields(w, time, steps, formed, bound, mass, speed, reach);
  w("engine", static_cast<std::uint32_t>(engine_.index()));
  w("walls", settings_.walls);
  w("mesh_wrenches", wrenches_);
  auto ps = w.nested("particles");
  ParticleState::state_fields(state_, ps);
  auto ms = w.nested("meshes");
  MeshScene::state_fields(meshes_, ms);
  std::visit(
      [&](const auto& e) {
        auto r = w.nested("register");
        std::decay_t<decltype(e.reg)>::state_fields(e.reg, r);
        auto m = w.nested("mesh_register");
        std::decay_t<decltype(e.mesh_reg)>::state_fields(e.mesh_reg, m);
      },
      engine_);
  w("has_bonds", static_cast<std::uint8_t>(bonds_.has_value()));
  if (bonds_) {
    auto b = w.nested("bonds");
    BondSet::state_fields(*bonds_, b);
  }
}

void Solver::restore_state(const StateArchive& archive, const std::string& prefix) {
  const ArchiveReader r(archive, prefix);
  std::uint32_t engine = 0;
  r("engine", engine);
  if (engine != engine_.index())
    throw ArchiveError("checkpoint field " + prefix + "engine: the checkpoint was written with " +
                       "another contact-law composition (variant " + std::to_string(engine) +
                       ", this run " + std::to_string(engine_.index()) + ")");
  std::uint8_t has_bonds = 0;
  r("has_bonds", has_bonds);
  if ((has_bonds != 0) != bonds_.has_value())
    throw ArchiveError("checkpoint field " + prefix + "has_bonds: the checkpoint was written " +
                       (has_bonds ? "with" : "without") + " bonds, this run is " +
                       (bonds_ ? "with" : "without"));
  std::vector<Plane> walls;
  r("walls", walls);
  if (walls.size() != settings_.walls.size())
    throw ArchiveError("checkpoint field " + prefix + "walls: " + std::to_string(walls.size()) +
                       " walls, this run has " + std::to_string(settings_.walls.size()));
  ParticleState particles;
  auto ps = r.nested("particles");
  ParticleState::state_fields(particles, ps);
  particles.check_consistent();
  if (particles.size() != state_.size())
    throw ArchiveError("checkpoint field " + prefix +
                       "particles: " + std::to_string(particles.size()) +
                       " particles, this run has " + std::to_string(state_.size()));
  scalar_fields(r, time_, steps_, bonds_formed_, energy_bound_, total_mass_, max_mesh_speed_,
                reach_);
  settings_.walls = std::move(walls);
  state_ = std::move(particles);
  r("mesh_wrenches", wrenches_);
  auto ms = r.nested("meshes");
  MeshScene::state_fields(meshes_, ms);
  std::visit(
      [&](auto& e) {
        auto rr = r.nested("register");
        std::decay_t<decltype(e.reg)>::state_fields(e.reg, rr);
        auto m = r.nested("mesh_register");
        std::decay_t<decltype(e.mesh_reg)>::state_fields(e.mesh_reg, m);
      },
      engine_);
  if (bonds_) {
    auto b = r.nested("bonds");
    BondSet::state_fields(*bonds_, b);
  }
}

std::uint64_t Solver::state_hash() const {
  StateArchive a;
  save_state(a);
  return archive_hash(a);
}

}  // namespace furrow::dem
