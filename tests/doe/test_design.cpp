// Designs: the structure each textbook construction promises (orthogonality, balance,
// defining relations, run counts, the BBD's pair blocks, the CCD's rotatability moments),
// the run order's reproducibility, decoding and the steepest-ascent path.
#include <catch2/catch.hpp>

#include "doe/data_table.h"
#include "doe/design.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <set>
#include <string>
#include <vector>

using namespace furrow::doe;

namespace {

const std::string kData = std::string(FURROW_SOURCE_DIR) + "/tests/doe/data/";

std::vector<int> row_of(const Eigen::MatrixXd& m, Eigen::Index r) {
  std::vector<int> v;
  for (Eigen::Index j = 0; j < m.cols(); ++j) v.push_back(static_cast<int>(std::lround(m(r, j))));
  return v;
}

bool is_permutation_of_rows(const std::vector<std::size_t>& order, std::size_t n) {
  std::vector<std::size_t> sorted = order;
  std::sort(sorted.begin(), sorted.end());
  for (std::size_t i = 0; i < n; ++i)
    if (sorted.size() != n || sorted[i] != i) return false;
  return true;
}

}  // namespace

TEST_CASE("doe: Plackett-Burman 12 is orthogonal and balanced: X^T X = 12 I over its 11 columns",
          "[doe]") {
  const Design d = plackett_burman(11, 12);
  REQUIRE(d.runs() == 12);
  REQUIRE(d.factors() == 11);
  const Eigen::MatrixXd xtx = d.coded.transpose() * d.coded;
  CHECK((xtx - 12.0 * Eigen::MatrixXd::Identity(11, 11)).cwiseAbs().maxCoeff() == 0.0);
  for (Eigen::Index j = 0; j < 11; ++j) CHECK(d.coded.col(j).sum() == 0.0);  // 6 + and 6 −
  CHECK(d.coded.cwiseAbs().minCoeff() == 1.0);
  // Fewer factors: the first columns of the same matrix.
  const Design d5 = plackett_burman(5, 12);
  CHECK(d5.coded == d.coded.leftCols(5));
  // Default size: the smallest N above the factor count.
  CHECK(plackett_burman(11).runs() == 12);
  CHECK(plackett_burman(12).runs() == 16);
}

TEST_CASE("doe: every Plackett-Burman size built (8 ... 96) is an orthogonal, balanced matrix",
          "[doe]") {
  const std::vector<int> sizes = plackett_burman_sizes(96);
  CHECK(sizes == std::vector<int>{8, 12, 16, 20, 24, 32, 40, 48, 64, 80, 96});
  for (int n : sizes) {
    INFO("N = " << n);
    const Design d = plackett_burman(n - 1, n);
    const Eigen::MatrixXd xtx = d.coded.transpose() * d.coded;
    CHECK((xtx - n * Eigen::MatrixXd::Identity(n - 1, n - 1)).cwiseAbs().maxCoeff() == 0.0);
    CHECK(d.coded.colwise().sum().cwiseAbs().maxCoeff() == 0.0);
  }
  CHECK_THROWS_WITH(plackett_burman(5, 28), Catch::Contains("--runs 28"));
  CHECK_THROWS_WITH(plackett_burman(12, 12), Catch::Contains("at most 11 factors"));
}

