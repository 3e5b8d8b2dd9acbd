#include "dem/solver.h"

#include "dem/forces.h"
#include "dem/integrator.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace furrow::dem {

namespace {

// Sum over [0, n) of f(i) in fixed blocks, so the rounding is the same for any thread count.
template <class F>
double deterministic_sum(std::size_t n, F&& f) {
  constexpr std::size_t kBlock = 4096;
  const std::size_t nb = (n + kBlock - 1) / kBlock;
  std::vector<double> partial(nb, 0.0);
#pragma omp parallel for schedule(static)
  for (std::size_t b = 0; b < nb; ++b) {
    double acc = 0.0;
    const std::size_t end = std::min(n, (b + 1) * kBlock);
    for (std::size_t i = b * kBlock; i < end; ++i) acc += f(i);
    partial[b] = acc;
  }
  double total = 0.0;
  for (double p : partial) total += p;
  return total;
}

}  // namespace

Solver::Solver(SolverSettings settings, MaterialTable materials, ParticleState state)
    : settings_(std::move(settings)),
      materials_(std::move(materials)),
      state_(std::move(state)),
      meshes_(settings_.meshes) {
  if (!(settings_.dt > 0.0)) throw std::invalid_argument("Solver: time step must be > 0");
  if (!(settings_.skin > 0.0)) throw std::invalid_argument("Solver: Verlet skin must be > 0");
  const bool jkr = settings_.normal == NormalModel::kJkr;
  const bool net = settings_.jkr_friction_load == JkrFrictionLoad::kNet;
  switch (settings_.rolling) {
    case RollingModel::kNone:
      if (jkr && net)
        engine_.emplace<Engine<JkrNetNoRolling>>();
      else if (jkr)
        engine_.emplace<Engine<JkrNoRolling>>();
      else
        engine_.emplace<Engine<HertzMindlinNoRolling>>();
      break;
    case RollingModel::kStandard:
      if (jkr && net)
        engine_.emplace<Engine<JkrNetStandardRolling>>();
      else if (jkr)
        engine_.emplace<Engine<JkrStandardRolling>>();
      else
        engine_.emplace<Engine<HertzMindlinStandardRolling>>();
      break;
    case RollingModel::kEpsd:
      if (jkr && net)
        engine_.emplace<Engine<JkrNetEpsdRolling>>();
      else if (jkr)
        engine_.emplace<Engine<JkrEpsdRolling>>();
      else
        engine_.emplace<Engine<HertzMindlinEpsdRolling>>();
      break;
  }
  double rmin = 0.0, rmax = 0.0;
  if (state_.size() > 0) {
    const auto [lo, hi] = std::minmax_element(state_.radius.begin(), state_.radius.end());
    rmin = *lo;
    rmax = *hi;
  }
  // The largest tear-off gap over the pairs present; R* = r_max bounds walls and meshes
  // (1/R_j = 0) and, generously, particle pairs (R* ≤ r_max/2). δ_c grows as R*^{1/3}.
  if (jkr) {
    for (std::size_t a = 0; a < materials_.size(); ++a)
      for (std::size_t b = 0; b < materials_.size(); ++b)
        if (materials_.has_pair(static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b)))
          reach_ = std::max(reach_, JkrNormal::reach(materials_.pair(static_cast<std::uint16_t>(a),
                                                                     static_cast<std::uint16_t>(b)),
                                                     rmax));
  }
  register_settings_ = {settings_.skin, rmin, reach_};
  const Vec3 len = settings_.domain.length();
  const double pair_reach = 2.0 * rmax + reach_ + settings_.skin;
  for (int k = 0; k < 3; ++k) {
    if (settings_.domain.periodic[k] && len[k] < 2.0 * pair_reach) {
      std::ostringstream os;
      os << "periodic length along axis " << k << " (" << len[k]
         << " m) must be at least twice the largest contact reach 2*(2*r_max + tear-off gap + "
         << "skin) = " << 2.0 * pair_reach << " m";
      throw std::invalid_argument(os.str());
    }
  }
  // Every material pair that can meet must have an interaction.
  std::vector<bool> used(materials_.size(), false);
  for (auto m : state_.material) used[m] = true;
  for (std::size_t a = 0; a < used.size(); ++a) {
    if (!used[a]) continue;
    for (std::size_t b = 0; b < used.size(); ++b)
      if (used[b] &&
          !materials_.has_pair(static_cast<std::uint16_t>(a), static_cast<std::uint16_t>(b)))
        throw std::invalid_argument("no interaction set for materials '" +
                                    materials_.material(static_cast<std::uint16_t>(a)).name +
                                    "' and '" +
                                    materials_.material(static_cast<std::uint16_t>(b)).name + "'");
    for (const Plane& w : settings_.walls)
      if (!materials_.has_pair(static_cast<std::uint16_t>(a), w.material))
        throw std::invalid_argument("no interaction set for materials '" +
                                    materials_.material(static_cast<std::uint16_t>(a)).name +
                                    "' and wall material '" + materials_.material(w.material).name +
                                    "'");
    for (const MeshBodySettings& mb : settings_.meshes)
      if (!materials_.has_pair(static_cast<std::uint16_t>(a), mb.material))
        throw std::invalid_argument("no interaction set for materials '" +
                                    materials_.material(static_cast<std::uint16_t>(a)).name +
                                    "' and the material '" + materials_.material(mb.material).name +
                                    "' of mesh body '" + mb.name + "'");
  }
  // Energy bound: initial kinetic energy plus the work gravity can do across the domain
  // (×10 margin; walls that move may add more — their scenarios widen it).
  const double g = settings_.gravity.norm();
  const double height = len.norm();
  double mass = 0.0;
  for (double m : state_.mass) mass += m;
  total_mass_ = mass;
  energy_bound_ = 10.0 * (kinetic_energy() + mass * g * height) + 1e-12;

  if (settings_.bonds) {
    if (settings_.bonds->material_count != materials_.size())
      throw std::invalid_argument(
          "bond settings cover " + std::to_string(settings_.bonds->material_count) +
          " materials, the material table has " + std::to_string(materials_.size()));
    if (!std::isfinite(settings_.bond_formation_time))
      throw std::invalid_argument("bond formation time " +
                                  std::to_string(settings_.bond_formation_time) +
                                  " s is not allowed: it must be a finite time in s");
    bonds_.emplace(*settings_.bonds);  // validates
  }

  std::visit([this](auto& e) { rebuild(e); }, engine_);
  // Bonds formed now start unstressed: the initial force pass has nothing to add for them.
  if (bonds_ && settings_.bond_formation_time <= 0.0) {
    bonds_->create(state_, settings_.domain, time_);
    bonds_formed_ = true;
  }
  std::visit([this](auto& e) { forces(e, false); }, engine_);
}

