#include "coupling/furrow_profile.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace furrow::coupling {

namespace {

std::string num(double v) {
  std::ostringstream s;
  s.precision(10);
  s << v;
  return s.str();
}

[[noreturn]] void fail(const std::string& text) {
  throw std::invalid_argument("furrow_profile: " + text);
}

// Cells in [lo, hi] of edge `cell`: a whole number, to 1e-6 of a cell.
std::size_t cells_in(const char* lo_name, const char* hi_name, double lo, double hi, double cell) {
  if (!std::isfinite(lo) || !std::isfinite(hi) || !(hi > lo))
    fail(std::string("settings.") + lo_name + " = " + num(lo) + " m, " + hi_name + " = " + num(hi) +
         " m; expected finite values with " + lo_name + " < " + hi_name);
  const double n = (hi - lo) / cell;
  const double whole = std::round(n);
  if (whole < 1.0 || std::abs(n - whole) > 1e-6)
    fail(std::string("settings.") + lo_name + ".." + hi_name + " spans " + num(hi - lo) + " m = " +
         num(n) + " cells of " + num(cell) + " m; expected a whole number (>= 1) of cells");
  return static_cast<std::size_t>(whole);
}

std::size_t cell_index(double v, double lo, double cell, std::size_t n) {
  const auto i = static_cast<std::size_t>(std::floor((v - lo) / cell));
  return std::min(i, n - 1);  // v < hi already checked; round-off at the top edge
}

void validate(const FurrowProfileSettings& s) {
  if (!std::isfinite(s.cell_size) || s.cell_size <= 0.0)
    fail("settings.cell_size = " + num(s.cell_size) + " m; expected a finite value > 0");
  if (!std::isfinite(s.x_min) || !std::isfinite(s.x_max) || !(s.x_max > s.x_min))
    fail("settings.x_min = " + num(s.x_min) + " m, x_max = " + num(s.x_max) +
         " m; expected finite values with x_min < x_max (the steady region)");
  if (!std::isfinite(s.surface_z) || !(s.surface_z > s.z_min && s.surface_z < s.z_max))
    fail("settings.surface_z = " + num(s.surface_z) +
         " m; expected a value inside (z_min, z_max) = (" + num(s.z_min) + ", " + num(s.z_max) +
         ") m");
  if (!std::isfinite(s.furrow_centre_y) || s.furrow_centre_y < s.y_min ||
      s.furrow_centre_y > s.y_max)
    fail("settings.furrow_centre_y = " + num(s.furrow_centre_y) +
         " m; expected a value in [y_min, y_max] = [" + num(s.y_min) + ", " + num(s.y_max) + "] m");
  if (!std::isfinite(s.occupancy_threshold) || s.occupancy_threshold <= 0.0 ||
      s.occupancy_threshold > 1.0)
    fail("settings.occupancy_threshold = " + num(s.occupancy_threshold) +
         "; expected a fraction in (0, 1] of the reference count");
  if (!std::isfinite(s.reference_depth) || s.reference_depth < 0.0)
    fail("settings.reference_depth = " + num(s.reference_depth) +
         " m; expected a finite value >= 0");
  if (!std::isfinite(s.reference_offset) || s.reference_offset < 0.0)
    fail("settings.reference_offset = " + num(s.reference_offset) +
         " m; expected a finite value >= 0");
  if (!std::isfinite(s.reference_count) || s.reference_count < 0.0)
    fail("settings.reference_count = " + num(s.reference_count) +
         "; expected 0 (the median of the reference cells) or a count > 0");
  if (!std::isfinite(s.furrow_threshold) || s.furrow_threshold < 0.0)
    fail("settings.furrow_threshold = " + num(s.furrow_threshold) +
         " m; expected a finite value >= 0");
}

}  // namespace

