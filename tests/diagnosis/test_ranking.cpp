// The diagnosis' statistics (diagnosis/ranking.h) on constructed residuals with known answers.
#include "diagnosis/diagnose.h"
#include "diagnosis/ranking.h"

#include <catch2/catch.hpp>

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
  // Another condition's features are not used.
  CHECK_THROWS_AS(fit_parameter(rec, pts, {"other"}, 0.0, 10.0), std::invalid_argument);
}

TEST_CASE("the budget buys seeds, then fit levels, and refuses too few runs", "[diagnosis]") {
  // 2 conditions, 1 fitted, 7 mechanisms: minimum 2·2·2 (base and final, 2 seeds) + 14 + 2 = 24.
  const BudgetPlan d = plan_budget(0, 2, 1, 7);
  CHECK(d.seeds == 2);
  CHECK(d.fit_levels == 3);
  CHECK(d.runs == 8 + 14 + 3);
  CHECK(d.minimum == 24);
  const BudgetPlan b = plan_budget(24, 2, 1, 7);
  CHECK(b.seeds == 2);
  CHECK(b.fit_levels == 2);
  CHECK(plan_budget(40, 2, 1, 7).seeds == 3);
  CHECK(plan_budget(40, 2, 1, 7).fit_levels == 5);
  CHECK_THROWS_WITH(plan_budget(23, 2, 1, 7), Catch::Contains("below the minimum 24 runs"));
}
