// Response-surface fits against the study's published numbers (eq. 24, Table 9, Table 12),
// against independent computations (leave-one-out PRESS, partial SS by refitting without the
// term, pure error from the centre replicates), exact polynomial data, and the errors.
#include <catch2/catch.hpp>

#include "doe/data_table.h"
#include "doe/design.h"
#include "doe/response_surface.h"

#include <cmath>
#include <string>
#include <vector>

using namespace furrow::doe;

namespace {

const std::string kData = std::string(FURROW_SOURCE_DIR) + "/tests/doe/data/";

ResponseSurfaceFit rolling_fit() {
  return fit_response_surface(read_data_table(kData + "rolling_bbd_runs.tsv"),
                              "rolling_distance_mm", {}, FitOptions{});
}

const Coefficient& coef(const ResponseSurfaceFit& f, const std::string& term) {
  for (const Coefficient& c : f.coefficients)
    if (c.term == term) return c;
  FAIL("no term " << term);
  return f.coefficients.front();
}

const AnovaRow& anova(const ResponseSurfaceFit& f, const std::string& term) {
  for (const AnovaRow& r : f.anova)
    if (r.term == term) return r;
  FAIL("no ANOVA row " << term);
  return f.anova.front();
}

// |x − printed| within half a unit of the printed last digit.
bool matches_printed(double x, double printed, double last_digit) {
  return std::abs(x - printed) <= 0.5 * last_digit + 1e-12;
}

// Residual sum of squares of least squares y ~ X by an SVD (independent of the QR in the fit).
double svd_sse(const Eigen::MatrixXd& x, const Eigen::VectorXd& y) {
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(x, Eigen::ComputeThinU | Eigen::ComputeThinV);
  return (y - x * svd.solve(y)).squaredNorm();
}

}  // namespace

TEST_CASE("doe: rolling BBD: the study's eq. 24 coefficients to their printed precision", "[doe]") {
  const ResponseSurfaceFit f = rolling_fit();
  REQUIRE(f.runs == 29);
  // Coding from the data's min and max = the study's Table 3 levels.
  CHECK(f.factors[0].low == 2.0);
  CHECK(f.factors[0].high == 12.0);
  CHECK(f.factors[2].low == 0.04);
  CHECK(f.factors[2].high == 0.08);
  // Y = 246.99 − 8.26X5 − 3.04X6 − 143.27X7 − 1.93X8 + 0.28X5X6 + 0.18X5X7 − 0.85X5X8
  //     − 1.11X6X7 − 4.62X6X8 + 0.49X7X8 + 2.05X5² + 6.48X6² + 37.89X7² − 0.7289X8²
  const std::vector<std::pair<std::string, double>> eq24{
      {"intercept", 246.99},
      {"gamma_J_m2", -8.26},
      {"mu_s", -3.04},
      {"mu_r", -143.27},
      {"restitution", -1.93},
      {"gamma_J_m2*mu_s", 0.28},
      {"gamma_J_m2*mu_r", 0.18},
      {"gamma_J_m2*restitution", -0.85},
      {"mu_s*mu_r", -1.11},
      {"mu_s*restitution", -4.62},
      {"mu_r*restitution", 0.49},
      {"gamma_J_m2^2", 2.05},
      {"mu_s^2", 6.48},
      {"mu_r^2", 37.89},
  };
  for (const auto& [term, printed] : eq24) {
    INFO(term << ": fitted " << coef(f, term).coded << ", printed " << printed);
    CHECK(matches_printed(coef(f, term).coded, printed, 0.01));
  }
  CHECK(matches_printed(coef(f, "restitution^2").coded, -0.7289, 0.0001));
  CHECK(matches_printed(f.r2, 0.9947, 0.0001));
}

