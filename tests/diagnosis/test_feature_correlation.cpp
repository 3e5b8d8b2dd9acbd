// The features' bed-to-bed correlation (diagnosis/feature_correlation.h) on drawn realisations
// whose correlation is known.
#include "diagnosis/feature_correlation.h"

#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include <cmath>
#include <random>

using namespace furrow::diagnosis;
using Approx = Catch::Detail::Approx;

namespace {

// `groups` groups of `per_group` realisations of three features: a and b correlated by rho,
// c independent of both; each group shifted by its own offsets (a configuration's mean).
std::vector<std::vector<Realisation>> draw(int groups, int per_group, double rho, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<std::vector<Realisation>> out;
  for (int g = 0; g < groups; ++g) {
    const double shift = 50.0 * g;
    out.emplace_back();
    for (int k = 0; k < per_group; ++k) {
      const double u = z(rng), v = z(rng), w = z(rng);
      out.back().push_back({{"a", shift + 3.0 * u},
                            {"b", -shift + 0.5 * (rho * u + std::sqrt(1 - rho * rho) * v)},
                            {"c", 2.0 * shift + 10.0 * w}});
    }
  }
  return out;
}

// "<prefix>0" … (appended: GCC 12's -Wrestrict misfires on "lit" + std::string).
std::vector<std::string> numbered(const char* prefix, int count) {
  std::vector<std::string> out;
  for (int i = 0; i < count; ++i) {
    std::string n(prefix);
    n += std::to_string(i);
    out.push_back(n);
  }
  return out;
}

// `groups` groups of `per_group` realisations of independent unit normals over `names`.
std::vector<std::vector<Realisation>> independent(const std::vector<std::string>& names, int groups,
                                                  int per_group, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> z(0.0, 1.0);
  std::vector<std::vector<Realisation>> out(static_cast<std::size_t>(groups));
  for (auto& g : out)
    for (int k = 0; k < per_group; ++k) {
      Realisation r;
      for (const std::string& n : names) r[n] = z(rng);
      g.push_back(r);
    }
  return out;
}

double min_eigenvalue(const FeatureCorrelation& c) {
  const auto n = static_cast<Eigen::Index>(c.names.size());
  const Eigen::Map<const Eigen::MatrixXd> m(c.matrix.data(), n, n);
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(m).eigenvalues()(0);
}

}  // namespace

TEST_CASE("the estimated correlation recovers a known one, whatever the groups' means",
          "[diagnosis]") {
  // 3 groups of 100: the sample correlation's sd is about (1 − ρ²)/√300 ≈ 0.02 at ρ = 0.8 and
  // 1/√300 ≈ 0.06 at 0; the group offsets (50 and more, against unit scatter) must not enter.
  const FeatureCorrelation c = estimate_correlation(draw(3, 100, 0.8, 7), {"a", "b", "c"});
  REQUIRE(c.names.size() == 3);
  CHECK(c.degrees_of_freedom == 297);
  CHECK(c.realisations == 300);
  CHECK(c.at("a", "a") == 1.0);
  CHECK(c.at("a", "b") == c.at("b", "a"));
  CHECK(c.at("a", "b") == Approx(0.8).margin(0.1));  // winsorising at 2.5 biases it a little
  CHECK(std::abs(c.at("a", "c")) < 0.18);
  CHECK(std::abs(c.at("b", "c")) < 0.18);
  CHECK(c.at("a", "zz") == 0.0);
  // With so many realisations the shrinkage is small.
  CHECK(c.shrinkage < 0.1);
  CHECK(min_eigenvalue(c) > 0.0);
  // The same realisations with every group's offsets moved again: the same matrix.
  auto moved = draw(3, 100, 0.8, 7);
  for (auto& g : moved)
    for (Realisation& r : g) r["a"] += 1000.0 * static_cast<double>(&g - moved.data());
  const FeatureCorrelation d = estimate_correlation(moved, {"a", "b", "c"});
  for (std::size_t k = 0; k < c.matrix.size(); ++k)
    CHECK(d.matrix[k] == Approx(c.matrix[k]).margin(1e-9));
}

TEST_CASE("one wild realisation does not set the correlation of the features it moves",
          "[diagnosis]") {
  // Independent features; one realisation (a pass jammed against the end wall) 1000 sd out in
  // a and b at once. A plain product-moment correlation over these 120 would be ≈ 1.
  auto groups = draw(2, 60, 0.0, 3);
  groups[0][5]["a"] += 3000.0;
  groups[0][5]["b"] += 500.0;
  const FeatureCorrelation c = estimate_correlation(groups, {"a", "b", "c"});
  CHECK(std::abs(c.at("a", "b")) < 0.3);  // 3 sd of r at 118 degrees of freedom ≈ 0.28
}

