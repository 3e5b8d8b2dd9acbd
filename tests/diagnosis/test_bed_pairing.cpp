// A fit level's runs less their own beds' base runs (diagnosis/bed_pairing.h), and the fit
// through those differences (fit_parameter's paired form, diagnosis/ranking.h): hand values,
// the estimate's error against a simulated one, and a fit bed's offset that the paired fit
// removes and the pooled one reads as response.
#include "diagnosis/bed_pairing.h"
#include "diagnosis/ranking.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <stdexcept>

using namespace furrow::diagnosis;
using Approx = Catch::Detail::Approx;

namespace {

Feature feat(const std::string& name, double v, double se = 0.1, double spread = 0.4) {
  Feature f{name, "c", "depth", "w1", "mm", v, se, 1, true};
  f.spread = spread;
  return f;
}

std::string fname(int k) {
  std::string s("c.depth.w");
  s += std::to_string(k);
  return s;
}

}  // namespace

TEST_CASE("bed pairing: the regression of the run on the base, clamped, its residual spread",
          "[diagnosis][pairing]") {
  // Six beds: base offsets g; "a" follows 2 + 0.7 g + r with r = ±0.1 alternating (r sums to
  // 0 and is orthogonal to g, so the regression is 0.7 exactly and the residual SD is
  // √(6 · 0.01 / 4)); "b" follows 1.5 g (clamped to 1); "c" −g (clamped to 0); "d" only on 3
  // beds; "e" over a base that does not vary.
  const std::vector<double> g{-2.0, -1.0, 0.0, 0.0, 1.0, 2.0};
  const std::vector<double> r{0.1, -0.1, 0.1, -0.1, -0.1, 0.1};  // Σ r = 0, Σ g r = 0
  std::vector<FeatureSet> base(6), run(6);
  for (std::size_t s = 0; s < 6; ++s) {
    base[s] = {feat("a", g[s]), feat("b", g[s]), feat("c", g[s]), feat("e", 3.0)};
    run[s] = {feat("a", 2.0 + 0.7 * g[s] + r[s]), feat("b", 1.5 * g[s]), feat("c", -g[s]),
              feat("e", 3.0 + r[s])};
    if (s < 3) {
      base[s].push_back(feat("d", g[s]));
      run[s].push_back(feat("d", g[s]));
    }
  }
  const BedPairing p = measure_bed_pairing(base, run);
  REQUIRE(p.terms.count("a") == 1);
  CHECK(p.terms.at("a").beta == Approx(0.7).margin(1e-12));
  CHECK(p.terms.at("a").residual_spread == Approx(std::sqrt(6 * 0.01 / 4)).margin(1e-12));
  CHECK(p.terms.at("a").beds == 6);
  CHECK(p.terms.at("a").sbb == Approx(10.0).margin(1e-12));  // Σ g², g about its mean 0
  REQUIRE(p.terms.at("a").levels.size() == 1);
  CHECK(p.terms.at("a").levels[0].residual_spread(0.7) ==
        Approx(p.terms.at("a").residual_spread).margin(1e-12));
  CHECK(p.terms.at("b").beta == 1.0);
  // Clamped at 1: the residual of 1.5 g − g = 0.5 g about its mean, over n − 2 = 4.
  CHECK(p.terms.at("b").residual_spread == Approx(0.5 * std::sqrt(10.0 / 4.0)).margin(1e-12));
  CHECK(p.terms.at("c").beta == 0.0);
  CHECK(p.terms.count("d") == 0);  // three beds: too few for a regression with its residual
  CHECK(p.terms.count("e") == 0);  // a base that does not vary: nothing to regress on
  std::vector<FeatureSet> short_run(run.begin(), run.begin() + 5);
  CHECK_THROWS_AS(measure_bed_pairing(base, short_run), std::invalid_argument);
}

