// The evidence of a set of realisations and its leave-one-out stability
// (diagnosis/evidence.h), on constructed recordings whose answer is known.
#include "diagnosis/evidence.h"
#include "support/two_probe_realisations.h"

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <map>
#include <random>

using namespace furrow;
using namespace furrow::diagnosis;
using furrow::test::pass;
using furrow::test::realisations;
using furrow::test::settings;

namespace {

// A ranking that names candidate "A" at evidence `delta_bic`.
Ranking names_a(double delta_bic) {
  Ranking r;
  r.supported = true;
  r.candidates.resize(2);
  r.candidates[0].mechanism = "A";
  r.candidates[0].delta_bic = delta_bic;
  r.verdict = "A explains the mismatch";
  return r;
}

// Data set k of the shared-offset tests: each realisation (a recorded pass or a simulated
// bed, both conditions) carries one depth offset of sd 1 mm shared by every window and the
// entry of both conditions, and white noise of 0.3 mm; four of each, nothing concealed.
// Probe A shifts every sample by 2 (it follows the offset exactly), B by ∓2 either side of
// x = 360 mm.
Realisations shared_offset_data(int k) {
  const auto shift = [](double) { return 2.0; };
  const auto step = [](double x) { return x < 360.0 ? -2.0 : 2.0; };
  const auto none = [](double) { return 0.0; };
  std::mt19937 rng(1000 + static_cast<unsigned>(k));
  std::normal_distribution<double> bed(0.0, 1.0);
  Realisations r;
  for (int p = 1; p <= 4; ++p) {
    const double off = bed(rng);
    r.recorded.push_back(pass("c", p, 10.0 + off, none, rng));
    r.recorded.push_back(pass("d", p, 12.0 + off, none, rng));
  }
  r.probes = {{"A", 1.0, {-5.0, 5.0}, {}}, {"B", 1.0, {-5.0, 5.0}, {}}};
  for (int s = 0; s < 4; ++s) {
    const double off = bed(rng);
    const auto noise = static_cast<unsigned>(rng());
    auto runs = [&](auto f) {
      std::mt19937 own(noise);  // common random numbers within a bed
      return std::vector<io::Recording>{pass("c", 1, 10.0 + off, f, own),
                                        pass("d", 1, 12.0 + off, f, own)};
    };
    r.base.push_back(runs(none));
    r.probes[0].per_seed.push_back(runs(shift));
    r.probes[1].per_seed.push_back(runs(step));
  }
  return r;
}

}  // namespace

TEST_CASE("a concealed shift is named, and stays first with any realisation left out",
          "[diagnosis]") {
  const Realisations r = realisations(1.0);  // 0.5 of A's unit
  const Evidence e = assess(r, settings(), 3.0, {});
  REQUIRE(e.ranking.supported);
  REQUIRE(e.ranking.candidates.front().mechanism == "A");
  CHECK(e.ranking.candidates.front().delta_theta == Approx(0.5).margin(0.1));
  REQUIRE(e.signatures.size() == 2);

  const Stability st = leave_one_out(r, settings(), 3.0, {}, "A");
  // Passes 1–4 of "c" (condition "d", recorded twice, is kept whole), then beds 1–3.
  REQUIRE(st.subsets.size() == 7);
  CHECK(st.subsets.front().left_out == "recorded pass 1");
  CHECK(st.subsets[4].left_out == "simulated bed 1");
  for (const LeaveOneOut& l : st.subsets) {
    CHECK(l.leading == "A");
    CHECK(l.delta_bic > 10.0);
  }
  CHECK(st.stable);
  // Measured against another leader, the same subsets are not stable.
  CHECK_FALSE(leave_one_out(r, settings(), 3.0, {}, "B").stable);
}