TEST_CASE("doe: rolling BBD: the study's Table 9 ANOVA (sums of squares, df, lack-of-fit p)",
          "[doe]") {
  const ResponseSurfaceFit f = rolling_fit();
  CHECK(matches_printed(f.model_row.ss, 2.572e5, 0.001e5));
  CHECK(f.model_row.df == 14);
  CHECK(matches_printed(f.residual.ss, 1367.43, 0.01));
  CHECK(f.residual.df == 14);
  CHECK(matches_printed(f.lack_of_fit.ss, 1219.93, 0.01));
  CHECK(f.lack_of_fit.df == 10);
  CHECK(matches_printed(f.lack_of_fit.p, 0.1301, 0.0001));
  CHECK(matches_printed(f.pure_error.ss, 147.50, 0.01));
  CHECK(f.pure_error.df == 4);
  CHECK(f.has_lack_of_fit);
  CHECK(matches_printed(anova(f, "mu_r").f, 2521.80, 0.01));
  CHECK(f.distinct_settings == 25);  // 24 edge points + the centre
}

TEST_CASE("doe: rolling BBD: pure error is the scatter of the five centre replicates", "[doe]") {
  const DataTable t = read_data_table(kData + "rolling_bbd_runs.tsv");
  std::vector<double> centre;
  for (std::size_t r = 0; r < t.rows(); ++r)
    if (t.numeric("gamma_J_m2")[r] == 7.0 && t.numeric("mu_s")[r] == 0.45 &&
        t.numeric("mu_r")[r] == 0.06 && t.numeric("restitution")[r] == 0.4)
      centre.push_back(t.numeric("rolling_distance_mm")[r]);
  REQUIRE(centre.size() == 5);
  double mean = 0.0;
  for (double y : centre) mean += y / 5.0;
  double ss = 0.0;
  for (double y : centre) ss += (y - mean) * (y - mean);
  const ResponseSurfaceFit f = rolling_fit();
  CHECK(f.pure_error.ss == Approx(ss).epsilon(1e-12));
  CHECK(f.lack_of_fit.ss == Approx(f.residual.ss - ss).epsilon(1e-12));
  CHECK(f.total.ss == Approx(f.model_row.ss + f.residual.ss).epsilon(1e-12));
}

TEST_CASE(
    "doe: partial (type III) sums of squares equal the residual-SS increase on dropping a term",
    "[doe]") {
  // Refit by an SVD without each term in turn. For this BBD the squares are not orthogonal
  // to each other (VIF 1.08), so the partial SS of the squares differ from the sequential
  // (type I) ones; the study's printed Table 9 values (model, residual, lack of fit, X7)
  // do not depend on the type — X7 is orthogonal to every other term.
  const ResponseSurfaceFit f = rolling_fit();
  const DataTable t = read_data_table(kData + "rolling_bbd_runs.tsv");
  const std::size_t n = t.rows(), p = f.terms.size();
  Eigen::MatrixXd x(n, p);
  Eigen::VectorXd y(n);
  for (std::size_t r = 0; r < n; ++r) {
    y(r) = t.numeric("rolling_distance_mm")[r];
    for (std::size_t j = 0; j < p; ++j) {
      double v = 1.0;
      for (std::size_t i = 0; i < f.factors.size(); ++i)
        v *= std::pow(f.factors[i].to_coded(t.numeric(f.factors[i].name)[r]), f.terms[j].powers[i]);
      x(r, j) = v;
    }
  }
  const double sse = svd_sse(x, y);
  CHECK(f.residual.ss == Approx(sse).epsilon(1e-10));
  for (std::size_t j = 1; j < p; ++j) {
    Eigen::MatrixXd reduced(n, p - 1);
    reduced << x.leftCols(j), x.rightCols(p - 1 - j);
    INFO(f.terms[j].name);
    CHECK(anova(f, f.terms[j].name).ss == Approx(svd_sse(reduced, y) - sse).epsilon(1e-8));
  }
  // Sequential SS of mu_r^2 (entered after everything but restitution^2) is not its partial SS.
  Eigen::MatrixXd before(n, p - 2), with(n, p - 1);
  before = x.leftCols(p - 2);
  with = x.leftCols(p - 1);
  const double sequential = svd_sse(before, y) - svd_sse(with, y);
  CHECK(std::abs(sequential - anova(f, "mu_r^2").ss) > 1.0);
}

