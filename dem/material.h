// Materials and the per-material-pair interaction table, with EDEM's mixing rules.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace furrow::dem {

/// Bulk properties of one material (a particle material or a wall material).
struct Material {
  std::string name;
  double density = 0.0;         ///< kg/m³
  double youngs_modulus = 0.0;  ///< E, Pa
  double poisson = 0.0;         ///< ν, 1, in (−1, 0.5)
  double shear_modulus = 0.0;   ///< G = E / (2(1+ν)), Pa
};

/// What a user sets for a pair of materials (EDEM's "interaction" table).
struct PairInteraction {
  double static_friction = 0.0;   ///< μ_s, 1
  double rolling_friction = 0.0;  ///< μ_r, 1 (EDEM's coefficient, a length ratio)
  double restitution = 1.0;       ///< e, 1, in (0, 1]
  double surface_energy = 0.0;    ///< JKR γ, J/m², ≥ 0 (EDEM's convention, jkr.h)
};

/// Everything the contact laws need for one ordered material pair, precomputed once per run.
/// Walls are partners of infinite radius and mass; their material enters only here.
struct PairParams {
  double e_star = 0.0;            ///< E*, Pa: 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂
  double g_star = 0.0;            ///< G*, Pa: 1/G* = (2−ν₁)/G₁ + (2−ν₂)/G₂ (Mindlin)
  double beta = 0.0;              ///< β = ln e / √(ln²e + π²) ≤ 0, 1 (EDEM)
  double static_friction = 0.0;   ///< μ_s, 1
  double rolling_friction = 0.0;  ///< μ_r, 1
  double restitution = 1.0;       ///< e, 1 (as input)
  double rolling_damping = 0.0;   ///< η_r of the type-C rolling model, 1
  double surface_energy = 0.0;    ///< JKR γ, J/m² (jkr.h; used only by the JKR composition)
};

/// β = ln e / √(ln²e + π²), 0 for e = 1 (EDEM). With the Hertz damping of hertz_mindlin.h
/// this makes a binary impact rebound with exactly e, at any speed (Chung & Ooi test 3,
/// verified in tests/dem/test_chung_ooi.cpp by an independent ODE solve).
double edem_beta(double restitution);

/// The run's materials and the complete pair table. Immutable once finalised.
class MaterialTable {
 public:
  /// Adds a material; returns its index. Throws on non-physical values.
  std::uint16_t add(const Material& m);
  /// Sets the interaction for the unordered pair (a, b).
  void set_interaction(std::uint16_t a, std::uint16_t b, const PairInteraction& p);
  /// Precomputes PairParams for every ordered pair; throws naming a pair left unset.
  /// rolling_damping: η_r of the type-C rolling model, 1.
  void finalize(double rolling_damping);

  [[nodiscard]] std::size_t size() const { return materials_.size(); }
  [[nodiscard]] const Material& material(std::uint16_t i) const { return materials_[i]; }
  [[nodiscard]] const PairParams& pair(std::uint16_t a, std::uint16_t b) const {
    return pairs_[static_cast<std::size_t>(a) * materials_.size() + b];
  }
  /// Index of a material by name; throws std::out_of_range naming it if absent.
  [[nodiscard]] std::uint16_t index_of(const std::string& name) const;
  /// Whether the interaction for (a, b) was set.
  [[nodiscard]] bool has_pair(std::uint16_t a, std::uint16_t b) const;

 private:
  std::vector<Material> materials_;
  std::vector<PairInteraction> interactions_;  // n×n, symmetric
  std::vector<bool> set_;                      // n×n
  std::vector<PairParams> pairs_;              // n×n, filled by finalize()
};

}  // namespace furrow::dem