TEST_CASE("leaving one out drops that pass where two stay, and that bed everywhere",
          "[diagnosis]") {
  const Realisations r = realisations(0.0);
  const auto repeats = [](const FeatureSet& f, const std::string& name) {
    for (const Feature& x : f)
      if (x.name == name) return x.repeats;
    return 0;
  };
  const Evidence pass2 = assess(r, settings(), 3.0, {}, {2, -1});
  CHECK(repeats(pass2.recorded, "c.depth.w1") == 3);
  CHECK(repeats(pass2.recorded, "d.depth.w1") == 2);  // two passes only: kept whole
  CHECK(repeats(pass2.simulated, "c.depth.w1") == 3);
  const Evidence bed3 = assess(r, settings(), 3.0, {}, {-1, 2});
  CHECK(repeats(bed3.recorded, "c.depth.w1") == 4);
  CHECK(repeats(bed3.simulated, "c.depth.w1") == 2);
  CHECK(repeats(bed3.probe.at(0), "d.depth.w2") == 2);
  // The left-out bed's own pair is gone from the signature: with bed 3 changed, the
  // signature without it is the same.
  Realisations changed = r;
  for (io::Recording& rec : changed.probes[0].per_seed[2])
    for (double& v : rec.columns[1].values) v += 5.0;
  const Evidence bed3_changed = assess(changed, settings(), 3.0, {}, {-1, 2});
  REQUIRE(bed3_changed.signatures[0].slope.size() == bed3.signatures[0].slope.size());
  for (std::size_t k = 0; k < bed3.signatures[0].slope.size(); ++k)
    CHECK(bed3_changed.signatures[0].slope[k].second.first ==
          Approx(bed3.signatures[0].slope[k].second.first));
  CHECK(assess(changed, settings(), 3.0, {}).signatures[0].slope[0].second.first !=
        Approx(assess(r, settings(), 3.0, {}).signatures[0].slope[0].second.first));

  Realisations bad = r;
  bad.probes[1].per_seed.pop_back();
  CHECK_THROWS_AS(assess(bad, settings(), 3.0, {}), std::invalid_argument);
}

TEST_CASE("a bed whose probe run failed leaves that condition's signature to the others",
          "[diagnosis]") {
  // assess takes whatever beds ran; which losses still rank a mechanism is diagnose's rule
  // (signature_coverage: with three beds, none may be lost, since leave one out would keep
  // one). Here the signature alone: bed 1's probe of A ran condition "c" only.
  const Realisations r = realisations(1.0);
  Realisations lost = r;
  auto& bed1 = lost.probes[0].per_seed[0];
  bed1.erase(std::remove_if(bed1.begin(), bed1.end(),
                            [](const io::Recording& x) { return x.conditions.condition == "d"; }),
             bed1.end());
  const Evidence full = assess(r, settings(), 3.0, {});
  const Evidence e = assess(lost, settings(), 3.0, {});
  // "d" is still in the signature, from beds 2 and 3: A shifts every sample by 2 per unit θ,
  // and each bed's pair shares its noise, so each bed's slope is 2 for a level (0 for the
  // fluctuation) and so is the mean of any beds.
  REQUIRE(e.signatures[0].slope.size() == full.signatures[0].slope.size());
  int levels = 0;
  for (const auto& [name, sl] : e.signatures[0].slope) {
    INFO(name);
    const bool level = name.find("fluctuation") == std::string::npos;
    levels += level ? 1 : 0;
    CHECK(sl.first == Approx(level ? 2.0 : 0.0).margin(1e-9));
  }
  CHECK(levels >= 6);  // both conditions' windows and entries
  const auto repeats = [](const FeatureSet& f, const std::string& name) {
    for (const Feature& x : f)
      if (x.name == name) return x.repeats;
    return 0;
  };
  CHECK(repeats(e.probe.at(0), "d.depth.w1") == 2);
  CHECK(repeats(e.probe.at(0), "c.depth.w1") == 3);
  REQUIRE(e.ranking.supported);
  CHECK(e.ranking.candidates.front().mechanism == "A");
  CHECK(e.ranking.candidates.front().delta_theta == Approx(0.5).margin(0.1));
}

TEST_CASE("a leader that one realisation unseats is not named", "[diagnosis]") {
  Ranking r = names_a(14.0);
  Stability st;
  st.subsets = {{"recorded pass 1", "A", 12.0},
                {"recorded pass 2", "B", 3.0},
                {"simulated bed 1", "", 0.0},
                {"simulated bed 2", "A", 9.0}};
  st.stable = false;
  Ranking kept = r;
  Stability all_a = st;
  for (LeaveOneOut& l : all_a.subsets) l.leading = "A";
  all_a.stable = true;
  require_stability(kept, all_a);
  CHECK(kept.supported);
  CHECK(kept.verdict == r.verdict);

  require_stability(r, st);
  CHECK_FALSE(r.supported);
  CHECK_THAT(r.verdict, Catch::Contains("no missing physics is named"));
  CHECK_THAT(r.verdict, Catch::Contains("without recorded pass 2, B leads"));
  CHECK_THAT(r.verdict, Catch::Contains("without simulated bed 1, none leads"));
  CHECK_THAT(r.verdict, Catch::Contains("2 of 4 subsets"));
  CHECK_THAT(r.verdict, Catch::Contains("A leads on all the data (ΔBIC = 14.0)"));  // one decimal
}

