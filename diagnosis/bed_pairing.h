// A fit level's features from its runs on a few beds, with those beds' base runs as a control
// variate. A level runs on the first --fit-beds beds only, while the base model ran on every
// bed; a fit bed's own offset (bed 100011's windows ran 3–7 mm shallower than the 16-bed mean)
// would otherwise read as the mechanism's response (docs/diagnosis.md, the twenty-first look).
// How much of a bed's offset carries over to the mechanism's run on the same bed is measured
// where every bed ran both: the signature's probe beds. A pure function over features.
#pragma once

#include "diagnosis/features.h"

#include <map>
#include <string>
#include <vector>

namespace furrow::diagnosis {

/// Per feature: how a mechanism's run on a bed goes with the base run on the same bed.
struct BedPairing {
  struct Term {
    /// The regression of the mechanism's run on the base run, bed by bed (cov / var of the base
    /// runs), clamped to [0, 1], dimensionless: 1, the bed's offset carries over whole (the
    /// same settled bed: surface undulation, linkage friction); 0, none (a bed settled anew:
    /// rolling friction is in the bed's cache key; or past the dynamics' chaotic horizon).
    double beta = 0.0;
    /// The standard deviation of (run − β × base run) between beds, feature unit (n − 2
    /// degrees of freedom): what one bed's corrected run may differ by.
    double residual_spread = 0.0;
    int beds = 0;  ///< beds that had the feature in both runs
  };
  std::map<std::string, Term> terms;  ///< feature name → its term; absent: not measured
};

/// Beds a term needs: the regression has n − 2 degrees of freedom.
inline constexpr int kMinBedsForPairing = 4;

/// Measures the pairing from S beds: `base_per_bed[s]` and `run_per_bed[s]` the base model's
/// and the mechanism's features on bed s (every condition; a bed without a feature on either
/// side is left out of that feature's term). A feature fewer than kMinBedsForPairing beds
/// have, or whose base runs do not vary, gets no term. std::invalid_argument if the two have
/// different numbers of beds.
BedPairing measure_bed_pairing(const std::vector<FeatureSet>& base_per_bed,
                               const std::vector<FeatureSet>& run_per_bed);

/// The weaker of two pairings (a mechanism's near and far probes), per feature: the smaller β
/// and the larger residual spread; a feature only one measures keeps its term. Why: a fit level
/// may lie beyond either probe, and a β too large claims an error smaller than the level has.
BedPairing weaker_pairing(const BedPairing& a, const BedPairing& b);

/// A point of the fit as its difference from the base model, per feature of `base_all` (the
/// base runs over every bed: value and se):
///   Δ = mean_b run_b − β mean_b base_b − (1 − β) base_all,
/// over the beds b with the feature in both `run_per_bed[b]` and `base_per_bed[b]` (the same
/// beds, in the same order); its se² = residual_spread² / B + (1 − β)² se_base². The error
/// left out, that Δ's and the base's errors go together by −(1 − β), only ever makes the
/// combined error larger than it is. A feature without a term is not paired: β = 0 and the
/// base's spread as the residual spread (the level's beds' mean against every bed's mean).
/// Features no bed has are left out; `repeats` is B, `spread` the residual spread.
/// std::invalid_argument if the two per-bed lists differ in length.
FeatureSet paired_difference(const std::vector<FeatureSet>& run_per_bed,
                             const std::vector<FeatureSet>& base_per_bed,
                             const FeatureSet& base_all, const BedPairing& pairing);

/// β over a pairing's features: how many have a term, and their quartiles (nearest rank;
/// zeros for none). For the report: near 1, the fit levels' beds' offsets cancelled; near 0,
/// the levels are as noisy as unpaired runs.
struct BetaQuartiles {
  int terms = 0;
  double q1 = 0.0, median = 0.0, q3 = 0.0;
};
BetaQuartiles beta_quartiles(const BedPairing& pairing);

}  // namespace furrow::diagnosis