std::size_t Solver::form_bonds() {
  if (!bonds_) throw std::logic_error("form_bonds: this run has no bond settings");
  bonds_formed_ = true;
  return bonds_->create(state_, settings_.domain, time_);
}

template <class E>
void Solver::rebuild(E& e) {
  e.reg.rebuild(state_, settings_.domain, settings_.walls, register_settings_);
  if (bonds_) bonds_->reorder(e.reg.last_order());
  if (meshes_.triangle_count() > 0) {
    e.mesh_reg.rebuild(state_, meshes_, settings_.domain, settings_.skin, reach_,
                       &e.reg.last_order());
    e.mesh_reg.set_built_with_particles(true);
  }
}

template <class E>
void Solver::forces(E& e, bool advance_bonds) {
  using Law = typename E::LawType;
  const ForceSettings fs{settings_.gravity, settings_.dt, reach_};
  // Bonds act in parallel with the contacts (bond_law.h), updated inside the contact pass at
  // the end-of-step positions and the half-step velocities, as the contact laws see them.
  // At construction (advance_bonds false) they have no force yet: they form unstressed.
  BondSet* bonds = bonds_ ? &*bonds_ : nullptr;
  if (bonds && !settings_.base_contact_while_bonded)
    compute_forces<Law, true>(fs, materials_, settings_.walls, meshes_, settings_.domain, e.reg,
                              e.mesh_reg, state_, bonds, advance_bonds);
  else
    compute_forces<Law, false>(fs, materials_, settings_.walls, meshes_, settings_.domain, e.reg,
                               e.mesh_reg, state_, bonds, advance_bonds);
  if (bonds && advance_bonds) bonds->finish_step(state_, settings_.domain, time_ + settings_.dt);
  wrenches_ = mesh_wrenches(state_, meshes_, e.mesh_reg);
}

template <class E>
void Solver::step_with(E& e) {
  const double dt = settings_.dt;
  if (bonds_ && !bonds_formed_ && time_ >= settings_.bond_formation_time - 0.5 * dt) {
    bonds_->create(state_, settings_.domain, time_);
    bonds_formed_ = true;
  }
  kick_drift(state_, dt);
  for (Plane& w : settings_.walls) w.point += dt * w.velocity;
  meshes_.advance(time_, dt);
  if (e.reg.needs_rebuild(state_, settings_.walls))
    rebuild(e);
  else if (e.mesh_reg.needs_rebuild(state_, meshes_)) {
    e.mesh_reg.rebuild(state_, meshes_, settings_.domain, settings_.skin, reach_, nullptr);
    e.mesh_reg.set_built_with_particles(false);
  }
  forces(e, true);
  kick(state_, dt);
  time_ += dt;
  ++steps_;
}

