// The diagnosis' statistics (diagnosis/ranking.h) on constructed residuals with known answers.
#include "diagnosis/diagnose.h"
#include "diagnosis/ranking.h"

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <algorithm>
#include <cmath>
#include <random>

using namespace furrow;
using namespace furrow::diagnosis;
using Approx = Catch::Detail::Approx;

namespace {

// "f<k>" (built by appending: GCC 12's -Wrestrict misfires on "lit" + std::string).
std::string fname(int k, const char* prefix = "f") {
  std::string s(prefix);
  s += std::to_string(k);
  return s;
}

Feature feat(const std::string& name, double v, double se) {
  return {name, "c", "depth", name, "mm", v, se, 1, true};
}

// n features; base 0; signature A = 1, 2, …; signature B alternating ±1 (orthogonal-ish).
struct Setup {
  FeatureSet base, probe_a, probe_b;
};
Setup setup(int n) {
  Setup s;
  for (int k = 0; k < n; ++k) {
    const std::string name = fname(k);
    s.base.push_back(feat(name, 0.0, 0.1));
    s.probe_a.push_back(feat(name, 1.0 + k, 0.1));
    s.probe_b.push_back(feat(name, k % 2 ? 1.0 : -1.0, 0.1));
  }
  return s;
}

}  // namespace

TEST_CASE("the mechanism whose signature made the residual is ranked first", "[diagnosis]") {
  const Setup s = setup(12);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  // Recorded = base + 2.5 × signature A (probe step 1) + unit noise; simulated = base.
  FeatureSet rec;
  for (int k = 0; k < 12; ++k) rec.push_back(feat(fname(k), 2.5 * (1.0 + k) + noise(rng), 1.0));
  const auto res = residuals(rec, s.base);
  const std::vector<Signature> sigs = {signature("A", 1.0, s.base, s.probe_a),
                                       signature("B", 1.0, s.base, s.probe_b)};
  const Ranking r = rank_mechanisms(res, sigs, {{-10.0, 10.0}, {-10.0, 10.0}});
  REQUIRE(r.supported);
  CHECK(r.candidates.front().mechanism == "A");
  CHECK(r.candidates.front().delta_theta == Approx(2.5).margin(0.15));
  CHECK(r.candidates.front().delta_bic > 100);
  CHECK(r.candidates.front().explained > 0.9);
}

TEST_CASE("residuals of pure noise support no missing physics", "[diagnosis]") {
  const Setup s = setup(12);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  FeatureSet rec;
  for (int k = 0; k < 12; ++k) rec.push_back(feat(fname(k), noise(rng), 1.0));
  const Ranking r = rank_mechanisms(
      residuals(rec, s.base),
      {signature("A", 1.0, s.base, s.probe_a), signature("B", 1.0, s.base, s.probe_b)},
      {{-10.0, 10.0}, {-10.0, 10.0}});
  CHECK_FALSE(r.supported);
  CHECK_THAT(r.verdict, Catch::StartsWith("no missing physics is supported"));
}

TEST_CASE("a significant mismatch no candidate explains is not pinned on one", "[diagnosis]") {
  const Setup s = setup(12);
  FeatureSet rec;  // a constant offset of 5σ on every feature: neither A (a ramp) nor B
  for (int k = 0; k < 12; ++k) rec.push_back(feat(fname(k), 5.0, 1.0));
  const Ranking r = rank_mechanisms(residuals(rec, s.base),
                                    {signature("B", 1.0, s.base, s.probe_b)}, {{-10.0, 10.0}});
  CHECK_FALSE(r.supported);
  CHECK_THAT(r.verdict, Catch::Contains("no candidate explains it decisively"));
}

TEST_CASE("a signature that explains an outlier only by its own error is not named",
          "[diagnosis]") {
  // Twelve residuals within noise but one, 6σ off: its noise was underestimated. Mechanism
  // "N" barely moves any feature (slope 0.05) but is very uncertain on that one (error 5 per
  // unit θ), so Δθ ≈ 1.2 loosens its σ from 1 to ~6 and "explains" the outlier; "A" is a
  // well-measured ramp that does not fit. The likelihood against the null alone names N.
  std::mt19937 rng(9);
  std::normal_distribution<double> noise(0.0, 0.5);
  std::vector<Residual> res;
  for (int k = 0; k < 12; ++k)
    res.push_back(
        {fname(k), "c", "depth", "steady", "mm", k == 0 ? 6.0 : noise(rng), 0.0, 1.0, 0.0, true});
  Signature n_sig{"N", 1.0, {}}, a_sig{"A", 1.0, {}};
  for (int k = 0; k < 12; ++k) {
    n_sig.slope.push_back({fname(k), {0.05, k == 0 ? 5.0 : 0.01}});
    a_sig.slope.push_back({fname(k), {1.0 + k, 0.01}});
  }
  const Ranking r = rank_mechanisms(res, {n_sig, a_sig}, {{-2.0, 2.0}, {-2.0, 2.0}});
  const auto find = [&](const std::string& m) {
    return *std::find_if(r.candidates.begin(), r.candidates.end(),
                         [&](const Candidate& c) { return c.mechanism == m; });
  };
  const Candidate n = find("N"), a = find("A"), none = find("");
  // The loophole is real: against the null alone N would be named decisively ...
  CHECK(n.delta_bic_null > 15.0);
  // ... but its noise-only twin does as well, so the evidence for N's direction is nil.
  CHECK(n.bic_noise_only < none.bic - 15.0);
  CHECK(std::abs(n.delta_bic) < 2.0);
  CHECK(a.delta_bic < 0.0);
  CHECK_FALSE(r.supported);
  CHECK_THAT(r.verdict, Catch::StartsWith("no missing physics is supported"));
}

TEST_CASE("a mechanism is measured against the better of the null and its noise-only twin",
          "[diagnosis]") {
  // The first test's data, far off the null (χ² in the thousands): the twin loosens σ by A's
  // small error at the largest Δθ the range allows and beats the null, but A's ramp explains
  // the residual, and its evidence is counted against the twin.
  const Setup s = setup(12);
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 1.0);
  FeatureSet rec;
  for (int k = 0; k < 12; ++k) rec.push_back(feat(fname(k), 2.5 * (1.0 + k) + noise(rng), 1.0));
  const Ranking r = rank_mechanisms(residuals(rec, s.base),
                                    {signature("A", 1.0, s.base, s.probe_a)}, {{-10.0, 10.0}});
  REQUIRE(r.candidates.size() == 2);
  const Candidate& a = r.candidates.front();
  const Candidate& none = r.candidates.back();
  REQUIRE(a.mechanism == "A");
  CHECK(a.bic_noise_only < none.bic);  // the twin beats the null ...
  CHECK(a.delta_bic == Approx(a.bic_noise_only - a.bic).epsilon(1e-12));  // ... and is the bar
  CHECK(a.delta_bic > 100.0);
  CHECK(r.supported);
}