TEST_CASE("doe: the study's bond screening runs (Table 11) are 4 columns of the textbook PB 12",
          "[doe]") {
  // The study calls its design "not a textbook PB matrix" because two runs are identical.
  // In fact its 12 rows are, in a shuffled run order, exactly the first four columns of the
  // 12-run Plackett-Burman matrix, and every 4-column projection of that matrix repeats one
  // run (11 distinct rows): the duplicate is a property of PB 12, not an error.
  const DataTable t = read_data_table(kData + "bond_pb_runs.tsv");
  std::multiset<std::vector<int>> study;
  for (std::size_t r = 0; r < t.rows(); ++r) {
    std::vector<int> v;
    for (const char* c : {"S_n_coded", "S_t_coded", "sigma_c_coded", "tau_c_coded"})
      v.push_back(static_cast<int>(t.numeric(c)[r]));
    study.insert(v);
  }
  const Design pb = plackett_burman(4, 12);
  std::multiset<std::vector<int>> ours;
  for (Eigen::Index r = 0; r < 12; ++r) ours.insert(row_of(pb.coded, r));
  CHECK(ours == study);

  const Design full = plackett_burman(11, 12);
  std::set<std::size_t> distinct_counts;
  for (int a = 0; a < 11; ++a)
    for (int b = a + 1; b < 11; ++b)
      for (int c = b + 1; c < 11; ++c)
        for (int e = c + 1; e < 11; ++e) {
          std::set<std::vector<int>> rows;
          for (Eigen::Index r = 0; r < 12; ++r)
            rows.insert({static_cast<int>(full.coded(r, a)), static_cast<int>(full.coded(r, b)),
                         static_cast<int>(full.coded(r, c)), static_cast<int>(full.coded(r, e))});
          distinct_counts.insert(rows.size());
        }
  CHECK(distinct_counts == std::set<std::size_t>{11});
}

TEST_CASE("doe: full factorial: 2^k distinct corners in Yates order", "[doe]") {
  const Design d = full_factorial(4);
  REQUIRE(d.runs() == 16);
  std::set<std::vector<int>> rows;
  for (Eigen::Index r = 0; r < 16; ++r) {
    rows.insert(row_of(d.coded, r));
    for (Eigen::Index j = 0; j < 4; ++j)  // A alternates fastest, D slowest
      CHECK(d.coded(r, j) == (((r >> j) & 1) != 0 ? 1.0 : -1.0));
  }
  CHECK(rows.size() == 16);
  CHECK(d.letters == std::vector<std::string>{"A", "B", "C", "D"});
  CHECK(factor_letter(8) == "J");  // no I
}

TEST_CASE("doe: fractional factorial: every run satisfies the defining relation", "[doe]") {
  const Design d = fractional_factorial(6, {"E=ABC", "f = -bcd"});
  REQUIRE(d.runs() == 16);
  CHECK(d.generators == std::vector<std::string>{"E=ABC", "F=-BCD"});
  // I = ABCE = −BCDF = −ADEF (the product of the two words), shortest first.
  CHECK(d.defining_relation == std::vector<std::string>{"ABCE", "-ADEF", "-BCDF"});
  CHECK(d.resolution == 4);
  for (Eigen::Index r = 0; r < 16; ++r) {
    const auto x = [&](int j) { return d.coded(r, j); };
    CHECK(x(0) * x(1) * x(2) * x(4) == 1.0);
    CHECK(x(1) * x(2) * x(3) * x(5) == -1.0);
    CHECK(x(0) * x(3) * x(4) * x(5) == -1.0);
  }
  // Main effects stay orthogonal and balanced.
  const Eigen::MatrixXd xtx = d.coded.transpose() * d.coded;
  CHECK((xtx - 16.0 * Eigen::MatrixXd::Identity(6, 6)).cwiseAbs().maxCoeff() == 0.0);

  const Design half = fractional_factorial(5, {"E=ABCD"});
  CHECK(half.resolution == 5);
  for (Eigen::Index r = 0; r < half.coded.rows(); ++r) CHECK(half.coded.row(r).prod() == 1.0);
}

TEST_CASE("doe: fractional factorial generators are checked and the errors name them", "[doe]") {
  CHECK_THROWS_WITH(fractional_factorial(5, {"E=ABX"}),
                    Catch::Contains("'E=ABX'") && Catch::Contains("'X' is not a base factor"));
  CHECK_THROWS_WITH(fractional_factorial(5, {"EABCD"}), Catch::Contains("'EABCD'"));
  CHECK_THROWS_WITH(fractional_factorial(5, {"C=ABD"}),
                    Catch::Contains("'C' is not one of the generated factors"));
  CHECK_THROWS_WITH(fractional_factorial(5, {"E=A"}), Catch::Contains("copy of a main effect"));
  CHECK_THROWS_WITH(fractional_factorial(5, {"E=AAB"}), Catch::Contains("repeated"));
  CHECK_THROWS_WITH(fractional_factorial(6, {"E=ABC", "E=ABD"}),
                    Catch::Contains("generated twice"));
  // E = ABC and F = ABC make E and F the same column: word EF, resolution II.
  CHECK_THROWS_WITH(fractional_factorial(6, {"E=ABC", "F=ABC"}),
                    Catch::Contains("EF") && Catch::Contains("resolution II"));
  CHECK_THROWS_WITH(fractional_factorial(5, {}), Catch::Contains("--generators"));
  CHECK(split_generators("D=ABC, E=ABD") == std::vector<std::string>{"D=ABC", " E=ABD"});
  CHECK(split_generators("").empty());
}