TEST_CASE("bed pairing: two probe levels share the β whose worse residual is least",
          "[diagnosis][pairing]") {
  // Sixteen beds with offsets g. At the near probe the run follows 0.9 g, at the far one 0.3 g,
  // each with its own noise. One β must serve both: at the near probe's 0.9 the far beds keep
  // 0.6 g of offset, at the far's 0.3 the near beds keep 0.6 g. The combined β minimises the
  // larger of the two residual SDs, each computed at that β; checked against a brute-force scan
  // of the same SDs computed from the data directly.
  std::mt19937_64 rng(7);
  std::normal_distribution<double> z(0.0, 1.0);
  const int S = 16;
  std::vector<FeatureSet> base(S), near(S), far(S);
  std::vector<double> b(S), rn(S), rf(S);
  for (std::size_t s = 0; s < S; ++s) {
    const double g = 2.0 * z(rng);
    b[s] = g + 0.2 * z(rng);
    rn[s] = 1.0 + 0.9 * g + 0.2 * z(rng);
    rf[s] = 3.0 + 0.3 * g + 0.2 * z(rng);
    base[s] = {feat("x", b[s]), feat("y", b[s]), feat("z", b[s])};
    near[s] = {feat("x", rn[s]), feat("y", rn[s])};
    far[s] = {feat("x", rf[s]), feat("z", rf[s])};
  }
  // The SD of r − β b about its mean, on S − 2 degrees of freedom, from the data.
  auto sd = [&](const std::vector<double>& r, double beta) {
    double m = 0.0;
    for (std::size_t s = 0; s < S; ++s) m += (r[s] - beta * b[s]) / S;
    double ss = 0.0;
    for (std::size_t s = 0; s < S; ++s) ss += std::pow(r[s] - beta * b[s] - m, 2);
    return std::sqrt(ss / (S - 2));
  };
  double best_beta = 0.0, best = 1e300;
  for (int k = 0; k <= 100000; ++k) {
    const double beta = k / 100000.0;
    const double w = std::max(sd(rn, beta), sd(rf, beta));
    if (w < best) {
      best = w;
      best_beta = beta;
    }
  }
  const BedPairing pn = measure_bed_pairing(base, near), pf = measure_bed_pairing(base, far);
  const BedPairing c = combine_pairings(pn, pf);
  const BedPairing::Term& x = c.terms.at("x");
  INFO("combined β " << x.beta << ", scanned " << best_beta);
  CHECK(x.beta == Approx(best_beta).margin(1e-4));
  // The scan's step, 10⁻⁵ in β, on slopes below 1 at the two SDs' crossing.
  CHECK(x.residual_spread == Approx(best).margin(1e-5));
  CHECK(x.beta > pf.terms.at("x").beta);  // between the two levels' own β
  CHECK(x.beta < pn.terms.at("x").beta);
  // Worse than either level's own fit, which a β chosen for one of them would hide.
  CHECK(x.residual_spread > pn.terms.at("x").residual_spread);
  CHECK(x.residual_spread > pf.terms.at("x").residual_spread);
  CHECK(x.levels.size() == 2);
  // A feature only one level has keeps that level's term.
  CHECK(c.terms.at("y").beta == pn.terms.at("y").beta);
  CHECK(c.terms.at("z").beta == pf.terms.at("z").beta);
  // Quartiles over the scored features asked about: x, y, z paired; w is not; s not scored.
  FeatureSet over{feat("x", 0.0), feat("y", 0.0), feat("z", 0.0), feat("w", 0.0), feat("s", 0.0)};
  over.back().scored = false;
  const BetaQuartiles q = beta_quartiles(c, over);
  CHECK(q.paired == 3);
  CHECK(q.scored == 4);
  CHECK(q.q1 == std::min({x.beta, c.terms.at("y").beta, c.terms.at("z").beta}));
  CHECK(beta_quartiles(BedPairing{}, over).paired == 0);
}