TEST_CASE("the detection limit is where the noise-free residual reaches the evidence asked",
          "[diagnosis]") {
  // Twelve features, σ = 1, a signature of 0.5 per unit θ known almost exactly: on the
  // residual Δθ × signature the mechanism fits exactly and the null's χ² is Δθ² Σ s², so the
  // evidence is Δθ² × 3 − ln 12 and reaches T at Δθ = √((T + ln 12) / 3).
  std::vector<Residual> res;
  Signature sig{"A", 1.0, {}};
  for (int k = 0; k < 12; ++k) {
    res.push_back({fname(k), "c", "depth", "steady", "mm", 0.0, 0.0, 1.0, 0.0, true});
    sig.slope.push_back({fname(k), {0.5, 1e-9}});
  }
  const double T = 10.0, expect = std::sqrt((T + std::log(12.0)) / 3.0);
  CHECK(detection_limit(res, sig, {-5.0, 5.0}, T, +1) == Approx(expect).epsilon(1e-6));
  CHECK(detection_limit(res, sig, {-5.0, 5.0}, T, -1) == Approx(-expect).epsilon(1e-6));
  // A range that stops short of it, or does not extend that way: none.
  CHECK(std::isnan(detection_limit(res, sig, {-1.0, 1.0}, T, +1)));
  CHECK(std::isnan(detection_limit(res, sig, {0.0, 5.0}, T, -1)));
  // An uncertain signature needs more: only ŝ √(1 − σ_s²/ŝ²) = 0.433 of its slope is counted
  // as effect (a residual that small needs Δθ 0.5/0.433 times as large with an exact
  // signature), and the mechanism's own σ grows with Δθ, which costs it more.
  for (auto& [name, sl] : sig.slope) sl.second = 0.25;
  const double uncertain = detection_limit(res, sig, {-5.0, 5.0}, T, +1);
  CHECK(uncertain > expect * 0.5 / (0.5 * std::sqrt(0.75)));
  CHECK(uncertain < 5.0);
  // A signature no larger than its error promises no detection at all.
  for (auto& [name, sl] : sig.slope) sl.second = 0.5;
  CHECK(std::isnan(detection_limit(res, sig, {-5.0, 5.0}, T, +1)));
}

TEST_CASE("locate words the significant mismatches and what matches", "[diagnosis]") {
  FeatureSet rec = {{"downhill.depth.steady", "downhill", "depth", "steady", "mm", 40, 1, 1, false},
                    {"downhill.depth.w1", "downhill", "depth", "w1", "mm", 40, 1.2, 1, true},
                    {"uphill.depth.w1", "uphill", "depth", "w1", "mm", 40, 1, 1, true},
                    {"uphill.draft.w1", "uphill", "draft", "w1", "N", 300, 10, 1, true},
                    {"downhill.draft.w1", "downhill", "draft", "w1", "N", 300, 10, 1, true}};
  FeatureSet sim = rec;
  sim[0].value = 46.1;  // 6.1 mm deeper, σ = √2 → 4.3σ
  sim[1].value = 46.1;
  sim[2].value = 41;
  for (Feature& f : sim) f.se = f.se;  // same noise on both sides
  const Located L = locate(rec, sim);
  REQUIRE_FALSE(L.statements.empty());
  CHECK_THAT(
      L.statements[0],
      Catch::StartsWith("downhill median depth: simulated 6.1 mm deeper than recorded (4.3σ"));
  CHECK(std::find(L.statements.begin(), L.statements.end(), "uphill: every channel within noise") !=
        L.statements.end());
  CHECK(std::find(L.statements.begin(), L.statements.end(), "draft matches in every condition") !=
        L.statements.end());
  CHECK(L.significant == 1);
}

TEST_CASE("a parameter fitted from runs along its range recovers the truth", "[diagnosis]") {
  // Features respond quadratically to θ: f_k(θ) = k θ + 0.1 θ²; recorded at θ = 3.3.
  auto sim_at = [](double t) {
    FeatureSet f;
    for (int k = 1; k <= 6; ++k)
      f.push_back(
          {fname(k, "c.depth.f"), "c", "depth", "w", "mm", k * t + 0.1 * t * t, 0.05, 1, true});
    return f;
  };
  FeatureSet rec = sim_at(3.3);
  for (Feature& f : rec) f.se = 0.2;
  std::vector<FitPoint> pts;
  for (double t : {0.0, 2.0, 4.0, 6.0}) pts.push_back({t, sim_at(t)});
  const ParameterFit F = fit_parameter(rec, pts, {"c"}, 0.0, 10.0);
  CHECK(F.theta == Approx(3.3).margin(1e-4));
  CHECK(F.lo < 3.3);
  CHECK(F.hi > 3.3);
  CHECK(F.hi - F.lo < 0.2);  // σ 0.2 over slopes 1…6: a tight interval
  CHECK_FALSE(F.at_bound);
  CHECK_FALSE(F.disjoint);
  CHECK(std::isnan(F.other_minimum));
  // Another condition's features are not used.
  CHECK_THROWS_AS(fit_parameter(rec, pts, {"other"}, 0.0, 10.0), std::invalid_argument);
}

TEST_CASE("the budget buys a third level, then seeds, then levels, and refuses too few runs",
          "[diagnosis]") {
  // 2 conditions, 1 fitted, 7 mechanisms: minimum 2·2·2 (base and final, 2 seeds) + 7·2·2
  // (signatures on every seed) + 2 = 38.
  const BudgetPlan d = plan_budget(0, 2, 1, 7);
  CHECK(d.seeds == 2);
  CHECK(d.fit_levels == 3);
  CHECK(d.runs == 8 + 28 + 3);
  CHECK(d.minimum == 38);
  const BudgetPlan b = plan_budget(38, 2, 1, 7);
  CHECK(b.seeds == 2);
  CHECK(b.fit_levels == 2);
  CHECK(b.runs == 38);
  // A third level first (39), then a third seed (2·2 + 14 more runs: 57 buys it), else the
  // levels (to 5 at 41).
  CHECK(plan_budget(39, 2, 1, 7).fit_levels == 3);
  CHECK(plan_budget(57, 2, 1, 7).seeds == 3);
  CHECK(plan_budget(57, 2, 1, 7).fit_levels == 3);
  CHECK(plan_budget(56, 2, 1, 7).seeds == 2);
  CHECK(plan_budget(56, 2, 1, 7).fit_levels == 5);
  CHECK(plan_budget(40, 2, 1, 7).fit_levels == 4);
  // A large budget buys beds up to kMaxSeeds (16), then levels: with 8 mechanisms a seed
  // costs 2·2 + 16 = 20 runs, so 16 seeds and 3 levels are 323, and 325 reaches 5 levels.
  CHECK(plan_budget(200, 2, 1, 8).seeds == 9);  // 9 × 20 + 3 = 183 ≤ 200 < 203
  const BudgetPlan big = plan_budget(400, 2, 1, 8);
  CHECK(big.seeds == kMaxSeeds);
  CHECK(big.fit_levels == 5);
  CHECK(big.runs == 325);
  CHECK(plan_budget(123, 2, 1, 8).seeds == 6);  // the full harness' plan
  CHECK(plan_budget(123, 2, 1, 8).fit_levels == 3);
  CHECK_THROWS_WITH(plan_budget(37, 2, 1, 7), Catch::Contains("below the minimum 38 runs"));
  // A second attempt (--attempts 2) costs another fit and its final runs: with the
  // harness' three conditions (one fitted) and eight mechanisms, 16 seeds and 3 levels are
  // 2·48 base and final + 384 signature + 3 fit = 483 runs for one attempt, and 48 + 3 more
  // for two; one run fewer buys 15 seeds, and the levels then to 5 (501 + 2·2 = 505).
  CHECK(plan_budget(483, 3, 1, 8).seeds == 16);
  const BudgetPlan two = plan_budget(534, 3, 1, 8, 0, 2);
  CHECK(two.seeds == 16);
  CHECK(two.fit_levels == 3);
  CHECK(two.runs == 534);
  const BudgetPlan less = plan_budget(533, 3, 1, 8, 0, 2);
  CHECK(less.seeds == 15);
  CHECK(less.fit_levels == 5);
  CHECK(less.runs == 505);
  CHECK(plan_budget(0, 3, 1, 8, 0, 2).runs == 2 * 3 * 2 + 3 * 2 + 8 * 3 * 2 + 2 * 3);
  CHECK_THROWS_WITH(plan_budget(534, 3, 1, 8, 0, 0), Catch::Contains("--attempts 0"));
  CHECK_THROWS_WITH(plan_budget(534, 3, 1, 8, 0, 9), Catch::Contains("allowed 1"));
}

