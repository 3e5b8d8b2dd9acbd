// The furrow run's plots, each as SVG and PNG (io/plot_files.h): depth along travel with the
// target and its qualified band, forces over time, and furrow cross-section profiles side by
// side (uphill vs downhill). Each writer takes the SVG's path ("out/depth.svg") and writes
// the PNG beside it with the same stem ("out/depth.png"), as io::write_plot names them. Inputs are
// SI (m, s, N), as the runner holds them; the plots show depths and profile coordinates in mm,
// travel in m, forces in N.
#pragma once

#include "coupling/depth_statistics.h"
#include "coupling/furrow_profile.h"

#include <filesystem>
#include <span>
#include <string>

namespace furrow::scenarios {

/// Tip depth (m) along travel (m): the depth in mm against travel in m, the target as a
/// dashed line and target ± tolerance as a shaded band (from `settings`, m), and, when
/// given, the regularly sampled depths (sample_travel m, sample_depth m, as
/// coupling::sample_at_travel returns them) as markers. Throws std::invalid_argument on
/// mismatched lengths, std::runtime_error if a file cannot be written.
void write_depth_plot(std::span<const double> travel, std::span<const double> depth,
                      const coupling::DepthStatsSettings& settings,
                      const std::filesystem::path& path, std::span<const double> sample_travel = {},
                      std::span<const double> sample_depth = {},
                      const std::string& title = "Opener tip depth along travel");

/// Forces (N) over time (s): draft and vertical force in one panel; the spring force in a
/// second panel when `spring` is not empty. Lengths must match `time`.
void write_force_plot(std::span<const double> time, std::span<const double> draft,
                      std::span<const double> vertical, std::span<const double> spring,
                      const std::filesystem::path& path,
                      const std::string& title = "Forces on the opener");

/// One profile for write_profile_plot; `profile` must outlive the call.
struct ProfileCurve {
  std::string label;  ///< legend, e.g. "uphill 15°"
  const coupling::FurrowProfile* profile = nullptr;
  std::string color = {};  ///< io/plot_color.h colour ("#d62728"); empty: a default palette
};

/// The surfaces of two or more profiles across the furrow: height above each profile's
/// undisturbed surface (mm) against the distance across from its furrow centre (mm), with
/// the undisturbed surface (0) as a line. At least one curve; a null profile is an error.
void write_profile_plot(std::span<const ProfileCurve> curves, const std::filesystem::path& path,
                        const std::string& title = "Furrow cross-section");

}  // namespace furrow::scenarios