TEST_CASE("signature similarity is the 1/σ²-weighted cosine over the scored residuals",
          "[diagnosis]") {
  std::vector<Residual> res(3);
  for (int k = 0; k < 3; ++k) {
    res[k].name = "f" + std::to_string(k);
    res[k].se_recorded = k == 2 ? 2.0 : 1.0;  // σ 1, 1, 2
  }
  Signature a, b;
  a.slope = {{"f0", {1.0, 0.1}}, {"f1", {0.0, 0.1}}, {"f2", {2.0, 0.1}}};
  b.slope = {{"f0", {0.0, 0.1}}, {"f1", {1.0, 0.1}}, {"f2", {2.0, 0.1}}};
  // Weights 1, 1, 1/4: a·b = 1, |a|² = 2, |b|² = 2.
  CHECK(signature_similarity(a, b, res) == Approx(0.5));
  CHECK(signature_similarity(a, a, res) == Approx(1.0));
  res[2].scored = false;  // only f0, f1 count: orthogonal
  CHECK(signature_similarity(a, b, res) == Approx(0.0).margin(1e-12));
}

TEST_CASE(
    "relabelling: the observed split is the full data's, every split counts, and a "
    "concealed shift is the most extreme of them",
    "[diagnosis]") {
  const Realisations r = realisations(1.0);
  const Evidence e = assess(r, settings(), 3.0, {});
  REQUIRE(e.ranking.supported);
  // Passes 1–4 (pass 1 and 2 in both conditions) and beds 1–3: 4 of 7, C(7, 4) = 35.
  const Permutation perm = permutation_null(r, e, settings(), {});
  CHECK(perm.recorded == 4);
  CHECK(perm.simulated == 3);
  CHECK(perm.exhaustive);
  REQUIRE(perm.splits == 35);
  CHECK(perm.observed == Approx(e.ranking.candidates.front().delta_bic).epsilon(1e-9));
  // Only the observed split puts every shifted pass on one side.
  CHECK(perm.p == Approx(1.0 / 35));
  CHECK(perm.min_p == Approx(1.0 / 35));
  CHECK(perm.best.back() == Approx(perm.observed).epsilon(1e-9));
  CHECK(std::is_sorted(perm.best.begin(), perm.best.end()));
  CHECK(perm.quantile(0.0) == perm.best.front());
  CHECK(perm.quantile(0.5) == perm.best[17]);  // the 18th of 35 (nearest rank)
  CHECK(perm.quantile(1.0) == perm.best.back());
  // By recorded passes kept on the recorded side: C(4, k) C(3, 4 − k) splits, k = 1 … 4, the
  // one with all four the observed.
  REQUIRE(perm.by_kept.size() == 4);
  const int count[] = {4, 18, 12, 1};
  for (int k = 1; k <= 4; ++k) {
    CHECK(perm.by_kept[k - 1].kept == k);
    CHECK(perm.by_kept[k - 1].splits == count[k - 1]);
  }
  CHECK(perm.by_kept.back().max == Approx(perm.observed).epsilon(1e-9));
  CHECK(perm.by_kept.front().max < perm.observed);  // k = 1: ¾ of the effect, the other way

  // A sample when there are more splits than allowed: seeded, so the same twice.
  PermutationSettings few;
  few.max_splits = 10;
  const Permutation a = permutation_null(r, e, settings(), {}, few);
  CHECK_FALSE(a.exhaustive);
  CHECK(a.splits == 10);
  // Of all 35 only the observed split reaches its ΔBIC, so the sample's p counts the observed
  // and any redraw of it: (1 + redraws) / 10, 0.1 with this seed, which redraws none.
  CHECK(a.p == Approx(0.1));
  CHECK(a.observed == Approx(perm.observed).epsilon(1e-9));
  CHECK(permutation_null(r, e, settings(), {}, few).best == a.best);

  Evidence missing = e;
  missing.signatures.pop_back();
  CHECK_THROWS_AS(permutation_null(r, missing, settings(), {}), std::invalid_argument);
}

