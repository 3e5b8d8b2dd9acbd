// The contact register: half neighbour lists with a Verlet skin, the per-contact history
// they carry, and the particle–wall candidate list. It owns one invariant — history[k]
// belongs to pair k of the current list — so it is a class.
//
// Layout (CSR, rebuilt only when some particle has moved more than skin/2 since the last
// build, or a wall has):
//   pair k of particle i, k in [row_start[i], row_start[i+1]): partner partner[k];
//   each unordered pair appears once, in the row of its owner: the larger particle, or
//   for equal radii the one with the smaller stable id. The owner depends on neither the
//   particle order nor the thread count, so a pair keeps its orientation (its history never
//   flips) across re-sorts; and owning by size means a particle searches only as far as
//   2 r_i + skin — a 1 mm grain among 5 mm ones scans 27 cells, not 343;
//   incoming[m], m in [in_start[j], in_start[j+1]): the pairs k whose partner is j, in
//   increasing k — the fixed order in which j gathers its reaction forces. Summation order
//   is therefore independent of the thread count (results are bit-identical at 1 and N
//   threads).
// History survives rebuilds: a pair present before and after keeps its history, matched
// through the particles' stable ids (particles are re-sorted by cell at every rebuild).
#pragma once

#include "dem/cell_grid.h"
#include "dem/domain.h"
#include "dem/particle_state.h"

#include <omp.h>

#include <algorithm>
#include <cstdint>
#include <vector>

namespace furrow::dem {

struct RegisterSettings {
  double skin = 0.0;        ///< Verlet skin, m
  double min_radius = 0.0;  ///< smallest particle radius, m (cell size)
  /// How far beyond touch a contact persists, m: an adhesive law's largest tear-off gap
  /// (jkr.h), 0 otherwise. Pairs are listed out to r_i + r_j + reach + skin.
  double reach = 0.0;
};

template <class History>
class ContactRegister {
 public:
  // --- particle pairs (CSR rows, see above) ---
  std::vector<std::uint32_t> row_start;  ///< N+1
  std::vector<std::uint32_t> partner;    ///< per pair: index j
  std::vector<History> history;          ///< per pair
  std::vector<Vec3> pair_force;          ///< per pair: force on i, N (forces stage)
  std::vector<Vec3> pair_torque_j;       ///< per pair: torque on j, N·m (forces stage)
  std::vector<std::uint32_t> in_start;   ///< N+1
  std::vector<std::uint32_t> incoming;   ///< pair indices, grouped by partner
  // --- particle–wall candidates, grouped by particle ---
  std::vector<std::uint32_t> wall_start;  ///< N+1
  std::vector<std::uint16_t> wall_index;  ///< per candidate: index into the walls
  std::vector<History> wall_history;      ///< per candidate
  std::vector<Vec3> wall_force;           ///< per candidate: force on the particle, N

  std::uint64_t builds = 0;  ///< number of rebuilds so far

  /// The permutation the last rebuild applied: new index k was old index last_order()[k].
  [[nodiscard]] const std::vector<std::uint32_t>& last_order() const { return order_; }

  /// True when a rebuild is due: some particle moved more than skin/2 since the last build,
  /// or some wall moved (relative motion counts in full).
  [[nodiscard]] bool needs_rebuild(const ParticleState& s, const std::vector<Plane>& walls) const;

  /// Re-sorts the particles by cell, rebuilds all lists and carries history over.
  void rebuild(ParticleState& s, const Domain& d, const std::vector<Plane>& walls,
               const RegisterSettings& rs);

  [[nodiscard]] std::size_t pair_count() const { return partner.size(); }

  /// Every field, lists and build state, for checkpoints (dem/state_archive.h): a restored
  /// register rebuilds when and as the saved one would have.
  template <class Self, class V>
  static void state_fields(Self& s, V& v) {
    v("row_start", s.row_start);
    v("partner", s.partner);
    v("history", s.history);
    v("pair_force", s.pair_force);
    v("pair_torque_j", s.pair_torque_j);
    v("in_start", s.in_start);
    v("incoming", s.incoming);
    v("wall_start", s.wall_start);
    v("wall_index", s.wall_index);
    v("wall_history", s.wall_history);
    v("wall_force", s.wall_force);
    v("builds", s.builds);
    auto g = v.nested("grid");
    CellGrid::state_fields(s.grid_, g);
    v("cell_start", s.cell_start_);
    v("x_build", s.x_build_);
    v("wall_build", s.wall_build_);
    v("order", s.order_);
    v("skin", s.skin_);
  }