TEST_CASE("fit beds cost levels × fitted conditions × beds, and no more beds than seeds",
          "[diagnosis]") {
  // The harness' 483-run plan (16 seeds, 3 levels, one fitted condition) with 4 beds a level:
  // 3 × 1 × 4 = 12 fit runs instead of 3, so 492 keeps 16 seeds and 491 buys 15.
  const BudgetPlan four = plan_budget(492, 3, 1, 8, 0, 1, 4);
  CHECK(four.seeds == 16);
  CHECK(four.fit_levels == 3);
  CHECK(four.fit_beds == 4);
  CHECK(four.runs == 492);
  CHECK(plan_budget(491, 3, 1, 8, 0, 1, 4).seeds == 15);
  CHECK(plan_budget(483, 3, 1, 8).fit_beds == 1);
  // Two attempts pay for the fit beds twice; two fitted conditions twice over.
  CHECK(plan_budget(0, 3, 1, 8, 0, 2, 2).runs == plan_budget(0, 3, 1, 8, 0, 2).runs + 2 * 3);
  CHECK(plan_budget(0, 3, 2, 8, 0, 1, 2).runs == plan_budget(0, 3, 2, 8).runs + 3 * 2);
  // The default plan has 2 seeds: a third fit bed would run a bed no base run measured.
  CHECK_THROWS_WITH(plan_budget(0, 3, 1, 8, 0, 1, 3),
                    Catch::Contains("--fit-beds 3: more than the default plan's 2 seeds"));
  CHECK_THROWS_WITH(plan_budget(0, 3, 1, 8, 0, 1, 0), Catch::Contains("--fit-beds 0"));
  // With a budget the plan starts at as many seeds as fit beds: 2 × 4 × 3 base and final,
  // 8 × 3 × 4 signature and 2 × 4 fit runs are 128 at least.
  CHECK(plan_budget(128, 3, 1, 8, 0, 1, 4).seeds == 4);
  CHECK(plan_budget(128, 3, 1, 8, 0, 1, 4).fit_levels == 2);
  CHECK_THROWS_WITH(plan_budget(127, 3, 1, 8, 0, 1, 4),
                    Catch::Contains("below the minimum 128 runs") && Catch::Contains("4 seeds") &&
                        Catch::Contains("× 4 fit beds"));
}

TEST_CASE(
    "leaving each fit bed out widens the interval by t times the jackknife's se, never narrowing "
    "it",
    "[diagnosis]") {
  ParameterFit f;
  f.theta = 2.5;
  f.lo = 2.0;
  f.hi = 3.0;
  // 1, 2, 3, 4: Σ (θ − 2.5)² = 5, se √(3/4 × 5) = 1.93649; t₀.₉₇₅(3) = 3.182446305: 6.16278.
  ParameterFit a = f;
  const BedJackknife s = widen_by_bed_jackknife(a, {1.0, 2.0, 3.0, 4.0}, -10.0, 10.0);
  CHECK(s.se == Approx(std::sqrt(3.75)).epsilon(1e-12));
  CHECK(s.half_width == Approx(3.182446305 * std::sqrt(3.75)).epsilon(1e-8));
  CHECK(s.widened);
  CHECK(a.lo == Approx(2.5 - s.half_width).epsilon(1e-12));
  CHECK(a.hi == Approx(2.5 + s.half_width).epsilon(1e-12));
  CHECK(a.theta == 2.5);
  // Clamped to the range.
  ParameterFit b = f;
  (void)widen_by_bed_jackknife(b, {1.0, 2.0, 3.0, 4.0}, 1.0, 4.0);
  CHECK(b.lo == 1.0);
  CHECK(b.hi == 4.0);
  // Two beds: the jackknife's se is half their difference, as sd / √2 of the two.
  ParameterFit two = f;
  CHECK(widen_by_bed_jackknife(two, {2.0, 3.0}, -10.0, 10.0).se == Approx(0.5).epsilon(1e-12));
  // A profile interval wider than the jackknife's is kept as it is.
  ParameterFit c = f;
  c.lo = -10.0;
  c.hi = 10.0;
  CHECK_FALSE(widen_by_bed_jackknife(c, {1.0, 2.0, 3.0, 4.0}, -20.0, 20.0).widened);
  CHECK(c.lo == -10.0);
  CHECK(c.hi == 10.0);
  // One bed measures nothing.
  ParameterFit d = f;
  const BedJackknife one = widen_by_bed_jackknife(d, {7.0}, 0.0, 10.0);
  CHECK(one.half_width == 0.0);
  CHECK_FALSE(one.widened);
  CHECK(d.lo == 2.0);
  CHECK(d.hi == 3.0);
  CHECK_THROWS_AS(widen_by_bed_jackknife(d, {1.0, std::nan("")}, 0.0, 10.0), std::invalid_argument);
}

TEST_CASE("the fitted curve weighs each point by its error: a precise base outweighs noisy levels",
          "[diagnosis]") {
  // Six features respond as θ; the base point at θ = 0 averages many beds (se 0.01), three
  // levels are single noisy runs (se 1, off by ±0.5). Recorded at θ = 0 exactly: weighted,
  // the curves pass through the base and θ̂ is 0; unweighted, the levels' noise would bend them
  // (the least-squares quadratic through 0, 1.5, 1.5, 3.5 is 0.175 at θ = 0, so θ̂ would move off
  // it).
  auto at = [](double t, double off, double se) {
    FitPoint p{t, {}};
    for (int k = 0; k < 6; ++k)
      p.simulated.push_back({fname(k, "c.depth.f"), "c", "depth", "w", "mm", t + off, se, 1, true});
    return p;
  };
  FeatureSet rec = at(0.0, 0.0, 0.01).simulated;
  const std::vector<FitPoint> pts{at(0.0, 0.0, 0.01), at(1.0, 0.5, 1.0), at(2.0, -0.5, 1.0),
                                  at(3.0, 0.5, 1.0)};
  // Over −2 … 4, so that the unweighted curve's root, −0.27, would be inside the range.
  const ParameterFit F = fit_parameter(rec, pts, {"c"}, -2.0, 4.0);
  CHECK(F.theta == Approx(0.0).margin(0.01));
  CHECK_FALSE(F.at_bound);
}

