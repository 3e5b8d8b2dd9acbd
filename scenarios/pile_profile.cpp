#include "scenarios/pile_profile.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace furrow::scenarios {

FlankFit fit_line(const std::vector<double>& x, const std::vector<double>& z) {
  FlankFit f;
  const std::size_t n = x.size();
  f.points = n;
  if (n < 3 || z.size() != n) return f;
  double mx = 0.0, mz = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    mx += x[i];
    mz += z[i];
  }
  mx /= static_cast<double>(n);
  mz /= static_cast<double>(n);
  double sxx = 0.0, sxz = 0.0, szz = 0.0;
  for (std::size_t i = 0; i < n; ++i) {
    sxx += (x[i] - mx) * (x[i] - mx);
    sxz += (x[i] - mx) * (z[i] - mz);
    szz += (z[i] - mz) * (z[i] - mz);
  }
  if (!(sxx > 0.0)) return f;
  f.slope = sxz / sxx;
  f.intercept = mz - f.slope * mx;
  f.r2 = szz > 0.0 ? sxz * sxz / (sxx * szz) : std::numeric_limits<double>::quiet_NaN();
  f.angle_deg = std::atan(std::abs(f.slope)) * 180.0 / std::numbers::pi;
  f.x_from = *std::min_element(x.begin(), x.end());
  f.x_to = *std::max_element(x.begin(), x.end());
  f.valid = true;
  return f;
}

PileProfile extract_pile_profile(const std::vector<double>& x, const std::vector<double>& y,
                                 const std::vector<double>& z, const std::vector<double>& radius,
                                 const PileProfileSettings& s) {
  const std::size_t n = x.size();
  if (y.size() != n || z.size() != n || radius.size() != n)
    throw std::invalid_argument("extract_pile_profile: x, y, z, radius differ in length");
  if (!(s.slab_half_width > 0.0) || !(s.bin_width > 0.0))
    throw std::invalid_argument("extract_pile_profile: slab half-width and bin width must be > 0");
  if (!(s.fit_from >= 0.0 && s.fit_from < s.fit_to && s.fit_to <= 1.0))
    throw std::invalid_argument("extract_pile_profile: need 0 <= fit_from < fit_to <= 1");
  PileProfile p;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  p.angle_deg = nan;
  double xmin = std::numeric_limits<double>::infinity(), xmax = -xmin;
  std::vector<std::size_t> slab;
  for (std::size_t i = 0; i < n; ++i) {
    if (std::abs(y[i] - s.centre_y) >= s.slab_half_width) continue;
    if (z[i] < s.plate_z - s.below_plate_tolerance) continue;  // fallen off the plate
    slab.push_back(i);
    xmin = std::min(xmin, x[i] - radius[i]);
    xmax = std::max(xmax, x[i] + radius[i]);
  }
  p.slab_particles = slab.size();
  if (slab.empty()) return p;
  const auto bins = static_cast<std::size_t>(std::floor((xmax - xmin) / s.bin_width)) + 1;
  p.bin_x.resize(bins);
  p.top_z.assign(bins, nan);
  for (std::size_t b = 0; b < bins; ++b)
    p.bin_x[b] = xmin + (static_cast<double>(b) + 0.5) * s.bin_width;
  // The silhouette: each sphere's outline z + √(r² − (x_b − x)²) over the bin centres x_b
  // it spans, so that a bin between two surface grains sees their flanks and not a hole.
  for (const std::size_t i : slab) {
    const double r = radius[i];
    const auto b0 =
        static_cast<std::size_t>(std::max(0.0, std::floor((x[i] - r - xmin) / s.bin_width)));
    const auto b1 = std::min(bins - 1, static_cast<std::size_t>((x[i] + r - xmin) / s.bin_width));
    for (std::size_t b = b0; b <= b1; ++b) {
      const double dx = p.bin_x[b] - x[i];
      if (std::abs(dx) > r) continue;
      const double top = z[i] + std::sqrt(r * r - dx * dx);
      if (std::isnan(p.top_z[b]) || top > p.top_z[b]) p.top_z[b] = top;
    }
  }
  std::size_t crest = 0;
  for (std::size_t b = 0; b < bins; ++b)
    if (!std::isnan(p.top_z[b]) && (std::isnan(p.top_z[crest]) || p.top_z[b] > p.top_z[crest]))
      crest = b;
  p.height = p.top_z[crest] - s.plate_z;
  p.crest_x = p.bin_x[crest];
  // Each flank: the bins on its side whose top lies in [fit_from, fit_to] of the height.
  const double lo = s.plate_z + std::max(s.fit_from * p.height, s.toe_height);
  const double hi = s.plate_z + s.fit_to * p.height;
  std::vector<double> lx, lz, rx, rz;
  for (std::size_t b = 0; b < bins; ++b) {
    const double t = p.top_z[b];
    if (std::isnan(t) || t < lo || t > hi) continue;
    (b < crest ? lx : rx).push_back(p.bin_x[b]);
    (b < crest ? lz : rz).push_back(t);
  }
  p.left = fit_line(lx, lz);
  p.right = fit_line(rx, rz);
  if (p.left.valid && p.right.valid) p.angle_deg = 0.5 * (p.left.angle_deg + p.right.angle_deg);
  return p;
}

}  // namespace furrow::scenarios
