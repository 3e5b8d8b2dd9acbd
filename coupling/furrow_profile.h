// The furrow's cross-section profile from the final particle positions, as the clay furrow
// study measures it: particle centroids counted in square grid cells across the furrow,
// each cell as long as the whole steady region along travel; the profile is the boundary
// of the loose particles. From the profile: furrow width, furrow depth and the side-ridge
// heights. Definitions, choices and the study's ambiguities: docs/furrow-metrics.md.
//
// Frame: the soil bin's, in m. x along travel, y across the furrow, z up along the normal
// of the undisturbed surface, which lies at z = surface_z (on a slope the bin frame is the
// slope's: the runner passes positions in it).
#pragma once

#include <Eigen/Core>

#include <cstddef>
#include <span>
#include <vector>

namespace furrow::coupling {

struct FurrowProfileSettings {
  double x_min = 0.0, x_max = 0.0;  ///< m, the steady region along travel (cell length)
  double y_min = 0.0, y_max = 0.0;  ///< m, across; a whole number of cells wide
  double z_min = 0.0, z_max = 0.0;  ///< m, grid bottom and top; a whole number of cells
  double cell_size = 0.01;          ///< m, edge of the square y–z cells
  double furrow_centre_y = 0.0;     ///< m, y of the opener's path
  double surface_z = 0.0;           ///< m, the undisturbed surface; z_min < surface_z < z_max
  /// 1: a cell is "filled" when its count ≥ occupancy_threshold × the reference count.
  double occupancy_threshold = 0.5;
  /// m: reference cells lie wholly below surface_z − reference_depth ...
  double reference_depth = 0.03;
  /// m: ... and have their centre at least this far across from furrow_centre_y.
  double reference_offset = 0.1;
  /// Centroids per filled cell; > 0 uses this value, 0 (default) the median count of the
  /// reference cells (cells deep in the bed and away from the furrow: packed, undisturbed).
  double reference_count = 0.0;
  /// m: a column belongs to the furrow where its surface is more than this below surface_z.
  double furrow_threshold = 0.005;
  /// true: the surface height within the boundary cell follows the cells' fill
  /// (see FurrowProfile::surface); false: the top of the first filled cell.
  bool interpolate = true;
};

struct FurrowProfile {
  std::size_t columns = 0;  ///< ny, cells across (y)
  std::size_t rows = 0;     ///< nz, cells up (z)
  double cell_size = 0.0;   ///< m
  /// Centroids per cell, row-major by z: counts[iz * columns + iy], iz = 0 the bottom row
  /// (z_min), iy = 0 the column at y_min. Particles outside the grid box are not counted.
  std::vector<std::size_t> counts;
  std::vector<double> y;       ///< m, column centres (columns)
  std::vector<double> z;       ///< m, row centres (rows)
  double reference_count = 0;  ///< centroids in a filled cell (given or the reference median)
  /// m, per column: the top of the packed bed. Scanning down, the first cell k with
  /// count ≥ threshold × reference; with interpolate, surface = bottom(k) + cell·(min(1, f_k)
  /// + f_{k+1}), f = count / reference (the packed-equivalent height of the two boundary
  /// cells: exact for a flat packed surface anywhere in a cell); else top(k).
  std::vector<double> surface;
  double surface_z = 0.0;        ///< m, the undisturbed surface (copied from the settings)
  double furrow_centre_y = 0.0;  ///< m, the opener's path (copied from the settings)

  /// Furrow: the run of columns containing the one nearest furrow_centre_y whose surface
  /// lies more than furrow_threshold below surface_z (none if that column doesn't).
  bool has_furrow = false;
  double furrow_left = 0.0;   ///< m, y of the left edge (surface crosses the threshold)
  double furrow_right = 0.0;  ///< m, y of the right edge; linearly interpolated crossings
  double width = 0.0;         ///< m, furrow_right − furrow_left; 0 without a furrow
  /// m, surface_z − the lowest surface in the furrow; without a furrow, surface_z − the
  /// surface of the centre column (≈ 0 for an undisturbed bed, may be slightly negative).
  double depth = 0.0;
  /// m, highest surface − surface_z over the columns left (y < furrow_left) and right
  /// (y > furrow_right) of the furrow (of the centre column without a furrow); may be < 0.
  double left_ridge = 0.0;
  double right_ridge = 0.0;
  double mean_ridge = 0.0;  ///< m, (left_ridge + right_ridge) / 2

  /// counts of the cell at column iy, row iz (no bounds check beyond the vector's).
  [[nodiscard]] std::size_t count(std::size_t iy, std::size_t iz) const {
    return counts[iz * columns + iy];
  }
};

/// Counts, surface and metrics of the particle centroids `positions` (m, bin frame).
/// Errors (std::invalid_argument naming the setting, its value and what is allowed):
/// non-finite or empty ranges, ranges not a whole number of cells (to 1e-6 cell), surface_z
/// not inside (z_min, z_max), occupancy_threshold not in (0, 1], furrow_centre_y outside
/// the y range, no reference cell or an empty reference, a column whose filled bed reaches
/// the grid's top (raise z_max) or that has no filled cell (lower z_min), a furrow
/// reaching the grid's side (widen the y range), or no column on one side of the furrow.
FurrowProfile furrow_profile(std::span<const Eigen::Vector3d> positions,
                             const FurrowProfileSettings& settings);

}  // namespace furrow::coupling