TEST_CASE("runs that move every feature together: the fit beds' jackknife covers the truth",
          "[diagnosis]") {
  // 14 features respond as a_k θ (a_k 0.5 … 1.5), recorded at θ = 3.3 with σ 0.05. Each run
  // also carries a shock g a_k, g ~ N(0, 0.6²) shared by its features (a run that acts as if
  // at another θ), and its own noise N(0, 0.1²) per feature. Every point's se is its marginal
  // one (√(0.6² a_k² + 0.1²), over √runs), as diagnose floors it at the beds' spread. The
  // base point averages 16 beds; each of 3 levels, 4 fit beds. The profile counts the 14
  // features as independent where one shock moves them all, so its interval is too narrow;
  // leaving each bed out shows the shock, and the widened interval covers the truth about 95 %.
  const int n = 14, beds = 4, draws = 400;
  const double truth = 3.3, shock = 0.6, own = 0.1, rec_se = 0.05;
  const std::vector<double> levels{2.0, 4.0, 6.0};
  std::mt19937_64 rng(20261225);
  std::normal_distribution<double> z(0.0, 1.0);
  auto slope = [&](int k) { return 0.5 + static_cast<double>(k) / (n - 1); };
  auto marginal = [&](int k) { return std::hypot(shock * slope(k), own); };
  // One point at θ: the mean of `runs` runs.
  auto point = [&](double t, int runs) {
    FitPoint p{t, {}};
    std::vector<double> g(static_cast<std::size_t>(runs));
    for (double& x : g) x = shock * z(rng);
    for (int k = 0; k < n; ++k) {
      double v = 0.0;
      for (double gr : g) v += slope(k) * (t + gr) + own * z(rng);
      const double se = marginal(k) / std::sqrt(static_cast<double>(runs));
      p.simulated.push_back(
          {fname(k, "c.depth.f"), "c", "depth", "w", "mm", v / runs, se, runs, true});
    }
    return p;
  };
  int covered_profile = 0, covered_widened = 0;
  for (int d = 0; d < draws; ++d) {
    FeatureSet rec;
    for (int k = 0; k < n; ++k)
      rec.push_back({fname(k, "c.depth.f"), "c", "depth", "w", "mm",
                     slope(k) * truth + rec_se * z(rng), rec_se, 16, true});
    const FitPoint base = point(0.0, 16);
    // Each bed's level runs, and their mean per level.
    std::vector<std::vector<FitPoint>> bed_levels(beds);
    for (int b = 0; b < beds; ++b)
      for (double t : levels) bed_levels[b].push_back(point(t, 1));
    std::vector<FitPoint> pooled{base};
    for (std::size_t l = 0; l < levels.size(); ++l) {
      FitPoint m{levels[l], bed_levels[0][l].simulated};
      for (int k = 0; k < n; ++k) {
        double v = 0.0;
        for (int b = 0; b < beds; ++b) v += bed_levels[b][l].simulated[k].value;
        m.simulated[k].value = v / beds;
        m.simulated[k].se = marginal(k) / std::sqrt(static_cast<double>(beds));
        m.simulated[k].repeats = beds;
      }
      pooled.push_back(m);
    }
    ParameterFit fit = fit_parameter(rec, pooled, {"c"}, 0.0, 10.0);
    if (fit.lo <= truth && truth <= fit.hi) ++covered_profile;
    // The fit again with each bed's levels left out: the other beds' mean, its se over √3.
    std::vector<double> left_out;
    for (int b = 0; b < beds; ++b) {
      std::vector<FitPoint> pts{base};
      for (std::size_t l = 0; l < levels.size(); ++l) {
        FitPoint m{levels[l], bed_levels[0][l].simulated};
        for (int k = 0; k < n; ++k) {
          double v = 0.0;
          for (int o = 0; o < beds; ++o)
            if (o != b) v += bed_levels[o][l].simulated[k].value;
          m.simulated[k].value = v / (beds - 1);
          m.simulated[k].se = marginal(k) / std::sqrt(static_cast<double>(beds - 1));
          m.simulated[k].repeats = beds - 1;
        }
        pts.push_back(m);
      }
      left_out.push_back(fit_parameter(rec, pts, {"c"}, 0.0, 10.0).theta);
    }
    (void)widen_by_bed_jackknife(fit, left_out, 0.0, 10.0);
    if (fit.lo <= truth && truth <= fit.hi) ++covered_widened;
  }
  const double profile = static_cast<double>(covered_profile) / draws;
  const double widened = static_cast<double>(covered_widened) / draws;
  INFO("coverage: profile " << profile << ", widened " << widened);
  // The profile alone misses far more often than its nominal 5 %.
  CHECK(profile < 0.8);
  // Widened, within 4 binomial standard errors (√(0.95 · 0.05 / 400) ≈ 0.011) of 95 %.
  CHECK(widened > 0.95 - 4 * 0.011);
}

TEST_CASE("signatures on several beds average, and their scatter widens the error", "[diagnosis]") {
  auto sig = [](std::vector<std::pair<std::string, std::pair<double, double>>> slope) {
    return Signature{"m", 2.0, std::move(slope)};
  };
  // Two beds that agree within their errors: the mean, error √(Σ se²) / n; a feature one
  // of the two lacks is dropped.
  const Signature a = average_signatures({sig({{"up.depth.w1", {1.0, 0.2}},
                                               {"up.draft.w1", {10.0, 3.0}},
                                               {"up.draft.w2", {8.0, 3.0}},
                                               {"up.depth.w2", {5.0, 0.2}}}),
                                          sig({{"up.depth.w1", {1.2, 0.2}},
                                               {"up.draft.w1", {12.0, 3.0}},
                                               {"up.draft.w2", {9.0, 3.0}}})});
  REQUIRE(a.slope.size() == 3);
  CHECK(a.step == 2.0);
  CHECK(a.slope[0].first == "up.depth.w1");
  CHECK(a.slope[0].second.first == Approx(1.1));
  // between-bed variance of the mean 0.01 < modelled 0.02: not scaled
  CHECK(a.slope[0].second.second == Approx(std::sqrt(0.08) / 2.0));
  CHECK(a.slope[1].second.first == Approx(11.0));
  CHECK(a.slope[1].second.second == Approx(std::sqrt(18.0) / 2.0));
  // Beds that disagree by far more than their errors: the channel's errors grow by the
  // pooled ratio (draft: empirical variances of the mean 100 and 64 against a modelled 4.5).
  const Signature b = average_signatures(
      {sig({{"up.draft.w1", {0.0, 3.0}}, {"up.draft.w2", {0.0, 3.0}}, {"up.depth.w1", {1.0, 0.2}}}),
       sig({{"up.draft.w1", {20.0, 3.0}},
            {"up.draft.w2", {16.0, 3.0}},
            {"up.depth.w1", {1.0, 0.2}}})});
  REQUIRE(b.slope.size() == 3);
  const double ratio = (100.0 / 4.5 + 64.0 / 4.5) / 2.0;
  CHECK(b.slope[0].second.first == Approx(10.0));
  CHECK(b.slope[0].second.second == Approx(std::sqrt(4.5 * ratio)));
  CHECK(b.slope[1].second.second == Approx(std::sqrt(4.5 * ratio)));
  CHECK(b.slope[2].second.second == Approx(std::sqrt(0.08) / 2.0));  // depth: its own channel
  // A condition name with a dot ("field.2023") keeps its channels apart.
  const Signature c = average_signatures(
      {sig({{"field.2023.draft.w1", {0.0, 3.0}}, {"field.2023.depth.w1", {1.0, 0.2}}}),
       sig({{"field.2023.draft.w1", {20.0, 3.0}}, {"field.2023.depth.w1", {1.0, 0.2}}})});
  CHECK(c.slope[1].second.second == Approx(std::sqrt(0.08) / 2.0));
  // Six beds, one with a jammed run's error: the modelled error is the beds' median one /
  // √6, not the jam's / 6 (slopes 1…6: between-bed variance of the mean 3.5 / 6 < 9 / 6, so
  // not scaled up).
  std::vector<Signature> six;
  for (int k = 0; k < 6; ++k)
    six.push_back(sig({{"up.draft.w1", {1.0 + k, k == 5 ? 3.0e4 : 3.0}}}));
  CHECK(average_signatures(six).slope[0].second.first == Approx(3.5));
  CHECK(average_signatures(six).slope[0].second.second == Approx(3.0 / std::sqrt(6.0)));
  // Three beds, the first without "up.draft.w2" (its probe run failed): that feature is the
  // mean of the two that have it, its error theirs over √2; one that a single bed has is
  // dropped (one bed cannot show the scatter).
  const Signature d =
      average_signatures({sig({{"up.draft.w1", {1.0, 3.0}}, {"dn.draft.w1", {9.0, 3.0}}}),
                          sig({{"up.draft.w1", {2.0, 3.0}}, {"up.draft.w2", {2.0, 3.0}}}),
                          sig({{"up.draft.w1", {3.0, 3.0}}, {"up.draft.w2", {4.0, 3.0}}})});
  REQUIRE(d.slope.size() == 2);
  CHECK(d.slope[0].first == "up.draft.w1");
  CHECK(d.slope[0].second.first == Approx(2.0));
  CHECK(d.slope[1].first == "up.draft.w2");
  CHECK(d.slope[1].second.first == Approx(3.0));
  // between-bed variances of the mean 1/3 and 1 against modelled 3 and 4.5: not scaled
  CHECK(d.slope[0].second.second == Approx(3.0 / std::sqrt(3.0)));
  CHECK(d.slope[1].second.second == Approx(3.0 / std::sqrt(2.0)));
  // One bed is returned as it is; none is an error.
  CHECK(average_signatures({sig({{"x.y.z", {3.0, 1.0}}})}).slope[0].second.second == 1.0);
  CHECK_THROWS_AS(average_signatures({}), std::invalid_argument);
}