void Solver::step() {
  std::visit([this](auto& e) { step_with(e); }, engine_);
}

void Solver::set_wall_motion(std::size_t wall, const Vec3& point, const Vec3& velocity) {
  settings_.walls.at(wall).point = point;
  settings_.walls.at(wall).velocity = velocity;
}

double Solver::kinetic_energy() const {
  const ParticleState& s = state_;
  return deterministic_sum(s.size(), [&s](std::size_t i) {
    return 0.5 * s.mass[i] * s.velocity[i].squaredNorm() +
           0.5 / s.inv_inertia[i] * s.angular_velocity[i].squaredNorm();
  });
}

Vec3 Solver::wall_force(std::size_t w) const {
  return std::visit(
      [w](const auto& e) {
        Vec3 f = Vec3::Zero();
        for (std::size_t k = 0; k < e.reg.wall_index.size(); ++k)
          if (e.reg.wall_index[k] == w) f -= e.reg.wall_force[k];
        return f;
      },
      engine_);
}

namespace {

// The coupling's pose and twist must be finite; anything else means the driver went unstable.
void check_mesh_state(const std::string& name, double time, const Pose& pose, const Twist& twist) {
  if (!pose.position.allFinite() || !pose.orientation.coeffs().allFinite() ||
      !(pose.orientation.norm() > 0.5) || !twist.linear.allFinite() || !twist.angular.allFinite()) {
    std::ostringstream os;
    os << "mesh body '" << name << "' was given a non-finite or zero pose or twist"
       << " at t = " << time << " s (position " << pose.position.transpose() << ", quaternion "
       << pose.orientation.coeffs().transpose() << ", velocity " << twist.linear.transpose()
       << ", angular velocity " << twist.angular.transpose()
       << "); the caller driving it (the coupling) has gone unstable";
    throw InstabilityError(os.str());
  }
}

}  // namespace

void Solver::set_mesh_state(std::size_t b, const Pose& pose, const Twist& twist) {
  if (b >= meshes_.body_count())
    throw std::out_of_range("set_mesh_state: no mesh body " + std::to_string(b));
  check_mesh_state(meshes_.body(b).name, time_, pose, twist);
  meshes_.set_state(b, pose, twist);
}

void Solver::place_mesh(std::size_t b, const Pose& pose, const Twist& twist) {
  if (b >= meshes_.body_count())
    throw std::out_of_range("place_mesh: no mesh body " + std::to_string(b));
  check_mesh_state(meshes_.body(b).name, time_, pose, twist);
  meshes_.place(b, pose, twist);
}

std::vector<Vec3> Solver::mesh_triangle_forces(std::size_t b) const {
  if (b >= meshes_.body_count())
    throw std::out_of_range("mesh_triangle_forces: no mesh body " + std::to_string(b));
  const std::uint32_t first = meshes_.first_triangle(b);
  std::vector<Vec3> f(meshes_.first_triangle(b + 1) - first, Vec3::Zero());
  std::visit(
      [&](const auto& e) {
        for (const auto& block : e.mesh_reg.blocks)
          for (int q = 0; q < block.count; ++q)
            if (block.contact[q].body == b)
              f[block.contact[q].triangle - first] -= block.contact[q].force;
      },
      engine_);
  return f;
}

Solver::MeshContactStats Solver::mesh_contact_stats() const {
  return std::visit(
      [](const auto& e) {
        MeshContactStats st;
        for (const auto& block : e.mesh_reg.blocks) {
          st.contacts += block.count;
          st.dropped += block.overflow;
        }
        return st;
      },
      engine_);
}

std::uint64_t Solver::mesh_candidate_builds() const {
  return std::visit([](const auto& e) { return e.mesh_reg.builds; }, engine_);
}