FurrowProfile furrow_profile(std::span<const Eigen::Vector3d> positions,
                             const FurrowProfileSettings& s) {
  validate(s);
  const double c = s.cell_size;
  const std::size_t ny = cells_in("y_min", "y_max", s.y_min, s.y_max, c);
  const std::size_t nz = cells_in("z_min", "z_max", s.z_min, s.z_max, c);

  FurrowProfile p;
  p.columns = ny;
  p.rows = nz;
  p.cell_size = c;
  p.surface_z = s.surface_z;
  p.furrow_centre_y = s.furrow_centre_y;
  p.counts.assign(ny * nz, 0);
  for (std::size_t i = 0; i < ny; ++i) p.y.push_back(s.y_min + (static_cast<double>(i) + 0.5) * c);
  for (std::size_t k = 0; k < nz; ++k) p.z.push_back(s.z_min + (static_cast<double>(k) + 0.5) * c);

  for (const Eigen::Vector3d& q : positions) {
    // Half-open cells [lo, hi); non-finite positions fail every comparison and are skipped.
    if (!(q.x() >= s.x_min && q.x() < s.x_max && q.y() >= s.y_min && q.y() < s.y_max &&
          q.z() >= s.z_min && q.z() < s.z_max))
      continue;
    const std::size_t iy = cell_index(q.y(), s.y_min, c, ny);
    const std::size_t iz = cell_index(q.z(), s.z_min, c, nz);
    ++p.counts[iz * ny + iy];
  }

  if (s.reference_count > 0.0) {
    p.reference_count = s.reference_count;
  } else {
    // Median of the cells wholly below surface_z − reference_depth and at least
    // reference_offset across from the furrow: packed bed the opener never reached. The
    // median, not the mean, so a few cells at the bin's walls or floor do not bias it.
    std::vector<double> ref;
    const double top_limit = s.surface_z - s.reference_depth + 1e-9 * c;
    for (std::size_t k = 0; k < nz; ++k) {
      if (p.z[k] + 0.5 * c > top_limit) continue;
      for (std::size_t i = 0; i < ny; ++i)
        if (std::abs(p.y[i] - s.furrow_centre_y) >= s.reference_offset - 1e-9 * c)
          ref.push_back(static_cast<double>(p.counts[k * ny + i]));
    }
    if (ref.empty())
      fail("no reference cell: none lies wholly below surface_z - reference_depth = " +
           num(s.surface_z - s.reference_depth) + " m with its centre >= reference_offset = " +
           num(s.reference_offset) + " m from furrow_centre_y = " + num(s.furrow_centre_y) +
           " m; expected a grid reaching deeper (lower z_min) or wider, or set reference_count");
    const auto mid = ref.begin() + static_cast<std::ptrdiff_t>(ref.size() / 2);
    std::nth_element(ref.begin(), mid, ref.end());
    double median = *mid;
    if (ref.size() % 2 == 0) median = 0.5 * (median + *std::max_element(ref.begin(), mid));
    if (median <= 0.0)
      fail("the " + std::to_string(ref.size()) +
           " reference cells (deep in the bed, away from the furrow) hold a median of 0 "
           "centroids; expected a packed bed there (check the bin frame, surface_z, z_min, or "
           "set reference_count)");
    p.reference_count = median;
  }

  const double need = s.occupancy_threshold * p.reference_count;
  p.surface.resize(ny);
  for (std::size_t i = 0; i < ny; ++i) {
    std::size_t k = nz;
    for (std::size_t kk = nz; kk-- > 0;)
      if (static_cast<double>(p.counts[kk * ny + i]) >= need) {
        k = kk;
        break;
      }
    if (k == nz)
      fail("column at y = " + num(p.y[i]) + " m has no cell with >= " + num(need) +
           " centroids (occupancy_threshold x reference count); expected a bed in every "
           "column: lower z_min below the furrow bottom, or check the y range and the frame");
    if (k == nz - 1)
      fail("column at y = " + num(p.y[i]) + " m is filled up to the grid's top row (z_max = " +
           num(s.z_max) + " m); expected the surface below it: raise z_max above the ridges");
    const double bottom = s.z_min + static_cast<double>(k) * c;
    if (s.interpolate) {
      const double f = static_cast<double>(p.counts[k * ny + i]) / p.reference_count;
      const double f_above = static_cast<double>(p.counts[(k + 1) * ny + i]) / p.reference_count;
      p.surface[i] = bottom + c * (std::min(1.0, f) + f_above);  // f_above < threshold ≤ 1
    } else {
      p.surface[i] = bottom + c;
    }
  }

  // The furrow: the run of columns around the centre column with a surface deficit above
  // the threshold; its edges where the deficit crosses the threshold between column centres.
  const std::size_t ic = cell_index(s.furrow_centre_y, s.y_min, c, ny);
  if (ic == 0 || ic + 1 == ny)
    fail("furrow_centre_y = " + num(s.furrow_centre_y) +
         " m falls in the grid's edge column; expected columns on both sides of the furrow "
         "(widen the y range)");
  const auto deficit = [&](std::size_t i) { return s.surface_z - p.surface[i]; };
  const double thr = s.furrow_threshold;
  std::size_t lo = ic, hi = ic;  // first and last furrow columns
  p.has_furrow = deficit(ic) > thr;
  if (p.has_furrow) {
    while (lo > 0 && deficit(lo - 1) > thr) --lo;
    while (hi + 1 < ny && deficit(hi + 1) > thr) ++hi;
    if (lo == 0 || hi + 1 == ny)
      fail(
          "the furrow (surface more than furrow_threshold = " + num(thr) +
          " m below surface_z) reaches the grid's side at y = " + num(lo == 0 ? s.y_min : s.y_max) +
          " m; expected undisturbed or ridged columns on both sides: widen the y range");
    const auto crossing = [&](std::size_t out, std::size_t in) {
      const double t = (thr - deficit(out)) / (deficit(in) - deficit(out));
      return p.y[out] + t * (p.y[in] - p.y[out]);
    };
    p.furrow_left = crossing(lo - 1, lo);
    p.furrow_right = crossing(hi + 1, hi);
    p.width = p.furrow_right - p.furrow_left;
    p.depth = deficit(lo);
    for (std::size_t i = lo; i <= hi; ++i) p.depth = std::max(p.depth, deficit(i));
  } else {
    p.furrow_left = p.furrow_right = s.furrow_centre_y;
    p.depth = deficit(ic);
  }
  // Ridges: over the columns outside the furrow (outside the centre column without one).
  p.left_ridge =
      *std::max_element(p.surface.begin(), p.surface.begin() + static_cast<std::ptrdiff_t>(lo)) -
      s.surface_z;
  p.right_ridge =
      *std::max_element(p.surface.begin() + static_cast<std::ptrdiff_t>(hi + 1), p.surface.end()) -
      s.surface_z;
  p.mean_ridge = 0.5 * (p.left_ridge + p.right_ridge);
  return p;
}

}  // namespace furrow::coupling