TEST_CASE("doe: predicted R^2 from the hat matrix equals leave-one-out refits", "[doe]") {
  const ResponseSurfaceFit f = rolling_fit();
  const DataTable t = read_data_table(kData + "rolling_bbd_runs.tsv");
  const std::vector<std::string> names{"gamma_J_m2", "mu_s", "mu_r", "restitution"};
  const std::size_t n = t.rows();
  double press = 0.0;
  for (std::size_t out = 0; out < n; ++out) {
    Eigen::MatrixXd x(n - 1, 4);
    Eigen::VectorXd y(n - 1);
    std::size_t r = 0;
    for (std::size_t q = 0; q < n; ++q) {
      if (q == out) continue;
      for (std::size_t j = 0; j < 4; ++j) x(r, j) = t.numeric(names[j])[q];
      y(r) = t.numeric("rolling_distance_mm")[q];
      ++r;
    }
    const ResponseSurfaceFit loo = fit_response_surface(x, y, names, "y", FitOptions{});
    Eigen::VectorXd at(4);
    for (std::size_t j = 0; j < 4; ++j) at(j) = t.numeric(names[j])[out];
    const double e = t.numeric("rolling_distance_mm")[out] - predict_natural(loo, at);
    press += e * e;
  }
  CHECK(f.press == Approx(press).epsilon(1e-9));
  CHECK(f.r2_pred == Approx(1.0 - press / f.total.ss).epsilon(1e-9));
  CHECK(f.r2_adj == Approx(1.0 - (f.residual.ss / 14.0) / (f.total.ss / 28.0)).epsilon(1e-12));
}

TEST_CASE("doe: natural-unit coefficients equal a fit on the uncoded columns", "[doe]") {
  const ResponseSurfaceFit f = rolling_fit();
  FitOptions raw;
  raw.coded = true;  // take the natural values as they are: the fit is then in natural units
  const ResponseSurfaceFit g = fit_response_surface(read_data_table(kData + "rolling_bbd_runs.tsv"),
                                                    "rolling_distance_mm", {}, raw);
  REQUIRE(g.coefficients.size() == f.coefficients.size());
  for (std::size_t t = 0; t < f.coefficients.size(); ++t) {
    INFO(f.coefficients[t].term);
    CHECK(f.coefficients[t].natural == Approx(g.coefficients[t].coded).epsilon(1e-7).margin(1e-9));
  }
  CHECK_FALSE(g.notes.empty());  // values outside [-1, 1] under --coded are noted
  CHECK(g.r2 == Approx(f.r2).epsilon(1e-12));
}

TEST_CASE("doe: bond PB runs: the study's Table 12 main effects and p values", "[doe]") {
  FitOptions o;
  o.model = ModelOrder::Linear;
  o.coded = true;
  const ResponseSurfaceFit f =
      fit_response_surface(read_data_table(kData + "bond_pb_runs.tsv"), "compaction_kPa", {}, o);
  CHECK(f.residual.df == 7);
  // Table 12 prints effects, mean(+) − mean(−), which is twice the coded coefficient.
  CHECK(matches_printed(2.0 * coef(f, "S_n_coded").coded, 141.72, 0.01));
  CHECK(matches_printed(2.0 * coef(f, "S_t_coded").coded, 42.09, 0.01));
  CHECK(matches_printed(2.0 * coef(f, "sigma_c_coded").coded, -36.97, 0.01));
  CHECK(matches_printed(2.0 * coef(f, "tau_c_coded").coded, 87.62, 0.01));
  CHECK(matches_printed(coef(f, "S_n_coded").p, 0.0062, 0.0001));
  CHECK(matches_printed(coef(f, "sigma_c_coded").p, 0.3466, 0.0001));
  CHECK(matches_printed(coef(f, "tau_c_coded").p, 0.0481, 0.0001));
  // S_t: p = 0.28846, which rounds to 0.2885; the study prints 0.2884 (truncated). One unit
  // of the last printed digit, stated rather than hidden in a tolerance.
  CHECK(coef(f, "S_t_coded").p == Approx(0.28846).margin(0.000005));
  CHECK(std::abs(coef(f, "S_t_coded").p - 0.2884) < 0.0001);
  // The duplicated run gives one df of pure error.
  CHECK(f.pure_error.df == 1);
  CHECK(f.distinct_settings == 11);
}

