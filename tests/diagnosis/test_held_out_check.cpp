// The check that a named mechanism survives its fit (diagnosis/held_out_check.h), on
// constructed residuals whose mismatches have closed forms.
#include "diagnosis/held_out_check.h"

#include <catch2/catch.hpp>

using namespace furrow::diagnosis;
using Approx = Catch::Detail::Approx;

namespace {

// A residual with z = simulated − recorded (σ = 1: se_recorded 1, se_simulated 0).
Residual res(const std::string& name, const std::string& condition, double z, bool scored = true) {
  return {name, condition, "depth", "steady", "mm", 0.0, z, 1.0, 0.0, scored};
}

Ranking named(const std::string& mechanism) {
  Ranking r;
  Candidate c;
  c.mechanism = mechanism;
  c.delta_bic = 30.1;
  r.candidates = {c, Candidate{}};
  r.supported = true;
  r.verdict = mechanism + " explains the mismatch";
  return r;
}

}  // namespace

TEST_CASE("the held-out check compares the held-out scored features both sets have",
          "[diagnosis]") {
  const std::vector<Residual> before = {
      res("u0", "uphill", 5.0), res("d0", "downhill", 3.0), res("d1", "downhill", -2.0),
      res("d2", "downhill", 10.0, false), res("d3", "downhill", 2.0)};
  // Another order; d3 lost (a failed final run), d9 the reruns' only.
  const std::vector<Residual> after = {res("d1", "downhill", 0.5), res("u0", "uphill", 9.0),
                                       res("d9", "downhill", 7.0), res("d0", "downhill", 1.0),
                                       res("d2", "downhill", 10.0, false)};
  const HeldOutCheck c = check_held_out(before, after, {"downhill"});
  CHECK(c.conditions == std::vector<std::string>{"downhill"});
  CHECK(c.features == 2);
  CHECK_FALSE(c.correlated);
  CHECK(c.chi2_before == Approx(9.0 + 4.0));
  CHECK(c.chi2_after == Approx(0.25 + 1.0));
  CHECK(c.tested());
  CHECK_FALSE(c.contradicts());

  SECTION("with the features' correlation: zᵀC⁻¹z, the 2×2 closed form") {
    FeatureCorrelation corr;
    corr.names = {"d1", "u0", "d0"};
    corr.matrix = {1.0, 0.0, 0.5, 0.0, 1.0, 0.0, 0.5, 0.0, 1.0};
    const HeldOutCheck k = check_held_out(before, after, {"downhill"}, corr);
    CHECK(k.correlated);
    CHECK(k.features == 2);
    // (z₀² − 2ρz₀z₁ + z₁²)/(1 − ρ²), ρ = 0.5
    CHECK(k.chi2_before == Approx((9.0 + 6.0 + 4.0) / 0.75));
    CHECK(k.chi2_after == Approx((1.0 - 0.5 + 0.25) / 0.75));
    // A block that is no correlation (|ρ| > 1) is refused.
    corr.matrix[2] = corr.matrix[6] = 1.5;
    CHECK_THROWS_WITH(check_held_out(before, after, {"downhill"}, corr),
                      Catch::Contains("held-out features is not positive definite"));
  }
  SECTION("the fitted conditions do not count") {
    const HeldOutCheck u = check_held_out(before, after, {"uphill"});
    CHECK(u.features == 1);
    CHECK(u.contradicts());  // 25 → 81
  }
  SECTION("nothing held out, or nothing both have: untested, no evidence either way") {
    for (const HeldOutCheck& n :
         {check_held_out(before, after, {}), check_held_out(before, after, {"level"}),
          check_held_out(before, {}, {"downhill"})}) {
      CHECK(n.features == 0);
      CHECK_FALSE(n.tested());
      CHECK_FALSE(n.contradicts());
    }
    CHECK(check_held_out(before, after, {}).untested_reason() ==
          "nothing is held out: every condition is fitted");
    CHECK_THAT(check_held_out(before, {}, {"downhill"}).untested_reason(),
               Catch::StartsWith("no held-out scored feature"));
    CHECK(c.untested_reason().empty());
  }
  SECTION("a mismatch that is not finite is untested, not a withdrawal") {
    // σ = 0 (no noise measured on either side) makes z infinite.
    std::vector<Residual> flat = after;
    flat[0].se_recorded = 0.0;  // d1
    const HeldOutCheck f = check_held_out(before, flat, {"downhill"});
    CHECK(f.features == 2);
    CHECK_FALSE(f.tested());
    CHECK_FALSE(f.contradicts());
    CHECK_THAT(f.untested_reason(), Catch::Contains("not finite"));
  }
}

