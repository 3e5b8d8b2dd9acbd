// The particle–mesh contact register: for each particle, the triangles within reach
// (r + skin) and the contacts it has with mesh bodies, with their history. It owns one
// invariant — the candidate lists hold every triangle that can touch before the next
// rebuild — so it is a class.
//
// Candidates (CSR, ascending triangle id per particle) are rebuilt when a full particle
// rebuild re-sorts the particles, or when particles and meshes together have moved by a
// skin since the last build (a mesh moving through a resting bed then costs a candidate
// rebuild, not a particle re-sort). Triangles are binned in a uniform grid over the domain,
// each into the cells its reach-expanded box overlaps; a particle then tests only its own
// cell's triangles.
//
// Contacts live in a fixed block per particle that has candidates (kMaxMeshContacts, a
// bound no real geometry reaches: more than that many separate touching patches at once;
// extra ones are dropped and counted in `overflow`). A block outlives rebuilds: it follows
// its particle through re-sorts. Each step the new contacts take over the history of the
// old contact of the same body whose body-frame point is nearest (within half a radius),
// so a contact sliding from one triangle to the next keeps its tangential spring and
// rolling state.
#pragma once

#include "dem/cell_grid.h"
#include "dem/mesh_contact.h"
#include "dem/mesh_scene.h"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

namespace furrow::dem {

inline constexpr int kMaxMeshContacts = 6;

/// One particle–mesh contact as the last force stage left it.
template <class History>
struct MeshContact {
  History history{};
  Vec3 point_body = Vec3::Zero();  ///< contact point in the body's frame, m (history matching)
  Vec3 point = Vec3::Zero();       ///< contact point, world frame, m
  Vec3 force = Vec3::Zero();       ///< on the particle, N, world frame
  Vec3 torque = Vec3::Zero();      ///< on the particle about its centre, N·m
  double overlap = 0.0;            ///< m
  std::uint32_t triangle = 0;      ///< global triangle id (MeshScene)
  std::uint16_t body = 0;
  template <class Self, class V>
  static void state_fields(Self& c, V& v) {
    v("history", c.history);
    v("point_body", c.point_body);
    v("point", c.point);
    v("force", c.force);
    v("torque", c.torque);
    v("overlap", c.overlap);
    v("triangle", c.triangle);
    v("body", c.body);
  }
};

template <class History>
struct MeshContactBlock {
  std::array<MeshContact<History>, kMaxMeshContacts> contact;
  std::uint32_t particle = 0;  ///< index of the particle it belongs to (set at rebuild)
  std::uint8_t count = 0;      ///< contacts in use
  std::uint8_t overflow = 0;   ///< contacts dropped in the last force stage (saturates at 255)
  template <class Self, class V>
  static void state_fields(Self& b, V& v) {
    v("contact", b.contact);
    v("particle", b.particle);
    v("count", b.count);
    v("overflow", b.overflow);
  }
};

template <class History>
class MeshRegister {
 public:
  static constexpr std::uint32_t kNoBlock = std::numeric_limits<std::uint32_t>::max();

  std::vector<std::uint32_t> cand_start;  ///< N+1
  std::vector<std::uint32_t> cand_tri;    ///< global triangle ids, ascending per particle
  std::vector<std::uint32_t> block_of;    ///< N: index into blocks, or kNoBlock
  std::vector<MeshContactBlock<History>> blocks;
  std::uint64_t builds = 0;

  [[nodiscard]] bool empty() const { return triangle_count_ == 0; }

  /// True if particles and meshes together may have closed a skin since the last build.
  [[nodiscard]] bool needs_rebuild(const ParticleState& s, const MeshScene& m) const;

  /// Rebuilds the candidates for the current positions: triangles within r + reach + skin
  /// (reach: how far beyond touch a contact persists, m — an adhesive law's tear-off gap, else
  /// 0; skin: the slack before the next rebuild, m). `order` is the permutation the particle
  /// register just applied (new index k was order[k]), or nullptr if the particles were not
  /// re-sorted; contact blocks follow their particles through it.
  void rebuild(const ParticleState& s, const MeshScene& m, const Domain& d, double skin,
               double reach, const std::vector<std::uint32_t>* order);

  /// Marks the last build as done together with a particle rebuild (see needs_rebuild).
  void set_built_with_particles(bool b) { with_particles_ = b; }

