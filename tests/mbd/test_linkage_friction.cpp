// Friction and damping in the depth-control linkage (PlanterModel::linkage_friction), applied
// by DART at the lower link's frame pin B, against the analytic moment balance of
// reference/parallelogram_reference.h: the static-friction threshold is the net moment about
// B, a slipping linkage accelerates at (Q − τ)/M, viscous damping decays a free vibration at
// the rate the linearised model gives, and a unit restored from a checkpointed state goes on
// bit for bit with the friction constraint active.
#include <catch2/catch.hpp>

#include "mbd/model_error.h"
#include "mbd_test_support.h"
#include "reference/parallelogram_reference.h"

#include <cmath>
#include <numbers>
#include <vector>

using namespace furrow::mbd;
using namespace furrow::mbd::test;

namespace {

// The default model released from rest with the links level (φ = 0), no spring damping (the
// reference's inertia and moment then describe the first steps exactly), on flat ground.
PlanterModel released_model(double friction_nm, double damping_nms = 0.0) {
  PlanterModel m = default_model();
  m.spring.damping = 0.0;
  m.initial_angle = 0.0;
  m.linkage_friction.coulomb_torque = friction_nm;
  m.linkage_friction.viscous = damping_nms;
  return m;
}

}  // namespace

TEST_CASE("linkage friction holds the linkage below the moment about B and lets go above it",
          "[mbd][linkage_friction]") {
  const PlanterSimSettings settings = settings_on_slope(0.0);
  const reference::ParallelogramReference ref{released_model(0.0), settings.gravity};
  // Net moment about B at φ = 0: gravity and the pre-compressed spring, both lowering.
  const double q0 = ref.Q(0.0);
  REQUIRE(q0 > 50.0);  // N·m: a real load on the friction

  SECTION("1 % above the moment: it stays put") {
    PlanterRowUnit unit(released_model(1.01 * q0), settings);
    unit.advance(0.5);
    // Sticking, the LCP holds dφ/dt at 0 up to its force mixing (CFM 1e-9 on the
    // friction row, 1e-5 on the loop closure).
    CHECK(std::abs(unit.linkage_angle()) < 1e-7);
    CHECK(unit.loop_closure_error() < 1e-6);
  }
  SECTION("1 % below it: it slips, at the acceleration (Q − τ)/M") {
    const double tau = 0.99 * q0;
    PlanterRowUnit unit(released_model(tau), settings);
    const int n = 20;  // 2 ms: φ moves ~2e-7 rad, Q changes by < 1e-4 of Q − τ
    for (int i = 0; i < n; ++i) unit.step();
    const double a = unit.linkage_rate() / (n * unit.time_step());
    const double a_ref = (q0 - tau) / ref.inertia();
    REQUIRE(a_ref > 0.5);  // rad/s²
    CHECK(a == Approx(a_ref).epsilon(1e-3));
    CHECK(unit.linkage_angle() > 0.0);  // lowering, as Q > 0 says
  }
  SECTION("without friction it accelerates at Q/M, which the friction reduces") {
    PlanterRowUnit unit(released_model(0.0), settings);
    const int n = 20;
    for (int i = 0; i < n; ++i) unit.step();
    const double a = unit.linkage_rate() / (n * unit.time_step());
    CHECK(a == Approx(q0 / ref.inertia()).epsilon(1e-3));
  }
}

