// Polydisperse particle generation: size classes by mass fraction, seeded random
// non-overlapping insertion into a box region.
#pragma once

#include "dem/domain.h"
#include "dem/particle_state.h"

#include <cstdint>
#include <vector>

namespace furrow::dem {

struct SizeClass {
  double radius = 0.0;         ///< m (after any coarse-graining scale)
  double mass_fraction = 0.0;  ///< 1; fractions of all classes sum to 1
};

/// Particle counts per class for `total` particles of one density: number fractions
/// n_k ∝ w_k / r_k³, rounded by largest remainder so they sum to `total` exactly.
std::vector<std::size_t> class_counts(const std::vector<SizeClass>& classes, std::size_t total);

struct InsertionSettings {
  Vec3 region_lo = Vec3::Zero();  ///< m
  Vec3 region_hi = Vec3::Ones();  ///< m; particles lie wholly inside [lo, hi]
  double density = 0.0;           ///< kg/m³
  std::uint16_t material = 0;
  Vec3 velocity = Vec3::Zero();  ///< m/s, initial velocity of every particle
  std::uint64_t seed = 1;
  std::size_t max_attempts = 2000;  ///< per particle, before giving up
};

/// Inserts the particles of `classes` (counts from class_counts) at random, largest first,
/// with no overlap with each other or with particles already in `s`. The order of the
/// result is shuffled so sizes are mixed in memory. Throws std::runtime_error saying how
/// many were placed and the solid fraction asked for if the region is too full.
void insert_random(ParticleState& s, const std::vector<SizeClass>& classes, std::size_t total,
                   const InsertionSettings& ins);

}  // namespace furrow::dem
