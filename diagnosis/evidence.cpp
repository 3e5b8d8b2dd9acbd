#include "diagnosis/evidence.h"

#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

namespace furrow::diagnosis {

namespace {

// The realisations of several seeds' beds as repeats of one set (renumbered, so that each
// seed's run is one repeat), less the seed left out.
std::vector<io::Recording> over_seeds(const std::vector<std::vector<io::Recording>>& per_seed,
                                      int skip) {
  std::vector<io::Recording> out;
  for (std::size_t s = 0; s < per_seed.size(); ++s) {
    if (static_cast<int>(s) == skip) continue;
    for (io::Recording rec : per_seed[s]) {
      rec.conditions.repeat = static_cast<int>(s) + 1;
      out.push_back(std::move(rec));
    }
  }
  return out;
}

// Furrow passes per condition.
std::map<std::string, std::set<int>> passes(const std::vector<io::Recording>& recs) {
  std::map<std::string, std::set<int>> out;
  for (const io::Recording& r : recs)
    if (r.kind == "furrow") out[r.conditions.condition].insert(r.conditions.repeat);
  return out;
}

}  // namespace

Evidence assess(const Realisations& r, const FeatureSettings& features, double threshold_sigma,
                const RankSettings& rank, LeftOut left_out) {
  const int S = static_cast<int>(r.base.size());
  for (const Realisations::Probe& p : r.probes)
    if (static_cast<int>(p.per_seed.size()) != S)
      throw std::invalid_argument("assess: the probe of " + p.mechanism + " has " +
                                  std::to_string(p.per_seed.size()) + " beds, the base " +
                                  std::to_string(S));
  std::vector<io::Recording> recorded;
  {
    const auto count = passes(r.recorded);
    for (const io::Recording& rec : r.recorded) {
      const auto it = count.find(rec.conditions.condition);
      const bool drop = left_out.repeat >= 0 && rec.conditions.repeat == left_out.repeat &&
                        it != count.end() && it->second.size() >= 3;
      if (!drop) recorded.push_back(rec);
    }
  }
  const int skip = left_out.seed;
  if (recorded.empty() || S - (skip >= 0 && skip < S ? 1 : 0) < 1)
    throw std::invalid_argument("assess: nothing is left to compare");

  Evidence e;
  e.recorded = combine_recordings(recorded, features);
  e.recorded_own = e.recorded;
  e.simulated = combine_recordings(over_seeds(r.base, skip), features);
  pool_bed_noise(e.recorded, e.simulated);
  e.located = locate(e.recorded, e.simulated, threshold_sigma);

  // Each seed's base features: the left side of every mechanism's pair on that bed.
  std::vector<FeatureSet> base_per_seed(static_cast<std::size_t>(S));
  for (int s = 0; s < S; ++s)
    if (s != skip)
      base_per_seed[static_cast<std::size_t>(s)] = combine_recordings(r.base[s], features);
  std::vector<std::pair<double, double>> spans;
  for (const Realisations::Probe& p : r.probes) {
    e.probe.push_back(combine_recordings(over_seeds(p.per_seed, skip), features));
    std::vector<Signature> per_bed;
    for (int s = 0; s < S; ++s)
      if (s != skip)
        per_bed.push_back(
            signature(p.mechanism, p.step, base_per_seed[static_cast<std::size_t>(s)],
                      combine_recordings(p.per_seed[static_cast<std::size_t>(s)], features)));
    e.signatures.push_back(average_signatures(per_bed));
    spans.push_back(p.span);
  }
  e.ranking = rank_mechanisms(e.located.residuals, e.signatures, spans, rank);
  return e;
}

Stability leave_one_out(const Realisations& r, const FeatureSettings& features,
                        double threshold_sigma, const RankSettings& rank,
                        const std::string& leader) {
  Stability out;
  std::set<int> numbers;
  for (const auto& [cond, reps] : passes(r.recorded))
    if (reps.size() >= 3) numbers.insert(reps.begin(), reps.end());
  std::vector<std::pair<LeftOut, std::string>> subsets;
  for (int n : numbers) subsets.push_back({{n, -1}, "recorded pass " + std::to_string(n)});
  if (r.base.size() >= 3)
    for (std::size_t s = 0; s < r.base.size(); ++s)
      subsets.push_back({{-1, static_cast<int>(s)}, "simulated bed " + std::to_string(s + 1)});
  for (const auto& [which, label] : subsets) {
    const Evidence e = assess(r, features, threshold_sigma, rank, which);
    const Candidate& top = e.ranking.candidates.front();
    out.subsets.push_back({label, top.mechanism, top.delta_bic});
    if (top.mechanism != leader) out.stable = false;
  }
  return out;
}

void require_stability(Ranking& ranking, const Stability& stability) {
  if (!ranking.supported || stability.stable) return;
  const Candidate& top = ranking.candidates.front();
  std::ostringstream v;
  v.precision(3);
  v << "no missing physics is named: " << top.mechanism
    << " leads on all the data (ΔBIC = " << top.delta_bic
    << " against the null) but not with every realisation in turn left out (";
  int shown = 0, other = 0;
  for (const LeaveOneOut& l : stability.subsets)
    if (l.leading != top.mechanism) {
      if (++other > 2) continue;
      v << (shown++ > 0 ? "; " : "") << "without " << l.left_out << ", "
        << (l.leading.empty() ? std::string("none") : l.leading) << " leads";
    }
  if (other > shown) v << "; " << other - shown << " more";
  v << "; " << other << " of " << stability.subsets.size() << " subsets)";
  ranking.supported = false;
  ranking.verdict = v.str();
}

}  // namespace furrow::diagnosis