  /// Bytes held by every list, public and private, B.
  [[nodiscard]] std::size_t memory_bytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(row_start) + bytes(partner) + bytes(history) + bytes(pair_force) +
           bytes(pair_torque_j) + bytes(in_start) + bytes(incoming) + bytes(wall_start) +
           bytes(wall_index) + bytes(wall_history) + bytes(wall_force) + bytes(cell_start_) +
           bytes(x_build_) + bytes(wall_build_) + bytes(order_);
  }

 private:
  CellGrid grid_;
  std::vector<std::uint32_t> cell_start_;
  std::vector<Vec3> x_build_;     // positions at the last build
  std::vector<Vec3> wall_build_;  // wall points at the last build
  std::vector<std::uint32_t> order_;
  double skin_ = 0.0;
};

// ------------------------------------------------------------------------------------------

template <class History>
bool ContactRegister<History>::needs_rebuild(const ParticleState& s,
                                             const std::vector<Plane>& walls) const {
  if (x_build_.size() != s.size() || wall_build_.size() != walls.size()) return true;
  double wall_max2 = 0.0;
  for (std::size_t w = 0; w < walls.size(); ++w)
    wall_max2 = std::max(wall_max2, (walls[w].point - wall_build_[w]).squaredNorm());
  const double half = 0.5 * skin_;
  const double wall_move = std::sqrt(wall_max2);
  if (wall_move >= half) return true;  // walls and particles each get half the skin
  const double lim2 = half * half;
  const std::size_t n = s.size();
  int flag = 0;
#pragma omp parallel for schedule(static) reduction(| : flag)
  for (std::size_t i = 0; i < n; ++i)
    if ((s.position[i] - x_build_[i]).squaredNorm() > lim2) flag = 1;
  return flag != 0;
}

template <class History>
void ContactRegister<History>::rebuild(ParticleState& s, const Domain& d,
                                       const std::vector<Plane>& walls,
                                       const RegisterSettings& rs) {
  const std::size_t n = s.size();
  skin_ = rs.skin;
  for (std::size_t i = 0; i < n; ++i) s.position[i] = d.wrap(s.position[i]);

  // Cells no smaller than the smallest pair's reach, bounded in number.
  const double cell = 2.0 * rs.min_radius + rs.reach + rs.skin;
  grid_.setup(d, cell, std::max<std::size_t>(64, 8 * n));

  std::vector<std::uint32_t>& order = order_;
  grid_.bin(s.position, order, cell_start_);
  s.permute(order);  // now cell c holds particles cell_start_[c] .. cell_start_[c+1]-1

  // Keep the old lists for the history transfer (old indices = order[new index]).
  std::vector<std::uint32_t> old_row_start;
  std::vector<std::uint32_t> old_partner;
  std::vector<History> old_history;
  std::vector<std::uint32_t> old_wall_start;
  std::vector<std::uint16_t> old_wall_index;
  std::vector<History> old_wall_history;
  const bool had_lists = row_start.size() == n + 1;
  if (had_lists) {
    old_row_start.swap(row_start);
    old_partner.swap(partner);
    old_history.swap(history);
    old_wall_start.swap(wall_start);
    old_wall_index.swap(wall_index);
    old_wall_history.swap(wall_history);
  }

  const auto& dims = grid_.dims();
  const Vec3 cs = grid_.cell_size();
  std::vector<std::uint32_t> count(n + 1, 0);

  // Visits the partners particle i owns (see above) within r_i + r_j + reach + skin, calling
  // f(j). They are no larger than i, so the stencil reaches 2 r_i + reach + skin.
  auto for_each_partner = [&](std::size_t i, auto&& f) {
    const Vec3 xi = s.position[i];
    const double ri = s.radius[i];
    const std::uint32_t idi = s.id[i];
    const double reach = 2.0 * ri + rs.reach + rs.skin;
    const auto c = grid_.coords(xi);
    int lo[3], hi[3];
    for (int k = 0; k < 3; ++k) {
      const int span = static_cast<int>(std::ceil(reach / cs[k]));
      if (d.periodic[k] && 2 * span + 1 >= dims[k]) {
        lo[k] = 0;  // the stencil covers the whole periodic axis: visit each cell once
        hi[k] = dims[k] - 1;
      } else if (d.periodic[k]) {
        lo[k] = c[k] - span;
        hi[k] = c[k] + span;
      } else {
        lo[k] = std::max(0, c[k] - span);
        hi[k] = std::min(dims[k] - 1, c[k] + span);
      }
    }
    for (int z = lo[2]; z <= hi[2]; ++z) {
      const int cz = d.periodic[2] ? (z % dims[2] + dims[2]) % dims[2] : z;
      for (int y = lo[1]; y <= hi[1]; ++y) {
        const int cy = d.periodic[1] ? (y % dims[1] + dims[1]) % dims[1] : y;
        for (int x = lo[0]; x <= hi[0]; ++x) {
          const int cx = d.periodic[0] ? (x % dims[0] + dims[0]) % dims[0] : x;
          const std::uint32_t cell_index = grid_.index(cx, cy, cz);
          for (std::uint32_t j = cell_start_[cell_index]; j < cell_start_[cell_index + 1]; ++j) {
            const double rj = s.radius[j];
            if (rj > ri || (rj == ri && s.id[j] <= idi)) continue;
            const double cut = ri + rj + rs.reach + rs.skin;
            if (d.minimum_image(xi - s.position[j]).squaredNorm() < cut * cut) f(j);
          }
        }
      }
    }
  };

  // One neighbour search (it dominates a rebuild): each thread appends the rows of a
  // contiguous block of particles to its own buffer, then the blocks are laid end to end.
  // Rows are per particle, so the result does not depend on the number of threads.
  std::vector<std::vector<std::uint32_t>> blocks(static_cast<std::size_t>(omp_get_max_threads()));
  std::vector<std::size_t> block_begin(blocks.size() + 1, n);
#pragma omp parallel
  {
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t a = n * t / nt, b = n * (t + 1) / nt;
    block_begin[t] = a;
    std::vector<std::uint32_t>& buf = blocks[t];
    for (std::size_t i = a; i < b; ++i) {
      const std::size_t before = buf.size();
      for_each_partner(i, [&](std::uint32_t j) { buf.push_back(j); });
      count[i + 1] = static_cast<std::uint32_t>(buf.size() - before);
    }
  }
  row_start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) row_start[i + 1] = row_start[i] + count[i + 1];
  const std::size_t np = row_start[n];
  partner.assign(np, 0);
  for (std::size_t t = 0; t < blocks.size(); ++t)
    if (!blocks[t].empty())
      std::copy(blocks[t].begin(), blocks[t].end(), partner.begin() + row_start[block_begin[t]]);
  history.assign(np, History{});
  pair_force.assign(np, Vec3::Zero());
  pair_torque_j.assign(np, Vec3::Zero());

