// The prepared soil bin of the furrow scenario: filled under the slope's gravity with the
// configured size distribution, settled (cohesionless, so it packs), levelled to the flat
// surface z = 0 by removing every particle that reaches above it (centre + radius > 0), and
// settled briefly again. Bonds and JKR act only in the furrow run that starts from it (bonds form
// there, at t = 0, between the particles that touch), so one bed serves every cohesion setting.
//
// Prepared beds are cached as HDF5 files (Hdf5Output's layout: /config holds the key,
// one snapshot the particles) named bed_<hash>.h5 in SoilBinSpec::cache_dir; the key is
// the full text of everything the bed depends on, and a file is used only if its key
// matches exactly (the hash only names the file). Files are written to a temporary name
// and renamed, so an interrupted preparation never leaves a half-written bed behind.
#pragma once

#include "dem/bond_set.h"
#include "dem/particle_state.h"
#include "scenarios/furrow_config.h"

#include <filesystem>
#include <string>

namespace furrow::scenarios {

struct PreparedBed {
  dem::ParticleState state;     ///< levelled particles, bin frame, at rest (nearly)
  std::string key;              ///< the cache key text
  std::filesystem::path file;   ///< the cache file (empty without a cache)
  bool from_cache = false;      ///< true: read, not prepared
  double wall_seconds = 0.0;    ///< s spent preparing (or reading)
  std::size_t removed = 0;      ///< particles removed by levelling
  double kinetic_energy = 0.0;  ///< J, at the end of preparation
};

/// The cache key: a YAML text of the bin spec, the slope, gravity, rolling model and the
/// particle and wall materials' parameters, with a format version.
std::string soil_bin_key(const FurrowConfig& cfg);

/// Reads the cached bed for cfg, or prepares (and caches) it. Progress on stderr unless
/// quiet. Throws ConfigError for a bin that cannot be filled, InstabilityError if the
/// settling blows up.
PreparedBed prepare_soil_bin(const FurrowConfig& cfg, bool quiet);

/// Cuts the field's undulation into a prepared bed: removes every particle whose centre z
/// lies above u.surface(x) (the remaining ones keep their order). Returns how many were
/// removed; with u.amplitude = 0 the state is left untouched and 0 is returned.
std::size_t cut_undulation(dem::ParticleState& state, const SurfaceUndulationSpec& u);

/// The plough pan: multiplies the strengths of every intact bond whose endpoints' mean z
/// lies below −pan.depth by pan.strength_factor (state: the particles the bonds index).
/// Returns how many bonds it strengthened; with strength_factor = 1 nothing is touched.
std::size_t apply_plough_pan(dem::BondSet& bonds, const dem::ParticleState& state,
                             const PloughPanSpec& pan);

}  // namespace furrow::scenarios
