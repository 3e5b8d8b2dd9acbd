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

double BedPairing::Sums::residual_spread(double beta) const {
  const double ss = srr - 2.0 * beta * sbr + beta * beta * sbb;
  return beds > 2 ? std::sqrt(std::max(0.0, ss) / (beds - 2)) : 0.0;
}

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
    BedPairing::Sums u;
    u.beds = n;
    for (const auto& [b, r] : v) {
      u.sbb += (b - mb) * (b - mb);
      u.sbr += (b - mb) * (r - mr);
      u.srr += (r - mr) * (r - mr);
    }
    if (!(u.sbb > 0.0)) continue;  // the base runs alike on every bed: nothing to regress on
    BedPairing::Term t;
    t.beta = std::clamp(u.sbr / u.sbb, 0.0, 1.0);
    t.residual_spread = u.residual_spread(t.beta);
    t.sbb = u.sbb;
    t.beds = n;
    t.levels = {u};
    out.terms.emplace(name, t);
  }
  return out;
}

BedPairing combine_pairings(const BedPairing& near, const BedPairing& far) {
  BedPairing out = near;
  for (const auto& [name, t] : far.terms) {
    const auto [it, fresh] = out.terms.emplace(name, t);
    if (fresh) continue;
    BedPairing::Term& c = it->second;
    c.levels.insert(c.levels.end(), t.levels.begin(), t.levels.end());
    // The larger residual spread at β: a maximum of functions convex in β (each the root of a
    // quadratic with a non-negative leading term), so convex, and golden-section search finds
    // its minimum on [0, 1].
    auto worst = [&](double beta) {
      double w = 0.0;
      for (const BedPairing::Sums& u : c.levels) w = std::max(w, u.residual_spread(beta));
      return w;
    };
    double a = 0.0, b = 1.0;
    const double g = (std::sqrt(5.0) - 1.0) / 2.0;
    for (int k = 0; k < 80; ++k) {
      const double x1 = b - g * (b - a), x2 = a + g * (b - a);
      if (worst(x1) <= worst(x2))
        b = x2;
      else
        a = x1;
    }
    c.beta = 0.5 * (a + b);
    c.residual_spread = worst(c.beta);
    c.sbb = std::min(c.sbb, t.sbb);
    c.beds = std::min(c.beds, t.beds);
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
    const bool paired = it != pairing.terms.end();
    const double beta = paired ? it->second.beta : 0.0;
    const double spread = paired ? it->second.residual_spread : all.spread;
    // β's own error: a fit bed off the beds' mean by (b̄_F − b̄) carries (β − β̂)(b̄_F − b̄).
    const double off = sb / n - all.value;
    const double beta_var = paired ? off * off / it->second.sbb : 0.0;
    Feature d = *first;
    d.value = sr / n - beta * (sb / n) - (1.0 - beta) * all.value;
    d.se = std::sqrt(spread * spread * (1.0 / n + beta_var) +
                     (1.0 - beta) * (1.0 - beta) * all.se * all.se);
    d.spread = spread;
    d.repeats = n;
    out.push_back(std::move(d));
  }
  return out;
}

BetaQuartiles beta_quartiles(const BedPairing& pairing, const FeatureSet& over) {
  std::vector<double> b;
  BetaQuartiles q;
  for (const Feature& f : over) {
    if (!f.scored) continue;
    ++q.scored;
    if (const auto it = pairing.terms.find(f.name); it != pairing.terms.end())
      b.push_back(it->second.beta);
  }
  q.paired = static_cast<int>(b.size());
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
