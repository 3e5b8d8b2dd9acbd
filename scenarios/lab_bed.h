// A box-shaped container of the calibration lab filled with the lab's clay (LabSoilSpec):
// particles inserted loosely over the box, settled under gravity without cohesion (so the
// bed packs, and one settled bed serves every JKR and bond setting), levelled by removing
// every particle that reaches above the levelling height (centre + radius > level_z), and
// settled briefly again. The test then starts from that bed with its own contact law: JKR
// as the sample says, and the bonds formed at its t = 0 between the particles that touch
// (lab_bed_solver_settings). The penetrometer's tank uses it; so can the shear box.
#pragma once

#include "dem/particle_state.h"
#include "dem/solver.h"
#include "scenarios/lab_soil.h"
#include "scenarios/progress.h"

#include <array>
#include <cstddef>
#include <string>
#include <vector>

namespace furrow::scenarios {

/// The container and how it is filled. The interior is the box lo..hi in the world frame
/// with its floor at lo[2]; the bed is levelled at hi[2] (the container's walls reach
/// above it, the top stays open).
struct BoxBedSpec {
  std::array<double, 3> lo{};  ///< m: x min, y min, floor height
  std::array<double, 3> hi{};  ///< m: x max, y max, levelling height (the bed's surface)
  std::string walls_material;  ///< floor and side walls, a material of the sample's set
  double settle_time = 0.3;    ///< s of settling before levelling, > 0
  double relax_time = 0.02;    ///< s of settling after levelling, >= 0
  double packing = 0.58;       ///< solid fraction expected after settling, for the count
  double overfill = 1.25;      ///< particles for overfill × the levelled depth, >= 1
  std::array<double, 3> gravity{0.0, 0.0, -9.81};  ///< m/s², world frame
};

struct LabBed {
  dem::ParticleState state;     ///< levelled, settled particles (nearly at rest)
  std::size_t inserted = 0;     ///< particles before levelling
  std::size_t removed = 0;      ///< particles removed by levelling
  double solid_fraction = 0.0;  ///< particle volume / box volume below the level, 1
  double kinetic_energy = 0.0;  ///< J, at the end of preparation
  double wall_seconds = 0.0;    ///< s spent preparing
  double dt = 0.0;              ///< s, the settling step
};

/// Particles for `box` at its packing and overfill: the count of the fill.
std::size_t box_bed_count(const LabSoilSpec& soil, const BoxBedSpec& box);

/// A copy of the particles lying wholly below z = level (centre z + radius <= level);
/// `removed` gets how many were dropped. Nothing then sticks out of the levelled surface,
/// so a tool placed just above it touches nothing.
dem::ParticleState level_bed(const dem::ParticleState& s, double level, std::size_t& removed);

/// Fills, settles (cohesionless Hertz–Mindlin with the sample's rolling friction), levels
/// and relaxes. Progress on stderr unless quiet. Throws ConfigError naming `key` (the
/// scenario's section for the container) when the box cannot hold the fill or the settled
/// bed does not reach the levelling height; dem::InstabilityError if settling blows up.
LabBed prepare_box_bed(const LabSoilSpec& soil, const BoxBedSpec& box,
                       const std::string& source_path, const std::string& key, bool quiet);

/// Solver settings for the test that starts from `bed`: the box's walls (open top; the
/// domain reaches `top` m above the floor's frame, z up to `top`), gravity, the sample's
/// rolling model and cohesion (contact.cohesion), its bonds formed at t = 0 when the sample
/// has them, the `meshes`, the time step (the sample's Rayleigh fraction, limited by the
/// bonds' step too) and the skin. `wall_names` gets one name per wall (xmin, …).
dem::SolverSettings lab_bed_solver_settings(const LabSoilSpec& soil, const BoxBedSpec& box,
                                            const dem::MaterialTable& materials,
                                            const dem::ParticleState& bed, double top,
                                            std::vector<dem::MeshBodySettings> meshes,
                                            std::vector<std::string>& wall_names);

/// Advances `solver` to time `until` (s), checking its health every 200 steps (throws
/// dem::InstabilityError with a diagnosis) and updating `progress` if given.
void run_solver_until(dem::Solver& solver, double until, Progress* progress = nullptr);

}  // namespace furrow::scenarios
