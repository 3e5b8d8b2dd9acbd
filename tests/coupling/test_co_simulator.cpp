// The co-simulation scheme (coupling/co_simulator.h) checked against a monolithic run of
// the same machine and a known spring–damper soil, and the DEM soil side checked for the
// wrench it hands back: the impulse-average of the contact forces over the interval, equal
// to the momentum the particles received from the opener.
#include <catch2/catch.hpp>

#include "coupling/co_simulator.h"
#include "coupling/dem_soil.h"
#include "coupling/opener_path.h"
#include "coupling/spring_damper_soil.h"
#include "dem/dem_test_support.h"
#include "dem/time_step.h"
#include "mbd/mbd_test_support.h"
#include "scenarios/material_set.h"
#include "scenarios/mesh_generators.h"
#include "scenarios/settle_config.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <vector>

using namespace furrow;
using furrow::mbd::test::kDeg;

TEST_CASE("opener path: ends, end velocities and a straight line", "[coupling]") {
  coupling::OpenerPath p;
  p.duration = 1e-4;
  p.start.position = {0.1, 0.0, -0.02};
  p.start_twist.linear = {1.4, 0.0, -0.3};
  p.end.position = {0.10014, 0.0, -0.02004};
  p.end_twist.linear = {1.38, 0.01, -0.5};
  p.end.orientation = Eigen::Quaterniond(Eigen::AngleAxisd(2e-5, Eigen::Vector3d::UnitY()));
  mbd::Pose x;
  mbd::Twist v;
  p.at(0.0, x, v);
  CHECK((x.position - p.start.position).norm() < 1e-15);
  CHECK((v.linear - p.start_twist.linear).norm() < 1e-12);
  p.at(p.duration, x, v);
  CHECK((x.position - p.end.position).norm() < 1e-15);
  CHECK((v.linear - p.end_twist.linear).norm() < 1e-12);
  CHECK(x.orientation.angularDistance(p.end.orientation) < 1e-12);
  CHECK(v.angular.y() == Approx(2e-5 / 1e-4).epsilon(1e-9));
  // The twist is the derivative of the pose (central difference).
  const double tau = 0.37e-4, h = 1e-9;
  mbd::Pose a, b;
  mbd::Twist va, vb;
  p.at(tau - h, a, va);
  p.at(tau + h, b, vb);
  p.at(tau, x, v);
  CHECK(((b.position - a.position) / (2 * h) - v.linear).norm() < 1e-5);
  // Constant velocity: the curve is the straight line.
  coupling::OpenerPath line;
  line.duration = 2e-4;
  line.start_twist.linear = line.end_twist.linear = {1.0, 0.0, -0.5};
  line.end.position = line.duration * line.start_twist.linear;
  line.at(0.5e-4, x, v);
  CHECK((x.position - 0.5e-4 * line.start_twist.linear).norm() < 1e-18);
}

TEST_CASE("wrench accumulator: impulse average and moments moved to one point", "[coupling]") {
  const Eigen::Vector3d ref(1.0, 0.0, 0.0);
  coupling::WrenchAccumulator acc(ref);
  // Two substeps of different length, each force at its own point.
  acc.add(1e-5, {0, 0, 10}, {0, 1, 0}, {0, 0, 0}, {1, 0, 0}, {0, 0, 0});
  acc.add(3e-5, {0, 0, 30}, {0, 0, 0}, {2, 0, 0}, {1, 0, -1}, {0, 0, 0});
  const coupling::IntervalWrench r = acc.result();
  CHECK(r.duration == Approx(4e-5));
  CHECK(r.substeps == 2);
  CHECK(r.mean.force.z() == Approx((10 * 1e-5 + 30 * 3e-5) / 4e-5));
  // (p − ref) × F: (−1,0,0)×(0,0,10) = (0,10,0); (1,0,0)×(0,0,30) = (0,−30,0).
  CHECK(r.mean.torque.y() == Approx(((1 + 10) * 1e-5 + (-30) * 3e-5) / 4e-5));
  CHECK(r.work == Approx(3e-5 * (-30)));  // only the second point moves along F
  CHECK((r.mean.reference_point - ref).norm() == 0.0);
}

