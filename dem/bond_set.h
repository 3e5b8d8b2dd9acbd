// The bonds between particles (bonded-particle model, EDEM "Bonding V2"; the law is in
// bond_law.h). It owns one invariant — every bond's endpoints are valid current particle
// indices, holding the particles whose stable ids it recorded — so it is a class.
//
// Bonds form once (create()), between particles closer than a contact radius, and live
// until they break; a broken bond is kept (intact = false) so that the pair never bonds
// again. Bonds are independent of the contact neighbour list: a bond of the study's soft
// parameters can stretch far beyond the neighbour skin and still pull.
//
// Bond k joins particles i(k) and j(k), oriented so that i has the smaller stable id; the
// normal runs from j to i and the stored force is the force on i. A bond's identity is its
// pair of stable ids; its index k changes when create() or reorder() re-sorts the bonds by
// their endpoints' memory position (the force pass then walks the particle arrays nearly in
// order — bonds in creation order cost a cache miss per endpoint).
//
// Per step, either compute() (after the drift, in the force stage; parallel over bonds, each
// writes only its own slots) then add_forces() (parallel over particles: each particle sums
// its incident bonds in the order of the partners' stable ids, so the result is
// bit-identical at any thread count and for any particle or bond order); or, in the solver,
// the fused pass: owner_forces() and partner_forces() inside the contact passes (forces.h),
// each in bond-index order (fixed for a given particle order, at any thread count), then
// finish_step(). Whether a bond is intact changes only in finish_step(), serially.
#pragma once

#include "dem/bond_law.h"
#include "dem/domain.h"
#include "dem/particle_state.h"

#include <cstdint>
#include <vector>

namespace furrow::dem {

/// Bond parameters for one ordered material pair. The table is symmetric.
struct BondPairSettings {
  bool enabled = false;           ///< whether pairs of these materials bond
  double normal_stiffness = 0.0;  ///< S_n, N/m³, > 0
  double shear_stiffness = 0.0;   ///< S_t, N/m³, > 0
  double normal_strength = 0.0;   ///< σ_c, Pa, > 0 (+∞ allowed: never breaks in tension)
  double shear_strength = 0.0;    ///< τ_c, Pa, > 0 (+∞ allowed: never breaks in shear)
  double damping_ratio = 0.0;     ///< ζ, 1, ≥ 0 (0 = no bond damping, EDEM's documented form)
};

struct BondSettings {
  double disk_radius_ratio = 1.1;     ///< λ, 1, > 0: R_b = λ min(R_i, R_j)
  double contact_radius_ratio = 1.0;  ///< ≥ 1: bonds form where |x_i − x_j| < ratio (R_i + R_j)
  std::size_t material_count = 0;     ///< n, number of particle materials
  std::vector<BondPairSettings> pairs;  ///< n², index a n + b, symmetric

  /// The settings of material pair (a, b). Throws std::out_of_range naming an index ≥ n.
  [[nodiscard]] const BondPairSettings& pair(std::uint16_t a, std::uint16_t b) const;

  /// Throws std::invalid_argument naming the bad key, its value and what is allowed:
  /// λ ≤ 0, ratio < 1, pairs not n² or not symmetric, and for an enabled pair S_n, S_t ≤ 0 or
  /// not finite, σ_c, τ_c ≤ 0, ζ < 0 or not finite.
  void validate() const;
};

/// One bond breakage, for output.
struct BondBreak {
  double time = 0.0;             ///< s, the time passed to compute()
  Vec3 position = Vec3::Zero();  ///< bond centre c = x_i − arm_i n, wrapped into the domain, m
  std::uint32_t id_i = 0;        ///< stable id of endpoint i
  std::uint32_t id_j = 0;        ///< stable id of endpoint j
  BondBreakMode mode = BondBreakMode::kNone;  ///< which criterion was reached
  double normal_stress = 0.0;                 ///< σ at breakage, Pa
  double shear_stress = 0.0;                  ///< τ at breakage, Pa
  template <class Self, class V>
  static void state_fields(Self& b, V& v) {
    v("time", b.time);
    v("position", b.position);
    v("id_i", b.id_i);
    v("id_j", b.id_j);
    v("mode", b.mode);
    v("normal_stress", b.normal_stress);
    v("shear_stress", b.shear_stress);
  }
};

class BondSet {
 public:
  /// Validates the settings (BondSettings::validate()).
  explicit BondSet(BondSettings settings);