TEST_CASE("a leader the relabellings match as often as not is not named", "[diagnosis]") {
  Ranking r = names_a(17.0);
  Permutation perm;
  perm.recorded = perm.simulated = 6;
  perm.splits = 924;
  perm.min_p = 1.0 / 924;
  perm.p = 0.2;
  Ranking untestable = r, passed = r;
  Permutation few = perm;
  few.splits = 20;
  few.min_p = 0.05;
  require_calibration(untestable, few, 0.01);  // cannot reach 0.01: left as it is
  CHECK(untestable.supported);
  Permutation rare = perm;
  rare.p = 1.0 / 924;
  require_calibration(passed, rare, 0.01);
  CHECK(passed.supported);
  CHECK(passed.verdict == r.verdict);
  require_calibration(r, perm, 0.01);
  CHECK_FALSE(r.supported);
  CHECK_THAT(r.verdict, Catch::Contains("no missing physics is named: A leads"));
  CHECK_THAT(r.verdict, Catch::Contains("p = 0.2 of 924 splits (at most 0.01 required)"));
  CHECK_THAT(r.verdict, Catch::Contains("(ΔBIC = 17.0)"));
}

TEST_CASE("the ΔBIC a data set needs is the one that gives p at most the asked", "[diagnosis]") {
  // 200 relabelled values 0, 0.1, … 19.9 with the observed (5.0) among them. Against the 199
  // others, a data set's p = (1 + #others ≥ it) / 200; p ≤ 0.02 allows 4 in the count (itself
  // and three others), so it must exceed the fourth largest other (19.6).
  Permutation perm;
  perm.splits = 200;
  perm.min_p = 1.0 / 200;
  for (int k = 0; k < 200; ++k) perm.best.push_back(0.1 * k);
  perm.observed = perm.best[50];
  const double v = perm.needed(0.02);
  CHECK(v == Approx(19.6));
  // Brute force: the p a value just above, and one at, the threshold would get.
  std::vector<double> others = perm.best;
  others.erase(others.begin() + 50);
  auto p_of = [&](double x) {
    return (1.0 + static_cast<double>(std::count_if(others.begin(), others.end(),
                                                    [&](double o) { return o >= x; }))) /
           200.0;
  };
  CHECK(p_of(v + 1e-9) <= 0.02);
  CHECK(p_of(v) > 0.02);
  // Too few splits for that p: unreachable.
  perm.splits = 20;
  CHECK(std::isinf(perm.needed(0.02)));
}

TEST_CASE(
    "with features that move together the ΔBIC threshold is passed by noise far more "
    "often than it claims, the relabelling p-value as often as it says",
    "[diagnosis]") {
  // Each realisation (a recorded pass or a simulated bed, both conditions) carries one depth
  // offset of sd 1 mm shared by every window and the entry of both conditions — six scored
  // features, one deviation — and white noise of 0.3 mm. Four of each, nothing concealed:
  // recorded and simulated are one population. A probe that shifts every sample follows the
  // offset exactly, so the likelihood, which counts the six as independent, gains ~6 z² from
  // one z: ΔBIC ≥ 10 needs z² ≳ 2 (P ≈ 0.16) rather than the χ²₁ tail it assumes (P ≈ 5e-4).
  const int datasets = 200;
  int named = 0, rejected = 0;
  for (int k = 0; k < datasets; ++k) {
    const Realisations r = shared_offset_data(k);
    const Evidence e = assess(r, settings(), 3.0, {});
    if (e.ranking.supported) ++named;
    const Permutation perm = permutation_null(r, e, settings(), {});
    REQUIRE(perm.splits == 70);  // C(8, 4)
    if (perm.p <= 0.1) ++rejected;
  }
  const double n = datasets;
  INFO("ΔBIC ≥ 10 in " << named << ", relabelling p ≤ 0.1 in " << rejected << " of " << datasets);
  // Binomial bounds, 3 sd: the threshold's rate far above its nominal ~5e-4 (expected ~0.16);
  // the relabelling's its 0.1 (exact under exchangeability: 7 of the 70 splits; a tie at 0,
  // where the null leads, gives p ≥ 0.4, so it does not bias the tail).
  CHECK(named / n > 0.16 - 3 * std::sqrt(0.16 * 0.84 / n));
  const double sd = std::sqrt(0.1 * 0.9 / n);
  CHECK(rejected / n < 0.1 + 3 * sd);
  CHECK(rejected / n > 0.1 - 3 * sd);
}

