// The attempts at a name. The ranking's leader is fitted and its held-out check made
// (held_out_check.h); a leader whose fit does not bring the held-out conditions closer by at
// least kHeldOutMinDrop is withdrawn, and with more than one attempt the candidates left are
// ranked again: the new leader must pass every rule the first did (its ΔBIC margin, leave one
// out, the relabelling) and then its own fit's held-out check. The fits are the caller's (they make
// runs); this owns the order of fit, check, withdrawal and ranking again, and what the verdict says
// of each (docs/diagnosis.md, the fifteenth look).
#pragma once

#include "diagnosis/evidence.h"
#include "diagnosis/held_out_check.h"
#include "diagnosis/ranking.h"

#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

namespace furrow::diagnosis {

/// What fitting a leader gave, as the held-out check needs it.
struct LeaderFit {
  HeldOutCheck check;  ///< the held-out conditions before and after the fit
  std::string words;   ///< the fitted value and its interval with its unit, for the verdict
};

/// One leader withdrawn by its held-out check.
struct Withdrawal {
  Candidate leader;     ///< as its ranking had it
  HeldOutCheck check;   ///< the check that withdrew it
  std::string verdict;  ///< its ranking's verdict once withdrawn (require_held_out)
  /// Whether the candidates left were ranked again (`then`); else `stopped` says why not.
  bool ranked_again = false;
  GatedRanking then;    ///< the ranking without every leader withdrawn so far
  std::string stopped;  ///< "" when ranked again
};

struct AttemptSettings {
  int attempts = 1;               ///< leaders fitted at most, ≥ 1 (DiagnoseOptions::attempts)
  bool held_out_required = true;  ///< false: the check is made and reported, withdraws nothing
};

/// The outcome of the attempts.
struct Attempts {
  /// The ranking whose leader is named in the end, or the last one that named none: the first
  /// ranking if nothing was withdrawn; after a withdrawal with nothing named after it, the
  /// withdrawn leader's (supported = false, its verdict the withdrawal's).
  Ranking ranking;
  /// ranking.verdict, then what each withdrawal and the ranking after it said.
  std::string verdict;
  std::vector<Withdrawal> withdrawals;  ///< in the order withdrawn
  int fitted = 0;                       ///< leaders fitted (0: the first ranking named none)
};

/// Fits a ranking's leader and reruns every condition at its fitted value.
using FitLeader = std::function<LeaderFit(const Candidate& leader)>;
/// The ranking, gated (rank_gated), of the candidates without `withdrawn` (registry ids).
using RankWithout = std::function<GatedRanking(const std::vector<std::string>& withdrawn)>;

/// From `first` (a gated ranking): fits its leader if it names one, withdraws it if its check
/// contradicts it (where required), and ranks again without the withdrawn while attempts and
/// candidates (first.candidates, the null aside) are left. Writes a line per withdrawal and
/// per ranking again to `progress`. std::invalid_argument for attempts < 1.
Attempts attempt_names(const Ranking& first, const AttemptSettings& settings, const FitLeader& fit,
                       const RankWithout& rank_without, std::ostream& progress);

}  // namespace furrow::diagnosis
