// Particle snapshots as VTK XML PolyData (.vtp) plus a ParaView collection file (.pvd).
//
// Each write() produces <directory>/<basename>_NNNNNN.vtp (counter from 000000) and then
// rewrites <directory>/<basename>.pvd listing every file written so far with its time, so
// ParaView can open the .pvd as an animated series while the run is still going.
//
// Encoding: "appended raw binary" — one <AppendedData encoding="raw"> block after the XML
// header, each array preceded by a UInt64 byte count (header_type="UInt64"), host byte
// order, which must be little-endian (checked at compile time). Raw beats base64 by a
// third in size and needs no encoding pass; VTK/ParaView read it natively. (It makes the
// .vtp not well-formed XML past the '_' marker; that is how VTK defines the format.)
//
// Particle arrays: Points = position (m); point data radius (m), mass (kg), velocity (m/s),
// angular_velocity (rad/s), force (N), id (UInt32), material (UInt16); field data
// TimeValue (s); a Verts cell per particle so ParaView renders the points.
// Mesh arrays (write_mesh): Points = world-frame vertices (m), one Polys cell per
// triangle, optional cell data force (N, what the particles exert on it) and pressure (Pa,
// its normal component over the triangle's area); field data TimeValue (s).
//
// Both files are written to "<name>.tmp" and renamed into place, so a reader never sees a
// half-written .vtp or .pvd, even if the process dies mid-write (not proof against power
// loss: there is no fsync). Errors throw std::runtime_error naming the file.
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "dem/particle_state.h"

#include <array>
#include <cstdint>

namespace furrow::io {

class VtpSeries {
 public:
  /// Creates `directory` if missing. `basename` names the files; it must be non-empty and
  /// contain no '/'. Existing files of the same name are overwritten as the series
  /// reaches them (higher-numbered leftovers from an older run are not deleted).
  VtpSeries(std::filesystem::path directory, std::string basename);

  VtpSeries(VtpSeries&&) noexcept = default;
  VtpSeries& operator=(VtpSeries&&) noexcept = default;
  // Two copies would both write the same numbered files and .pvd.
  VtpSeries(const VtpSeries&) = delete;
  VtpSeries& operator=(const VtpSeries&) = delete;

  /// Writes the next .vtp for simulation time `time_s` (s) and rewrites the .pvd. Returns
  /// the .vtp path. Throws std::invalid_argument if the state's arrays differ in length.
  std::filesystem::path write(double time_s, const dem::ParticleState& state);

  /// Writes the next .vtp of a triangle mesh at time `time_s` (s): `vertices` in m, world
  /// frame; `triangles` index them. `triangle_force` (N, world frame) is written as cell
  /// data with the derived pressure (Pa) if it is non-empty; it must then have one entry
  /// per triangle (else std::invalid_argument). Returns the .vtp path.
  std::filesystem::path write_mesh(double time_s, const std::vector<dem::Vec3>& vertices,
                                   const std::vector<std::array<std::uint32_t, 3>>& triangles,
                                   const std::vector<dem::Vec3>& triangle_force = {});

  [[nodiscard]] std::filesystem::path pvd_path() const;
  [[nodiscard]] const std::filesystem::path& directory() const { return directory_; }
  [[nodiscard]] std::size_t count() const { return entries_.size(); }  ///< files written
  /// The times of the files written so far, s (for checkpoints).
  [[nodiscard]] std::vector<double> times() const;
  /// Continues a series an earlier process wrote: its first times.size() files stay (the
  /// .pvd is rewritten to list exactly them), the next write() takes the following number.
  static VtpSeries resume(std::filesystem::path directory, std::string basename,
                          const std::vector<double>& times);

 private:
  void write_pvd() const;
  std::filesystem::path commit(double time_s, const std::string& xml);
  [[nodiscard]] std::string next_file_name() const;

  std::filesystem::path directory_;
  std::string basename_;
  std::vector<std::pair<double, std::string>> entries_;  // (time in s, .vtp file name)
};

}  // namespace furrow::io