TEST_CASE("few realisations pull the correlations toward independence", "[diagnosis]") {
  // 20 independent features, 3 groups of 6 (15 degrees of freedom): every sample correlation
  // is noise of about its own size, and the shrinkage takes nearly all of it.
  const std::vector<std::string> names = numbered("f", 20);
  const auto groups = independent(names, 3, 6, 5);
  const FeatureCorrelation c = estimate_correlation(groups, names);
  CHECK(c.degrees_of_freedom == 15);
  CHECK(c.shrinkage > 0.5);
  CHECK(min_eigenvalue(c) >= 0.01 - 1e-12);
  CHECK(c.first_mode_share < 0.2);
  // Too few degrees of freedom to estimate anything: the identity.
  const FeatureCorrelation few = estimate_correlation({{groups[0][0], groups[0][1]}}, names);
  CHECK(few.degrees_of_freedom == 1);
  CHECK(few.shrinkage == 1.0);
  CHECK(few.at("f0", "f1") == 0.0);
  CHECK(few.first_mode_share == Approx(1.0 / 20));
}

TEST_CASE("features a realisation lacks are correlated over the others that have them",
          "[diagnosis]") {
  // b is lost in every third realisation (a pass lost in one condition): its correlation
  // with a comes from the rest.
  auto groups = draw(3, 90, 0.8, 9);
  for (auto& g : groups)
    for (std::size_t k = 0; k < g.size(); k += 3) g[k].erase("b");
  const FeatureCorrelation c = estimate_correlation(groups, {"a", "b", "c"});
  CHECK(c.at("a", "b") == Approx(0.8).margin(0.1));
  CHECK(min_eigenvalue(c) > 0.0);
}

TEST_CASE("beds in pairs carry one degree of freedom each, not two", "[diagnosis]") {
  // 20 independent features in 10 groups of two (the default budget's two beds, ten times):
  // each pair's two deviations are exact opposites, so ν = 10 degrees of freedom, not 20. With
  // r ~ N(0, 1/ν), λ = Σ (1 − r²)²/ν / Σ r² ≈ 1 − 2/ν + 3/ν² = 0.83; counted as 20 rows (a first
  // version) the noise looked half as large and λ came out near 0.5.
  const std::vector<std::string> names = numbered("g", 20);
  const auto groups = independent(names, 10, 2, 17);
  const FeatureCorrelation c = estimate_correlation(groups, names);
  CHECK(c.degrees_of_freedom == 10);
  CHECK(c.shrinkage > 0.7);
}

TEST_CASE("a feature read twice is lifted to positive definite, one without scatter left alone",
          "[diagnosis]") {
  // b is a read again exactly: the sample matrix is singular, and with 300 realisations the
  // Schäfer–Strimmer λ (≈ 2/300) is below what lifts its smallest eigenvalue to 0.01, so λ is
  // raised to exactly that. d never moves: no scale, no correlation. A group of one is ignored.
  auto groups = draw(3, 100, 0.0, 21);
  for (auto& g : groups)
    for (Realisation& r : g) {
      r["b"] = r["a"];
      r["d"] = 4.0;
    }
  groups.push_back({{{"a", 1e6}, {"b", -1e6}, {"c", 0.0}, {"d", 4.0}}});
  const FeatureCorrelation c = estimate_correlation(groups, {"a", "b", "c", "d"});
  CHECK(c.degrees_of_freedom == 297);
  CHECK(c.realisations == 300);
  CHECK(c.shrinkage == Approx(0.01).margin(1e-9));  // e_min = 0: λ = 0.01 / 1
  CHECK(min_eigenvalue(c) == Approx(0.01).margin(1e-9));
  CHECK(c.at("a", "b") == Approx(0.99).margin(1e-9));
  CHECK(c.at("a", "d") == 0.0);
  CHECK(c.at("c", "d") == 0.0);
}