namespace {

struct Trajectory {
  std::vector<double> depth;  // m, tip depth after each step
  double soil_work = 0.0;     // J
  double coupling_error = 0.0;
};

mbd::PlanterSimSettings machine_settings(double dt) {
  mbd::PlanterSimSettings s = mbd::test::settings_on_slope(15.0, 5.0 / 3.6, dt);
  return s;
}

mbd::PlanterModel machine_model() {
  mbd::PlanterModel m = mbd::test::default_model();
  m.initial_angle = -9.6 * kDeg;  // the tip starts at the surface and sinks in
  return m;
}

coupling::SpringDamperSoilParams soil_params(const mbd::PlanterModel& m) {
  coupling::SpringDamperSoilParams p;
  p.stiffness = 8000.0;  // N/m (8 N/mm): a working depth of some 50 mm with this machine
  p.damping = 400.0;
  p.draft_ratio = 1.5;
  p.tip = m.tip;
  p.substeps = 8;
  return p;
}

Trajectory monolithic(double dt, double duration) {
  const mbd::PlanterModel model = machine_model();
  mbd::PlanterRowUnit machine(model, machine_settings(dt));
  const coupling::SpringDamperSoil soil(soil_params(model));
  Trajectory t;
  const auto n = static_cast<long>(std::lround(duration / dt));
  for (long k = 0; k < n; ++k) {
    machine.set_opener_wrench(soil.wrench_at(machine.opener_pose(), machine.opener_twist()));
    machine.step();
    t.depth.push_back(machine.tip_depth());
  }
  return t;
}

Trajectory coupled(double dt, double duration) {
  const mbd::PlanterModel model = machine_model();
  mbd::PlanterRowUnit machine(model, machine_settings(dt));
  coupling::SpringDamperSoil soil(soil_params(model));
  coupling::CoSimulator cosim(machine, soil);
  Trajectory t;
  const auto n = static_cast<long>(std::lround(duration / dt));
  for (long k = 0; k < n; ++k) {
    cosim.step();
    t.depth.push_back(machine.tip_depth());
  }
  t.soil_work = cosim.energy().soil_side;
  t.coupling_error = cosim.energy().coupling_error();
  return t;
}

// Largest |a − b| over the common instants (b sampled every `stride` entries of a).
double max_difference(const std::vector<double>& coarse, const std::vector<double>& fine,
                      std::size_t stride) {
  double e = 0.0;
  for (std::size_t k = 0; k < coarse.size(); ++k)
    e = std::max(e, std::abs(coarse[k] - fine[(k + 1) * stride - 1]));
  return e;
}

}  // namespace

TEST_CASE("co-simulation reproduces the monolithic run with a spring-damper soil, first order",
          "[coupling]") {
  // The machine sinks from the surface to its working depth (~50 mm) against the soil
  // spring over 1 s, uphill at 5 km/h. Monolithic: the soil law inside each multibody step.
  const double duration = 1.0;
  const Trajectory mono1 = monolithic(1e-4, duration), co1 = coupled(1e-4, duration);
  const Trajectory mono2 = monolithic(5e-5, duration), co2 = coupled(5e-5, duration);
  const double depth_end = mono1.depth.back();
  INFO("final depth " << depth_end * 1e3 << " mm");
  REQUIRE(depth_end > 0.02);
  REQUIRE(depth_end < 0.09);
  const double e1 = max_difference(co1.depth, mono1.depth, 1);
  const double e2 = max_difference(co2.depth, mono2.depth, 1);
  INFO("max depth error: dt 1e-4 s " << e1 * 1e3 << " mm, dt 5e-5 s " << e2 * 1e3 << " mm");
  // Stated error: within 1 % of the working depth at the study's 1e-4 s...
  CHECK(e1 < 0.01 * depth_end);
  // ...and first order: halving the step halves the error (ratio 2 ± 25 %).
  CHECK(e1 / e2 > 1.5);
  CHECK(e1 / e2 < 2.5);
  // The energy the scheme creates across the interface is a small share of the soil's work.
  INFO("soil work " << co1.soil_work << " J, coupling error " << co1.coupling_error << " J");
  CHECK(std::abs(co1.coupling_error) < 0.01 * std::abs(co1.soil_work));
  CHECK(std::abs(co2.coupling_error) < std::abs(co1.coupling_error));
}