namespace {

// A threshold mechanism (friction that acts only past some θ): nothing at the near probe
// (Δθ = 30), `far_response[k]` at the far one (Δθ = 65); every error `se` per unit θ.
Signature threshold_signature(const std::vector<double>& far_response, double se) {
  Signature s{"T", 30.0, {}};
  Signature far{"T", 65.0, {}};
  for (std::size_t k = 0; k < far_response.size(); ++k) {
    s.slope.push_back({fname(static_cast<int>(k)), {0.0, se}});
    far.slope.push_back({fname(static_cast<int>(k)), {far_response[k] / 65.0, se}});
  }
  return with_far_level(s, far);
}

}  // namespace

TEST_CASE("a far probe level makes the signature piecewise linear through base, probe and far",
          "[diagnosis]") {
  Signature s{"m", 2.0, {{"a", {1.0, 0.1}}, {"b", {-0.5, 0.2}}}};
  // "b" lacks a far level; "c" has only a far level.
  const Signature far{"m", 6.0, {{"a", {2.0, 0.05}}, {"c", {0.7, 0.1}}}};
  const Signature two = with_far_level(s, far);
  REQUIRE(two.has_far());
  CHECK(two.far_step == 6.0);
  // Up to the near probe, and on the base's other side: Δθ × slope, error |Δθ| × se.
  CHECK(signature_response(two, "a", 1.5).first == Approx(1.5));
  CHECK(signature_response(two, "a", 1.5).second == Approx(0.15));
  CHECK(signature_response(two, "a", -3.0).first == Approx(-3.0));
  CHECK(signature_response(two, "a", -3.0).second == Approx(0.3));
  // Between the probes: from (2, 2 ± 0.2) to (6, 12 ± 0.3), the errors correlated by ½ (a
  // shared base): halfway (Δθ = 4) 7, error √(0.1² + 0.15² + 0.1 × 0.15).
  CHECK(signature_response(two, "a", 4.0).first == Approx(7.0));
  CHECK(signature_response(two, "a", 4.0).second == Approx(std::sqrt(0.0475)));
  CHECK(signature_response(two, "a", 6.0).first == Approx(12.0));
  CHECK(signature_response(two, "a", 6.0).second == Approx(0.3));
  // Beyond the far probe along that segment: (8, 17), error √(0.1² + 0.45² − 0.1 × 0.45).
  CHECK(signature_response(two, "a", 8.0).first == Approx(17.0));
  CHECK(signature_response(two, "a", 8.0).second == Approx(std::sqrt(0.1675)));
  // A feature without a far level is linear through the near probe; one the signature lacks
  // is unmoved.
  CHECK(signature_response(two, "b", 8.0).first == Approx(-4.0));
  CHECK(signature_response(two, "b", 8.0).second == Approx(1.6));
  CHECK(signature_response(two, "zz", 4.0).first == 0.0);
  // One the far level alone has is linear through the far probe.
  CHECK(signature_response(two, "c", 4.0).first == Approx(2.8));
  CHECK(signature_response(two, "c", 4.0).second == Approx(0.4));
  // Without a far level it is the near line throughout.
  CHECK(signature_response(s, "a", 6.0).first == Approx(6.0));
  // The far level must lie beyond the near one, on its side, of the same mechanism.
  CHECK_THROWS_WITH(with_far_level(s, Signature{"m", -6.0, {}}),
                    Catch::Contains("not beyond its near step"));
  CHECK_THROWS_WITH(with_far_level(s, Signature{"m", 1.0, {}}),
                    Catch::Contains("not beyond its near step"));
  CHECK_THROWS_WITH(with_far_level(s, Signature{"other", 6.0, {}}),
                    Catch::Contains("the far level is of other"));
}

TEST_CASE("a far level collinear with the near one ranks as the near level alone", "[diagnosis]") {
  // Exact slopes (no error): the piecewise line through collinear levels is the near line,
  // so Δθ, χ² and the evidence are the single level's.
  const Setup s = setup(10);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  FeatureSet rec, far_probe;
  for (int k = 0; k < 10; ++k) {
    rec.push_back(feat(fname(k), 3.7 * (1.0 + k) + noise(rng), 1.0));
    far_probe.push_back(feat(fname(k), 5.0 * (1.0 + k), 0.0));
  }
  FeatureSet base = s.base, near_probe = s.probe_a;
  for (Feature& f : base) f.se = 0.0;
  for (Feature& f : near_probe) f.se = 0.0;
  const Signature one = signature("A", 1.0, base, near_probe);
  const Signature two = with_far_level(one, signature("A", 5.0, base, far_probe));
  const auto res = residuals(rec, s.base);
  const Candidate a1 = rank_mechanisms(res, {one}, {{-10.0, 10.0}}).candidates.front();
  const Candidate a2 = rank_mechanisms(res, {two}, {{-10.0, 10.0}}).candidates.front();
  REQUIRE(a1.mechanism == "A");
  REQUIRE(a2.mechanism == "A");
  // Equal σ: Δθ is the least-squares Σ s r / Σ s² (3.7 and the noise; beyond the near probe).
  double sr = 0.0, ss = 0.0;
  for (int k = 0; k < 10; ++k) {
    sr += (1.0 + k) * rec[static_cast<std::size_t>(k)].value;
    ss += (1.0 + k) * (1.0 + k);
  }
  CHECK(a1.delta_theta == Approx(sr / ss).epsilon(1e-6));
  CHECK(a1.delta_theta > 1.0);
  CHECK(a2.delta_theta == Approx(a1.delta_theta).epsilon(1e-6));
  CHECK(a2.chi2 == Approx(a1.chi2).epsilon(1e-6));
  CHECK(a2.delta_bic == Approx(a1.delta_bic).epsilon(1e-6));
}

