// Linked-cell binning of particles (counting sort by cell), the broad phase.
#pragma once

#include "dem/domain.h"

#include <cstdint>
#include <vector>

namespace furrow::dem {

/// A uniform grid over the domain. Particles outside a non-periodic face are clamped into
/// the edge cells (they are still found by their neighbours' stencils).
class CellGrid {
 public:
  /// cell_size in m; the grid is coarsened if it would exceed max_cells cells.
  void setup(const Domain& d, double cell_size, std::size_t max_cells);

  [[nodiscard]] std::array<int, 3> coords(const Vec3& x) const {
    std::array<int, 3> c{};
    for (int k = 0; k < 3; ++k) {
      int v = static_cast<int>(std::floor((x[k] - origin_[k]) * inv_cell_[k]));
      c[k] = v < 0 ? 0 : (v >= dims_[k] ? dims_[k] - 1 : v);
    }
    return c;
  }
  [[nodiscard]] std::uint32_t index(int cx, int cy, int cz) const {
    return static_cast<std::uint32_t>((cz * dims_[1] + cy) * dims_[0] + cx);
  }
  [[nodiscard]] std::size_t cell_count() const {
    return static_cast<std::size_t>(dims_[0]) * dims_[1] * dims_[2];
  }
  [[nodiscard]] const std::array<int, 3>& dims() const { return dims_; }
  [[nodiscard]] const Vec3& cell_size() const { return cell_; }

  /// Bins positions: fills order (particle indices sorted by cell, stable) and
  /// cell_start (size cell_count()+1; cell c holds order[cell_start[c] .. cell_start[c+1])).
  void bin(const std::vector<Vec3>& x, std::vector<std::uint32_t>& order,
           std::vector<std::uint32_t>& cell_start) const;

  /// Every field, for checkpoints (dem/state_archive.h).
  template <class Self, class V>
  static void state_fields(Self& s, V& v) {
    v("origin", s.origin_);
    v("cell", s.cell_);
    v("inv_cell", s.inv_cell_);
    v("dims", s.dims_);
  }

 private:
  Vec3 origin_ = Vec3::Zero();
  Vec3 cell_ = Vec3::Ones();
  Vec3 inv_cell_ = Vec3::Ones();
  std::array<int, 3> dims_{1, 1, 1};
};

}  // namespace furrow::dem
