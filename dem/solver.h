// The DEM time loop: one velocity-Verlet step over (settings, materials, state), with the
// contact-law composition chosen once, at construction.
//
// Stages of a step (the fields each writes are listed in particle_state.h):
//   integrate  kick_drift: v, ω half-kick; x drift; orientation
//   walls      planes translate by their velocity; mesh bodies move (mesh_scene.h)
//   broad      contact register rebuilt if the skin is used up (re-sorts particles); else
//              the mesh candidates alone if particles and meshes have closed a skin
//   forces     contact laws + gravity → force, torque; then the mesh bodies' wrenches
//   integrate  kick: second half-kick
#pragma once

#include "dem/bond_set.h"
#include "dem/contact_law.h"
#include "dem/contact_register.h"
#include "dem/domain.h"
#include "dem/material.h"
#include "dem/mesh_register.h"
#include "dem/mesh_scene.h"
#include "dem/particle_state.h"
#include "dem/state_archive.h"

#include <cstdint>
#include <optional>
#include <stdexcept>
#include <string>
#include <variant>
#include <vector>

namespace furrow::dem {

struct SolverSettings {
  Domain domain;
  std::vector<Plane> walls;
  Vec3 gravity = Vec3(0, 0, -9.81);  ///< m/s², world frame
  double dt = 0.0;                   ///< s, > 0 (see time_step.h)
  double skin = 0.0;                 ///< Verlet skin, m, > 0
  RollingModel rolling = RollingModel::kStandard;
  NormalModel normal = NormalModel::kHertz;  ///< kJkr: cohesion with each pair's γ (jkr.h)
  /// With kJkr: which normal force limits friction and rolling (jkr.h). kRepulsive: EDEM's
  /// description, the default; kNet: the net normal force. Ignored for kHertz.
  JkrFrictionLoad jkr_friction_load = JkrFrictionLoad::kRepulsive;
  std::vector<MeshBodySettings> meshes;  ///< rigid triangulated bodies (mesh_body.h)
  /// Bonds between particles (bond_set.h, EDEM Bonding V2); none without a value.
  std::optional<BondSettings> bonds;
  /// When the bonds form, s: at the start of the first step at or after this time; ≤ 0 forms
  /// them at construction. Solver::form_bonds() forms bonds at any time (a scenario event)
  /// and supersedes the schedule.
  double bond_formation_time = 0.0;
  /// While a pair is bonded, whether the base contact law (Hertz–Mindlin, JKR) acts as well.
  /// true: EDEM's and the study's combination (bond forces add to the base contact). false:
  /// bonded pairs feel the bond alone, as LIGGGHTS' disableNormalWhenBonded and LAMMPS'
  /// bpm bonds by default; after breakage the base contact acts in either case.
  bool base_contact_while_bonded = true;
};

/// Thrown when the state goes non-physical; what() says which particle, when, and why.
class InstabilityError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

class Solver {
 public:
  /// Takes the materials (finalised) and the initial state; builds the contact register
  /// and the initial forces.
  Solver(SolverSettings settings, MaterialTable materials, ParticleState state);

  /// Advances one time step.
  void step();

  [[nodiscard]] double time() const { return time_; }  ///< s
  [[nodiscard]] std::uint64_t step_count() const { return steps_; }
  [[nodiscard]] const ParticleState& state() const { return state_; }
  [[nodiscard]] const SolverSettings& settings() const { return settings_; }
  [[nodiscard]] const MaterialTable& materials() const { return materials_; }
  /// How far beyond touch a contact can persist in this run, m: the largest JKR tear-off gap
  /// |δ_c| over the material pairs present, at R* = the largest radius (0 without JKR).
  [[nodiscard]] double contact_reach() const { return reach_; }

  // --- bonds ---
  /// The bonds, or nullptr when the run has none (settings().bonds empty).
  [[nodiscard]] const BondSet* bonds() const { return bonds_ ? &*bonds_ : nullptr; }
  /// The same, to adjust bond parameters between steps (BondSet::scale_strength).
  [[nodiscard]] BondSet* bonds() { return bonds_ ? &*bonds_ : nullptr; }
  /// Forms bonds now between the particles within the bonds' contact radius (pairs already
  /// bonded, or bonded once and broken, are skipped). Returns the number formed. Throws
  /// std::logic_error if the run has no bond settings.
  std::size_t form_bonds();
  /// Whether the scheduled bond formation (bond_formation_time) has happened.
  [[nodiscard]] bool bonds_formed() const { return bonds_formed_; }

  /// Moves a wall (its point and velocity); takes effect from the next step. m, m/s.
  void set_wall_motion(std::size_t wall, const Vec3& point, const Vec3& velocity);

  /// Translational + rotational kinetic energy, J (a deterministic sum).
  [[nodiscard]] double kinetic_energy() const;
  /// Force exerted by the particles on wall w in the last force stage, N, world frame.
  [[nodiscard]] Vec3 wall_force(std::size_t w) const;