  /// Every field, for checkpoints (dem/state_archive.h).
  template <class Self, class V>
  static void state_fields(Self& s, V& v) {
    v("cand_start", s.cand_start);
    v("cand_tri", s.cand_tri);
    v("block_of", s.block_of);
    v("blocks", s.blocks);
    v("builds", s.builds);
    auto g = v.nested("grid");
    CellGrid::state_fields(s.grid_, g);
    v("cell_start", s.cell_start_);
    v("cell_tri", s.cell_tri_);
    v("x_build", s.x_build_);
    v("v_build", s.v_build_);
    v("skin", s.skin_);
    v("triangle_count", s.triangle_count_);
    v("with_particles", s.with_particles_);
    v("version_build", s.version_build_);
  }

  [[nodiscard]] std::size_t memory_bytes() const {
    auto bytes = [](const auto& v) { return v.capacity() * sizeof(v[0]); };
    return bytes(cand_start) + bytes(cand_tri) + bytes(block_of) + bytes(blocks) +
           bytes(cell_start_) + bytes(cell_tri_) + bytes(x_build_) + bytes(v_build_);
  }

 private:
  CellGrid grid_;
  std::vector<std::uint32_t> cell_start_;
  std::vector<std::uint32_t> cell_tri_;
  std::vector<Vec3> x_build_;  // particle positions at the last build
  std::vector<Vec3> v_build_;  // world vertices at the last build
  double skin_ = 0.0;
  std::size_t triangle_count_ = 0;
  bool with_particles_ = false;
  std::uint64_t version_build_ = 0;  // MeshScene::geometry_version() at the last build
};

// ------------------------------------------------------------------------------------------

template <class History>
bool MeshRegister<History>::needs_rebuild(const ParticleState& s, const MeshScene& m) const {
  if (m.triangle_count() == 0) return false;
  if (x_build_.size() != s.size() || v_build_.size() != m.world_vertices().size()) return true;
  double vmax2 = 0.0;
  if (m.geometry_version() != version_build_) {  // else nothing moved: skip the vertex pass
    const auto& wv = m.world_vertices();
    for (std::size_t k = 0; k < wv.size(); ++k)
      vmax2 = std::max(vmax2, (wv[k] - v_build_[k]).squaredNorm());
  }
  const double mesh_move = std::sqrt(vmax2);
  if (mesh_move >= skin_) return true;
  // Static meshes, candidates built with the particle lists: the particle register rebuilds
  // (both) before any particle moves half a skin, so this bound cannot be reached first.
  if (mesh_move == 0.0 && with_particles_) return false;
  // Distances change by at most (particle move + mesh move): rebuild before they sum to skin.
  const double lim = skin_ - mesh_move;
  const double lim2 = lim * lim;
  const std::size_t n = s.size();
  int flag = 0;
#pragma omp parallel for schedule(static) reduction(| : flag)
  for (std::size_t i = 0; i < n; ++i)
    if ((s.position[i] - x_build_[i]).squaredNorm() >= lim2) flag = 1;
  return flag != 0;
}

template <class History>
void MeshRegister<History>::rebuild(const ParticleState& s, const MeshScene& m, const Domain& d,
                                    double skin, double contact_reach,
                                    const std::vector<std::uint32_t>* order) {
  const std::size_t n = s.size();
  const std::size_t nt = m.triangle_count();
  skin_ = skin;
  triangle_count_ = nt;
  double rmax = 0.0;
  for (double r : s.radius) rmax = std::max(rmax, r);
  const double reach = rmax + contact_reach + skin;
  const auto& wv = m.world_vertices();

  // Triangles into cells. A cell is kept for a triangle when the triangle comes within
  // reach of the cell's box (tested against its circumscribed sphere); edge cells also
  // hold everything beyond the domain (particles outside are clamped into them).
  grid_.setup(d, std::max(reach, 1e-9), std::max<std::size_t>(64, 4 * n));
  const auto dims = grid_.dims();
  const Vec3 cs = grid_.cell_size();
  const double half_diag = 0.5 * cs.norm();
  std::vector<std::pair<std::uint32_t, std::uint32_t>> entries;  // (cell, triangle)
  for (std::uint32_t g = 0; g < nt; ++g) {
    const auto& t = m.triangle(g);
    const Vec3 lo = wv[t[0]].cwiseMin(wv[t[1]]).cwiseMin(wv[t[2]]).array() - reach;
    const Vec3 hi = wv[t[0]].cwiseMax(wv[t[1]]).cwiseMax(wv[t[2]]).array() + reach;
    const auto c0 = grid_.coords(lo), c1 = grid_.coords(hi);
    for (int z = c0[2]; z <= c1[2]; ++z)
      for (int y = c0[1]; y <= c1[1]; ++y)
        for (int x = c0[0]; x <= c1[0]; ++x) {
          const bool edge = x == 0 || y == 0 || z == 0 || x == dims[0] - 1 || y == dims[1] - 1 ||
                            z == dims[2] - 1;
          if (!edge) {
            const Vec3 centre =
                d.lo + Vec3((x + 0.5) * cs[0], (y + 0.5) * cs[1], (z + 0.5) * cs[2]);
            const Vec3 q = closest_point_on_triangle(centre, wv[t[0]], wv[t[1]], wv[t[2]], t).point;
            if ((q - centre).norm() > half_diag + reach) continue;
          }
          entries.emplace_back(grid_.index(x, y, z), g);
        }
  }
  cell_start_.assign(grid_.cell_count() + 1, 0);
  for (const auto& e : entries) ++cell_start_[e.first + 1];
  for (std::size_t c = 0; c < grid_.cell_count(); ++c) cell_start_[c + 1] += cell_start_[c];
  cell_tri_.assign(entries.size(), 0);
  {
    std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
    for (const auto& e : entries) cell_tri_[fill[e.first]++] = e.second;  // g ascending
  }

  // Each particle's candidates: its cell's triangles within r + skin. Per-thread buffers
  // over contiguous particle blocks, laid end to end: independent of the thread count.
  std::vector<std::uint32_t> count(n + 1, 0);
  std::vector<std::vector<std::uint32_t>> bufs(static_cast<std::size_t>(omp_get_max_threads()));
  std::vector<std::size_t> buf_begin(bufs.size() + 1, n);
#pragma omp parallel
  {
    const auto th = static_cast<std::size_t>(omp_get_thread_num());
    const auto nth = static_cast<std::size_t>(omp_get_num_threads());
    const std::size_t a = n * th / nth, b = n * (th + 1) / nth;
    buf_begin[th] = a;
    std::vector<std::uint32_t>& buf = bufs[th];
    buf.clear();
    for (std::size_t i = a; i < b; ++i) {
      const Vec3& xi = s.position[i];
      const double cut = s.radius[i] + contact_reach + skin;
      const auto c = grid_.coords(xi);
      const std::uint32_t ci = grid_.index(c[0], c[1], c[2]);
      const std::size_t before = buf.size();
      for (std::uint32_t k = cell_start_[ci]; k < cell_start_[ci + 1]; ++k) {
        const std::uint32_t g = cell_tri_[k];
        const auto& t = m.triangle(g);
        const Vec3 q = closest_point_on_triangle(xi, wv[t[0]], wv[t[1]], wv[t[2]], t).point;
        if ((q - xi).squaredNorm() < cut * cut) buf.push_back(g);
      }
      count[i + 1] = static_cast<std::uint32_t>(buf.size() - before);
    }
  }
  cand_start.assign(n + 1, 0);
  for (std::size_t i = 0; i < n; ++i) cand_start[i + 1] = cand_start[i] + count[i + 1];
  cand_tri.assign(cand_start[n], 0);
  for (std::size_t t = 0; t < bufs.size(); ++t)
    if (!bufs[t].empty())
      std::copy(bufs[t].begin(), bufs[t].end(), cand_tri.begin() + cand_start[buf_begin[t]]);

  // Contact blocks follow their particles; particles without candidates lose theirs (no
  // triangle within r + skin: no contact can be alive).
  std::vector<std::uint32_t> old_block_of;
  std::vector<MeshContactBlock<History>> old_blocks;
  old_block_of.swap(block_of);
  old_blocks.swap(blocks);
  block_of.assign(n, kNoBlock);
  for (std::size_t i = 0; i < n; ++i) {
    if (cand_start[i + 1] == cand_start[i]) continue;
    block_of[i] = static_cast<std::uint32_t>(blocks.size());
    const std::size_t oi = order ? (*order)[i] : i;
    if (oi < old_block_of.size() && old_block_of[oi] != kNoBlock)
      blocks.push_back(old_blocks[old_block_of[oi]]);
    else
      blocks.emplace_back();
    blocks.back().particle = static_cast<std::uint32_t>(i);
  }

  x_build_ = s.position;
  v_build_ = wv;
  version_build_ = m.geometry_version();
  ++builds;
}

}  // namespace furrow::dem
