// The evidence a set of realisations gives: from the recorded passes and the simulated
// runs' recordings (the base model and every candidate's probe, per seed's bed) to the
// located residuals and the ranked candidates; and how that ranking stands when one
// realisation is left out (one recorded pass, one simulated bed), and how often the
// recorded and simulated realisations, relabelled, do as well as the full data. A pure
// function over recordings: the runs are made by diagnose.cpp, this only reads what they
// wrote. docs/diagnosis.md#statistics.
#pragma once

#include "diagnosis/bed_seeds.h"
#include "diagnosis/features.h"
#include "diagnosis/ranking.h"
#include "io/recording.h"

#include <string>
#include <utility>
#include <vector>

namespace furrow::diagnosis {

/// What a ranking is computed from, per realisation.
struct Realisations {
  /// Every recorded pass (furrow and profile recordings; `conditions.repeat` numbers a pass).
  std::vector<io::Recording> recorded;
  /// [bed]: the base model's runs on bed s, every condition (furrow and profile); one seed in
  /// every condition, or each condition's own (DiagnoseOptions::beds, bed_seeds.h).
  std::vector<std::vector<io::Recording>> base;
  struct Probe {
    std::string mechanism;           ///< registry id
    double step = 1.0;               ///< probe − base, parameter unit
    std::pair<double, double> span;  ///< (lo − base, hi − base), parameter unit
    /// [bed]: the runs at the probe value on bed s, every condition; the same beds, in the
    /// same order, as `base`.
    std::vector<std::vector<io::Recording>> per_seed;
    /// A far level (Signature::far_step): far probe − base, parameter unit, 0 for none; and
    /// its runs per seed as `per_seed` (empty without one).
    double far_step = 0.0;
    std::vector<std::vector<io::Recording>> far_per_seed{};
  };
  std::vector<Probe> probes;
  /// How the beds are laid out, on both sides alike (the relabelling needs it): per_condition,
  /// each condition's recorded passes and simulated beds its own ground, so the features of
  /// two conditions are independent by design and the correlation is estimated within each
  /// condition only (estimate_correlation's blocks); shared, pass k of every condition one
  /// bed, the correlation between conditions estimated too. Default shared: it assumes nothing.
  BedSharing beds = BedSharing::shared;
};

/// Which realisation is left out: none (both −1), the recorded passes numbered `repeat`
/// (in every condition that keeps two or more), or the simulated bed `seed` (an index into
/// Realisations::base, base and probes alike).
struct LeftOut {
  int repeat = -1;
  int seed = -1;
};

struct Evidence {
  FeatureSet recorded_own;            ///< the recordings' features, their own noise
  FeatureSet recorded;                ///< the same, the bed noise pooled with the base runs'
  FeatureSet simulated;               ///< the base runs over every seed, pooled with the recordings
  std::vector<FeatureSet> probe;      ///< per probe: its runs over every seed (own noise)
  std::vector<FeatureSet> far_probe;  ///< per probe: its far level's, as `probe` (empty: none)
  std::vector<Signature> signatures;  ///< per probe: averaged over the seeds' pairs
  /// The scored features' bed-to-bed correlation, from the recorded passes and the base beds,
  /// each about its own side's median. Always estimated; the ranking counts it only with
  /// RankSettings::correlated, the located channels' χ² (channel_mismatches) always.
  FeatureCorrelation correlation;
  /// RankSettings::correlated, as assess was given it: whether `ranking` counted `correlation`.
  bool correlation_ranked = false;
  Located located;
  Ranking ranking;
  /// The correlation as the ranking counted it: `correlation`, or an empty one (the features
  /// independent) without RankSettings::correlated. What everything judged by the ranking's
  /// likelihood (detection limits, the held-out check) must use.
  [[nodiscard]] const FeatureCorrelation& ranked_correlation() const;
};

/// Locates the residuals, estimates the features' correlation and ranks the probes'
/// mechanisms on the realisations, less the one left out (with rank.correlated, counting the
/// correlation).
/// std::invalid_argument if a probe (or its far level) has another number of seeds than the base,
/// or nothing is left to compare.
Evidence assess(const Realisations& r, const FeatureSettings& features, double threshold_sigma,
                const RankSettings& rank, LeftOut left_out = {});

/// The ranking with one realisation left out.
struct LeaveOneOut {
  std::string left_out;    ///< "recorded pass 3", "simulated bed 2" (1-based)
  std::string leading;     ///< the first candidate's id, "" for the null
  double delta_bic = 0.0;  ///< the first candidate's ΔBIC (Candidate::delta_bic; 0 for the null)
};

struct Stability {
  std::vector<LeaveOneOut> subsets;  ///< empty: too few realisations to leave one out
  /// The full data's leader is first in every subset (vacuously true without subsets).
  bool stable = true;
};

/// Simulated beds needed before leave_one_out leaves one out: each subset keeps the
/// kMinBedsForScatter that show the beds' scatter.
inline constexpr int kMinBedsToLeaveOut = kMinBedsForScatter + 1;

/// Each recorded pass number left out in turn (where every condition that has it keeps at
/// least two passes; a condition recorded once or twice is kept whole), then each simulated
/// bed (with three or more: one bed cannot show the bed-to-bed noise). `leader`: the full
/// data's first candidate ("" for the null). Why: a named mechanism must not rest on one
/// realisation (docs/diagnosis.md#statistics).
Stability leave_one_out(const Realisations& r, const FeatureSettings& features,
                        double threshold_sigma, const RankSettings& rank,
                        const std::string& leader);

/// A mechanism is named only if the ranking is stable: when `ranking` names one and
/// `stability` is not stable, the ranking no longer names it (supported = false) and its
/// verdict says which realisation, left out, put which candidate first.
void require_stability(Ranking& ranking, const Stability& stability);

/// How a relabelling test is drawn.
struct PermutationSettings {
  /// Every relabelling when there are at most this many, else this many: the observed one and
  /// a seeded random sample of the others (with replacement).
  int max_splits = 2000;
  unsigned seed = 1;  ///< of the sample
};

/// The full data's evidence against the relabelled realisations: under "nothing is
/// missing" the R recorded passes and the S simulated beds are one population (the
/// assumption pool_bed_noise makes), so any R of the R + S may be called the recorded ones
/// and the rest the simulated; each relabelling is ranked with the full data's signatures.
/// The share of relabellings whose best ΔBIC reaches the observed one is a p-value that
/// needs no model of how the features go together (docs/diagnosis.md#statistics: the
/// likelihood counts correlated features as independent, and its ΔBIC is inflated).
struct Permutation {
  int splits = 0;          ///< relabellings ranked, the observed one included
  bool exhaustive = true;  ///< every relabelling (else a sample)
  int recorded = 0;        ///< R: recorded passes (the realisations relabelled)
  int simulated = 0;       ///< S: simulated beds
  double observed = 0.0;   ///< the full data's best ΔBIC (Candidate::delta_bic; 0: the null leads)
  double p = 1.0;          ///< share of the splits whose best ΔBIC ≥ observed
  double min_p = 1.0;      ///< 1 / splits: the smallest p so few realisations can give
  std::vector<double> best;  ///< every split's best ΔBIC (0 where the null leads), ascending
  /// The splits by how many recorded passes stay on the recorded side (k = R: the observed
  /// one; k = 0: the sides swapped). Under a real effect the residual carries (2k/R − 1) of
  /// it (R = S), so large values at k near 0 or R are the effect, near R/2 the noise.
  struct Kept {
    int kept = 0;     ///< k, recorded passes on the recorded side
    int splits = 0;   ///< relabellings with that k
    double max = 0;   ///< their largest best ΔBIC
    double mean = 0;  ///< their mean best ΔBIC
  };
  std::vector<Kept> by_kept;  ///< k = 0 … R, those with splits
  /// The q-quantile of `best` (nearest rank), q in [0, 1]; 0 without splits.
  [[nodiscard]] double quantile(double q) const;
  /// The best ΔBIC another data set would have to exceed to reach p ≤ max_p against these
  /// relabelled values (the observed split's left out): the floor(max_p × splits)-th largest
  /// of the others (the data set itself takes one place in the count); +∞ where no p that
  /// small can come out of so few splits.
  [[nodiscard]] double needed(double max_p) const;
  /// Whether so many splits can give p ≤ max_p at all (min_p ≤ max_p).
  [[nodiscard]] bool can_reach(double max_p) const { return min_p <= max_p; }
};

/// Relabels the recorded passes (furrow and profile recordings, by `conditions.repeat`;
/// other kinds stay recorded) and the simulated beds (`base`), ranks each relabelling
/// with `full`'s signatures and the probes' spans, and places the observed best ΔBIC among
/// them. With rank.correlated each relabelling estimates the correlation from its own two
/// sides. `full`: assess(r, …) with nothing left
/// out. Needs a recorded pass and a bed (std::invalid_argument otherwise).
Permutation permutation_null(const Realisations& r, const Evidence& full,
                             const FeatureSettings& features, const RankSettings& rank,
                             const PermutationSettings& settings = {});

/// A mechanism is named only if the relabellings rarely match it: when `ranking` names one,
/// the test can reach `max_p` (min_p ≤ max_p) and p > max_p, the ranking no longer names it
/// and its verdict says how often the relabellings did as well. With too few realisations
/// for the test (min_p > max_p) the ranking is left as it is (the report says so).
void require_calibration(Ranking& ranking, const Permutation& perm, double max_p);

/// What names a ranking's leader besides its own margin (RankSettings::min_delta_bic): the
/// located residuals' threshold and the two tests against chance.
struct NamingGates {
  double threshold_sigma = 3.0;  ///< |z| of a located residual called significant (assess)
  RankSettings rank;             ///< the ranking's likelihood and margin
  /// Name a mechanism only if it is first with each recorded pass, and each simulated bed,
  /// left out in turn (require_stability); false: measured, reported only.
  bool leave_one_out = true;
  /// Name a mechanism only if relabelling the recorded passes and simulated beds reaches its
  /// ΔBIC in at most this share of the splits (require_calibration); 1: reported only.
  /// Applied where the realisations can reach it (1 / splits ≤ this).
  double max_permutation_p = 0.01;
};

/// A ranking with its tests against chance measured and applied.
struct GatedRanking {
  Evidence evidence;        ///< assess(r, …): evidence.ranking is the ranking before the tests
  Stability stability;      ///< leave_one_out against evidence.ranking's leader
  Permutation permutation;  ///< permutation_null of the same data
  /// evidence.ranking with require_stability (where asked) and require_calibration applied.
  Ranking ranking;
};

/// assess, leave_one_out and permutation_null on `r` less the probes of `withdrawn` (registry
/// ids), and the ranking with the gates applied: the diagnosis' first ranking, and each one
/// after a withdrawal (attempts.h), whose verdicts then say it is of the candidates left
/// (Ranking::scope). std::invalid_argument as assess and permutation_null.
GatedRanking rank_gated(const Realisations& r, const FeatureSettings& features,
                        const NamingGates& gates, const std::vector<std::string>& withdrawn = {});

}  // namespace furrow::diagnosis
