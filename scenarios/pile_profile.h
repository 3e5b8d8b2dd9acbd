// The angle of repose of a pile from its particles, as the lifted-cylinder test reads it off
// a photograph: the side profile of a central slab (|y| < w) is its silhouette, the highest
// sphere outline over each bin centre along x; each flank — left and right of the crest — is fitted
// by a straight line between two stated fractions of the pile height (excluding the rounded crest
// and the toe of loose grains, and never lower than a stated toe height); the angle of repose is
// the mean of the two flank angles.
#pragma once

#include <cstddef>
#include <vector>

namespace furrow::scenarios {

struct PileProfileSettings {
  double plate_z = 0.0;          ///< m, height of the surface the pile stands on
  double slab_half_width = 0.0;  ///< m, > 0: particles with |y − centre_y| < this
  double bin_width = 0.0;        ///< m, > 0: profile bins along x
  double fit_from = 0.2;         ///< fraction of the pile height where the flank fit starts
  double fit_to = 0.8;           ///< fraction where it ends; 0 ≤ fit_from < fit_to ≤ 1
  /// m, ≥ 0: bins whose top is lower than this above the plate are the toe and never fitted,
  /// whatever fit_from says. The grains that spread over the plate in one layer have their
  /// tops at one diameter: a toe of 3 radii keeps that flat layer out of a low pile's fit.
  double toe_height = 0.0;
  double centre_y = 0.0;  ///< m, slab centre
  /// Particles whose centre lies below plate_z − this are not on the plate (fallen), m.
  double below_plate_tolerance = 0.0;
};

/// A straight line z = intercept + slope·x fitted to one flank's profile points.
struct FlankFit {
  double slope = 0.0;      ///< dz/dx, 1
  double intercept = 0.0;  ///< m
  double angle_deg = 0.0;  ///< atan |slope|, deg
  double r2 = 0.0;         ///< coefficient of determination of the fit, 1
  std::size_t points = 0;  ///< profile bins used
  double x_from = 0.0;     ///< m, x range of the bins used
  double x_to = 0.0;
  bool valid = false;  ///< fewer than 3 bins in the band: not fitted
};

struct PileProfile {
  std::vector<double> bin_x;  ///< m, bin centres
  std::vector<double> top_z;  ///< m, height of the slab's silhouette per bin; NaN if empty
  double height = 0.0;        ///< m, highest top above plate_z
  double crest_x = 0.0;       ///< m, x of the highest bin
  FlankFit left, right;       ///< left: x < crest (rising slope), right: x > crest
  double angle_deg = 0.0;     ///< mean of the two flank angles (NaN unless both are valid)
  std::size_t slab_particles = 0;
};

/// Extracts the profile from particle centres (m) and radii (m). Throws std::invalid_argument
/// for inconsistent sizes or settings.
PileProfile extract_pile_profile(const std::vector<double>& x, const std::vector<double>& y,
                                 const std::vector<double>& z, const std::vector<double>& radius,
                                 const PileProfileSettings& s);

/// Least-squares line through (x, z): slope, intercept and R² (NaN R² for constant z).
FlankFit fit_line(const std::vector<double>& x, const std::vector<double>& z);

}  // namespace furrow::scenarios
