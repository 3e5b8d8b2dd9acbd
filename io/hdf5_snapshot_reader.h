// Reads back what Hdf5Output wrote: the /config text and a particle snapshot, as a
// dem::ParticleState ready for a solver (mass, inverse mass and inertia rebuilt from the
// stored mass and radius, forces zero). Used to start runs from prepared soil beds
// (scenarios/soil_bin.h). Errors (missing file, missing or mis-shaped dataset) throw
// std::runtime_error naming the file and the dataset.
#pragma once

#include "dem/particle_state.h"

#include <cstddef>
#include <filesystem>
#include <string>

namespace furrow::io {

/// The /config string of an HDF5 run file.
std::string read_hdf5_config(const std::filesystem::path& path);

/// Number of groups under /snapshots.
std::size_t read_hdf5_snapshot_count(const std::filesystem::path& path);

/// Snapshot `index` (0-based, file order) as a particle state; `time_s` receives its time
/// attribute (s) when not null.
dem::ParticleState read_hdf5_snapshot(const std::filesystem::path& path, std::size_t index,
                                      double* time_s = nullptr);

}  // namespace furrow::io