  // --- mesh bodies ---
  [[nodiscard]] const MeshScene& meshes() const { return meshes_; }
  /// Wrench of the particles on mesh body b in the last force stage (world frame, torque
  /// about the body's reference point), exactly minus what the body applied to them.
  [[nodiscard]] const Wrench& mesh_wrench(std::size_t b) const { return wrenches_.at(b); }
  /// Sets mesh body b's pose and twist now (the coupling layer's entry point); the body then
  /// moves with that twist through the next step. Its prescribed motion, if any, is dropped.
  /// A non-finite pose or twist throws InstabilityError naming the body.
  void set_mesh_state(std::size_t b, const Pose& pose, const Twist& twist);
  /// Places mesh body b at `pose` moving with `twist` as its state at the end of the next
  /// step: that step does not move it, and its contact forces (mesh_wrench) are computed at
  /// this pose and twist. The coupling layer calls this before every substep with the pose
  /// its interpolated multibody path has at the substep's end. Same checks as set_mesh_state.
  void place_mesh(std::size_t b, const Pose& pose, const Twist& twist);
  /// Force of the particles on each triangle of body b in the last force stage, N, world
  /// frame, one entry per triangle of the body's mesh.
  [[nodiscard]] std::vector<Vec3> mesh_triangle_forces(std::size_t b) const;
  /// Particle–mesh contacts in the last force stage, and contacts dropped for want of room
  /// (mesh_register.h; nonzero only for pathological geometry).
  struct MeshContactStats {
    std::size_t contacts = 0;
    std::size_t dropped = 0;
  };
  [[nodiscard]] MeshContactStats mesh_contact_stats() const;
  [[nodiscard]] std::uint64_t mesh_candidate_builds() const;
  /// Contacts in the current state, from one walk over the lists.
  struct ContactStats {
    std::size_t contacts = 0;           ///< particle–particle pairs with overlap > 0
    double max_relative_overlap = 0.0;  ///< largest overlap / smaller radius, walls included, 1
    std::uint32_t worst_id = 0;         ///< stable id of the particle with that overlap
    /// Its partner: "particle <id>", "wall <index>" or "mesh <name>" ("" if no contact).
    std::string worst_partner;
  };
  [[nodiscard]] ContactStats contact_stats() const;
  [[nodiscard]] std::size_t contact_count() const { return contact_stats().contacts; }
  [[nodiscard]] double max_relative_overlap() const { return contact_stats().max_relative_overlap; }
  /// Candidate pairs in the neighbour list (contacts plus pairs within the skin).
  [[nodiscard]] std::size_t neighbor_pair_count() const;
  [[nodiscard]] std::uint64_t neighbor_builds() const;
  /// Throws InstabilityError if any position or velocity is not finite, a particle is more
  /// than its diameter behind a wall (it left the domain), an overlap exceeds half the
  /// smaller radius, or the kinetic energy exceeds what gravity and the initial motion can
  /// supply (energy blow-up). Each message names the particle, the time and step, the likely
  /// cause and the remedy.
  /// What check_health() measured, for callers that also record it.
  struct Health {
    double kinetic_energy = 0.0;  ///< J
    ContactStats contacts;
  };
  Health check_health() const;

  /// Bytes held by the state and the contact register (for the benchmarks).
  [[nodiscard]] std::size_t memory_bytes() const;

  // --- checkpoints (dem/state_archive.h) ---
  /// Everything that evolves: particles, contact and mesh-contact history and lists (with
  /// their build state, so a restored run rebuilds when the saved one would), bonds intact
  /// and broken, mesh poses and twists, wall motion, time and counters; under "<prefix>".
  void save_state(StateArchive& archive, const std::string& prefix = "dem/") const;
  /// Continues from a saved state: this solver must be built from the same settings,
  /// materials and initial particle count (the run's configuration); then the run goes on
  /// bit for bit as the saved one would have. Throws ArchiveError naming a missing or
  /// mismatched field (another contact law, bonds on in one and not the other).
  void restore_state(const StateArchive& archive, const std::string& prefix = "dem/");
  /// Hash of save_state()'s blobs: equal hashes mean bit-identical states.
  [[nodiscard]] std::uint64_t state_hash() const;

 private:
  template <class Law>
  struct Engine {
    using LawType = Law;
    ContactRegister<typename Law::History> reg;
    MeshRegister<typename Law::History> mesh_reg;
  };
  using EngineVariant =
      std::variant<Engine<HertzMindlinNoRolling>, Engine<HertzMindlinStandardRolling>,
                   Engine<HertzMindlinEpsdRolling>, Engine<JkrNoRolling>,
                   Engine<JkrStandardRolling>, Engine<JkrEpsdRolling>, Engine<JkrNetNoRolling>,
                   Engine<JkrNetStandardRolling>, Engine<JkrNetEpsdRolling>>;

  template <class E>
  void step_with(E& e);
  template <class E>
  void rebuild(E& e);
  template <class E>
  void forces(E& e, bool advance_bonds);

  SolverSettings settings_;
  MaterialTable materials_;
  ParticleState state_;
  EngineVariant engine_;
  MeshScene meshes_;
  std::vector<Wrench> wrenches_;
  std::optional<BondSet> bonds_;
  bool bonds_formed_ = false;
  RegisterSettings register_settings_;
  double reach_ = 0.0;  // m, largest distance beyond touch a contact persists (JKR tear-off)
  double time_ = 0.0;
  std::uint64_t steps_ = 0;
  double energy_bound_ = 0.0;            // J, see check_health()
  double total_mass_ = 0.0;              // kg
  mutable double max_mesh_speed_ = 0.0;  // m/s, largest mesh vertex speed seen by check_health
};

}  // namespace furrow::dem