TEST_CASE("features of different blocks are independent by design, each block its own estimate",
          "[diagnosis]") {
  // Block 1 is block 0 read again under other names: perfectly correlated across the blocks,
  // which the blocks declare independent. So the cross entries are 0 however the data go,
  // each block's entries are those block 0 alone gives, and λ, pooled over the two blocks'
  // identical pairs, is block 0's own.
  const auto zero = draw(2, 16, 0.6, 31);
  std::vector<std::vector<Realisation>> both = zero;
  for (auto& g : both)
    for (Realisation& r : g)
      for (const char* n : {"a", "b", "c"}) {
        std::string copy(n);
        copy += "1";
        r[copy] = r.at(n);
      }
  const FeatureCorrelation alone = estimate_correlation(zero, {"a", "b", "c"});
  const FeatureCorrelation blocked =
      estimate_correlation(both, {"a", "b", "c", "a1", "b1", "c1"}, {0, 0, 0, 1, 1, 1});
  REQUIRE(alone.shrinkage < 1.0);  // something was estimated
  CHECK(blocked.block_diagonal);
  CHECK_FALSE(alone.block_diagonal);
  CHECK(blocked.shrinkage == Approx(alone.shrinkage).margin(1e-12));
  for (const char* x : {"a", "b", "c"})
    for (const char* y : {"a", "b", "c"}) {
      std::string x1(x), y1(y);
      x1 += "1";
      y1 += "1";
      CHECK(blocked.at(x, y) == Approx(alone.at(x, y)).margin(1e-12));
      CHECK(blocked.at(x1, y1) == Approx(alone.at(x, y)).margin(1e-12));
      CHECK(blocked.at(x, y1) == 0.0);
    }
  // Unblocked, the copies are read as the same feature: correlated near 1 across.
  const FeatureCorrelation pooled = estimate_correlation(both, {"a", "b", "c", "a1", "b1", "c1"});
  CHECK(pooled.at("a", "a1") > 0.9);
  CHECK_THROWS_WITH(estimate_correlation(both, {"a", "b"}, {0}),
                    Catch::Contains("1 block indices for 2 features"));
}

TEST_CASE("conditions independent by design: the blocks estimate their correlation better",
          "[diagnosis]") {
  // Three conditions of 12 features each, equicorrelated at 0.5 within a condition and
  // independent across (each condition's beds its own), from 2 groups of 16 (the harness'
  // passes and beds). Estimated over every pair, the ~2/3 of pairs across conditions are noise
  // alone and pull λ toward 1, and the correlations within with it; held at 0, λ comes from
  // the pairs within. Over 40 draws the blocks' summed squared error of the within entries
  // is the smaller, and so is their mean λ.
  const int conditions = 3, per = 12, draws = 40;
  std::vector<std::string> names;
  std::vector<int> blocks;
  for (int c = 0; c < conditions; ++c)
    for (int i = 0; i < per; ++i) {
      std::string n("c");
      n += std::to_string(c);
      n += "f";
      n += std::to_string(i);
      names.push_back(n);
      blocks.push_back(c);
    }
  double err_pooled = 0.0, err_blocked = 0.0, lambda_pooled = 0.0, lambda_blocked = 0.0;
  double cross_pooled = 0.0;
  for (int k = 0; k < draws; ++k) {
    std::mt19937 rng(500 + static_cast<unsigned>(k));
    std::normal_distribution<double> z(0.0, 1.0);
    std::vector<std::vector<Realisation>> groups(2);
    for (auto& g : groups)
      for (int r = 0; r < 16; ++r) {
        Realisation x;
        for (int c = 0; c < conditions; ++c) {
          const double common = z(rng);  // the condition's bed offset
          for (int i = 0; i < per; ++i)
            x[names[static_cast<std::size_t>(c * per + i)]] =
                std::sqrt(0.5) * common + std::sqrt(0.5) * z(rng);
        }
        g.push_back(x);
      }
    const FeatureCorrelation p = estimate_correlation(groups, names);
    const FeatureCorrelation b = estimate_correlation(groups, names, blocks);
    lambda_pooled += p.shrinkage / draws;
    lambda_blocked += b.shrinkage / draws;
    for (std::size_t i = 0; i < names.size(); ++i)
      for (std::size_t j = i + 1; j < names.size(); ++j) {
        if (blocks[i] == blocks[j]) {
          const double ep = p.at(names[i], names[j]) - 0.5, eb = b.at(names[i], names[j]) - 0.5;
          err_pooled += ep * ep;
          err_blocked += eb * eb;
        } else {
          CHECK(b.at(names[i], names[j]) == 0.0);
          cross_pooled += std::abs(p.at(names[i], names[j]));
        }
      }
  }
  INFO("λ " << lambda_pooled << " pooled, " << lambda_blocked << " blocked; within-condition "
            << "squared error " << err_pooled << " pooled, " << err_blocked << " blocked");
  CHECK(lambda_blocked < lambda_pooled);
  CHECK(err_blocked < err_pooled);
  CHECK(cross_pooled > 0.0);  // pooled, chance correlations across conditions remain
}