TEST_CASE("a mechanism acting only past its near probe is ranked by its far level", "[diagnosis]") {
  // Residuals that are the threshold mechanism's response at Δθ = 50 (4/7 of the way from the
  // near to the far probe), σ 1: the near level alone sees nothing in them; with the far
  // level Δθ and the residual come back exactly.
  const std::vector<double> far_response = {6.0, -4.0, 5.0, 3.0, -6.0, 4.0, 2.0, -3.0};
  const Signature two = threshold_signature(far_response, 1e-6);
  Signature one = two;
  one.far_step = 0.0;
  one.far_slope.clear();
  const double u = (50.0 - 30.0) / (65.0 - 30.0);
  std::vector<Residual> res;
  for (std::size_t k = 0; k < far_response.size(); ++k)
    res.push_back({fname(static_cast<int>(k)), "c", "depth", "steady", "mm", u * far_response[k],
                   0.0, 1.0, 0.0, true});
  const std::pair<double, double> span{0.0, 100.0};
  const Ranking r2 = rank_mechanisms(res, {two}, {span});
  const Ranking r1 = rank_mechanisms(res, {one}, {span});
  REQUIRE(r2.candidates.front().mechanism == "T");
  CHECK(r2.candidates.front().delta_theta == Approx(50.0).epsilon(1e-4));
  CHECK(r2.candidates.front().chi2 == Approx(0.0).margin(1e-6));
  CHECK(r2.supported);
  // The near level alone: the null leads (its slopes are 0, it explains nothing).
  CHECK(r1.candidates.front().mechanism.empty());
  CHECK_FALSE(r1.supported);
  // Detection limits: none with the near level alone; past the near probe with the far one
  // (below it the response is 0), where Σ(u r)² − ln 8 reaches 10: u = √((10 + ln 8) / Σ r²).
  CHECK(std::isnan(detection_limit(res, one, span, 10.0, +1)));
  double sum2 = 0.0;
  for (double x : far_response) sum2 += x * x;
  const double expect = 30.0 + 35.0 * std::sqrt((10.0 + std::log(8.0)) / sum2);
  CHECK(detection_limit(res, two, span, 10.0, +1) == Approx(expect).epsilon(1e-4));
}

TEST_CASE("two signatures alike at the near probe differ by their far levels", "[diagnosis]") {
  std::vector<Residual> res;
  for (int k = 0; k < 4; ++k)
    res.push_back({fname(k), "c", "depth", "steady", "mm", 0.0, 0.0, 1.0, 0.0, true});
  Signature a{"a", 1.0, {}}, b{"b", 1.0, {}}, fa{"a", 3.0, {}}, fb{"b", 3.0, {}};
  for (int k = 0; k < 4; ++k) {
    a.slope.push_back({fname(k), {1.0, 0.1}});
    b.slope.push_back({fname(k), {1.0, 0.1}});
    // Far slopes (per unit θ, as the near ones): a's +1 on every feature; b's +1 on the
    // first two, −1 on the others.
    fa.slope.push_back({fname(k), {1.0, 0.1}});
    fb.slope.push_back({fname(k), {k < 2 ? 1.0 : -1.0, 0.1}});
  }
  CHECK(signature_similarity(a, b, res) == Approx(1.0));
  // (near · near + far · far) = 4 + (1 + 1 − 1 − 1) = 4; each norm² 4 + 4 = 8.
  const Signature a2 = with_far_level(a, fa), b2 = with_far_level(b, fb);
  CHECK(signature_similarity(a2, b2, res) == Approx(0.5));
  // Two linear mechanisms (each far slope its near one) are as alike with far levels as
  // without: the levels weigh alike, per unit θ.
  Signature c{"c", 1.0, {}}, d{"d", 1.0, {}};
  const double cs[] = {1.0, 2.0, 0.0, 1.0}, ds[] = {2.0, 1.0, 1.0, 0.0};
  for (int k = 0; k < 4; ++k) {
    c.slope.push_back({fname(k), {cs[k], 0.1}});
    d.slope.push_back({fname(k), {ds[k], 0.1}});
  }
  const double near_only = signature_similarity(c, d, res);
  CHECK(near_only == Approx(4.0 / 6.0));  // (2 + 2 + 0 + 0) / √(6 × 6)
  CHECK(signature_similarity(with_far_level(c, Signature{"c", 4.0, c.slope}),
                             with_far_level(d, Signature{"d", 4.0, d.slope}),
                             res) == Approx(near_only));
  // One of the two without a far level: the near levels alone are compared.
  CHECK(signature_similarity(a2, b, res) == Approx(1.0));
}

TEST_CASE("a second probe level costs mechanisms × conditions × seeds more runs", "[diagnosis]") {
  // 3 conditions, 1 fitted, 8 mechanisms (the harness): one level at 183 buys 6 seeds; a far
  // probe for each costs 2·6·3 + (8 + 8)·3·6 + 3 = 327 for the same six.
  CHECK(plan_budget(183, 3, 1, 8).seeds == 6);
  const BudgetPlan two = plan_budget(327, 3, 1, 8, 8);
  CHECK(two.seeds == 6);
  CHECK(two.fit_levels == 3);
  CHECK(two.runs == 327);
  CHECK(plan_budget(326, 3, 1, 8, 8).seeds == 5);
  CHECK(plan_budget(0, 3, 1, 8, 8).runs == 2 * 2 * 3 + 2 * 8 * 3 * 2 + 3);
  CHECK(plan_budget(0, 3, 1, 8, 8).minimum == 2 * 2 * 3 + 2 * 8 * 3 * 2 + 2);
  // Only the mechanisms with a far probe pay for it: 7 of 8 cost 18 runs less at 6 beds.
  CHECK(plan_budget(309, 3, 1, 8, 7).seeds == 6);
  CHECK(plan_budget(308, 3, 1, 8, 7).seeds == 5);
  CHECK_THROWS_WITH(plan_budget(100, 3, 1, 8, 8),
                    Catch::Contains("below the minimum 110 runs") &&
                        Catch::Contains("8 mechanisms + 8 far probes"));
}

namespace {

// Every scored feature of `res` correlated with every other by rho.
FeatureCorrelation uniform_correlation(const std::vector<Residual>& res, double rho) {
  FeatureCorrelation c;
  for (const Residual& r : res) c.names.push_back(r.name);
  const std::size_t n = c.names.size();
  c.matrix.assign(n * n, rho);
  for (std::size_t i = 0; i < n; ++i) c.matrix[i * n + i] = 1.0;
  c.shrinkage = 0.0;
  return c;
}

}  // namespace

TEST_CASE("with an identity correlation the ranking is the independent one", "[diagnosis]") {
  const Setup s = setup(12);
  std::mt19937 rng(13);
  std::normal_distribution<double> noise(0.0, 1.0);
  FeatureSet rec;
  for (int k = 0; k < 12; ++k) rec.push_back(feat(fname(k), 0.3 * (1.0 + k) + noise(rng), 1.0));
  const auto res = residuals(rec, s.base);
  const std::vector<Signature> sigs = {signature("A", 1.0, s.base, s.probe_a),
                                       signature("B", 1.0, s.base, s.probe_b)};
  const std::vector<std::pair<double, double>> bounds = {{-10.0, 10.0}, {-10.0, 10.0}};
  const Ranking a = rank_mechanisms(res, sigs, bounds);
  const Ranking b = rank_mechanisms(res, sigs, bounds, {}, uniform_correlation(res, 0.0));
  REQUIRE(a.candidates.size() == b.candidates.size());
  for (std::size_t k = 0; k < a.candidates.size(); ++k) {
    CHECK(b.candidates[k].mechanism == a.candidates[k].mechanism);
    CHECK(b.candidates[k].delta_theta == Approx(a.candidates[k].delta_theta).margin(1e-6));
    CHECK(b.candidates[k].neg2_log_l == Approx(a.candidates[k].neg2_log_l).epsilon(1e-9));
    CHECK(b.candidates[k].bic_noise_only == Approx(a.candidates[k].bic_noise_only).epsilon(1e-9));
  }
}