TEST_CASE("paired difference: hand values, the unpaired fallback and a bed that lacks a feature",
          "[diagnosis][pairing]") {
  BedPairing p;
  p.terms["a"] = {0.8, 0.3, 9.0, 16, {}};
  // Every bed's base: a = 10 ± 0.2 (se), spread 0.5; b (no term) = 4 ± 0.1, spread 0.6.
  const FeatureSet all{feat("a", 10.0, 0.2, 0.5), feat("b", 4.0, 0.1, 0.6)};
  // Two fit beds: bed 0 has a and b, bed 1 only a.
  const std::vector<FeatureSet> base{{feat("a", 12.0), feat("b", 5.0)}, {feat("a", 11.0)}};
  const std::vector<FeatureSet> run{{feat("a", 15.0), feat("b", 6.5)}, {feat("a", 13.0)}};
  const FeatureSet d = paired_difference(run, base, all, p);
  REQUIRE(d.size() == 2);
  // a: mean run 14, mean base 11.5: 14 − 0.8 · 11.5 − 0.2 · 10 = 2.8; the fit beds 1.5 off the
  // beds' mean, Σ(b − b̄)² = 9: se² = 0.3² (1/2 + 1.5²/9) + 0.2² · 0.2².
  CHECK(d[0].name == "a");
  CHECK(d[0].value == Approx(2.8).margin(1e-12));
  CHECK(d[0].se == Approx(std::sqrt(0.09 * (0.5 + 2.25 / 9) + 0.04 * 0.04)).margin(1e-12));
  CHECK(d[0].repeats == 2);
  // b, unpaired: the one bed's run less every bed's mean, 6.5 − 4; se² = 0.6² + 0.1².
  CHECK(d[1].name == "b");
  CHECK(d[1].value == Approx(2.5).margin(1e-12));
  CHECK(d[1].se == Approx(std::hypot(0.6, 0.1)).margin(1e-12));
  CHECK(d[1].repeats == 1);
  CHECK_THROWS_AS(paired_difference(run, {base[0]}, all, p), std::invalid_argument);
}

TEST_CASE("paired difference: on one fit bed, unbiased and its error as stated",
          "[diagnosis][pairing]") {
  // 16 beds, each with an offset g ~ N(0, 3²) that the base run carries whole and the
  // mechanism's run carries by `carry` (1: the same settled bed; ½: half of it), each run its
  // own noise N(0, 0.3²); the mechanism moves the feature by 2 at the probe (measured on all 16
  // beds) and by 1 at the level, run on bed 0 alone. Over 4,000 draws the paired Δ's error over
  // its se has mean 0 and an SD between 1 (the se known) and √(14/12) = 1.08 (a Student t on
  // the residual's 14 degrees of freedom, the se estimated), each within 4 standard errors of
  // an SD of 4,000 (0.015); the unpaired Δ (the bed's run less every bed's mean) errs by about
  // carry × g.
  for (const double carry : {1.0, 0.5}) {
    std::mt19937_64 rng(20261225);
    std::normal_distribution<double> z(0.0, 1.0);
    const int S = 16, draws = 4000;
    double sum = 0.0, sum2 = 0.0, unpaired2 = 0.0, paired2 = 0.0;
    for (int d = 0; d < draws; ++d) {
      std::vector<FeatureSet> base(S), probe(S);
      double mean = 0.0, g0 = 0.0;
      for (int s = 0; s < S; ++s) {
        const double g = 3.0 * z(rng);
        if (s == 0) g0 = g;
        const double b = g + 0.3 * z(rng);
        base[static_cast<std::size_t>(s)] = {feat("a", b)};
        probe[static_cast<std::size_t>(s)] = {feat("a", 2.0 + carry * g + 0.3 * z(rng))};
        mean += b / S;
      }
      double ss = 0.0;
      for (const FeatureSet& f : base) ss += (f[0].value - mean) * (f[0].value - mean);
      const double spread = std::sqrt(ss / (S - 1));
      const FeatureSet all{feat("a", mean, spread / std::sqrt(1.0 * S), spread)};
      const BedPairing p = measure_bed_pairing(base, probe);
      const double level = 1.0 + carry * g0 + 0.3 * z(rng);  // bed 0: its offset, own noise
      const FeatureSet dp = paired_difference({{feat("a", level)}}, {base[0]}, all, p);
      const double err = dp[0].value - 1.0;
      sum += err / dp[0].se;
      sum2 += err * err / (dp[0].se * dp[0].se);
      paired2 += err * err;
      const double unpaired = level - mean - 1.0;
      unpaired2 += unpaired * unpaired;
    }
    const double m = sum / draws, sd = std::sqrt(sum2 / draws - m * m);
    INFO("carry " << carry << ": z mean " << m << ", z sd " << sd << ", rms paired "
                  << std::sqrt(paired2 / draws) << ", rms unpaired "
                  << std::sqrt(unpaired2 / draws));
    CHECK(std::abs(m) < 0.07);  // 4 standard errors of a mean of 4,000
    CHECK(sd > 1.0 - 4 * 0.015);
    CHECK(sd < std::sqrt(14.0 / 12.0) + 4 * 0.015);
    // The bed's offset is what the unpaired difference errs by; paired, the runs' noise (and,
    // with carry ½, half the error of every bed's mean).
    CHECK(std::sqrt(paired2 / draws) < 0.4 * std::sqrt(unpaired2 / draws));
  }
}

