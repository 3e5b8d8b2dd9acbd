// Optimisation of fitted surfaces: analytic optima (interior and on the bounds), target
// level sets (not unique; the nearest-to-centre pick checked against the analytic nearest
// point and the KKT condition), unreachable targets, and the desirability function.
#include <catch2/catch.hpp>

#include "doe/data_table.h"
#include "doe/design.h"
#include "doe/optimise.h"
#include "doe/response_surface.h"

#include <cmath>
#include <functional>
#include <string>

using namespace furrow::doe;

namespace {

const std::string kData = std::string(FURROW_SOURCE_DIR) + "/tests/doe/data/";

// An exact fit of y = f(coded x) on a 3^2 grid (or a 2^2 grid for a linear model).
ResponseSurfaceFit exact_fit(const std::function<double(double, double)>& f, ModelOrder order) {
  Eigen::MatrixXd x(9, 2);
  Eigen::VectorXd y(9);
  int r = 0;
  for (double a : {-1.0, 0.0, 1.0})
    for (double b : {-1.0, 0.0, 1.0}) {
      x(r, 0) = a;
      x(r, 1) = b;
      y(r) = f(a, b);
      ++r;
    }
  FitOptions o;
  o.model = order;
  o.coded = true;
  return fit_response_surface(x, y, {"x1", "x2"}, "y", o);
}

}  // namespace

TEST_CASE("doe: a concave quadratic's interior maximum is found, unique", "[doe]") {
  // y = 10 − (x1 − 0.3)² − 2 (x2 + 0.4)² + 0.5 (x1 − 0.3)(x2 + 0.4): negative definite, its
  // maximum 10 at (0.3, −0.4), inside the box.
  const auto f = [](double a, double b) {
    const double u = a - 0.3, v = b + 0.4;
    return 10.0 - u * u - 2.0 * v * v + 0.5 * u * v;
  };
  const ResponseSurfaceFit fit = exact_fit(f, ModelOrder::Quadratic);
  OptimiseOptions o;
  o.goal = Goal::Maximise;
  const OptimiseResult r = optimise(fit, o);
  CHECK(r.unique);
  CHECK(r.best.coded[0] == Approx(0.3).margin(1e-6));
  CHECK(r.best.coded[1] == Approx(-0.4).margin(1e-6));
  CHECK(r.best.predicted == Approx(10.0).epsilon(1e-10));
  CHECK(r.reachable_max == Approx(10.0).epsilon(1e-10));
  CHECK(r.best.desirability == 1.0);  // above the largest observed value
  CHECK(r.alternatives.empty());
  // A target equal to the maximum value is reached at that one point only.
  OptimiseOptions at_max;
  at_max.target = 10.0;
  const OptimiseResult t = optimise(fit, at_max);
  CHECK(t.reached);
  CHECK(t.unique);
  CHECK(t.best.coded[0] == Approx(0.3).margin(1e-6));
  CHECK(t.best.coded[1] == Approx(-0.4).margin(1e-6));
  CHECK(t.note.find("outside the range") == std::string::npos);
  // The same surface's minimum in the box is on the boundary; check it against a fine grid.
  o.goal = Goal::Minimise;
  const OptimiseResult m = optimise(fit, o);
  double grid_min = 1e300;
  for (int i = 0; i <= 400; ++i)
    for (int j = 0; j <= 400; ++j) grid_min = std::min(grid_min, f(-1 + i / 200.0, -1 + j / 200.0));
  CHECK(m.best.predicted <= grid_min + 1e-9);
  CHECK(m.best.predicted >= grid_min - 1e-3);
}

TEST_CASE("doe: a minimum outside the box lands on the nearest face (KKT)", "[doe]") {
  // y = (x1 − 2)² + x2²: the box minimum is (1, 0), y = 1.
  const ResponseSurfaceFit fit = exact_fit(
      [](double a, double b) { return (a - 2) * (a - 2) + b * b; }, ModelOrder::Quadratic);
  OptimiseOptions o;
  o.goal = Goal::Minimise;
  const OptimiseResult r = optimise(fit, o);
  CHECK(r.unique);
  CHECK(r.best.coded[0] == Approx(1.0).margin(1e-9));
  CHECK(r.best.coded[1] == Approx(0.0).margin(1e-6));
  CHECK(r.best.predicted == Approx(1.0).margin(1e-9));
}

TEST_CASE("doe: a target on a level line is not unique: the point nearest the centre is picked",
          "[doe]") {
  const ResponseSurfaceFit fit =
      exact_fit([](double a, double b) { return a + b; }, ModelOrder::Linear);
  OptimiseOptions o;
  o.goal = Goal::Target;
  o.target = 0.0;
  const OptimiseResult r0 = optimise(fit, o);
  CHECK_FALSE(r0.unique);
  CHECK(r0.reached);
  CHECK(r0.solution_dimension == 1);
  CHECK(r0.note.find("1-dimensional") != std::string::npos);
  CHECK(r0.pick_rule.find("nearest the design centre") != std::string::npos);
  CHECK(std::abs(r0.best.coded[0]) < 1e-6);  // the centre itself lies on x1 + x2 = 0
  CHECK(std::abs(r0.best.coded[1]) < 1e-6);

  // Target 1: the nearest point of the line x1 + x2 = 1 to the origin is (0.5, 0.5).
  o.target = 1.0;
  const OptimiseResult r = optimise(fit, o);
  CHECK_FALSE(r.unique);
  CHECK(r.best.coded[0] == Approx(0.5).margin(1e-5));
  CHECK(r.best.coded[1] == Approx(0.5).margin(1e-5));
  CHECK(r.best.desirability == Approx(1.0).margin(1e-6));
  REQUIRE(r.alternatives.size() >= 2);
  for (const OptimumPoint& p : r.alternatives) {
    CHECK(p.coded[0] + p.coded[1] == Approx(1.0).margin(1e-5));  // on the line
    CHECK(std::abs(p.coded[0]) <= 1.0);
    CHECK(std::abs(p.coded[1]) <= 1.0);
    CHECK(std::hypot(p.coded[0], p.coded[1]) >= std::hypot(0.5, 0.5) - 1e-6);
  }

  // Target 2 is reached at the corner (1, 1) only: unique.
  o.target = 2.0;
  const OptimiseResult corner = optimise(fit, o);
  CHECK(corner.unique);
  CHECK(corner.best.coded[0] == Approx(1.0).margin(1e-6));
  CHECK(corner.best.coded[1] == Approx(1.0).margin(1e-6));
}