TEST_CASE("doe: central composite designs: run counts, alpha, rotatability moments", "[doe]") {
  for (bool rotatable : {false, true}) {
    Design d = central_composite(3, rotatable);
    add_centre_points(d, 6);
    REQUIRE(d.runs() == 8 + 6 + 6);
    const auto count = [&](PointType t) {
      return std::count(d.point_types.begin(), d.point_types.end(), t);
    };
    CHECK(count(PointType::Factorial) == 8);
    CHECK(count(PointType::Axial) == 6);
    CHECK(count(PointType::Centre) == 6);
    const double alpha = rotatable ? std::pow(8.0, 0.25) : 1.0;
    CHECK(d.alpha == Approx(alpha).epsilon(1e-15));
    for (Eigen::Index r = 8; r < 14; ++r) {
      CHECK(d.coded.row(r).cwiseAbs().maxCoeff() == Approx(alpha).epsilon(1e-15));
      CHECK((d.coded.row(r).array() != 0.0).count() == 1);
    }
    // Box & Hunter's rotatability condition for a second-order design: Σ x_i⁴ = 3 Σ x_i² x_j².
    const double iiii = d.coded.col(0).array().pow(4).sum();
    const double iijj = (d.coded.col(0).array().square() * d.coded.col(1).array().square()).sum();
    if (rotatable)
      CHECK(iiii == Approx(3.0 * iijj).epsilon(1e-12));
    else
      CHECK(iiii != Approx(3.0 * iijj));
  }
  CHECK(central_composite(2, true).alpha == Approx(std::sqrt(2.0)));
}

TEST_CASE("doe: Box-Behnken 4 factors + 5 centre points: 29 runs, each pair once at (+-1, +-1)",
          "[doe]") {
  Design d = box_behnken(4);
  add_centre_points(d, 5);
  REQUIRE(d.runs() == 29);
  std::map<std::pair<int, int>, std::set<std::pair<int, int>>> pairs;
  int edge = 0, centre = 0;
  for (Eigen::Index r = 0; r < 29; ++r) {
    std::vector<int> nonzero;
    for (int j = 0; j < 4; ++j)
      if (d.coded(r, j) != 0.0) nonzero.push_back(j);
    if (nonzero.empty()) {
      ++centre;
      CHECK(d.point_types[static_cast<std::size_t>(r)] == PointType::Centre);
      continue;
    }
    ++edge;
    CHECK(d.point_types[static_cast<std::size_t>(r)] == PointType::Edge);
    REQUIRE(nonzero.size() == 2);
    const int a = nonzero[0], b = nonzero[1];
    CHECK(std::abs(d.coded(r, a)) == 1.0);
    CHECK(std::abs(d.coded(r, b)) == 1.0);
    const auto inserted =
        pairs[{a, b}].insert({static_cast<int>(d.coded(r, a)), static_cast<int>(d.coded(r, b))});
    CHECK(inserted.second);  // no (±1, ±1) combination twice
  }
  CHECK(edge == 24);
  CHECK(centre == 5);
  CHECK(pairs.size() == 6);  // C(4, 2): every pair
  for (const auto& [pair, combos] : pairs) CHECK(combos.size() == 4);

  CHECK(box_behnken(3).runs() == 12);
  CHECK(box_behnken(5).runs() == 40);
  CHECK_THROWS_WITH(box_behnken(6), Catch::Contains("--factors 6"));
}