TEST_CASE("paired fit: a fit bed's offset does not move θ̂ where pooling it against every bed does",
          "[diagnosis][pairing]") {
  // Eight features respond as a_k θ (a_k 1 … 2.4) over a base of 5 a_k, recorded at θ = 3.3.
  // The only fit bed sits 2 a_k above the beds' mean in every run on it (the base run too);
  // the probe at θ = 8 averages every bed. Paired, the levels' offset cancels and θ̂ = 3.3;
  // pooled (each level the bed's run against every bed's mean), the offset reads as response
  // and θ̂ moves down.
  const int n = 8;
  const double truth = 3.3, offset = 2.0;
  auto a = [](int k) { return 1.0 + 0.2 * k; };
  FeatureSet rec, base_all, bed0;
  for (int k = 0; k < n; ++k) {
    rec.push_back(feat(fname(k), 5 * a(k) + a(k) * truth, 0.05));
    base_all.push_back(feat(fname(k), 5 * a(k), 0.05, 0.4));
    bed0.push_back(feat(fname(k), 5 * a(k) + offset * a(k)));
  }
  BedPairing p;
  // β = 1 with a residual spread 0.1, measured on beds spread wide (Σ(b − b̄)² = 10⁶): β known.
  for (int k = 0; k < n; ++k) p.terms[fname(k)] = {1.0, 0.1, 1e6, 16, {}};
  auto run_at = [&](double t) {
    FeatureSet f = bed0;
    for (int k = 0; k < n; ++k) f[static_cast<std::size_t>(k)].value += a(k) * t;
    return f;
  };
  auto shifted = [&](double t) {  // every bed's mean at θ = t (the probe)
    FeatureSet f = base_all;
    for (int k = 0; k < n; ++k) f[static_cast<std::size_t>(k)].value += a(k) * t;
    return f;
  };
  PairedFitPoints paired{0.0, base_all, {}};
  FeatureSet probe_diff = shifted(8.0);
  for (int k = 0; k < n; ++k) probe_diff[static_cast<std::size_t>(k)].value -= 5 * a(k);
  paired.differences.push_back({8.0, probe_diff});
  std::vector<FitPoint> pooled{{0.0, base_all}, {8.0, shifted(8.0)}};
  for (double t : {2.0, 4.0, 6.0}) {
    paired.differences.push_back({t, paired_difference({run_at(t)}, {bed0}, base_all, p)});
    FeatureSet lvl = run_at(t);
    for (Feature& f : lvl) f.se = 0.1;
    pooled.push_back({t, lvl});
  }
  const ParameterFit fp = fit_parameter(rec, paired, {"c"}, 0.0, 10.0);
  CHECK(fp.theta == Approx(truth).margin(1e-3));
  CHECK(fp.lo < truth);
  CHECK(fp.hi > truth);
  const ParameterFit fu = fit_parameter(rec, pooled, {"c"}, 0.0, 10.0);
  CHECK(fu.theta < truth - 1.0);  // the levels read 2 too high: θ̂ near 3.3 − 2, bent by the base
  // The base's error enters once: with the base's se 1 and the differences exact (se 10⁻⁶),
  // σ² = se_rec² + se_base² per feature, and the interval's half-width is √(3.841 / Σ a_k²/σ²)
  // (χ²_min = 0 on exact data).
  PairedFitPoints loose = paired;
  for (Feature& f : loose.base) f.se = 1.0;
  for (FitPoint& pt : loose.differences)
    for (Feature& f : pt.simulated) f.se = 1e-6;
  const ParameterFit fl = fit_parameter(rec, loose, {"c"}, 0.0, 10.0);
  double info = 0.0;
  for (int k = 0; k < n; ++k) info += a(k) * a(k) / (0.05 * 0.05 + 1.0);
  CHECK(fl.theta == Approx(truth).margin(1e-4));
  CHECK(fl.hi - fl.theta == Approx(std::sqrt(3.841 / info)).epsilon(1e-3));
  CHECK(fl.theta - fl.lo == Approx(std::sqrt(3.841 / info)).epsilon(1e-3));
  // A difference point at the base value is refused, as is a fit with no other θ.
  PairedFitPoints at_base{0.0, base_all, {{0.0, probe_diff}}};
  CHECK_THROWS_AS(fit_parameter(rec, at_base, {"c"}, 0.0, 10.0), std::invalid_argument);
  CHECK_THROWS_AS(fit_parameter(rec, PairedFitPoints{0.0, base_all, {}}, {"c"}, 0.0, 10.0),
                  std::invalid_argument);
}