TEST_CASE("a probe's far level is paired bed by bed and bends the fitted response", "[diagnosis]") {
  // A: 2 per unit θ up to its probe (Δθ = 1), then on to 9 at Δθ = 3. The recordings carry 5:
  // 3/7 of the way from the probe to the far one, Δθ = 1 + 2 × 3/7 (linear: 2.5).
  const Realisations r = realisations(5.0, 9.0);
  const Evidence e = assess(r, settings(), 3.0, {});
  REQUIRE(e.signatures.size() == 2);
  const Signature& a = e.signatures[0];
  REQUIRE(a.has_far());
  CHECK(a.far_step == 3.0);
  CHECK_FALSE(e.signatures[1].has_far());
  REQUIRE(a.far_slope.size() == a.slope.size());
  for (const auto& [name, sl] : a.far_slope) {
    INFO(name);
    CHECK(sl.first ==
          Approx(name.find("fluctuation") == std::string::npos ? 3.0 : 0.0).margin(1e-9));
  }
  CHECK_FALSE(e.far_probe.at(0).empty());
  CHECK(e.far_probe.at(1).empty());
  REQUIRE(e.ranking.supported);
  CHECK(e.ranking.candidates.front().mechanism == "A");
  CHECK(e.ranking.candidates.front().delta_theta == Approx(1.0 + 2.0 * 3.0 / 7.0).margin(0.1));
  // Without the far level the same recordings fit the near line's 2.5.
  const Evidence one = assess(realisations(5.0), settings(), 3.0, {});
  CHECK(one.ranking.candidates.front().delta_theta == Approx(2.5).margin(0.1));
  // A far level on another number of beds than the base is refused.
  Realisations bad = r;
  bad.probes[0].far_per_seed.pop_back();
  CHECK_THROWS_WITH(assess(bad, settings(), 3.0, {}),
                    Catch::Contains("the far probe of A has 2 beds, the base 3"));
}

TEST_CASE("with the features' correlation counted, features that move together are one z",
          "[diagnosis]") {
  // The data sets of the test above, ranked with --correlated-noise: the likelihood now sees
  // the shared offset as mostly one deviation, and noise passes the ΔBIC threshold at most
  // half as often as with independent features (~0.16). Not as rarely as it claims: σ and the
  // correlation are both estimated from 4 + 4 realisations, 6 degrees of freedom for 8
  // features (σ alone would give P(|t₆| ≥ 3.48) ≈ 0.013 per candidate). The relabelling p
  // stays calibrated.
  const int datasets = 200;
  int named_indep = 0, named_corr = 0, rejected = 0;
  RankSettings corr;
  corr.correlated = true;
  double shrinkage = 0.0, first_mode = 0.0;
  int channels = 0, key_indep = 0, key_corr = 0;  // located channels at P ≤ 0.0027
  for (int k = 0; k < datasets; ++k) {
    const Realisations r = shared_offset_data(k);
    const Evidence off = assess(r, settings(), 3.0, {});
    if (off.ranking.supported) ++named_indep;
    const Evidence e = assess(r, settings(), 3.0, corr);
    // Without the flag the correlation is estimated all the same, and the ranking does not
    // count it: exactly the independent ranking.
    REQUIRE(off.correlation.matrix == e.correlation.matrix);
    if (k == 0) {
      std::vector<std::pair<double, double>> spans;
      for (const auto& p : r.probes) spans.push_back(p.span);
      const Ranking plain = rank_mechanisms(off.located.residuals, off.signatures, spans);
      REQUIRE(plain.candidates.size() == off.ranking.candidates.size());
      for (std::size_t c = 0; c < plain.candidates.size(); ++c) {
        CHECK(off.ranking.candidates[c].mechanism == plain.candidates[c].mechanism);
        CHECK(off.ranking.candidates[c].delta_bic == plain.candidates[c].delta_bic);
      }
    }
    // Each condition's depth channel, whose features share the offset: Σ z² counts it once
    // per feature, zᵀC⁻¹z about once.
    for (const ChannelMismatch& c : channel_mismatches(e.located.residuals, e.correlation)) {
      ++channels;
      if (c.p <= 0.0027) ++key_indep;
      if (c.p_correlated <= 0.0027) ++key_corr;
    }
    REQUIRE(e.correlation.names.size() == 8);
    shrinkage += e.correlation.shrinkage / datasets;
    first_mode += e.correlation.first_mode_share / datasets;
    if (e.ranking.supported) ++named_corr;
    const Permutation perm = permutation_null(r, e, settings(), corr);
    REQUIRE(perm.splits == 70);
    // The observed split estimates its correlation from the same groups as assess.
    CHECK(perm.observed ==
          Approx(std::max(0.0, e.ranking.candidates.front().delta_bic)).margin(1e-9));
    if (perm.p <= 0.1) ++rejected;
  }
  INFO("ΔBIC ≥ 10: " << named_indep << " independent, " << named_corr << " correlated of "
                     << datasets << "; relabelled p ≤ 0.1 in " << rejected << "; mean shrinkage "
                     << shrinkage << ", first mode " << first_mode << "; channels at P ≤ 0.0027 "
                     << key_indep << " by Σ z², " << key_corr << " by zᵀC⁻¹z, of " << channels);
  // The located channels: under noise P ≤ 0.0027 should be ~1 of the 400. Σ z² gives 23,
  // zᵀC⁻¹z 11 (measured): the correlation halves what counting the offset per feature adds,
  // and σ from 6 degrees of freedom keeps the rest (as for the ΔBIC above).
  CHECK(key_corr < key_indep);
  const double n = datasets;
  CHECK(named_indep / n > 0.16 - 3 * std::sqrt(0.16 * 0.84 / n));  // as the test above
  CHECK(2 * named_corr <= named_indep);
  const double sd = std::sqrt(0.1 * 0.9 / n);
  CHECK(rejected / n < 0.1 + 3 * sd);
  CHECK(rejected / n > 0.1 - 3 * sd);
  // Six of the eight scored features are one offset: the first mode carries most of it.
  CHECK(first_mode > 0.5);
}