Solver::ContactStats Solver::contact_stats() const {
  const ParticleState& s = state_;
  const Domain& d = settings_.domain;
  return std::visit(
      [&](const auto& e) {
        ContactStats st;
        for (std::size_t i = 0; i < s.size(); ++i) {
          for (std::uint32_t k = e.reg.row_start[i]; k < e.reg.row_start[i + 1]; ++k) {
            const std::uint32_t j = e.reg.partner[k];
            const double rs = s.radius[i] + s.radius[j];
            const double dist2 = d.minimum_image(s.position[i] - s.position[j]).squaredNorm();
            if (dist2 >= rs * rs) continue;
            ++st.contacts;
            const double rel = (rs - std::sqrt(dist2)) / std::min(s.radius[i], s.radius[j]);
            if (rel > st.max_relative_overlap) {
              st.max_relative_overlap = rel;
              st.worst_id = s.id[i];
              st.worst_partner = "particle " + std::to_string(s.id[j]);
            }
          }
          for (std::uint32_t k = e.reg.wall_start[i]; k < e.reg.wall_start[i + 1]; ++k) {
            const double ov =
                s.radius[i] - settings_.walls[e.reg.wall_index[k]].distance(s.position[i]);
            if (ov / s.radius[i] > st.max_relative_overlap) {
              st.max_relative_overlap = ov / s.radius[i];
              st.worst_id = s.id[i];
              st.worst_partner = "wall " + std::to_string(e.reg.wall_index[k]);
            }
          }
          if (i < e.mesh_reg.block_of.size() && e.mesh_reg.block_of[i] != e.mesh_reg.kNoBlock) {
            const auto& block = e.mesh_reg.blocks[e.mesh_reg.block_of[i]];
            for (int q = 0; q < block.count; ++q)
              if (block.contact[q].overlap / s.radius[i] > st.max_relative_overlap) {
                st.max_relative_overlap = block.contact[q].overlap / s.radius[i];
                st.worst_id = s.id[i];
                st.worst_partner = "mesh " + meshes_.body(block.contact[q].body).name;
              }
          }
        }
        return st;
      },
      engine_);
}

std::size_t Solver::neighbor_pair_count() const {
  return std::visit([](const auto& e) { return e.reg.pair_count(); }, engine_);
}

std::uint64_t Solver::neighbor_builds() const {
  return std::visit([](const auto& e) { return e.reg.builds; }, engine_);
}

Solver::Health Solver::check_health() const {
  const ParticleState& s = state_;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (!s.position[i].allFinite() || !s.velocity[i].allFinite() ||
        !s.angular_velocity[i].allFinite()) {
      std::ostringstream os;
      os << "particle id " << s.id[i] << " has a non-finite position or velocity at t = " << time_
         << " s (step " << steps_ << "); likely cause: a time step above the stable one or a "
         << "non-physical input (zero radius or mass); remedy: reduce dt_s or check the inputs";
      throw InstabilityError(os.str());
    }
  }
  // Through a wall: a particle more than its diameter behind one has left the domain (the
  // wall's contact could not stop it within a step).
  for (std::size_t w = 0; w < settings_.walls.size(); ++w) {
    const Plane& p = settings_.walls[w];
    for (std::size_t i = 0; i < s.size(); ++i) {
      if (p.distance(s.position[i]) < -2.0 * s.radius[i]) {
        std::ostringstream os;
        os << "particle id " << s.id[i] << " left the domain through wall " << w
           << " at t = " << time_ << " s (step " << steps_ << "), at (" << s.position[i].transpose()
           << ") m, " << -p.distance(s.position[i]) << " m behind it; likely cause: a time step "
           << "above the stable one (it crossed the wall within a step) or a mesh pushing it "
           << "through; remedy: reduce dt_s or the mesh's speed";
        throw InstabilityError(os.str());
      }
    }
  }
  const ContactStats cs = contact_stats();
  const double ov = cs.max_relative_overlap;
  if (ov > 0.5) {
    std::ostringstream os;
    os << "an overlap of " << ov * 100 << " % of the smaller radius at t = " << time_ << " s (step "
       << steps_ << ") between particle id " << cs.worst_id << " and " << cs.worst_partner
       << ": contacts are far too soft for the impact speeds, or the "
       << "time step is too large; remedy: raise the modulus, lower impact speeds or dt_s";
    throw InstabilityError(os.str());
  }
  const double ke = kinetic_energy();
  // Moving meshes can give every particle up to twice their speed (an elastic bounce);
  // the largest speed seen so far counts, since particles stay fast after a mesh stops.
  if (meshes_.body_count()) max_mesh_speed_ = std::max(max_mesh_speed_, meshes_.max_vertex_speed());
  const double vmesh = 2.0 * max_mesh_speed_;
  const double bound = energy_bound_ + 10.0 * 0.5 * total_mass_ * vmesh * vmesh;
  if (ke > bound) {
    std::ostringstream os;
    os << "kinetic energy " << ke << " J at t = " << time_ << " s exceeds " << bound
       << " J, ten times what gravity, the initial motion and the moving meshes can supply: an "
       << "energy blow-up (time step above the stable one?); remedy: reduce dt_s";
    throw InstabilityError(os.str());
  }
  return {ke, cs};
}

std::size_t Solver::memory_bytes() const {
  const ParticleState& s = state_;
  std::size_t b = s.size() * (5 * sizeof(Vec3) + 4 * sizeof(double) + sizeof(Quat) +
                              sizeof(std::uint16_t) + sizeof(std::uint32_t));
  b += std::visit([](const auto& e) { return e.reg.memory_bytes() + e.mesh_reg.memory_bytes(); },
                  engine_);
  return b;
}

}  // namespace furrow::dem