#pragma omp parallel for schedule(dynamic, 256)
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t row_begin = row_start[i];
    const std::uint32_t k = row_start[i + 1];
    // Partners in memory order: a fixed summation order for a given particle order, and
    // the force loop walks memory forwards (particles are sorted by cell).
    std::sort(partner.begin() + row_begin, partner.begin() + k);
    if (had_lists) {
      const std::uint32_t oi = order[i];
      for (std::uint32_t q = row_begin; q < k; ++q) {
        const std::uint32_t oj = order[partner[q]];
        for (std::uint32_t p = old_row_start[oi]; p < old_row_start[oi + 1]; ++p) {
          if (old_partner[p] == oj) {
            history[q] = old_history[p];
            break;
          }
        }
      }
    }
  }

  // Incoming pairs per partner, in increasing pair index.
  in_start.assign(n + 1, 0);
  for (std::size_t k = 0; k < np; ++k) ++in_start[partner[k] + 1];
  for (std::size_t i = 0; i < n; ++i) in_start[i + 1] += in_start[i];
  incoming.assign(np, 0);
  {
    std::vector<std::uint32_t> fill(in_start.begin(), in_start.end() - 1);
    for (std::size_t k = 0; k < np; ++k)
      incoming[fill[partner[k]]++] = static_cast<std::uint32_t>(k);
  }

  // Wall candidates.
  wall_start.assign(n + 1, 0);
  wall_index.clear();
  wall_history.clear();
  for (std::size_t i = 0; i < n; ++i) {
    for (std::size_t w = 0; w < walls.size(); ++w) {
      if (walls[w].distance(s.position[i]) < s.radius[i] + rs.reach + rs.skin) {
        wall_index.push_back(static_cast<std::uint16_t>(w));
        History h{};
        if (had_lists) {
          const std::uint32_t oi = order[i];
          for (std::uint32_t p = old_wall_start[oi]; p < old_wall_start[oi + 1]; ++p)
            if (old_wall_index[p] == w) h = old_wall_history[p];
        }
        wall_history.push_back(h);
      }
    }
    wall_start[i + 1] = static_cast<std::uint32_t>(wall_index.size());
  }
  wall_force.assign(wall_index.size(), Vec3::Zero());

  x_build_ = s.position;
  wall_build_.resize(walls.size());
  for (std::size_t w = 0; w < walls.size(); ++w) wall_build_[w] = walls[w].point;
  ++builds;
}

}  // namespace furrow::dem