TEST_CASE("paired fit: levels that share their one bed's error are no surer together than one",
          "[diagnosis][pairing]") {
  // Eight features respond as a_k θ, recorded at θ = 3.3 (se 0.05), the base known to 0.01, a
  // probe at θ = 8 on every bed (se 0.02). Three levels (2, 4, 6) run on one fit bed, and what
  // is left of that bed's response after pairing, e_k ~ N(0, 0.3²), is the same in all three
  // (each level's se 0.3). Counted as independent, the curve through them claims less than
  // that error and the 95 % interval covers the truth less often than it says; flagged
  // on_fit_beds, the curve's error is at least one level's and the coverage is the nominal
  // 95 % (the precise probe pins the curve, so a little above it would be no fault). Each
  // against 95 % ± 4 binomial standard errors of 2,000 draws (0.0049 each).
  const int n = 8, draws = 2000;
  const double truth = 3.3, sigma = 0.3;
  auto a = [](int k) { return 1.0 + 0.2 * k; };
  std::mt19937_64 rng(11);
  std::normal_distribution<double> z(0.0, 1.0);
  int covered_shared = 0, covered_independent = 0;
  for (int d = 0; d < draws; ++d) {
    FeatureSet rec, base;
    std::vector<double> e(n);
    for (int k = 0; k < n; ++k) {
      rec.push_back(feat(fname(k), a(k) * truth + 0.05 * z(rng), 0.05));
      base.push_back(feat(fname(k), 0.0, 0.01));
      e[static_cast<std::size_t>(k)] = sigma * z(rng);
    }
    PairedFitPoints pts{0.0, base, {}};
    FitPoint probe{8.0, {}, false};
    for (int k = 0; k < n; ++k) probe.simulated.push_back(feat(fname(k), a(k) * 8.0, 0.02));
    pts.differences.push_back(probe);
    for (double t : {2.0, 4.0, 6.0}) {
      FitPoint lvl{t, {}, true};
      for (int k = 0; k < n; ++k)
        lvl.simulated.push_back(feat(fname(k), a(k) * t + e[static_cast<std::size_t>(k)], sigma));
      pts.differences.push_back(lvl);
    }
    const ParameterFit fs = fit_parameter(rec, pts, {"c"}, 0.0, 10.0);
    if (fs.lo <= truth && truth <= fs.hi) ++covered_shared;
    for (FitPoint& p : pts.differences) p.on_fit_beds = false;
    const ParameterFit fi = fit_parameter(rec, pts, {"c"}, 0.0, 10.0);
    if (fi.lo <= truth && truth <= fi.hi) ++covered_independent;
  }
  const double shared = static_cast<double>(covered_shared) / draws;
  const double independent = static_cast<double>(covered_independent) / draws;
  INFO("coverage: shared " << shared << ", independent " << independent);
  CHECK(shared > 0.95 - 4 * 0.0049);
  CHECK(independent < 0.95 - 4 * 0.0049);
}
