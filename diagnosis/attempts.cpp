#include "diagnosis/attempts.h"

#include "diagnosis/number_text.h"
#include "scenarios/config_reader.h"

#include <algorithm>
#include <ostream>
#include <stdexcept>

namespace furrow::diagnosis {

Attempts attempt_names(const Ranking& first, const AttemptSettings& settings, const FitLeader& fit,
                       const RankWithout& rank_without, std::ostream& progress) {
  if (settings.attempts < 1)
    throw std::invalid_argument("attempts " + std::to_string(settings.attempts) +
                                ": at least 1 leader is fitted");
  Attempts out;
  out.ranking = first;
  std::vector<std::string> withdrawn;  // ids, in the order withdrawn
  std::string history;                 // the withdrawals, in words, for the verdict
  const auto left = [&] {
    return std::count_if(first.candidates.begin(), first.candidates.end(), [&](const Candidate& c) {
      return !c.mechanism.empty() &&
             std::find(withdrawn.begin(), withdrawn.end(), c.mechanism) == withdrawn.end();
    });
  };
  while (out.ranking.supported) {
    const Candidate top = out.ranking.candidates.front();
    const LeaderFit f = fit(top);
    ++out.fitted;
    if (!settings.held_out_required || !f.check.contradicts()) break;
    require_held_out(out.ranking, f.check, f.words);
    progress << "diagnose: " << out.ranking.verdict << "\n";
    withdrawn.push_back(top.mechanism);
    Withdrawal w;
    w.leader = top;
    w.check = f.check;
    w.verdict = out.ranking.verdict;
    if (out.fitted >= settings.attempts || left() == 0) {
      w.stopped =
          out.fitted >= settings.attempts ? "attempts used (--attempts)" : "no candidate left";
      out.withdrawals.push_back(w);
      break;
    }
    w.ranked_again = true;
    w.then = rank_without(withdrawn);
    const std::string without = scenarios::join(withdrawn, ", ");
    progress << "diagnose: ranked again without " << without << ": " << w.then.ranking.verdict
             << "\n";
    out.withdrawals.push_back(w);
    if (!w.then.ranking.supported) {
      // The withdrawal's verdict stands, with what the ranking without it says.
      history += "; ranked again without " + without + ": " + w.then.ranking.verdict;
      break;
    }
    history += "; " + top.mechanism + " led before it and was withdrawn (ΔBIC " +
               fixed(top.delta_bic, 1) + "; its fit took the held-out mismatch from " +
               fixed(f.check.chi2_before, 1) + " to " + fixed(f.check.chi2_after, 1) + ")";
    out.ranking = w.then.ranking;
  }
  out.verdict = out.ranking.verdict + history;
  return out;
}

}  // namespace furrow::diagnosis
