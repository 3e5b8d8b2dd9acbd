// The "settle" scene: a box filled with the study's polydisperse clay, left to rest under
// gravity. Built from a SettleConfig by the CLI, the tests and the benchmarks alike.
#pragma once

#include "dem/solver.h"
#include "scenarios/settle_config.h"

#include <filesystem>
#include <string>
#include <vector>

namespace furrow::scenarios {

struct SettleScene {
  dem::Solver solver;
  double rayleigh_step = 0.0;           ///< s, of the smallest particle
  std::vector<std::string> wall_names;  ///< per solver wall: xmin, xmax, …
  std::vector<std::string> warnings;    ///< from the mesh files (open mesh, …)
};

/// Generates the particles (seeded) and sets up the solver. Throws ConfigError naming
/// the key for a time step above the stable limit, an insertion box that cannot hold the
/// particles, and the like.
/// `extra_meshes` (built in code: the calibration rigs) are added after cfg.meshes.
SettleScene build_settle_scene(const SettleConfig& cfg,
                               std::vector<dem::MeshBodySettings> extra_meshes = {});

struct SettleSummary {
  std::size_t particles = 0;
  double dt = 0.0;             ///< s
  double rayleigh_step = 0.0;  ///< s
  std::uint64_t steps = 0;
  double wall_seconds = 0.0;  ///< s of wall time in the time loop
  double particle_steps_per_second = 0.0;
  std::uint64_t neighbor_builds = 0;
  double kinetic_energy = 0.0;           ///< J, at the end
  double mean_coordination = 0.0;        ///< 2 × contacts / particles, 1
  double floor_force_over_weight = 0.0;  ///< vertical floor force / total weight, 1
  /// Per mesh body: name and its vertical force (along −gravity reversed: what it carries)
  /// over the total weight, 1.
  std::vector<std::pair<std::string, double>> mesh_force_over_weight;
  std::uint64_t mesh_candidate_builds = 0;
  std::string cohesion = "none";  ///< contact.cohesion used: none | jkr
  std::size_t bonds_formed = 0;   ///< bonds ever formed
  std::size_t bonds_intact = 0;   ///< at the end
  std::size_t bonds_broken = 0;   ///< at the end
  std::vector<std::string> warnings;
  double bed_height = 0.0;  ///< m, 99th percentile of particle tops above the floor
  int threads = 1;

  [[nodiscard]] std::string to_json() const;
  [[nodiscard]] std::string to_text() const;
};

/// Runs the scene to cfg.duration, writing outputs into out_dir; prints progress unless
/// quiet. Returns the summary (also written to summary.json and the HDF5 file).
SettleSummary run_settle(const SettleConfig& cfg, const std::filesystem::path& out_dir, bool quiet);

}  // namespace furrow::scenarios