TEST_CASE("linkage damping at B decays a free vibration at the linearised rate",
          "[mbd][linkage_friction]") {
  const double damping_nms = GENERATE(0.0, 2.0, 6.0);  // N·m·s/rad
  CAPTURE(damping_nms);
  PlanterModel model = default_model();
  model.spring.damping = 0.0;  // the joint's damping alone
  model.linkage_friction.viscous = damping_nms;
  const PlanterSimSettings settings = settings_on_slope(0.0);
  const Eigen::Vector3d load = -300.0 * settings.gravity.normalized();
  const reference::ParallelogramReference ref{model, settings.gravity, load};
  const double phi_eq = ref.equilibrium();
  const double m = ref.inertia(), k = ref.stiffness(phi_eq);
  const double zeta = damping_nms / (2 * std::sqrt(k * m));
  const double omega_d = std::sqrt(k / m) * std::sqrt(1 - zeta * zeta);
  model.initial_angle = phi_eq + 0.005;  // rad

  PlanterRowUnit unit(model, settings);
  unit.set_opener_wrench({load, Eigen::Vector3d::Zero(), unit.tip_position()});
  std::vector<double> peaks;
  double prev2 = 0.0, prev = unit.linkage_angle() - phi_eq;
  const double periods = 5;
  while (unit.time() < periods * 2 * std::numbers::pi / omega_d) {
    unit.step();
    const double x = unit.linkage_angle() - phi_eq;
    if (unit.steps() > 2 && prev > prev2 && prev >= x) peaks.push_back(prev);
    prev2 = prev;
    prev = x;
  }
  REQUIRE(peaks.size() >= 4);
  const double decrement = std::log(peaks.front() / peaks.back()) / double(peaks.size() - 1);
  const double decrement_ref = 2 * std::numbers::pi * zeta / std::sqrt(1 - zeta * zeta);
  if (damping_nms == 0.0) {
    CHECK(std::abs(decrement) < 1e-3);
  } else {
    REQUIRE(decrement_ref > 0.05);  // measurable against the undamped ~0
    // DART integrates joint damping implicitly: it shifts the decay by O(c dt / M) ~ 1e-3;
    // peaks picked from samples (no refinement) add ~1e-3.
    CHECK(decrement == Approx(decrement_ref).epsilon(1e-2));
  }
}

TEST_CASE("a unit restored from a state goes on bit for bit with linkage friction acting",
          "[mbd][linkage_friction][checkpoint]") {
  PlanterModel model = default_model();
  model.linkage_friction.coulomb_torque = 30.0;
  model.linkage_friction.viscous = 1.0;
  const PlanterSimSettings settings = settings_on_slope(15.0, 5.0 / 3.6);
  // A soil-like push that rises and falls, so the linkage sticks and slips in turn.
  auto push = [](PlanterRowUnit& u) {
    const double fz = 900.0 + 400.0 * std::sin(2 * std::numbers::pi * 8.0 * u.time());
    u.set_opener_wrench({{-200.0, 0.0, fz}, Eigen::Vector3d::Zero(), u.tip_position()});
  };
  PlanterRowUnit straight(model, settings);
  PlanterRowUnit first(model, settings);
  const int half = 1500;
  for (int i = 0; i < half; ++i) {
    push(straight);
    straight.step();
    push(first);
    first.step();
  }
  const PlanterRowUnitState saved = first.state();
  PlanterRowUnit resumed(model, settings);
  resumed.set_state(saved);
  double travel_min = 1e9, travel_max = -1e9;  // the linkage moved: friction was exercised
  for (int i = 0; i < half; ++i) {
    push(straight);
    straight.step();
    push(resumed);
    resumed.step();
    travel_min = std::min(travel_min, straight.linkage_angle());
    travel_max = std::max(travel_max, straight.linkage_angle());
  }
  CHECK(travel_max - travel_min > 1e-3);
  const PlanterRowUnitState a = straight.state(), b = resumed.state();
  CHECK(a.positions == b.positions);
  CHECK(a.velocities == b.velocities);
  CHECK(a.towing_force == b.towing_force);
}

TEST_CASE("negative linkage friction or damping is refused, naming the key",
          "[mbd][linkage_friction]") {
  PlanterModel model = default_model();
  model.linkage_friction.coulomb_torque = -1.0;
  try {
    validate_planter_model(model);
    FAIL("accepted a negative friction torque");
  } catch (const ModelError& e) {
    CHECK(e.key() == "planter.linkage_friction_nm");
  }
  model.linkage_friction.coulomb_torque = 0.0;
  model.linkage_friction.viscous = -0.5;
  try {
    validate_planter_model(model);
    FAIL("accepted a negative damping");
  } catch (const ModelError& e) {
    CHECK(e.key() == "planter.linkage_damping_nms");
  }
}
