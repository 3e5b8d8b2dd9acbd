// A fit level's features from its runs on a few beds, with those beds' base runs as a control
// variate. A level runs on the first --fit-beds beds only, while the base model ran on every
// bed; a fit bed's own offset (bed 100011's windows ran 3–7 mm shallower than the 16-bed mean)
// would otherwise read as the mechanism's response (docs/diagnosis.md, the twenty-first look).
// How much of a bed's offset carries over to the mechanism's run on the same bed is measured
// where every bed ran both: the signature's probe beds. Pure functions over features.
#pragma once

#include "diagnosis/features.h"

#include <map>
#include <string>
#include <vector>

namespace furrow::diagnosis {

/// Per feature: how a mechanism's run on a bed goes with the base run on the same bed.
struct BedPairing {
  /// One probe level's beds: the sums a regression of the run (r) on the base run (b) needs,
  /// each about its own mean over the beds, feature unit².
  struct Sums {
    int beds = 0;      ///< beds that had the feature in both runs
    double sbb = 0.0;  ///< Σ (b − b̄)²
    double sbr = 0.0;  ///< Σ (b − b̄)(r − r̄)
    double srr = 0.0;  ///< Σ (r − r̄)²
    /// The residual SD of r − β b between beds at this β, on beds − 2 degrees of freedom
    /// (β is estimated), feature unit.
    [[nodiscard]] double residual_spread(double beta) const;
  };
  struct Term {
    /// The run's regression on the base run, bed by bed, dimensionless, in [0, 1]: 1, the bed's
    /// offset carries over whole (the same settled bed: surface undulation, linkage friction);
    /// 0, none (a bed settled anew: rolling friction is in the bed's cache key; or past the
    /// dynamics' chaotic horizon). With two probe levels, the one β whose larger residual
    /// spread of the two is smallest.
    double beta = 0.0;
    /// What one bed's corrected run (run − β × base run) may differ by: the residual SD at β
    /// (with two levels, the larger of the two), feature unit.
    double residual_spread = 0.0;
    /// Σ (b − b̄)² over the beds (with two levels, the smaller), feature unit²: what β's own
    /// error scales with (paired_difference).
    double sbb = 0.0;
    int beds = 0;  ///< beds the term was measured on (with two levels, the fewer)
    /// The probe levels' sums, each level's own (one or two).
    std::vector<Sums> levels;
  };
  std::map<std::string, Term> terms;  ///< feature name → its term; absent: not measured
};

/// Beds a term needs: two degrees of freedom for the residual after β and the mean, so that
/// its SD is an estimate at all (three beds would leave one, and its SD a single difference).
inline constexpr int kMinBedsForPairing = 4;

/// Measures the pairing from S beds: `base_per_bed[s]` and `run_per_bed[s]` the base model's
/// and the mechanism's features on bed s (every condition; a bed without a feature on either
/// side is left out of that feature's term). β = Σ(b − b̄)(r − r̄) / Σ(b − b̄)², clamped to
/// [0, 1]: a bed's offset cannot carry over more than whole or against itself, and a β past
/// either end from S beds is their noise. A feature fewer than kMinBedsForPairing beds have,
/// or whose base runs do not vary, gets no term. std::invalid_argument if the two have
/// different numbers of beds.
BedPairing measure_bed_pairing(const std::vector<FeatureSet>& base_per_bed,
                               const std::vector<FeatureSet>& run_per_bed);

/// One pairing for two probe levels of a mechanism (near and far), per feature: the β in
/// [0, 1] that minimises the larger of the two levels' residual spreads at that β (each level's
/// residual computed at the common β, not at its own: a β that fits one level's beds poorly
/// leaves part of their offset in the residual), that larger spread, and the smaller Σ(b − b̄)².
/// Why one for both: a fit level may lie between or beyond the probes, and no single level's
/// β is known to hold there. A feature only one measures keeps its term.
BedPairing combine_pairings(const BedPairing& near, const BedPairing& far);

/// A point of the fit as its difference from the base model, per feature of `base_all` (the
/// base runs over every bed: value and se):
///   Δ = mean_b run_b − β mean_b base_b − (1 − β) base_all,
/// over the B beds b with the feature in both `run_per_bed[b]` and `base_per_bed[b]` (the same
/// beds, in the same order); its se² = residual_spread² (1/B + (mean_b base_b − base_all)² /
/// Σ(b − b̄)²) + (1 − β)² se_base². The middle term is β's own error, which a fit bed away from
/// the beds' mean carries (0 where the B beds are every bed). Left out: that Δ's and the base's
/// errors go together by −(1 − β). At each point that only makes the error of base + Δ larger
/// than it is (by 2(1 − β) se_base²), and so along the fitted curve between the base and its
/// points. A feature without a term is not paired: β = 0 and the base's spread as the residual
/// spread (the level's beds' mean against every bed's mean). Features no bed has are left out;
/// `repeats` is B, `spread` the residual spread. std::invalid_argument if the two per-bed lists
/// differ in length.
FeatureSet paired_difference(const std::vector<FeatureSet>& run_per_bed,
                             const std::vector<FeatureSet>& base_per_bed,
                             const FeatureSet& base_all, const BedPairing& pairing);

/// β over the scored features of `over` (the fit's base features): how many a pairing has a term
/// for, of how many, and their quartiles (nearest rank; zeros for none), dimensionless. For the
/// report: near 1, the fit levels' beds' offsets cancel; near 0, or without terms (fewer than
/// kMinBedsForPairing beds), the levels are as noisy as unpaired runs.
struct BetaQuartiles {
  int paired = 0;  ///< scored features with a term
  int scored = 0;  ///< scored features in `over`
  double q1 = 0.0, median = 0.0, q3 = 0.0;
};
BetaQuartiles beta_quartiles(const BedPairing& pairing, const FeatureSet& over);

}  // namespace furrow::diagnosis
