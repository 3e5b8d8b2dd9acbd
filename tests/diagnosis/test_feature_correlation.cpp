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