TEST_CASE("DEM soil side: the wrench handed back is the particles' momentum change", "[coupling]") {
  // No gravity and no walls: the only external force on the particles is the opener's, so
  // the impulse the opener took over an interval equals minus the particles' momentum
  // change (with the velocity-Verlet half kicks at the interval ends accounted for).
  const dem::test::ScopedThreads one(1);  // 36 particles: threads would only contend
  const auto set = scenarios::load_material_set(std::string(FURROW_SOURCE_DIR) +
                                                "/models/materials/clay_study.yaml");
  dem::MaterialTable materials = scenarios::make_material_table(set, 0.3);
  const auto clay = materials.index_of("clay");
  const auto steel = materials.index_of("steel_65Mn");
  dem::ParticleState state;
  const double r = 0.003;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 3; ++j)
      for (int k = 0; k < 3; ++k)
        state.add_sphere({0.012 + 0.0065 * i, -0.0065 + 0.0065 * j, 0.004 + 0.0065 * k}, r, 1689.0,
                         clay);
  dem::SolverSettings st;
  st.domain.lo = {-0.1, -0.04, -0.01};
  st.domain.hi = {0.15, 0.04, 0.22};
  st.gravity = dem::Vec3::Zero();
  st.dt = 0.2 * dem::rayleigh_time_step(state, materials);
  st.skin = 0.3 * r;
  dem::MeshBodySettings opener;
  opener.name = "opener";
  opener.mesh = std::make_shared<dem::TriangleMesh>(scenarios::make_opener());
  opener.material = steel;
  st.meshes.push_back(opener);
  dem::Solver solver(std::move(st), std::move(materials), std::move(state));
  coupling::DemSoil soil(solver, 0, dem::Pose{});

  const int substeps = 25;
  coupling::OpenerPath path;
  path.duration = substeps * solver.settings().dt;
  path.start_twist.linear = path.end_twist.linear = {1.5, 0.0, 0.0};
  double impulse_seen = 0.0;
  for (int interval = 0; interval < 40; ++interval) {
    path.end.position = path.start.position + path.duration * path.start_twist.linear;
    const dem::Vec3 w0 = solver.mesh_wrench(0).force;
    dem::Vec3 p0 = dem::Vec3::Zero();
    for (std::size_t i = 0; i < solver.state().size(); ++i)
      p0 += solver.state().mass[i] * solver.state().velocity[i];
    const coupling::IntervalWrench w = soil.advance(path);
    dem::Vec3 p1 = dem::Vec3::Zero();
    for (std::size_t i = 0; i < solver.state().size(); ++i)
      p1 += solver.state().mass[i] * solver.state().velocity[i];
    const dem::Vec3 w1 = solver.mesh_wrench(0).force;
    const double dt = solver.settings().dt;
    const dem::Vec3 impulse = -(p1 - p0) - 0.5 * dt * (w0 - w1);
    CHECK(w.substeps == substeps);
    CHECK((w.mean.force * path.duration - impulse).norm() <=
          1e-9 * std::max(impulse.norm(), 1e-12) + 1e-15);
    // The mesh sits at the path's end pose after the interval.
    CHECK((solver.meshes().pose(0).position - path.end.position).norm() < 1e-15);
    impulse_seen = std::max(impulse_seen, impulse.norm());
    path.start = path.end;
  }
  INFO("largest interval impulse " << impulse_seen << " N s");
  CHECK(impulse_seen > 1e-6);  // the opener did hit the particles
}

TEST_CASE("co-simulator: the machine applies the soil's wrench of the previous interval",
          "[coupling]") {
  const mbd::PlanterModel model = machine_model();
  mbd::PlanterRowUnit machine(model, machine_settings(1e-4));
  coupling::SpringDamperSoil soil(soil_params(model));
  coupling::CoSimulator cosim(machine, soil);
  for (int k = 0; k < 3000; ++k) {
    const coupling::IntervalWrench before = cosim.last_interval();
    cosim.step();
    REQUIRE((cosim.applied_wrench().force - before.mean.force).norm() == 0.0);
    REQUIRE((machine.opener_wrench().force - before.mean.force).norm() == 0.0);
  }
  CHECK(cosim.last_interval().mean.force.z() > 0.0);  // the tip is in the soil
  CHECK(cosim.time() == Approx(0.3));
}