TEST_CASE("a name whose fit brings the held-out conditions no closer is withdrawn", "[diagnosis]") {
  const std::vector<Residual> before = {res("d0", "downhill", 1.0), res("d1", "downhill", 2.0)};
  const std::vector<Residual> worse = {res("d0", "downhill", -2.0), res("d1", "downhill", 1.5)};
  const std::vector<Residual> same = {res("d0", "downhill", 2.0), res("d1", "downhill", -1.0)};
  const std::vector<Residual> better = {res("d0", "downhill", 0.5), res("d1", "downhill", 1.0)};
  // Closer, but by less than positive evidence: 5 → 4.25.
  const std::vector<Residual> hair = {res("d0", "downhill", 0.5), res("d1", "downhill", 2.0)};

  const HeldOutCheck w = check_held_out(before, worse, {"downhill"});
  REQUIRE(w.contradicts());  // 5 → 6.25
  Ranking r = named("speed_fluctuation");
  require_held_out(r, w, "amplitude 0.355 [0.00936, 1.72] km/h");
  CHECK_FALSE(r.supported);
  CHECK_THAT(r.verdict, Catch::StartsWith("no missing physics is named: speed_fluctuation leads"));
  CHECK_THAT(r.verdict, Catch::Contains("ΔBIC = 30.1"));
  CHECK_THAT(r.verdict, Catch::Contains("amplitude 0.355 [0.00936, 1.72] km/h"));
  // One decimal, as the progress line and the report write them (6.25: half to even).
  CHECK_THAT(r.verdict, Catch::Contains("Σ z² over 2 features is 5.0 with the base model and 6.2 "
                                        "with the fit"));
  CHECK(check_held_out(before, same, {"downhill"}).contradicts());  // 5 → 5: not closer
  CHECK(check_held_out(before, hair, {"downhill"}).contradicts());  // 5 → 4.25: by 0.75 < 2
  CHECK_FALSE(check_held_out(before, better, {"downhill"}).contradicts());  // 5 → 1.25
  // At the line: a drop of exactly kHeldOutMinDrop keeps the name (10 → 8).
  const std::vector<Residual> ten = {res("d0", "downhill", 3.0), res("d1", "downhill", 1.0)};
  const std::vector<Residual> eight = {res("d0", "downhill", 2.0), res("d1", "downhill", 2.0)};
  CHECK_FALSE(check_held_out(ten, eight, {"downhill"}).contradicts());
  CHECK(check_held_out(ten, ten, {"downhill"}).contradicts());
  Ranking h = named("clay_clay_cohesion");
  require_held_out(h, check_held_out(before, hair, {"downhill"}), "11.5");
  CHECK_THAT(h.verdict, Catch::Contains("does not bring the held-out ones closer (by at least 2)"));

  // A check that does not contradict, and an untested one, leave the name.
  for (const HeldOutCheck& c :
       {check_held_out(before, better, {"downhill"}), check_held_out(before, worse, {})}) {
    Ranking k = named("rolling_resistance");
    require_held_out(k, c, "0.3");
    CHECK(k.supported);
    CHECK(k.verdict == "rolling_resistance explains the mismatch");
  }
  // A ranking that names nothing is left as it is.
  Ranking none = named("bond_strength");
  none.supported = false;
  none.verdict = "no missing physics is supported";
  require_held_out(none, w, "x");
  CHECK(none.verdict == "no missing physics is supported");
}

