#include "diagnosis/bed_pairing.h"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace furrow::diagnosis {

namespace {

std::map<std::string, const Feature*> index_of(const FeatureSet& f) {
  std::map<std::string, const Feature*> out;
  for (const Feature& x : f) out.emplace(x.name, &x);
  return out;
}

void same_beds(std::size_t a, std::size_t b, const char* what) {
  if (a != b)
    throw std::invalid_argument(std::string(what) + ": " + std::to_string(a) + " beds of runs, " +
                                std::to_string(b) + " of base runs; allowed: the same beds");
}

}  // namespace

BedPairing measure_bed_pairing(const std::vector<FeatureSet>& base_per_bed,
                               const std::vector<FeatureSet>& run_per_bed) {
  same_beds(run_per_bed.size(), base_per_bed.size(), "measure_bed_pairing");
  // name → (base, run) per bed that has both
  std::map<std::string, std::vector<std::pair<double, double>>> pairs;
  for (std::size_t s = 0; s < base_per_bed.size(); ++s) {
    const auto run = index_of(run_per_bed[s]);
    for (const Feature& b : base_per_bed[s])
      if (const auto it = run.find(b.name); it != run.end())
        pairs[b.name].push_back({b.value, it->second->value});
  }
  BedPairing out;
  for (const auto& [name, v] : pairs) {
    const int n = static_cast<int>(v.size());
    if (n < kMinBedsForPairing) continue;
    double mb = 0.0, mr = 0.0;
    for (const auto& [b, r] : v) {
      mb += b;
      mr += r;
    }
    mb /= n;
    mr /= n;
    double sbb = 0.0, sbr = 0.0;
    for (const auto& [b, r] : v) {
      sbb += (b - mb) * (b - mb);
      sbr += (b - mb) * (r - mr);
    }
    if (!(sbb > 0.0)) continue;  // the base runs alike on every bed: nothing to regress on
    BedPairing::Term t;
    // Clamped: a bed's offset cannot carry over more than whole or against itself; a β
    // estimated past either end from S beds is their noise.
    t.beta = std::clamp(sbr / sbb, 0.0, 1.0);
    double m = 0.0;
    for (const auto& [b, r] : v) m += r - t.beta * b;
    m /= n;
    double ss = 0.0;
    for (const auto& [b, r] : v) ss += (r - t.beta * b - m) * (r - t.beta * b - m);
    t.residual_spread = std::sqrt(ss / (n - 2));
    t.beds = n;
    out.terms.emplace(name, t);
  }
  return out;
}

BedPairing weaker_pairing(const BedPairing& a, const BedPairing& b) {
  BedPairing out = a;
  for (const auto& [name, t] : b.terms) {
    const auto [it, fresh] = out.terms.emplace(name, t);
    if (fresh) continue;
    it->second.beta = std::min(it->second.beta, t.beta);
    it->second.residual_spread = std::max(it->second.residual_spread, t.residual_spread);
    it->second.beds = std::min(it->second.beds, t.beds);
  }
  return out;
}

FeatureSet paired_difference(const std::vector<FeatureSet>& run_per_bed,
                             const std::vector<FeatureSet>& base_per_bed,
                             const FeatureSet& base_all, const BedPairing& pairing) {
  same_beds(run_per_bed.size(), base_per_bed.size(), "paired_difference");
  std::vector<std::map<std::string, const Feature*>> run, base;
  for (std::size_t s = 0; s < run_per_bed.size(); ++s) {
    run.push_back(index_of(run_per_bed[s]));
    base.push_back(index_of(base_per_bed[s]));
  }
  FeatureSet out;
  for (const Feature& all : base_all) {
    double sr = 0.0, sb = 0.0;
    int n = 0;
    const Feature* first = nullptr;
    for (std::size_t s = 0; s < run.size(); ++s) {
      const auto r = run[s].find(all.name);
      const auto b = base[s].find(all.name);
      if (r == run[s].end() || b == base[s].end()) continue;
      if (first == nullptr) first = r->second;
      sr += r->second->value;
      sb += b->second->value;
      ++n;
    }
    if (n == 0) continue;
    const auto it = pairing.terms.find(all.name);
    const double beta = it != pairing.terms.end() ? it->second.beta : 0.0;
    const double spread = it != pairing.terms.end() ? it->second.residual_spread : all.spread;
    Feature d = *first;
    d.value = sr / n - beta * (sb / n) - (1.0 - beta) * all.value;
    d.se = std::sqrt(spread * spread / n + (1.0 - beta) * (1.0 - beta) * all.se * all.se);
    d.spread = spread;
    d.repeats = n;
    out.push_back(std::move(d));
  }
  return out;
}

BetaQuartiles beta_quartiles(const BedPairing& pairing) {
  std::vector<double> b;
  for (const auto& [name, t] : pairing.terms) b.push_back(t.beta);
  BetaQuartiles q;
  q.terms = static_cast<int>(b.size());
  if (b.empty()) return q;
  std::sort(b.begin(), b.end());
  auto rank = [&](double p) {
    const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(b.size())));
    return b[std::clamp<std::size_t>(k, 1, b.size()) - 1];
  };
  q.q1 = rank(0.25);
  q.median = rank(0.5);
  q.q3 = rank(0.75);
  return q;
}

}  // namespace furrow::diagnosis
