// The evidence a set of realisations gives: from the recorded passes and the simulated
// runs' recordings (the base model and every candidate's probe, per seed's bed) to the
// located residuals and the ranked candidates; and how that ranking stands when one
// realisation is left out (one recorded pass, one simulated bed). A pure function over
// recordings: the runs are made by diagnose.cpp, this only reads what they wrote.
// docs/diagnosis.md#leave-one-out-stability.
#pragma once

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
  /// [seed]: the base model's runs on that seed's bed, every condition (furrow and profile).
  std::vector<std::vector<io::Recording>> base;
  struct Probe {
    std::string mechanism;           ///< registry id
    double step = 1.0;               ///< probe − base, parameter unit
    std::pair<double, double> span;  ///< (lo − base, hi − base), parameter unit
    /// [seed]: the runs at the probe value on that seed's bed, every condition; the same
    /// seeds, in the same order, as `base`.
    std::vector<std::vector<io::Recording>> per_seed;
  };
  std::vector<Probe> probes;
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
  std::vector<Signature> signatures;  ///< per probe: averaged over the seeds' pairs
  Located located;
  Ranking ranking;
};

/// Locates the residuals and ranks the probes' mechanisms on the realisations, less the one
/// left out. std::invalid_argument if a probe has another number of seeds than the base, or
/// nothing is left to compare.
Evidence assess(const Realisations& r, const FeatureSettings& features, double threshold_sigma,
                const RankSettings& rank, LeftOut left_out = {});

/// The ranking with one realisation left out.
struct LeaveOneOut {
  std::string left_out;    ///< "recorded pass 3", "simulated bed 2" (1-based)
  std::string leading;     ///< the first candidate's id, "" for the null
  double delta_bic = 0.0;  ///< the first candidate's ΔBIC against the null (0 for the null)
};

struct Stability {
  std::vector<LeaveOneOut> subsets;  ///< empty: too few realisations to leave one out
  /// The full data's leader is first in every subset (vacuously true without subsets).
  bool stable = true;
};

/// Each recorded pass number left out in turn (where every condition that has it keeps at
/// least two passes; a condition recorded once or twice is kept whole), then each simulated
/// bed (with three or more: one bed cannot show the bed-to-bed noise). `leader`: the full
/// data's first candidate ("" for the null). Why: a named mechanism must not rest on one
/// realisation (docs/diagnosis.md#leave-one-out-stability).
Stability leave_one_out(const Realisations& r, const FeatureSettings& features,
                        double threshold_sigma, const RankSettings& rank,
                        const std::string& leader);

/// A mechanism is named only if the ranking is stable: when `ranking` names one and
/// `stability` is not stable, the ranking no longer names it (supported = false) and its
/// verdict says which realisation, left out, put which candidate first.
void require_stability(Ranking& ranking, const Stability& stability);

}  // namespace furrow::diagnosis