  /// Forms a bond between every pair closer than contact_radius_ratio (R_i + R_j) (minimum
  /// image) whose material pair is enabled, unless the pair is already bonded or was bonded
  /// and broke (a broken bond never re-forms). New bonds start unstressed. Cell grid over the
  /// domain (cell_grid.h), O(N) for bounded size ratios. time in s, stored as each new
  /// bond's creation time. Returns the number formed. Throws std::invalid_argument on a material
  /// index ≥ material_count or a state with fewer particles than the bonds refer to.
  std::size_t create(const ParticleState& s, const Domain& d, double time);

  /// The particles were permuted: new index k holds the particle that was at order[k] (as
  /// ParticleState::permute and ContactRegister::last_order()). Remaps the endpoints and
  /// rebuilds the incidence lists. order may be longer than the state the bonds were made
  /// on (particles appended since). Throws std::invalid_argument if order is not a
  /// permutation or is shorter than that state.
  void reorder(const std::vector<std::uint32_t>& order);

  /// Advances every intact bond over one step dt (s) at time (s): turns its frame,
  /// increments, checks breakage (a break is recorded in breaks(), with the bond centre),
  /// and stores its force, torques and stresses. Parallel over bonds; no shared writes.
  /// Throws std::logic_error if an endpoint no longer holds the particle it was made with
  /// (the particles were permuted without reorder()).
  void compute(const ParticleState& s, const Domain& d, double dt, double time);

  /// Adds the stored forces and torques of the intact bonds into s.force and s.torque.
  /// Each particle sums its bonds in increasing bond index: bit-identical at any thread
  /// count. Parallel over particles.
  void add_forces(ParticleState& s) const;

  // --- the fused force pass (forces.h): the same update, split by particle -------------
  /// Updates the intact bonds particle p owns (those whose smaller endpoint index is p), as
  /// compute() does, and adds their force and torque on p to f, t (N, N·m). Writes only
  /// those bonds' slots: safe in a parallel loop over p. Returns 1 if an endpoint is stale
  /// (see compute()), else 0; the caller throws via throw_stale().
  int owner_forces(std::uint32_t p, const ParticleState& s, const Domain& d, double dt, Vec3& f,
                   Vec3& t);
  /// Adds the force and torque on p of the intact bonds p does not own, as the last
  /// owner_forces() left them, in increasing bond index. Reads only.
  void partner_forces(std::uint32_t p, Vec3& f, Vec3& t) const;
  /// After a fused pass: records the step's breaks (time in s) in bond order.
  void finish_step(const ParticleState& s, const Domain& d, double time);
  [[noreturn]] static void throw_stale();
  /// Throws std::logic_error if the state has fewer particles than the bonds refer to.
  void check_state_size(const ParticleState& s, const char* who) const;

  [[nodiscard]] const BondSettings& settings() const { return settings_; }
  /// Bonds ever formed, intact or broken; bond indices are [0, size()).
  [[nodiscard]] std::size_t size() const { return i_.size(); }
  [[nodiscard]] std::size_t intact_count() const { return intact_count_; }
  [[nodiscard]] std::size_t broken_count() const { return size() - intact_count_; }
  /// Every breakage so far, in the order of the steps, within a step by bond index (the
  /// particles' memory order: deterministic, thread-count independent).
  [[nodiscard]] const std::vector<BondBreak>& breaks() const { return breaks_; }

  /// Every bond and list, for checkpoints (dem/state_archive.h); the settings come from the
  /// run's configuration.
  template <class Self, class V>
  static void state_fields(Self& s, V& v) {
    v("i", s.i_);
    v("j", s.j_);
    v("id_i", s.id_i_);
    v("id_j", s.id_j_);
    v("params", s.params_);
    v("created_at", s.created_at_);
    v("history", s.history_);
    v("state", s.state_);
    v("broke_now", s.broke_now_);
    v("mode", s.mode_);
    v("force", s.force_);
    v("torque_i", s.torque_i_);
    v("torque_j", s.torque_j_);
    v("incidence_start", s.incidence_start_);
    v("incidence", s.incidence_);
    v("owner_start", s.owner_start_);
    v("partner_start", s.partner_start_);
    v("partner_bonds", s.partner_bonds_);
    v("particle_count", s.particle_count_);
    v("intact_count", s.intact_count_);
    v("breaks", s.breaks_);
  }

  /// Multiplies bond k's strengths σ_c and τ_c by `factor` (> 0, finite; +∞ strengths stay
  /// +∞): a bond-by-bond strength field, e.g. a compacted layer below a depth. Its stiffness
  /// and state are untouched. Throws std::invalid_argument on a bad factor or k ≥ size().
  void scale_strength(std::size_t k, double factor);