TEST_CASE("what the beds carry over is the held-out residual less its regression on the fitted",
          "[diagnosis]") {
  // Fitted: u0, u1 (uphill); held out: d0, d1 (downhill); x0 unscored.
  const std::vector<Residual> before = {res("u0", "uphill", 2.0), res("u1", "uphill", -1.0),
                                        res("x0", "uphill", 50.0, false),
                                        res("d0", "downhill", 3.0), res("d1", "downhill", 1.0)};
  const std::vector<Residual> after = {res("d0", "downhill", 1.0), res("d1", "downhill", 0.0)};
  // Without a bed correlation nothing is carried over.
  CHECK(check_held_out(before, after, {"downhill"}).chi2_chance == Approx(9.0 + 1.0));

  FeatureCorrelation beds;
  beds.names = {"u0", "u1", "d0", "d1", "x0"};
  // u0 and u1 uncorrelated; d0 goes with u0 (0.6), d1 with u1 (−0.5); d0–d1 0.2. x0, unscored,
  // would carry 0.5 × 50 to d0 if it counted.
  beds.matrix = {1.0, 0.0,  0.6, 0.0,  0.0,  //
                 0.0, 1.0,  0.0, -0.5, 0.0,  //
                 0.6, 0.0,  1.0, 0.2,  0.5,  //
                 0.0, -0.5, 0.2, 1.0,  0.0,  //
                 0.0, 0.0,  0.5, 0.0,  1.0};
  const HeldOutCheck c = check_held_out(before, after, {"downhill"}, {}, beds);
  // C_FF = I: ẑ_d0 = 0.6 × 2 = 1.2, ẑ_d1 = −0.5 × −1 = 0.5.
  CHECK(c.chi2_before == Approx(10.0));
  CHECK(c.chi2_after == Approx(1.0));
  CHECK(c.chi2_chance == Approx((3.0 - 1.2) * (3.0 - 1.2) + (1.0 - 0.5) * (1.0 - 0.5)));

  SECTION("correlated fitted features: C_HF C_FF⁻¹ z_F") {
    beds.matrix[1] = beds.matrix[5] = 0.5;  // u0–u1 0.5
    const HeldOutCheck k = check_held_out(before, after, {"downhill"}, {}, beds);
    // C_FF⁻¹ z_F = [[1, .5], [.5, 1]]⁻¹ (2, −1) = (2.5 / 0.75, −2 / 0.75)
    const double a = 2.5 / 0.75, b = -2.0 / 0.75;
    const double p0 = 0.6 * a, p1 = -0.5 * b;
    CHECK(k.chi2_chance == Approx((3.0 - p0) * (3.0 - p0) + (1.0 - p1) * (1.0 - p1)));
  }
  SECTION("and measured with the ranked correlation, as the other two") {
    FeatureCorrelation ranked;
    ranked.names = {"d0", "d1"};
    ranked.matrix = {1.0, 0.5, 0.5, 1.0};
    const HeldOutCheck k = check_held_out(before, after, {"downhill"}, ranked, beds);
    const double e0 = 3.0 - 1.2, e1 = 1.0 - 0.5;
    CHECK(k.chi2_chance == Approx((e0 * e0 - e0 * e1 + e1 * e1) / 0.75));
  }
  SECTION("a fitted feature without noise to measure carries nothing") {
    std::vector<Residual> flat = before;
    flat[0].se_recorded = 0.0;  // u0: σ = 0, z infinite
    const HeldOutCheck k = check_held_out(flat, after, {"downhill"}, {}, beds);
    CHECK(k.chi2_chance == Approx(3.0 * 3.0 + (1.0 - 0.5) * (1.0 - 0.5)));
  }
  SECTION("a fitted feature the bed correlation lacks carries nothing") {
    beds.names = {"uX", "u1", "d0", "d1", "x0"};
    const HeldOutCheck k = check_held_out(before, after, {"downhill"}, {}, beds);
    CHECK(k.chi2_chance == Approx((3.0) * (3.0) + (1.0 - 0.5) * (1.0 - 0.5)));
  }
}