TEST_CASE("doe: a target outside the reachable range gives the closest achievable, with a note",
          "[doe]") {
  const ResponseSurfaceFit fit =
      exact_fit([](double a, double b) { return a + b; }, ModelOrder::Linear);
  OptimiseOptions o;
  o.target = 3.0;
  const OptimiseResult r = optimise(fit, o);
  CHECK_FALSE(r.reached);
  CHECK(r.unique);
  CHECK(r.best.predicted == Approx(2.0).margin(1e-9));
  CHECK(r.best.coded[0] == Approx(1.0).margin(1e-9));
  CHECK(r.note.find("outside the range") != std::string::npos);
  CHECK(r.reachable_min == Approx(-2.0).margin(1e-9));
  // Desirability of the target form with L = −2 (observed min), T = U = 3: (2 + 2) / (3 + 2).
  CHECK(r.best.desirability == Approx(0.8).margin(1e-9));
  o.target = -5.0;
  CHECK(optimise(fit, o).best.predicted == Approx(-2.0).margin(1e-9));
}

TEST_CASE("doe: a maximum along a whole edge is reported as a set", "[doe]") {
  // y = x1 (x2 has no effect): every point of the edge x1 = 1 is a maximum.
  const ResponseSurfaceFit fit = exact_fit([](double a, double) { return a; }, ModelOrder::Linear);
  OptimiseOptions o;
  o.goal = Goal::Maximise;
  const OptimiseResult r = optimise(fit, o);
  CHECK_FALSE(r.unique);
  CHECK(r.solution_dimension == 1);
  CHECK(r.best.coded[0] == Approx(1.0).margin(1e-9));
  CHECK(r.best.coded[1] == Approx(0.0).margin(1e-4));  // nearest the centre on the edge
}

TEST_CASE(
    "doe: rolling BBD to the measured 197.97 mm: a 3-dimensional set — the pick satisfies KKT",
    "[doe]") {
  const ResponseSurfaceFit fit = fit_response_surface(
      read_data_table(kData + "rolling_bbd_runs.tsv"), "rolling_distance_mm", {}, FitOptions{});
  OptimiseOptions o;
  o.target = 197.97;
  const OptimiseResult r = optimise(fit, o);
  CHECK(r.reached);
  CHECK_FALSE(r.unique);
  CHECK(r.solution_dimension == 3);
  CHECK(r.note.find("3-dimensional") != std::string::npos);
  CHECK(r.best.predicted == Approx(197.97).margin(r.tolerance));
  // Nearest point of the level set to the centre: x parallel to the gradient of y there.
  const Eigen::VectorXd x = Eigen::Map<const Eigen::VectorXd>(r.best.coded.data(), 4);
  const Eigen::VectorXd g = gradient_coded(fit, x);
  CHECK(std::abs(x.dot(g)) / (x.norm() * g.norm()) == Approx(1.0).margin(1e-6));
  for (const OptimumPoint& p : r.alternatives) {
    CHECK(p.predicted == Approx(197.97).margin(r.tolerance));
    CHECK(Eigen::Map<const Eigen::VectorXd>(p.coded.data(), 4).norm() >= x.norm() - 1e-9);
  }
  // Natural units decode with the data's coding.
  CHECK(r.best.natural[2] == Approx(0.06 + 0.02 * r.best.coded[2]).epsilon(1e-12));
  // Deterministic for a seed.
  const OptimiseResult again = optimise(fit, o);
  CHECK(again.best.coded == r.best.coded);
}

TEST_CASE("doe: Derringer-Suich desirability", "[doe]") {
  // Target T = 4 between L = 0 and U = 10, weight 1 and 2.
  CHECK(desirability(2.0, Goal::Target, 4.0, 0.0, 10.0, 1.0) == Approx(0.5));
  CHECK(desirability(7.0, Goal::Target, 4.0, 0.0, 10.0, 1.0) == Approx(0.5));
  CHECK(desirability(7.0, Goal::Target, 4.0, 0.0, 10.0, 2.0) == Approx(0.25));
  CHECK(desirability(4.0, Goal::Target, 4.0, 0.0, 10.0, 1.0) == 1.0);
  CHECK(desirability(11.0, Goal::Target, 4.0, 0.0, 10.0, 1.0) == 0.0);
  CHECK(desirability(2.5, Goal::Maximise, 0.0, 0.0, 10.0, 1.0) == Approx(0.25));
  CHECK(desirability(12.0, Goal::Maximise, 0.0, 0.0, 10.0, 1.0) == 1.0);
  CHECK(desirability(-1.0, Goal::Maximise, 0.0, 0.0, 10.0, 1.0) == 0.0);
  CHECK(desirability(2.5, Goal::Minimise, 0.0, 0.0, 10.0, 1.0) == Approx(0.75));
  CHECK(desirability(-3.0, Goal::Minimise, 0.0, 0.0, 10.0, 1.0) == 1.0);
}