TEST_CASE("correlated errors: an offset every feature shares is one z, not six", "[diagnosis]") {
  // Six features, σ = 1, correlated by ρ = 0.9: one bed offset read six times. The residual
  // is 2 in every one. Independent, χ² = 6·4 = 24; correlated, χ² = 4 · 1ᵀC⁻¹1 =
  // 4 · 6/(1 + 5ρ) = 4.36. A mechanism that shifts them all alike (exact slope 1) fits it
  // exactly: its ΔBIC is the null's χ² − ln 6, named (22.2) as independent, not (2.57) when
  // the correlation is counted. A residual of ±2 in turn (against the shared mode) is the
  // other way: 4 · 6/(1 − ρ) = 240.
  const int n = 6;
  const double rho = 0.9;
  FeatureSet base, probe, common, differential;
  for (int k = 0; k < n; ++k) {
    base.push_back(feat(fname(k), 0.0, 0.0));
    probe.push_back(feat(fname(k), 1.0, 0.0));
    common.push_back(feat(fname(k), 2.0, 1.0));
    differential.push_back(feat(fname(k), k % 2 ? 2.0 : -2.0, 1.0));
  }
  const Signature shift = signature("shift", 1.0, base, probe);
  const auto res = residuals(common, base);
  const FeatureCorrelation c = uniform_correlation(res, rho);
  const Ranking indep = rank_mechanisms(res, {shift}, {{-10.0, 10.0}});
  const Ranking corr = rank_mechanisms(res, {shift}, {{-10.0, 10.0}}, {}, c);
  auto of = [](const Ranking& r, const std::string& m) {
    for (const Candidate& x : r.candidates)
      if (x.mechanism == m) return x;
    return Candidate{};
  };
  CHECK(of(indep, "").chi2 == Approx(24.0));
  CHECK(of(corr, "").chi2 == Approx(4.0 * n / (1 + (n - 1) * rho)));
  CHECK(of(indep, "shift").delta_theta == Approx(2.0).margin(1e-6));
  CHECK(of(corr, "shift").delta_theta == Approx(2.0).margin(1e-6));
  CHECK(of(indep, "shift").delta_bic == Approx(24.0 - std::log(6.0)).epsilon(1e-6));
  CHECK(of(corr, "shift").delta_bic ==
        Approx(4.0 * n / (1 + (n - 1) * rho) - std::log(6.0)).epsilon(1e-6));
  CHECK(indep.supported);
  CHECK_FALSE(corr.supported);
  // ln det Σ enters −2 ln L: the null's is χ² + ln det C (σ = 1), det C = (1−ρ)^(n−1)(1+(n−1)ρ).
  CHECK(of(corr, "").neg2_log_l ==
        Approx(of(corr, "").chi2 + (n - 1) * std::log(1 - rho) + std::log(1 + (n - 1) * rho)));
  // A matrix that is not a correlation is refused, naming the pair.
  FeatureCorrelation lopsided = c;
  lopsided.matrix[1] = 0.2;  // C(f0, f1) against C(f1, f0) = 0.9
  CHECK_THROWS_WITH(rank_mechanisms(res, {shift}, {{-10.0, 10.0}}, {}, lopsided),
                    Catch::Contains("the correlation of f1 and f0 is not symmetric"));
  const auto res_d = residuals(differential, base);
  CHECK(of(rank_mechanisms(res_d, {shift}, {{-10.0, 10.0}}, {}, c), "").chi2 ==
        Approx(4.0 * n / (1 - rho)));
}

TEST_CASE("correlated errors rank a far level as the near one where the two are collinear",
          "[diagnosis]") {
  // The two code paths of the correlated likelihood (one eigensolve on the linear part, a
  // Cholesky factor per Δθ beyond the near probe) agree where they must: exact collinear
  // levels, Δθ beyond the near probe.
  const Setup s = setup(10);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 1.0);
  FeatureSet rec, far_probe;
  for (int k = 0; k < 10; ++k) {
    rec.push_back(feat(fname(k), 3.7 * (1.0 + k) + noise(rng), 1.0));
    far_probe.push_back(feat(fname(k), 5.0 * (1.0 + k), 0.0));
  }
  FeatureSet base = s.base, near_probe = s.probe_a;
  for (Feature& f : base) f.se = 0.0;
  for (Feature& f : near_probe) f.se = 0.0;
  const Signature one = signature("A", 1.0, base, near_probe);
  const Signature two = with_far_level(one, signature("A", 5.0, base, far_probe));
  const auto res = residuals(rec, s.base);
  const FeatureCorrelation c = uniform_correlation(res, 0.4);
  const Candidate a1 = rank_mechanisms(res, {one}, {{-10.0, 10.0}}, {}, c).candidates.front();
  const Candidate a2 = rank_mechanisms(res, {two}, {{-10.0, 10.0}}, {}, c).candidates.front();
  REQUIRE(a1.mechanism == "A");
  CHECK(a1.delta_theta > 1.0);
  CHECK(a2.delta_theta == Approx(a1.delta_theta).epsilon(1e-6));
  CHECK(a2.neg2_log_l == Approx(a1.neg2_log_l).epsilon(1e-9));
  CHECK(a2.delta_bic == Approx(a1.delta_bic).epsilon(1e-6));
  // Generalised least squares: Δθ = sᵀC⁻¹r / sᵀC⁻¹s, with C = (1−ρ)I + ρ11ᵀ (σ = 1).
  Eigen::MatrixXd C = Eigen::MatrixXd::Constant(10, 10, 0.4);
  C.diagonal().setOnes();
  Eigen::VectorXd sv(10), rv(10);
  for (int k = 0; k < 10; ++k) {
    sv(k) = 1.0 + k;
    rv(k) = rec[static_cast<std::size_t>(k)].value;
  }
  const Eigen::LDLT<Eigen::MatrixXd> ldlt(C);
  CHECK(a1.delta_theta == Approx(sv.dot(ldlt.solve(rv)) / sv.dot(ldlt.solve(sv))).epsilon(1e-6));
}

TEST_CASE("the correlated likelihood is the dense one, on both sides of a near probe",
          "[diagnosis]") {
  // Eight features of unequal σ, correlated unequally, a signature with its own error and a
  // far level that bends away from the near line. −2 ln L at the fitted Δθ against a dense
  // evaluation: Σ = D C D + diag(var of the response), d = r − response, dᵀΣ⁻¹d + ln det Σ.
  // Residuals of 0.6 × the near signature fit below the near probe (the one-eigensolve path),
  // of 3 × beyond it (the factor-per-Δθ path).
  const int n = 8;
  FeatureSet base, near_probe, far_probe;
  for (int k = 0; k < n; ++k) {
    base.push_back(feat(fname(k), 0.0, 0.05 * (1 + k % 3)));
    near_probe.push_back(feat(fname(k), 1.0 + 0.5 * k, 0.1));
    far_probe.push_back(feat(fname(k), 2.0 * (1.0 + 0.5 * k) + (k % 2 ? 1.5 : -1.0), 0.2));
  }
  const Signature sig =
      with_far_level(signature("A", 1.0, base, near_probe), signature("A", 4.0, base, far_probe));
  FeatureCorrelation c;
  for (int k = 0; k < n; ++k) c.names.push_back(fname(k));
  c.matrix.assign(static_cast<std::size_t>(n * n), 0.0);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      c.matrix[static_cast<std::size_t>(i * n + j)] =
          i == j ? 1.0
                 : 0.5 * std::pow(0.8, std::abs(i - j)) * (i % 3 == 2 ? -1.0 : 1.0) *
                       (j % 3 == 2 ? -1.0 : 1.0);  // s_i s_j: symmetric
  c.shrinkage = 0.0;
  for (const double scale : {0.6, 3.0}) {
    FeatureSet rec;
    std::mt19937 rng(23);
    std::normal_distribution<double> noise(0.0, 0.3);
    for (int k = 0; k < n; ++k)
      rec.push_back(feat(fname(k), scale * (1.0 + 0.5 * k) + noise(rng), 0.3 + 0.1 * k));
    const auto res = residuals(rec, base);
    const Ranking rk = rank_mechanisms(res, {sig}, {{-2.0, 6.0}}, {}, c);
    const Candidate* a = nullptr;
    for (const Candidate& x : rk.candidates)
      if (x.mechanism == "A") a = &x;
    REQUIRE(a != nullptr);
    INFO("scale " << scale << ": Δθ " << a->delta_theta);
    CHECK((scale < 1.0 ? a->delta_theta < 1.0 : a->delta_theta > 1.0));
    Eigen::MatrixXd S(n, n);
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i) {
      const Residual& ri = res[static_cast<std::size_t>(i)];
      for (int j = 0; j < n; ++j)
        S(i, j) = c.matrix[static_cast<std::size_t>(i * n + j)] * ri.sigma() *
                  res[static_cast<std::size_t>(j)].sigma();
      const auto [mean, se] = signature_response(sig, ri.name, a->delta_theta);
      S(i, i) += se * se;
      d(i) = ri.recorded - ri.simulated - mean;
    }
    const Eigen::LLT<Eigen::MatrixXd> llt(S);
    REQUIRE(llt.info() == Eigen::Success);
    const double chi2 = d.dot(llt.solve(d));
    const double logdet = 2.0 * llt.matrixLLT().diagonal().array().log().sum();
    CHECK(a->chi2 == Approx(chi2).epsilon(1e-9));
    CHECK(a->neg2_log_l == Approx(chi2 + logdet).epsilon(1e-9));
  }
}

