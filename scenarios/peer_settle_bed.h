// The peers' "settle" workload (shared/peers/RESULTS.md, gen_lattice.py, in.settle.lammps)
// as furrowsim inputs: the constants, the initial FCC lattice, the settled bed and its
// on-disk forms (a small binary cache, and the LAMMPS data files the peers read).
#pragma once

#include "dem/domain.h"
#include "dem/material.h"
#include "dem/particle_state.h"

#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace furrow::scenarios::peers {

using dem::Vec3;

/// The workload's constants, SI units (RESULTS.md "Workload definition").
struct Workload {
  static constexpr std::array<double, 3> kRadii{5.0e-3, 3.0e-3, 2.0e-3};   ///< m
  static constexpr std::array<double, 3> kMassFraction{0.24, 0.39, 0.37};  ///< 1
  static constexpr double kClayDensity = 1689.0;                           ///< kg/m³
  static constexpr double kClayShear = 1.0e7;                              ///< G, Pa
  static constexpr double kClayPoisson = 0.4;                              ///< 1
  static constexpr double kSteelDensity = 7850.0;  ///< kg/m³ (unused by a fixed wall)
  static constexpr double kSteelShear = 7.9e10;    ///< G, Pa
  static constexpr double kSteelPoisson = 0.3;     ///< 1
  static constexpr double kFrictionPP = 0.742;     ///< particle–particle μ_s
  static constexpr double kRollingPP = 0.104;      ///< particle–particle μ_r
  static constexpr double kRestitutionPP = 0.355;  ///< particle–particle e
  static constexpr double kFrictionPW = 0.438;     ///< particle–wall μ_s
  static constexpr double kRollingPW = 0.069;      ///< particle–wall μ_r
  static constexpr double kRestitutionPW = 0.238;  ///< particle–wall e
  static constexpr double kGravity = 9.81;         ///< m/s², along −z
  static constexpr double kDt = 1.7e-5;            ///< s
  static constexpr double kSkin = 1.0e-3;          ///< m
  static constexpr double kFallSpeed = 2.0;        ///< m/s, initial downward speed (v0)
  static constexpr double kSettleTail = 0.2;       ///< s after the top layer lands (ttail)
  static constexpr int kTargetLayers = 40;         ///< K of gen_lattice.py
  static constexpr double kSpacingFactor = 1.05;   ///< s = 1.05 d_max
};

/// Particle positions and sizes in a box (periodic x, y; floor at z = lo.z).
struct Bed {
  Vec3 lo = Vec3::Zero();       ///< m
  Vec3 hi = Vec3::Zero();       ///< m
  std::vector<Vec3> position;   ///< m
  std::vector<double> radius;   ///< m
  std::vector<double> density;  ///< kg/m³

  [[nodiscard]] std::size_t size() const { return position.size(); }
};

/// What gen_lattice.py prints about its lattice.
struct LatticeInfo {
  int n = 0;  ///< sites per row (L = n s)
  int layers = 0;
  double spacing = 0.0;                 ///< s, m
  double length = 0.0;                  ///< L, m
  double z_top = 0.0;                   ///< top-layer centre height, m
  std::array<std::size_t, 3> counts{};  ///< particles of radius 5, 3, 2 mm
};

/// The initial lattice of gen_lattice.py for n_atoms spheres: same counts (Python's
/// round of the number fractions, the rest to the last class), spacing, layers and box
/// (z from 0 to z_top + 2 s). The radius shuffle uses furrowsim's own RNG, so which site
/// gets which radius differs from the Python script's.
Bed make_lattice(std::size_t n_atoms, std::uint64_t seed, LatticeInfo* info = nullptr);

/// Number of settle steps: ceil((t_fall + ttail) / dt), t_fall the time for the top layer
/// (at z_top, starting at v0 downwards) to fall to z = 0, as in in.settle.lammps.
std::uint64_t settle_steps(double z_top);

/// What a cached settled bed was made with; a cache file is used only if all match.
struct CacheKey {
  std::uint64_t n = 0;
  std::uint64_t seed = 0;
  double dt = 0.0;
  double v0 = 0.0;
  double ttail = 0.0;
  std::uint64_t rolling = 0;  ///< the rolling model used for the settle
};

/// Binary cache: magic, key, box, then x y z r ρ per particle (native doubles).
void write_bed_cache(const std::string& path, const Bed& bed, const CacheKey& key);
/// The cached bed if the file exists, is complete and matches key; nullopt otherwise.
std::optional<Bed> read_bed_cache(const std::string& path, const CacheKey& key);

/// Reads a LAMMPS data file with "Atoms" lines 'atom-ID atom-type diameter density x y z'
/// (extra columns, e.g. image flags, are ignored), sorted by atom ID.
Bed read_lammps_data(const std::string& path);
/// Writes the bed in the same format (what shared/peers/clean_data.py produces).
void write_lammps_data(const std::string& path, const Bed& bed, const std::string& title);

/// Clay (index 0) and steel (index 1) with the workload's interactions, finalised. The peers'
/// workload is cohesionless; the cohesion benchmarks add JKR surface energies (J/m²) to the
/// clay–clay and clay–steel pairs.
dem::MaterialTable workload_materials(double surface_energy_pp = 0.0,
                                      double surface_energy_pw = 0.0);

/// A state at rest (zero velocities) for the bed, all of material `material`.
dem::ParticleState make_state(const Bed& bed, std::uint16_t material);

}  // namespace furrow::scenarios::peers