TEST_CASE("doe: the randomised run order is a permutation, reproducible for a seed", "[doe]") {
  DesignSpec spec;
  spec.type = DesignType::BoxBehnken;
  spec.factors = 4;
  spec.centre_points = 5;
  spec.seed = 42;
  const Design a = make_design(spec);
  const Design b = make_design(spec);
  spec.seed = 43;
  const Design c = make_design(spec);
  spec.randomise = false;
  const Design standard = make_design(spec);
  CHECK(is_permutation_of_rows(a.run_order, 29));
  CHECK(is_permutation_of_rows(c.run_order, 29));
  CHECK(a.run_order == b.run_order);
  CHECK(a.run_order != c.run_order);
  CHECK(a.coded == standard.coded);  // the design itself does not move
  std::vector<std::size_t> identity(29);
  for (std::size_t i = 0; i < 29; ++i) identity[i] = i;
  CHECK(standard.run_order == identity);
  CHECK(a.run_order != identity);
  // Portability rests on the engine, which the standard fixes bit for bit ([rand.predef]:
  // the 10000th output of a default-constructed mt19937_64).
  std::mt19937_64 engine;
  engine.discard(9999);
  CHECK(engine() == 9981545732273789042ULL);
}

TEST_CASE("doe: decoding maps -1, 0, +1 to low, centre, high", "[doe]") {
  const std::vector<Factor> f{{"gamma_J_m2", 2.0, 12.0}, {"mu_r", 0.04, 0.08}};
  Eigen::MatrixXd coded(3, 2);
  coded << -1, 1, 0, 0, 1, -1;
  const Eigen::MatrixXd nat = decode(coded, f);
  CHECK(nat(0, 0) == 2.0);
  CHECK(nat(1, 0) == 7.0);
  CHECK(nat(2, 0) == 12.0);
  CHECK(nat(0, 1) == Approx(0.08));
  CHECK(nat(1, 1) == Approx(0.06));
  CHECK(encode(0.07, f[1]) == Approx(0.5));
  CHECK_THROWS_WITH(decode(coded, {f[0]}), Catch::Contains("2 factors but 1 ranges"));
  CHECK_THROWS_AS(decode(coded, {f[0], {"bad", 1.0, 1.0}}), DesignError);
}

TEST_CASE("doe: steepest path moves along the coefficients, the lead factor by the step", "[doe]") {
  const std::vector<double> b{2.0, -1.0, 0.5};
  const std::vector<Factor> f{{"a", 0.0, 10.0}, {"b", -1.0, 1.0}, {"c", 100.0, 200.0}};
  const auto up = steepest_path(b, f, 0.5, 4, true);
  const auto down = steepest_path(b, f, 0.5, 4, false);
  REQUIRE(up.size() == 5);
  for (std::size_t m = 0; m < up.size(); ++m) {
    // The lead factor (largest |b|: a) moves m × step; the others in proportion b_i / b_a.
    CHECK(up[m].coded[0] == Approx(0.5 * static_cast<double>(m)));
    for (std::size_t i = 0; i < 3; ++i) {
      CHECK(up[m].coded[i] == Approx(up[m].coded[0] * b[i] / b[0]));
      CHECK(down[m].coded[i] == Approx(-up[m].coded[i]));
      CHECK(up[m].natural[i] == Approx(decode(up[m].coded[i], f[i])));
    }
  }
  CHECK(up[2].natural[0] == Approx(10.0));  // coded 1 → high
  CHECK_THROWS_AS(steepest_path({0.0, 0.0, 0.0}, f, 0.5, 4, true), DesignError);
  CHECK_THROWS_AS(steepest_path(b, f, -1.0, 4, true), DesignError);
}

TEST_CASE("doe: design types parse from their short names — unknown names list the allowed",
          "[doe]") {
  for (const char* n : {"pb", "full", "fractional", "ccf", "ccd", "bbd"})
    CHECK(to_string(parse_design_type(n)) == n);
  CHECK_THROWS_WITH(parse_design_type("taguchi"),
                    Catch::Contains("'taguchi'") && Catch::Contains("pb, full, fractional"));
  DesignSpec spec;
  spec.type = DesignType::FullFactorial;
  spec.factors = 3;
  spec.runs = 12;
  CHECK_THROWS_WITH(make_design(spec), Catch::Contains("--runs applies to Plackett-Burman"));
}