TEST_CASE("doe: exact polynomial data: coefficients recovered to 1e-10", "[doe]") {
  // y = 3 + 0.5 a − 2 b + 0.25 c + 0.1 a b − 0.3 b c + 0.05 a c + 0.02 a² + 1.5 b² − 0.4 c²
  // in natural units, on a face-centred CCD decoded to a ∈ [10, 30], b ∈ [0.1, 0.9], c ∈ [−5, 5].
  Design d = central_composite(3, false);
  add_centre_points(d, 2);
  const std::vector<Factor> ranges{{"a", 10, 30}, {"b", 0.1, 0.9}, {"c", -5, 5}};
  const Eigen::MatrixXd x = decode(d.coded, ranges);
  auto truth = [](double a, double b, double c) {
    return 3 + 0.5 * a - 2 * b + 0.25 * c + 0.1 * a * b - 0.3 * b * c + 0.05 * a * c +
           0.02 * a * a + 1.5 * b * b - 0.4 * c * c;
  };
  Eigen::VectorXd y(x.rows());
  for (Eigen::Index r = 0; r < x.rows(); ++r) y(r) = truth(x(r, 0), x(r, 1), x(r, 2));
  const ResponseSurfaceFit f = fit_response_surface(x, y, {"a", "b", "c"}, "y", FitOptions{});
  const std::vector<std::pair<std::string, double>> natural{
      {"intercept", 3}, {"a", 0.5},    {"b", -2},     {"c", 0.25},  {"a*b", 0.1},
      {"a*c", 0.05},    {"b*c", -0.3}, {"a^2", 0.02}, {"b^2", 1.5}, {"c^2", -0.4}};
  for (const auto& [term, v] : natural) {
    INFO(term);
    CHECK(std::abs(coef(f, term).natural - v) <= 1e-10 * std::max(1.0, std::abs(v)));
  }
  // Coded coefficients: the same polynomial at coded points. ∂²y/∂x_b² in coded units is
  // 2 b_bb h_b², so the coded b² coefficient is 1.5 × 0.4² exactly.
  CHECK(std::abs(coef(f, "b^2").coded - 1.5 * 0.16) <= 1e-10);
  CHECK(std::abs(coef(f, "a*c").coded - 0.05 * 10 * 5) <= 1e-10);
  CHECK(f.r2 == Approx(1.0).epsilon(1e-12));
  Eigen::VectorXd at(3);
  at << 17.0, 0.33, -1.2;
  CHECK(predict_natural(f, at) == Approx(truth(17.0, 0.33, -1.2)).epsilon(1e-12));
  // The gradient in coded units against central differences of the prediction.
  Eigen::VectorXd z(3);
  z << 0.3, -0.7, 0.1;
  const Eigen::VectorXd g = gradient_coded(f, z);
  for (int i = 0; i < 3; ++i) {
    Eigen::VectorXd zp = z, zm = z;
    zp(i) += 1e-5;
    zm(i) -= 1e-5;
    CHECK(g(i) == Approx((predict_coded(f, zp) - predict_coded(f, zm)) / 2e-5).epsilon(1e-7));
  }
  CHECK(linear_coefficients(f) ==
        std::vector<double>{coef(f, "a").coded, coef(f, "b").coded, coef(f, "c").coded});
}

