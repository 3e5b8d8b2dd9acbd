// A named mechanism must survive its own fit. The ranking names a mechanism from every
// condition's residual; the fit sets its parameter on the fitted conditions alone; the reruns
// at the fitted value then predict the held-out conditions. A mechanism that is really what the
// recordings lack brings those predictions closer; one that only resembles it (a signature
// that fits the residual's direction for the wrong reason) does not. In the fourteenth look
// tractor speed fluctuation passed every rule of the ranking in the linkage friction case,
// and its fit made the held-out mismatch larger (docs/diagnosis.md, the fifteenth look).
#pragma once

#include "diagnosis/feature_correlation.h"
#include "diagnosis/ranking.h"

#include <cmath>
#include <string>
#include <vector>

namespace furrow::diagnosis {

/// The drop in the held-out mismatch a fit must give, chi2_before − chi2_after, dimensionless:
/// about 2 ln B of the fitted model at θ̂ against the base on data the fit did not see (no
/// parameter is fitted there; "about", because the after side's σ pools the final runs' noise
/// and the ln det terms are left out), at Kass & Raftery's (1995) "positive" (2 ln B ≥ 2,
/// B ≥ e). A drop of 0.1 over 31 features is no evidence either way (the sixteenth look: a
/// wrong name, with the gates loosened, took 56.0 to 55.9).
inline constexpr double kHeldOutMinDrop = 2.0;

/// The held-out conditions' mismatch before the fit (the base model) and after it (the reruns
/// at the fitted θ̂), over the scored features both have there.
struct HeldOutCheck {
  std::vector<std::string> conditions;  ///< the held-out conditions asked for
  int features = 0;                     ///< scored features compared; 0: nothing to compare
  /// The base model's mismatch over them, dimensionless: Σ z², or zᵀ C⁻¹ z when `correlated`.
  double chi2_before = 0.0;
  double chi2_after = 0.0;  ///< the fitted model's, the same way
  /// What chance shared by the beds predicts, the same way: the held-out mismatch left once
  /// the fitted conditions' base-model residuals are carried to the held-out features by the
  /// beds' correlation alone, z_H − C_HF C_FF⁻¹ z_F. Where a pass (and a simulated seed) is
  /// one bed in every condition (--beds shared), a chance deviation of the recorded beds from
  /// the simulated ones shows in every condition, and a fit that absorbs it on the fitted
  /// conditions brings the held-out ones closer too (the sixteenth look). With each condition
  /// on beds of its own (--beds per_condition) the correlation between conditions is 0 by
  /// design (FeatureCorrelation::block_diagonal), and this is chi2_before: nothing carries
  /// over. Until 2026-12-25 it was estimated there too, and its chance values moved this either
  /// way (above chi2_before in the seventeenth look). chi2_before without a bed correlation,
  /// or with no fitted feature it holds.
  double chi2_chance = 0.0;
  bool correlated = false;  ///< the features' correlation counted (mismatch_chi2)
  /// Something was compared, and both mismatches are finite (a feature without noise to
  /// measure, σ = 0, gives an infinite z: no measure of closer or not).
  [[nodiscard]] bool tested() const {
    return features > 0 && std::isfinite(chi2_before) && std::isfinite(chi2_after);
  }
  /// Tested, and the fitted model's held-out mismatch is not below the base model's by
  /// kHeldOutMinDrop. Untested (nothing held out, no feature both sets have, or not finite) is
  /// no evidence either way.
  [[nodiscard]] bool contradicts() const {
    return tested() && !(chi2_before - chi2_after >= kHeldOutMinDrop);
  }
  /// Why it is untested, in words ("" when tested).
  [[nodiscard]] std::string untested_reason() const;
};

/// Compares `before` (the base model's residuals) with `after` (the fitted model's) over the
/// scored features of the `held_out` conditions that both have, matched by name, in `before`'s
/// order. `correlation`: the one the ranking counted (empty: the features independent).
/// `bed_correlation`: the features' bed-to-bed correlation as estimated (Evidence::correlation,
/// whether or not the ranking counted it), for chi2_chance; the other conditions' scored
/// features in `before` are the fitted ones. std::invalid_argument as mismatch_chi2.
HeldOutCheck check_held_out(const std::vector<Residual>& before, const std::vector<Residual>& after,
                            const std::vector<std::string>& held_out,
                            const FeatureCorrelation& correlation = {},
                            const FeatureCorrelation& bed_correlation = {});

/// A mechanism is named only if its fit brings the held-out conditions closer by at least
/// kHeldOutMinDrop: when
/// `ranking` names one and `check` contradicts it, the ranking no longer names it
/// (supported = false) and its verdict says so with both mismatches. `fit`: the fitted value
/// and its interval in words, for the verdict.
void require_held_out(Ranking& ranking, const HeldOutCheck& check, const std::string& fit);

}  // namespace furrow::diagnosis
