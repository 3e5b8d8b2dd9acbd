#include "dem/cell_grid.h"

#include <algorithm>
#include <stdexcept>

namespace furrow::dem {

void CellGrid::setup(const Domain& d, double cell_size, std::size_t max_cells) {
  if (!(cell_size > 0.0)) throw std::invalid_argument("CellGrid: cell size must be > 0");
  const Vec3 len = d.length();
  for (;;) {
    std::size_t total = 1;
    for (int k = 0; k < 3; ++k) {
      // Periodic axes need an integer number of cells no smaller than the cell size.
      dims_[k] = std::max(1, static_cast<int>(std::floor(len[k] / cell_size)));
      cell_[k] = len[k] / dims_[k];
      inv_cell_[k] = 1.0 / cell_[k];
      total *= static_cast<std::size_t>(dims_[k]);
    }
    if (total <= max_cells) break;
    cell_size *= 1.25;
  }
  origin_ = d.lo;
}

void CellGrid::bin(const std::vector<Vec3>& x, std::vector<std::uint32_t>& order,
                   std::vector<std::uint32_t>& cell_start) const {
  const std::size_t n = x.size();
  const std::size_t nc = cell_count();
  std::vector<std::uint32_t> cell_of(n);
  cell_start.assign(nc + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const auto c = coords(x[i]);
    cell_of[i] = index(c[0], c[1], c[2]);
    ++cell_start[cell_of[i] + 1];
  }
  for (std::size_t c = 0; c < nc; ++c) cell_start[c + 1] += cell_start[c];
  order.resize(n);
  std::vector<std::uint32_t> fill(cell_start.begin(), cell_start.end() - 1);
  for (std::size_t i = 0; i < n; ++i) order[fill[cell_of[i]]++] = static_cast<std::uint32_t>(i);
}

}  // namespace furrow::dem