TEST_CASE("doe: rank-deficient models are refused, naming the aliased terms or the runs needed",
          "[doe]") {
  // A quadratic on a two-level design: every square equals the intercept.
  const Design full = full_factorial(4);
  Eigen::VectorXd y = full.coded.col(0) + 0.5 * full.coded.col(1);
  y(3) += 0.1;
  CHECK_THROWS_WITH(fit_response_surface(full.coded, y, {"A", "B", "C", "D"}, "y", FitOptions{}),
                    Catch::Contains("A^2 = intercept") && Catch::Contains("D^2 = intercept") &&
                        Catch::Contains("aliased"));
  // Too few runs for the terms.
  Design small = full_factorial(3);
  add_centre_points(small, 1);
  const Eigen::VectorXd ys = Eigen::VectorXd::LinSpaced(9, 1.0, 2.0);
  CHECK_THROWS_WITH(fit_response_surface(small.coded, ys, {"A", "B", "C"}, "y", FitOptions{}),
                    Catch::Contains("10 terms") && Catch::Contains("9 runs") &&
                        Catch::Contains("at least 10 runs"));
  // Enough rows but replicated: too few distinct settings.
  Eigen::MatrixXd rep(6, 2);
  rep << -1, -1, 1, 1, -1, -1, 1, 1, -1, -1, 1, 1;
  FitOptions lin;
  lin.model = ModelOrder::Linear;
  CHECK_THROWS_WITH(
      fit_response_surface(rep, Eigen::VectorXd::LinSpaced(6, 0, 1), {"A", "B"}, "y", lin),
      Catch::Contains("only 2 distinct factor settings"));
  // A factor that is collinear with another: B = A on every run.
  Eigen::MatrixXd col(5, 2);
  col << -1, -1, 0, 0, 1, 1, 0.5, 0.5, -0.5, -0.5;
  CHECK_THROWS_WITH(
      fit_response_surface(col, Eigen::VectorXd::LinSpaced(5, 0, 1), {"A", "B"}, "y", lin),
      Catch::Contains("B = A"));
  // A factor with a single value cannot be coded.
  Eigen::MatrixXd constant(4, 2);
  constant << 1, 5, 2, 5, 3, 5, 4, 5;
  CHECK_THROWS_WITH(fit_response_surface(constant, Eigen::VectorXd::LinSpaced(4, 0, 1),
                                         {"A", "temp_K"}, "y", lin),
                    Catch::Contains("'temp_K' has the single value 5"));
  CHECK_THROWS_WITH(parse_model_order("cubic"), Catch::Contains("linear, interaction, quadratic"));
}

TEST_CASE("doe: data tables: TSV and CSV, comments, and errors naming file, line, column, value",
          "[doe]") {
  const DataTable t = parse_data_table(
      "# a comment\n"
      "a, b ,label\n"
      "1, 2.5, x\n"
      "\n"
      "-3e2, +4, y\n",
      "runs.csv");
  REQUIRE(t.rows() == 2);
  CHECK(t.names() == std::vector<std::string>{"a", "b", "label"});
  CHECK(t.numeric("a") == std::vector<double>{1.0, -300.0});
  CHECK(t.numeric("b") == std::vector<double>{2.5, 4.0});
  CHECK(t.line_of(1) == 5);
  CHECK_THROWS_WITH(t.numeric("label"), Catch::Contains("runs.csv:3") &&
                                            Catch::Contains("column 'label'") &&
                                            Catch::Contains("'x' is not a number"));
  CHECK_THROWS_WITH(t.numeric("c"), Catch::Contains("runs.csv") &&
                                        Catch::Contains("no column 'c'") &&
                                        Catch::Contains("a, b, label"));
  CHECK_THROWS_WITH(parse_data_table("a\tb\n1\t2\n3\n", "t.tsv"),
                    Catch::Contains("t.tsv:3") && Catch::Contains("1 fields, expected 2"));
  CHECK_THROWS_WITH(parse_data_table("a\tb\n1\t\n", "t.tsv"),
                    Catch::Contains("t.tsv:2") && Catch::Contains("'b': empty cell"));
  CHECK_THROWS_WITH(parse_data_table("a\ta\n1\t2\n", "t.tsv"), Catch::Contains("appears twice"));
  CHECK_THROWS_WITH(parse_data_table("a\tb\n", "t.tsv"), Catch::Contains("no data rows"));
  const DataTable nan = parse_data_table("a\tb\n1\tnan\n2\t3\n", "n.tsv");
  CHECK_THROWS_WITH(nan.numeric("b"), Catch::Contains("n.tsv:2") && Catch::Contains("'nan'"));
  CHECK_THROWS_WITH(read_data_table("/nonexistent/x.tsv"), Catch::Contains("/nonexistent/x.tsv"));
  // Missing factor or response columns in a fit name the file.
  CHECK_THROWS_WITH(fit_response_surface(t, "zz", {}, FitOptions{}),
                    Catch::Contains("runs.csv: no column 'zz'"));
}