  /// Whether particles i and j (current indices) share an intact bond. Walks i's bonds.
  [[nodiscard]] bool bonded(std::uint32_t i, std::uint32_t j) const;

  // --- per bond k in [0, size()), for output and tests -------------------------------
  [[nodiscard]] std::uint32_t index_i(std::size_t k) const { return i_[k]; }  ///< current
  [[nodiscard]] std::uint32_t index_j(std::size_t k) const { return j_[k]; }  ///< current
  [[nodiscard]] std::uint32_t id_i(std::size_t k) const { return id_i_[k]; }  ///< stable
  [[nodiscard]] std::uint32_t id_j(std::size_t k) const { return id_j_[k]; }  ///< stable
  [[nodiscard]] bool intact(std::size_t k) const { return state_[k] == kIntact; }
  [[nodiscard]] BondBreakMode break_mode(std::size_t k) const { return mode_[k]; }
  [[nodiscard]] const BondLaw::Params& params(std::size_t k) const { return params_[k]; }
  /// s, the time passed to the create() that formed it.
  [[nodiscard]] double created_at(std::size_t k) const { return created_at_[k]; }
  [[nodiscard]] const BondLaw::History& history(std::size_t k) const { return history_[k]; }
  /// Force on i of the last compute(), N (zero once broken).
  [[nodiscard]] const Vec3& force(std::size_t k) const { return force_[k]; }
  /// Torque on i about its centre of the last compute(), N·m.
  [[nodiscard]] const Vec3& torque_i(std::size_t k) const { return torque_i_[k]; }
  /// Torque on j about its centre of the last compute(), N·m.
  [[nodiscard]] const Vec3& torque_j(std::size_t k) const { return torque_j_[k]; }
  /// σ and τ of the last compute() (at breakage for a broken bond), Pa.
  [[nodiscard]] double normal_stress(std::size_t k) const {
    return BondLaw::normal_stress(params_[k], history_[k]);
  }
  [[nodiscard]] double shear_stress(std::size_t k) const {
    return BondLaw::shear_stress(params_[k], history_[k]);
  }

 private:
  static constexpr std::uint8_t kIntact = 0;
  static constexpr std::uint8_t kBroken = 2;

  void rebuild_incidence(std::size_t particle_count);
  static constexpr int kUpdateIntact = 0;
  static constexpr int kUpdateBroke = 1;
  static constexpr int kUpdateStale = 2;
  // Advances intact bond k over dt (the law, the stored results, the break flag).
  int update(std::size_t k, const ParticleState& s, const Domain& d, double dt);
  // Re-sorts the bonds by their endpoints' current indices (every per-bond array together).
  void sort_for_locality();
  // Whether i and j share a bond, intact or broken (i, j current indices).
  [[nodiscard]] bool ever_bonded(std::uint32_t i, std::uint32_t j) const;

  BondSettings settings_;
  // Per bond (SoA). Written by create() unless noted.
  std::vector<std::uint32_t> i_, j_;        // current endpoint indices; reorder
  std::vector<std::uint32_t> id_i_, id_j_;  // stable ids, id_i < id_j
  std::vector<BondLaw::Params> params_;     // fixed at creation
  std::vector<double> created_at_;          // s
  std::vector<BondLaw::History> history_;   // compute
  std::vector<std::uint8_t> state_;         // kIntact / kBroken; finish_step (serial) only, so
                                            // bonded() may read it during the force pass
  std::vector<std::uint8_t> broke_now_;     // 1: broke in this pass (update), until finish_step
  std::vector<BondBreakMode> mode_;         // kNone while intact; compute
  std::vector<Vec3> force_;                 // N, on i; compute
  std::vector<Vec3> torque_i_, torque_j_;   // N·m; compute
  // Per particle: bonds incident to particle p (either end, intact or broken) are
  // incidence_[incidence_start_[p] .. incidence_start_[p+1]), in increasing bond index.
  // Rebuilt by create() and reorder().
  std::vector<std::uint32_t> incidence_start_;  // particle_count_ + 1
  std::vector<std::uint32_t> incidence_;
  // The fused pass: bonds [owner_start_[p], owner_start_[p+1]) have min(i, j) = p;
  // partner_bonds_[partner_start_[p] .. partner_start_[p+1]) have max(i, j) = p.
  std::vector<std::uint32_t> owner_start_, partner_start_, partner_bonds_;
  std::size_t particle_count_ = 0;  // particles the incidence lists cover
  std::size_t intact_count_ = 0;
  std::vector<BondBreak> breaks_;
};

}  // namespace furrow::dem