TEST_CASE("a channel's features together: Σ z², and zᵀC⁻¹z with their correlation", "[diagnosis]") {
  // Condition c: four depth windows, each 2σ shallower than recorded, correlated by ρ = 0.3
  // with each other and with a draft feature; a second draft feature the correlation does not
  // hold; an unscored depth feature. Depth: Σ z² = 16, zᵀC⁻¹z = 4 · 4/(1 + 3ρ) = 8.42 (the
  // block of the four, whatever they share with the draft); draft: 1 + 9 = 10 either way (one
  // of its two is not held). Condition e: the same channel name, two depth features at z = −2
  // and +1 correlated by 0.6: (z₁² − 2ρz₁z₂ + z₂²)/(1 − ρ²) = 7.4/0.64 = 11.5625. The
  // correlation's names are in another order than the residuals'.
  auto f = [](const std::string& cond, const std::string& name, const std::string& channel,
              double v, double se, bool scored = true) {
    return Feature{name, cond, channel, name, "mm", v, se, 1, scored};
  };
  FeatureSet rec, sim;
  for (int k = 0; k < 4; ++k) {
    rec.push_back(f("c", fname(k, "d"), "depth", 2.0, 1.0));
    sim.push_back(f("c", fname(k, "d"), "depth", 0.0, 0.0));
  }
  rec.push_back(f("c", "d_unscored", "depth", 9.0, 1.0, false));
  sim.push_back(f("c", "d_unscored", "depth", 0.0, 0.0, false));
  rec.push_back(f("c", "t0", "draft", 1.0, 1.0));
  sim.push_back(f("c", "t0", "draft", 0.0, 0.0));
  rec.push_back(f("c", "t1", "draft", 0.0, 1.0));
  sim.push_back(f("c", "t1", "draft", 3.0, 0.0));
  rec.push_back(f("e", "e0", "depth", 2.0, 1.0));
  sim.push_back(f("e", "e0", "depth", 0.0, 0.0));
  rec.push_back(f("e", "e1", "depth", 0.0, 1.0));
  sim.push_back(f("e", "e1", "depth", 1.0, 0.0));
  const auto res = residuals(rec, sim);
  FeatureCorrelation c;
  c.names = {"e1", "t0", "d2", "d0", "e0", "d3", "d1"};
  const std::size_t n = c.names.size();
  c.matrix.assign(n * n, 0.0);
  auto is_d = [&](std::size_t i) { return c.names[i][0] == 'd' || c.names[i] == "t0"; };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      c.matrix[i * n + j] = i == j ? 1.0 : is_d(i) && is_d(j) ? 0.3 : 0.0;
  c.matrix[0 * n + 4] = c.matrix[4 * n + 0] = 0.6;  // e1, e0
  const std::vector<ChannelMismatch> m = channel_mismatches(res, c);
  REQUIRE(m.size() == 3);
  CHECK(m[0].condition == "c");
  CHECK(m[0].channel == "depth");
  CHECK(m[0].features == 4);
  CHECK(m[0].chi2 == Approx(16.0));
  CHECK(m[0].p == Approx(0.003019).epsilon(1e-3));  // P(χ²_4 ≥ 16) = 9e⁻⁸
  CHECK(m[0].chi2_correlated == Approx(16.0 / 1.9));
  CHECK(m[0].p_correlated == Approx(0.07732).epsilon(1e-3));  // P(χ²_4 ≥ 8.42)
  CHECK(m[1].channel == "draft");
  CHECK(m[1].features == 2);
  CHECK(m[1].chi2 == Approx(10.0));
  CHECK(m[1].chi2_correlated == Approx(10.0));
  CHECK(m[2].condition == "e");
  CHECK(m[2].channel == "depth");
  CHECK(m[2].chi2 == Approx(5.0));
  CHECK(m[2].chi2_correlated == Approx(7.4 / 0.64));
  // Without a correlation the two χ² are one.
  for (const ChannelMismatch& x : channel_mismatches(res)) {
    CHECK(x.chi2_correlated == x.chi2);
    CHECK(x.p_correlated == x.p);
  }
  // A block that is no correlation (ρ = −0.5 among c's four windows: an eigenvalue
  // 1 + 3ρ < 0) is refused.
  FeatureCorrelation bad = c;
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = 0; j < n; ++j)
      if (i != j && is_d(i) && is_d(j)) bad.matrix[i * n + j] = -0.5;
  CHECK_THROWS_WITH(channel_mismatches(res, bad),
                    Catch::Contains("c depth's features is not positive definite"));
}

TEST_CASE("a χ² profile with two minima as deep: the interval holds both", "[diagnosis]") {
  // Six features respond as a_k (θ − 5)², exactly (points at 0, 2, …, 10), recorded at θ = 3
  // (σ 0.2): the responses pass the recorded values at 3 and again at 7, so χ² is 0 at both
  // and the data cannot tell them apart. The interval is the hull of both minima's
  // neighbourhoods, and the other minimum is reported (on the profile's grid, 0.0125 apart).
  auto sim_at = [](double t) {
    FeatureSet f;
    for (int k = 1; k <= 6; ++k)
      f.push_back({fname(k, "c.depth.f"), "c", "depth", "w", "mm", 0.5 * k * (t - 5) * (t - 5),
                   0.05, 1, true});
    return f;
  };
  FeatureSet rec = sim_at(3.0);
  for (Feature& f : rec) f.se = 0.2;
  std::vector<FitPoint> pts;
  for (double t : {0.0, 2.0, 4.0, 6.0, 8.0, 10.0}) pts.push_back({t, sim_at(t)});
  const ParameterFit F = fit_parameter(rec, pts, {"c"}, 0.0, 10.0);
  const double best = F.theta, other = best < 5 ? 7.0 : 3.0;
  CHECK(std::min(std::abs(best - 3.0), std::abs(best - 7.0)) < 1e-3);
  CHECK(F.disjoint);
  CHECK(F.other_minimum == Approx(other).margin(0.0125));
  CHECK(F.lo < 3.0);
  CHECK(F.hi > 7.0);
  CHECK(F.hi - F.lo < 4.5);  // each minimum's neighbourhood is narrow: slopes ±2 a_k
}
