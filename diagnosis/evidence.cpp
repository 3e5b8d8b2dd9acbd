#include "diagnosis/evidence.h"
#include "diagnosis/number_text.h"

#include "scenarios/config_reader.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <sstream>
#include <stdexcept>

namespace furrow::diagnosis {

namespace {

// [seed][recording]: each run's features (recording_features), computed once for every use.
using SeedFeatures = std::vector<std::vector<FeatureSet>>;
SeedFeatures seed_features(const std::vector<std::vector<io::Recording>>& per_seed,
                           const FeatureSettings& features) {
  SeedFeatures out(per_seed.size());
  for (std::size_t s = 0; s < per_seed.size(); ++s)
    for (const io::Recording& rec : per_seed[s])
      out[s].push_back(recording_features(rec, features));
  return out;
}

// Several seeds' beds combined as repeats of one set, less the seed left out.
FeatureSet over_seeds(const SeedFeatures& per_seed, int skip) {
  std::vector<FeatureSet> all;
  for (std::size_t s = 0; s < per_seed.size(); ++s)
    if (static_cast<int>(s) != skip) all.insert(all.end(), per_seed[s].begin(), per_seed[s].end());
  return combine_features(all);
}

// Furrow passes per condition.
std::map<std::string, std::set<int>> passes(const std::vector<io::Recording>& recs) {
  std::map<std::string, std::set<int>> out;
  for (const io::Recording& r : recs)
    if (r.kind == "furrow") out[r.conditions.condition].insert(r.conditions.repeat);
  return out;
}

// Each seed's runs (less the one skipped) as one realisation each.
std::vector<Realisation> seed_realisations(const SeedFeatures& per_seed, int skip) {
  std::vector<Realisation> out;
  for (std::size_t s = 0; s < per_seed.size(); ++s)
    if (static_cast<int>(s) != skip) out.push_back(realisation_of(per_seed[s]));
  return out;
}

std::vector<std::string> scored_names(const std::vector<Residual>& res) {
  std::vector<std::string> out;
  for (const Residual& x : res)
    if (x.scored) out.push_back(x.name);
  return out;
}

// The correlation of the scored features of `res`, in scored_names' order: per condition
// (block-diagonal) when each condition's beds are its own, else over all of them.
FeatureCorrelation scored_correlation(const std::vector<std::vector<Realisation>>& groups,
                                      const std::vector<Residual>& res, BedSharing beds) {
  std::vector<int> blocks;
  if (beds == BedSharing::per_condition) {
    std::map<std::string, int> index;  // condition → its block
    for (const Residual& x : res)
      if (x.scored)
        blocks.push_back(index.emplace(x.condition, static_cast<int>(index.size())).first->second);
  }
  return estimate_correlation(groups, scored_names(res), blocks);
}

}  // namespace

Evidence assess(const Realisations& r, const FeatureSettings& features, double threshold_sigma,
                const RankSettings& rank, LeftOut left_out) {
  const int S = static_cast<int>(r.base.size());
  for (const Realisations::Probe& p : r.probes) {
    if (static_cast<int>(p.per_seed.size()) != S)
      throw std::invalid_argument("assess: the probe of " + p.mechanism + " has " +
                                  std::to_string(p.per_seed.size()) + " beds, the base " +
                                  std::to_string(S));
    if (p.far_step != 0.0 && static_cast<int>(p.far_per_seed.size()) != S)
      throw std::invalid_argument("assess: the far probe of " + p.mechanism + " has " +
                                  std::to_string(p.far_per_seed.size()) + " beds, the base " +
                                  std::to_string(S));
  }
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
  std::vector<FeatureSet> recorded_features;
  for (const io::Recording& rec : recorded)
    recorded_features.push_back(recording_features(rec, features));
  const SeedFeatures base = seed_features(r.base, features);
  e.recorded = combine_features(recorded_features);
  e.recorded_own = e.recorded;
  e.simulated = over_seeds(base, skip);
  pool_bed_noise(e.recorded, e.simulated);
  e.located = locate(e.recorded, e.simulated, threshold_sigma);

  // Each seed's base features: the left side of every mechanism's pair on that bed.
  std::vector<FeatureSet> base_per_seed(static_cast<std::size_t>(S));
  for (int s = 0; s < S; ++s)
    if (s != skip) base_per_seed[static_cast<std::size_t>(s)] = combine_features(base[s]);
  std::vector<std::pair<double, double>> spans;
  // A level's signature: each bed's probe paired with that bed's base, averaged.
  auto level = [&](const std::string& mechanism, double step, const SeedFeatures& per_seed) {
    std::vector<Signature> per_bed;
    for (int s = 0; s < S; ++s)
      if (s != skip)
        per_bed.push_back(signature(mechanism, step, base_per_seed[static_cast<std::size_t>(s)],
                                    combine_features(per_seed[static_cast<std::size_t>(s)])));
    return average_signatures(per_bed);
  };
  for (const Realisations::Probe& p : r.probes) {
    const SeedFeatures near = seed_features(p.per_seed, features);
    e.probe.push_back(over_seeds(near, skip));
    e.signatures.push_back(level(p.mechanism, p.step, near));
    e.far_probe.emplace_back();
    if (p.far_step != 0.0) {
      const SeedFeatures far = seed_features(p.far_per_seed, features);
      e.far_probe.back() = over_seeds(far, skip);
      e.signatures.back() =
          with_far_level(e.signatures.back(), level(p.mechanism, p.far_step, far));
    }
    spans.push_back(p.span);
  }
  {
    // Estimated with or without rank.correlated: the ranking uses it only with it, the
    // located channels' χ² (channel_mismatches) always.
    // The recorded passes by pass number (every condition of it), and the base beds. Not the
    // probes' runs: they are on the base's beds, and would count each bed's deviation again.
    std::map<int, std::vector<FeatureSet>> by_pass;
    for (std::size_t k = 0; k < recorded.size(); ++k)
      if (recorded[k].kind == "furrow" || recorded[k].kind == "profile")
        by_pass[recorded[k].conditions.repeat].push_back(recorded_features[k]);
    std::vector<std::vector<Realisation>> groups(2);
    for (const auto& [pass, f] : by_pass) groups[0].push_back(realisation_of(f));
    groups[1] = seed_realisations(base, skip);
    e.correlation = scored_correlation(groups, e.located.residuals, r.beds);
  }
  e.correlation_ranked = rank.correlated;
  e.ranking =
      rank_mechanisms(e.located.residuals, e.signatures, spans, rank, e.ranked_correlation());
  return e;
}

const FeatureCorrelation& Evidence::ranked_correlation() const {
  static const FeatureCorrelation independent;  // empty: immutable, so shared safely
  return correlation_ranked ? correlation : independent;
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
  if (r.base.size() >= static_cast<std::size_t>(kMinBedsToLeaveOut))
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
  v << "no missing physics is named: " << top.mechanism << " leads " << ranking.scope
    << " (ΔBIC = " << fixed(top.delta_bic, 1)
    << ") but not with every realisation in turn left out (";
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

double Permutation::needed(double max_p) const {
  const auto allowed =
      static_cast<std::size_t>(std::floor(max_p * static_cast<double>(splits) + 1e-9));
  if (allowed < 1 || best.empty()) return std::numeric_limits<double>::infinity();
  std::vector<double> others = best;  // ascending; one instance of the observed removed
  if (const auto it = std::lower_bound(others.begin(), others.end(), observed);
      it != others.end() && *it == observed)
    others.erase(it);
  if (others.size() < allowed) return 0.0;
  return others[others.size() - allowed];
}

double Permutation::quantile(double q) const {
  if (best.empty()) return 0.0;
  const double k = std::ceil(std::clamp(q, 0.0, 1.0) * static_cast<double>(best.size()));
  return best[static_cast<std::size_t>(std::max(1.0, k)) - 1];
}

Permutation permutation_null(const Realisations& r, const Evidence& full,
                             const FeatureSettings& features, const RankSettings& rank,
                             const PermutationSettings& settings) {
  // The realisations as units of per-recording features, computed once: the recorded
  // passes by pass number (every condition of that pass), then the simulated beds.
  std::vector<FeatureSet> fixed;  // recordings no run makes (lab tests): always recorded
  std::map<int, std::vector<FeatureSet>> by_pass;
  for (const io::Recording& rec : r.recorded) {
    if (rec.kind == "furrow" || rec.kind == "profile")
      by_pass[rec.conditions.repeat].push_back(recording_features(rec, features));
    else
      fixed.push_back(recording_features(rec, features));
  }
  std::vector<std::vector<FeatureSet>> units;
  for (auto& [pass, f] : by_pass) units.push_back(std::move(f));
  const int R = static_cast<int>(units.size());
  for (const std::vector<io::Recording>& bed : r.base) {
    units.emplace_back();
    for (const io::Recording& rec : bed) units.back().push_back(recording_features(rec, features));
  }
  const int N = static_cast<int>(units.size()), S = N - R;
  if (R < 1 || S < 1)
    throw std::invalid_argument("permutation_null: needs a recorded pass and a simulated bed (" +
                                std::to_string(R) + " and " + std::to_string(S) + ")");
  std::vector<std::pair<double, double>> spans;
  for (const Realisations::Probe& p : r.probes) spans.push_back(p.span);
  if (spans.size() != full.signatures.size())
    throw std::invalid_argument("permutation_null: the evidence has " +
                                std::to_string(full.signatures.size()) + " signatures, the " +
                                "realisations " + std::to_string(spans.size()) + " probes");

  // With correlated features: each unit as one realisation, once.
  std::vector<Realisation> unit_values;
  if (rank.correlated)
    for (const std::vector<FeatureSet>& u : units) unit_values.push_back(realisation_of(u));
  // The best ΔBIC (0 where the null leads) when the units flagged are the recorded ones.
  auto best_of = [&](const std::vector<char>& as_recorded) {
    std::vector<FeatureSet> rec = fixed, sim;
    std::vector<std::vector<Realisation>> groups(2);
    for (int u = 0; u < N; ++u) {
      const bool side = as_recorded[static_cast<std::size_t>(u)] != 0;
      auto& to = side ? rec : sim;
      to.insert(to.end(), units[static_cast<std::size_t>(u)].begin(),
                units[static_cast<std::size_t>(u)].end());
      if (rank.correlated) groups[side ? 0 : 1].push_back(unit_values[static_cast<std::size_t>(u)]);
    }
    FeatureSet recorded = combine_features(rec), simulated = combine_features(sim);
    pool_bed_noise(recorded, simulated);
    const std::vector<Residual> res = residuals(recorded, simulated);
    FeatureCorrelation corr;
    if (rank.correlated) corr = scored_correlation(groups, res, r.beds);
    const Ranking rk = rank_mechanisms(res, full.signatures, spans, rank, corr);
    return std::max(0.0, rk.candidates.front().delta_bic);
  };

  Permutation out;
  out.recorded = R;
  out.simulated = S;
  std::vector<char> observed(static_cast<std::size_t>(N), 0);
  std::fill(observed.begin(), observed.begin() + R, 1);
  double count = 1.0;  // C(N, R), as a double: it only decides between enumerating and sampling
  for (int k = 1; k <= R; ++k) count = count * (S + k) / k;
  std::vector<std::vector<char>> splits;
  if (count <= settings.max_splits) {
    // Every choice of R of the N units, the observed (the first R) first.
    std::vector<char> v = observed;
    do splits.push_back(v);
    while (std::prev_permutation(v.begin(), v.end()));
  } else {
    out.exhaustive = false;
    splits.push_back(observed);
    std::mt19937_64 rng(settings.seed);
    std::vector<int> idx(static_cast<std::size_t>(N));
    for (int k = 1; k < settings.max_splits; ++k) {
      for (int u = 0; u < N; ++u) idx[static_cast<std::size_t>(u)] = u;
      std::shuffle(idx.begin(), idx.end(), rng);
      std::vector<char> v(static_cast<std::size_t>(N), 0);
      for (int u = 0; u < R; ++u) v[static_cast<std::size_t>(idx[static_cast<std::size_t>(u)])] = 1;
      splits.push_back(std::move(v));
    }
  }
  out.best.reserve(splits.size());
  std::vector<Permutation::Kept> kept(static_cast<std::size_t>(R) + 1);
  for (const std::vector<char>& v : splits) {
    out.best.push_back(best_of(v));
    const auto k = std::count(v.begin(), v.begin() + R, char{1});
    Permutation::Kept& g = kept[static_cast<std::size_t>(k)];
    g.kept = static_cast<int>(k);
    ++g.splits;
    g.max = std::max(g.max, out.best.back());
    g.mean += out.best.back();
  }
  for (Permutation::Kept& g : kept)
    if (g.splits > 0) {
      g.mean /= g.splits;
      out.by_kept.push_back(g);
    }
  // The observed split is the first: ranked as the full data (the same features, pooled the
  // same way), so its best ΔBIC is the full ranking's (checked by the tests).
  out.observed = out.best.front();
  const double tie = 1e-9 * std::max(1.0, std::abs(out.observed));
  const auto reach = std::count_if(out.best.begin(), out.best.end(),
                                   [&](double b) { return b >= out.observed - tie; });
  out.splits = static_cast<int>(out.best.size());
  out.p = static_cast<double>(reach) / out.splits;
  out.min_p = 1.0 / out.splits;
  std::sort(out.best.begin(), out.best.end());
  return out;
}

void require_calibration(Ranking& ranking, const Permutation& perm, double max_p) {
  if (!ranking.supported || !perm.can_reach(max_p) || perm.p <= max_p) return;
  const Candidate& top = ranking.candidates.front();
  std::ostringstream v;
  v << "no missing physics is named: " << top.mechanism << " leads " << ranking.scope
    << " (ΔBIC = " << fixed(top.delta_bic, 1) << "), but with the " << perm.recorded
    << " recorded passes and " << perm.simulated
    << " simulated beds relabelled (nothing concealed by construction) a ΔBIC as large comes "
       "in p = "
    << num(perm.p) << " of " << perm.splits << " splits (at most " << num(max_p) << " required)";
  ranking.supported = false;
  ranking.verdict = v.str();
}

namespace {

Realisations without_probes(const Realisations& r, const std::vector<std::string>& mechanisms) {
  Realisations out = r;
  std::erase_if(out.probes, [&](const Realisations::Probe& p) {
    return std::find(mechanisms.begin(), mechanisms.end(), p.mechanism) != mechanisms.end();
  });
  return out;
}

}  // namespace

GatedRanking rank_gated(const Realisations& r, const FeatureSettings& features,
                        const NamingGates& gates, const std::vector<std::string>& withdrawn) {
  const Realisations left = withdrawn.empty() ? Realisations{} : without_probes(r, withdrawn);
  const Realisations& use = withdrawn.empty() ? r : left;
  GatedRanking g;
  g.evidence = assess(use, features, gates.threshold_sigma, gates.rank);
  g.ranking = g.evidence.ranking;
  if (!withdrawn.empty())
    g.ranking.scope = "on all the data without " + scenarios::join(withdrawn, ", ");
  // Always measured, required unless switched off (then only reported).
  g.stability = leave_one_out(use, features, gates.threshold_sigma, gates.rank,
                              g.ranking.candidates.front().mechanism);
  if (gates.leave_one_out) require_stability(g.ranking, g.stability);
  // Always measured, required where the realisations can reach the asked p.
  g.permutation = permutation_null(use, g.evidence, features, gates.rank);
  require_calibration(g.ranking, g.permutation, gates.max_permutation_p);
  return g;
}

}  // namespace furrow::diagnosis
