#include "dem/particle_generation.h"

#include "dem/random.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

namespace furrow::dem {

std::vector<std::size_t> class_counts(const std::vector<SizeClass>& classes, std::size_t total) {
  if (classes.empty()) throw std::invalid_argument("class_counts: no size classes");
  std::vector<double> x;
  double sum = 0.0;
  for (const auto& c : classes) {
    if (!(c.radius > 0.0) || !(c.mass_fraction >= 0.0))
      throw std::invalid_argument("class_counts: radius must be > 0 and mass fraction >= 0");
    x.push_back(c.mass_fraction / (c.radius * c.radius * c.radius));
    sum += x.back();
  }
  std::vector<std::size_t> counts(classes.size());
  std::vector<std::pair<double, std::size_t>> rem;
  std::size_t assigned = 0;
  for (std::size_t k = 0; k < classes.size(); ++k) {
    const double exact = static_cast<double>(total) * x[k] / sum;
    counts[k] = static_cast<std::size_t>(std::floor(exact));
    assigned += counts[k];
    rem.emplace_back(exact - std::floor(exact), k);
  }
  std::stable_sort(rem.begin(), rem.end(), [](auto& a, auto& b) { return a.first > b.first; });
  for (std::size_t r = 0; assigned < total; ++r, ++assigned) ++counts[rem[r % rem.size()].second];
  return counts;
}

namespace {

// Sparse hash grid of inserted spheres, for the overlap test during insertion.
struct InsertGrid {
  double cell;
  std::unordered_map<std::uint64_t, std::vector<std::uint32_t>> cells;
  static std::uint64_t key(std::int64_t x, std::int64_t y, std::int64_t z) {
    return (static_cast<std::uint64_t>(x & 0x1FFFFF) << 42) |
           (static_cast<std::uint64_t>(y & 0x1FFFFF) << 21) |
           static_cast<std::uint64_t>(z & 0x1FFFFF);
  }
  std::int64_t c(double v) const { return static_cast<std::int64_t>(std::floor(v / cell)); }
  void add(const Vec3& x, std::uint32_t i) { cells[key(c(x[0]), c(x[1]), c(x[2]))].push_back(i); }
};

}  // namespace

void insert_random(ParticleState& s, const std::vector<SizeClass>& classes, std::size_t total,
                   const InsertionSettings& ins) {
  const auto counts = class_counts(classes, total);
  std::vector<double> radii;
  radii.reserve(total);
  for (std::size_t k = 0; k < classes.size(); ++k)
    radii.insert(radii.end(), counts[k], classes[k].radius);
  std::stable_sort(radii.begin(), radii.end(), std::greater<>());  // largest first
  const double rmax = radii.empty() ? 0.0 : radii.front();
  double existing_rmax = 0.0;
  for (double r : s.radius) existing_rmax = std::max(existing_rmax, r);
  const double reach = std::max(rmax, existing_rmax);

  InsertGrid grid{2.0 * reach, {}};
  for (std::size_t i = 0; i < s.size(); ++i) grid.add(s.position[i], static_cast<std::uint32_t>(i));

  Random rng(ins.seed);
  const std::size_t first_new = s.size();
  s.reserve(first_new + total);
  double volume = 0.0;
  for (double r : radii) volume += 4.0 / 3.0 * std::numbers::pi * r * r * r;

  for (std::size_t p = 0; p < radii.size(); ++p) {
    const double r = radii[p];
    bool placed = false;
    for (std::size_t attempt = 0; attempt < ins.max_attempts && !placed; ++attempt) {
      Vec3 x;
      bool fits = true;
      for (int k = 0; k < 3; ++k) {
        const double lo = ins.region_lo[k] + r, hi = ins.region_hi[k] - r;
        if (hi < lo) fits = false;
        x[k] = rng.uniform(lo, hi);
      }
      if (!fits) break;
      const std::int64_t cx = grid.c(x[0]), cy = grid.c(x[1]), cz = grid.c(x[2]);
      bool overlap = false;
      for (std::int64_t dz = -1; dz <= 1 && !overlap; ++dz)
        for (std::int64_t dy = -1; dy <= 1 && !overlap; ++dy)
          for (std::int64_t dx = -1; dx <= 1 && !overlap; ++dx) {
            auto it = grid.cells.find(InsertGrid::key(cx + dx, cy + dy, cz + dz));
            if (it == grid.cells.end()) continue;
            for (std::uint32_t j : it->second) {
              const double rs = r + s.radius[j];
              if ((x - s.position[j]).squaredNorm() < rs * rs) {
                overlap = true;
                break;
              }
            }
          }
      if (overlap) continue;
      const std::size_t i = s.add_sphere(x, r, ins.density, ins.material);
      s.velocity[i] = ins.velocity;
      grid.add(x, static_cast<std::uint32_t>(i));
      placed = true;
    }
    if (!placed) {
      const Vec3 ext = ins.region_hi - ins.region_lo;
      std::ostringstream os;
      os << "could not insert particle " << p + 1 << " of " << total << " (radius " << r
         << " m) after " << ins.max_attempts << " attempts: the insertion region ("
         << ext.transpose() << " m) would be filled to a solid fraction of "
         << volume / (ext[0] * ext[1] * ext[2])
         << "; random insertion works up to about 0.3 — enlarge the region or insert fewer";
      throw std::runtime_error(os.str());
    }
  }

  // Shuffle the new particles (Fisher–Yates) so sizes are mixed; ids follow the new order.
  const std::size_t n_new = s.size() - first_new;
  std::vector<std::uint32_t> order(s.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  for (std::size_t k = n_new; k > 1; --k) {
    const std::size_t m = static_cast<std::size_t>(rng.below(k));
    std::swap(order[first_new + k - 1], order[first_new + m]);
  }
  s.permute(order);
  for (std::size_t k = 0; k < n_new; ++k)
    s.id[first_new + k] = static_cast<std::uint32_t>(s.next_id_ - n_new + k);
}

}  // namespace furrow::dem