TEST_CASE("beds per condition: the correlation is estimated within each condition only",
          "[diagnosis]") {
  // The shared-offset data carry one offset in both conditions of a pass or bed. Laid out
  // shared, the estimate sees it across the conditions; declared per condition (each
  // condition's ground its own, as a field trial's), features of two conditions are held
  // independent, and those within one are still estimated.
  Realisations r = shared_offset_data(0);
  const Evidence shared = assess(r, settings(), 3.0, {});
  r.beds = BedSharing::per_condition;
  const Evidence own = assess(r, settings(), 3.0, {});
  CHECK_FALSE(shared.correlation.block_diagonal);
  CHECK(own.correlation.block_diagonal);
  REQUIRE(own.correlation.names == shared.correlation.names);
  std::map<std::string, std::string> condition;
  for (const Residual& x : own.located.residuals) condition[x.name] = x.condition;
  double across_shared = 0.0;
  int within = 0;
  for (const std::string& a : own.correlation.names)
    for (const std::string& b : own.correlation.names) {
      if (a == b) continue;
      if (condition.at(a) != condition.at(b)) {
        CHECK(own.correlation.at(a, b) == 0.0);
        across_shared = std::max(across_shared, std::abs(shared.correlation.at(a, b)));
      } else if (own.correlation.at(a, b) != 0.0) {
        ++within;
      }
    }
  CHECK(across_shared > 0.0);
  CHECK(within > 0);
  // Ranked with the correlation, the relabelling's observed split estimates it the same way
  // (blocked), so it gives assess's ΔBIC; the pooled estimate gives another likelihood.
  RankSettings corr;
  corr.correlated = true;
  const Evidence ranked = assess(r, settings(), 3.0, corr);
  CHECK(ranked.correlation.block_diagonal);
  const Permutation perm = permutation_null(r, ranked, settings(), corr);
  CHECK(perm.observed ==
        Approx(std::max(0.0, ranked.ranking.candidates.front().delta_bic)).margin(1e-9));
  r.beds = BedSharing::shared;
  const Evidence pooled = assess(r, settings(), 3.0, corr);
  CHECK(pooled.ranking.candidates.front().neg2_log_l !=
        Approx(ranked.ranking.candidates.front().neg2_log_l).margin(1e-6));
}
