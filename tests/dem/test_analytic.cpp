// Analytic and structural checks of the DEM core: rolling and sliding on an incline,
// rolling resistance, a settled bed's force balance, energy conservation, determinism,
// the time-step guard, the mixing rules, periodic images and contact-history survival.
//
// Each check states its tolerance where it is made; the expected values are derived in
// the comments (or in dem_test_support.h), never taken from the solver.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dem/domain.h"
#include "dem/particle_generation.h"
#include "dem/solver.h"
#include "dem/time_step.h"
#include "dem_test_support.h"

namespace {

using namespace furrow::dem;
using namespace furrow::dem::test;

constexpr double kPi = std::numbers::pi;
constexpr double kG = 9.81;
const Elastic kSoil{"soil", 1e8, 0.30, 2500};

bool verbose() { return std::getenv("FURROW_TEST_VERBOSE") != nullptr; }

/// Least-squares slope of y(t).
double fitted_slope(const std::vector<double>& t, const std::vector<double>& y) {
  double tm = 0, ym = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    tm += t[i];
    ym += y[i];
  }
  tm /= static_cast<double>(t.size());
  ym /= static_cast<double>(t.size());
  double sty = 0, stt = 0;
  for (std::size_t i = 0; i < t.size(); ++i) {
    sty += (t[i] - tm) * (y[i] - ym);
    stt += (t[i] - tm) * (t[i] - tm);
  }
  return sty / stt;
}

/// Static Hertz overlap of a sphere pressed on a plane of the same material by force fn.
double static_overlap(const Elastic& m, double r, double fn) {
  return std::pow(fn / (4.0 / 3.0 * effective_youngs(m, m) * std::sqrt(r)), 2.0 / 3.0);
}

/// One sphere of radius r on the floor z = 0 (same material), placed at the static overlap
/// of the normal gravity component so the run starts near equilibrium. dt = 0.2 T_R.
struct FloorCase {
  double r = 0.01;
  PairInteraction interaction{0.5, 0.0, 0.5};
  Vec3 gravity = Vec3(0, 0, -kG);
  RollingModel rolling = RollingModel::kNone;
  double rolling_damping = 0.0;
  Vec3 velocity = Vec3::Zero();
  Vec3 spin = Vec3::Zero();
};

struct FloorRun {
  Solver solver;
  double mass;
  double overlap;  ///< initial (static) overlap, m
};

FloorRun floor_run(const FloorCase& c) {
  MaterialTable table;
  const auto mat = table.add(to_material(kSoil));
  table.set_interaction(mat, mat, c.interaction);
  table.finalize(c.rolling_damping);
  const double mass = sphere_mass(c.r, kSoil.density);
  const double overlap = static_overlap(kSoil, c.r, -mass * c.gravity.z());
  ParticleState s;
  const std::size_t i = s.add_sphere(Vec3(0, 0, c.r - overlap), c.r, kSoil.density, mat);
  s.velocity[i] = c.velocity;
  s.angular_velocity[i] = c.spin;
  SolverSettings set;
  set.domain.lo = Vec3(-0.5, -0.5, -0.1);
  set.domain.hi = Vec3(2.0, 0.5, 0.5);
  Plane floor;
  floor.material = mat;
  set.walls.push_back(floor);
  set.gravity = c.gravity;
  set.dt = kDefaultRayleighFraction * rayleigh_time_step(c.r, to_material(kSoil));
  set.skin = 0.1 * c.r;
  set.rolling = c.rolling;
  return {Solver(set, table, s), mass, overlap};
}

/// The rolling-resistance torque on particle 0 from the floor: the total torque minus the
/// moment of the tangential contact force, M_r = T + arm n × F_t (contact_law.h: the
/// tangential force acts at c − x = −arm n). Also returns the normal force.
Vec3 rolling_torque(const Solver& solver, double r, double& normal_force) {
  const ParticleState& s = solver.state();
  const Vec3 n = Vec3::UnitZ();
  const Vec3 f = -solver.wall_force(0);  // on the particle
  normal_force = f.dot(n);
  const Vec3 ft = f - normal_force * n;
  const double arm = r - 0.5 * (r - s.position[0].z());
  return s.torque[0] + arm * n.cross(ft);
}

}  // namespace

// ------------------------------------------------------------------------------------------
// A sphere on an incline (gravity tilted by θ about y; the floor stays z = 0). Rigid-body
// theory: with no slip, m a = m g sin θ + F, I α = −R F, a = R α  ⇒  a = g sin θ/(1 + I/mR²)
// = 5/7 g sin θ, which needs |F| = 2/7 m g sin θ ≤ μ m g cos θ, i.e. tan θ ≤ 3.5 μ. Above
// it the sphere slides: a = g (sin θ − μ cos θ), α = μ m g cos θ R/I = 2.5 μ g cos θ/R.
// (The torque arm R − δ/2 changes these by δ/R ≈ 6e-4, far below the 1 % tolerance.)
// Measured by least-squares slopes of v_x(t) and ω_y(t) over 0.05–0.25 s (after the
// contact transient). μ = 0.5, so the threshold is tan θ = 1.75 (60.3°).
TEST_CASE("Incline: rolls without slip below tan θ = 3.5 μ, slides above", "[dem][analytic]") {
  const ScopedThreads one_thread(1);
  const double mu = 0.5;
  for (double deg : {20.0, 40.0, 65.0, 75.0}) {
    const double th = deg * kPi / 180.0;
    FloorCase c;
    c.interaction = {mu, 0.0, 0.5};
    c.gravity = kG * Vec3(std::sin(th), 0, -std::cos(th));
    FloorRun run = floor_run(c);
    Solver& solver = run.solver;
    std::vector<double> t, v, w;
    const double dt = solver.settings().dt;
    const auto steps = static_cast<long>(0.25 / dt);
    for (long k = 0; k < steps; ++k) {
      solver.step();
      if (solver.time() < 0.05) continue;
      t.push_back(solver.time());
      v.push_back(solver.state().velocity[0].x());
      w.push_back(solver.state().angular_velocity[0].y());
    }
    const double a = fitted_slope(t, v), alpha = fitted_slope(t, w);
    const double arm = c.r - 0.5 * (c.r - solver.state().position[0].z());
    const double slip =
        solver.state().velocity[0].x() - arm * solver.state().angular_velocity[0].y();
    INFO("θ = " << deg << "°: a = " << a << " m/s², α = " << alpha << " rad/s², final slip " << slip
                << " m/s at v = " << v.back());
    if (verbose()) std::printf("incline %4.0f° a %.6f alpha %.4f slip %.3e\n", deg, a, alpha, slip);
    if (std::tan(th) < 3.5 * mu) {
      CHECK(rel_diff(a, 5.0 / 7.0 * kG * std::sin(th)) < 0.01);
      CHECK(std::abs(slip) < 1e-3 * std::abs(v.back()));  // rolling: contact point at rest
    } else {
      CHECK(rel_diff(a, kG * (std::sin(th) - mu * std::cos(th))) < 0.01);
      CHECK(rel_diff(alpha, 2.5 * mu * kG * std::cos(th) / c.r) < 0.01);
      CHECK(slip > 0.1 * v.back());  // gross slip
    }
  }
}

// The same sliding law on walls of other orientations (a vertical wall, normal +x, and an
// oblique one): the wall frame enters only through its normal, so a sphere pressed onto
// the wall by g cos θ and pulled along it by g sin θ must slide with a = g (sin θ − μ cos θ)
// against the pull's direction of friction, whatever the orientation. θ = 70°, μ = 0.5.
TEST_CASE("Sliding on walls of any orientation", "[dem][analytic]") {
  const ScopedThreads one_thread(1);
  const double mu = 0.5, th = 70 * kPi / 180.0, r = 0.01;
  const Vec3 oblique = Vec3(1, -2, 2).normalized();
  for (const auto& [n, along] : {std::pair{Vec3(1, 0, 0), Vec3(0, 0, -1)},
                                 std::pair{oblique, oblique.cross(Vec3(0, 1, 0)).normalized()}}) {
    MaterialTable table;
    const auto mat = table.add(to_material(kSoil));
    table.set_interaction(mat, mat, {mu, 0.0, 0.5});
    table.finalize(0.0);
    const double mass = sphere_mass(r, kSoil.density);
    const double overlap = static_overlap(kSoil, r, mass * kG * std::cos(th));
    ParticleState s;
    s.add_sphere(Vec3::Constant(0.1) + (r - overlap) * n, r, kSoil.density, mat);
    SolverSettings set;
    set.domain.lo = Vec3::Constant(-1);
    set.domain.hi = Vec3::Constant(1);
    Plane wall;
    wall.point = Vec3::Constant(0.1);
    wall.normal = n;
    set.walls.push_back(wall);
    set.gravity = kG * (std::sin(th) * along - std::cos(th) * n);
    set.dt = kDefaultRayleighFraction * rayleigh_time_step(r, to_material(kSoil));
    set.skin = 0.1 * r;
    set.rolling = RollingModel::kNone;
    Solver solver(set, table, s);
    std::vector<double> t, v;
    while (solver.time() < 0.2) {
      solver.step();
      if (solver.time() < 0.05) continue;
      t.push_back(solver.time());
      v.push_back(solver.state().velocity[0].dot(along));
    }
    const double a = fitted_slope(t, v);
    INFO("wall normal " << n.transpose() << ": a = " << a);
    CHECK(rel_diff(a, kG * (std::sin(th) - mu * std::cos(th))) < 0.01);
    // Friction on the sphere points against its sliding: the wall is pushed along +along.
    CHECK(solver.wall_force(0).dot(along) > 0);
    CHECK(std::abs(solver.state().velocity[0].dot(n)) < 1e-6);  // stays on the wall
  }
}

// ------------------------------------------------------------------------------------------
// Rolling resistance stops a rolling sphere (v₀ = 0.5 m/s along x, ω₀ = v₀/arm about y, no
// slip) on a flat floor, μ_r = 0.1.
//
// Standard (EDEM type A): τ = −μ_r F_n arm ω̂ with arm = R − δ/2. Rolling without slip has
// v = arm ω, so the dissipated power is τ ω = μ_r F_n v and the kinetic energy
// ½ m v₀² (1 + I/(m arm²)) = ½ m v₀² (1 + 0.4 R²/arm²) is used up over
//   d = v₀² (1 + 0.4 R²/arm²) / (2 μ_r g)          (= 0.7 v₀²/(μ_r g) for a rigid sphere)
// with F_n = m g. (The tangential force does no work on a non-slipping contact.)
// EPSD (type C): while rolling the spring torque sits at its cap μ_r R* F_n, R* = R for a
// wall; the power is μ_r R F_n ω = μ_r R F_n v/arm, so d_epsd = d · arm/R.
// Tolerance 2 % on d (the normal force carries the weight only up to the small
// oscillation left by the damped start).
namespace {
struct StopResult {
  double distance = 0;          ///< x where v_x first reaches 0, m (interpolated)
  double drift_after = 0;       ///< max |x − distance| over the following 0.2 s, m
  double speed_after = 0;       ///< max |v_x| over the last 0.1 s of that, m/s
  double torque_ratio_max = 0;  ///< max |M_r| / (μ_r R F_n⁺) while in contact
  double standard_torque_err = 0;  ///< max | |M_r| − μ_r F_n⁺ arm | / (μ_r m g R) (standard model)
};

StopResult roll_to_stop(RollingModel model, double rolling_damping, double mu_r, double v0) {
  const ScopedThreads one_thread(1);
  FloorCase c;
  c.interaction = {0.5, mu_r, 0.5};
  c.rolling = model;
  c.rolling_damping = rolling_damping;
  const double mass = sphere_mass(c.r, kSoil.density);
  const double arm0 = c.r - 0.5 * static_overlap(kSoil, c.r, mass * kG);
  c.velocity = Vec3(v0, 0, 0);
  c.spin = Vec3(0, v0 / arm0, 0);
  FloorRun run = floor_run(c);
  Solver& solver = run.solver;
  StopResult out;
  double x_prev = 0, v_prev = v0;
  bool stopped = false;
  double t_stop = 0;
  for (long k = 0; k < 10'000'000L; ++k) {
    solver.step();
    const ParticleState& s = solver.state();
    const double x = s.position[0].x(), v = s.velocity[0].x();
    double fn = 0;
    const Vec3 mr = rolling_torque(solver, c.r, fn);
    if (fn > 0) {
      out.torque_ratio_max = std::max(out.torque_ratio_max, mr.norm() / (mu_r * c.r * fn));
      if (model == RollingModel::kStandard && s.angular_velocity[0].norm() > 0) {
        const double arm = c.r - 0.5 * (c.r - s.position[0].z());
        out.standard_torque_err =
            std::max(out.standard_torque_err,
                     std::abs(mr.norm() - mu_r * fn * arm) / (mu_r * mass * kG * c.r));
      }
    }
    if (!stopped && v <= 0) {
      stopped = true;
      out.distance = x_prev + (x - x_prev) * v_prev / (v_prev - v);
      t_stop = solver.time();
    }
    if (stopped) {
      out.drift_after = std::max(out.drift_after, std::abs(x - out.distance));
      if (solver.time() > t_stop + 0.1) out.speed_after = std::max(out.speed_after, std::abs(v));
      if (solver.time() > t_stop + 0.2) break;
    }
    x_prev = x;
    v_prev = v;
  }
  return out;
}
}  // namespace

TEST_CASE("Standard rolling friction stops a rolling sphere in the energy-balance distance",
          "[dem][analytic][rolling]") {
  const double mu_r = 0.1, v0 = 0.5, r = 0.01;
  const double mass = sphere_mass(r, kSoil.density);
  const double arm = r - 0.5 * static_overlap(kSoil, r, mass * kG);
  const double d = v0 * v0 * (1 + 0.4 * r * r / (arm * arm)) / (2 * mu_r * kG);
  const StopResult res = roll_to_stop(RollingModel::kStandard, 0.0, mu_r, v0);
  INFO("stopped at " << res.distance << " m, predicted " << d
                     << " m (rigid 0.7 v²/(μ_r g) = " << 0.7 * v0 * v0 / (mu_r * kG)
                     << "), drift after " << res.drift_after << " m, speed after "
                     << res.speed_after << " m/s, torque error " << res.standard_torque_err);
  if (verbose())
    std::printf("standard: d %.6f pred %.6f drift %.3e speed %.3e torque err %.3e\n", res.distance,
                d, res.drift_after, res.speed_after, res.standard_torque_err);
  CHECK(rel_diff(res.distance, d) < 0.02);
  // Stopped: the known ω-dither of the model (τ dt/I per step, speed ~ 2.5 μ_r g dt) stays
  // far below v₀ and moves the sphere by less than 0.1 % of d.
  CHECK(res.drift_after < 1e-3 * d);
  CHECK(res.speed_after < 1e-3 * v0);
  // The torque is exactly μ_r F_n arm in magnitude whenever the sphere spins.
  CHECK(res.standard_torque_err < 1e-9);
}

TEST_CASE("EPSD rolling friction stops a rolling sphere — torque bounded by μ_r R* F_n",
          "[dem][analytic][rolling]") {
  const double mu_r = 0.1, v0 = 0.5, r = 0.01;
  const double mass = sphere_mass(r, kSoil.density);
  const double arm = r - 0.5 * static_overlap(kSoil, r, mass * kG);
  const double d = v0 * v0 * (1 + 0.4 * r * r / (arm * arm)) / (2 * mu_r * kG) * arm / r;
  for (double eta : {0.0, 0.3}) {
    const StopResult res = roll_to_stop(RollingModel::kEpsd, eta, mu_r, v0);
    INFO("η_r = " << eta << ": stopped at " << res.distance << " m, predicted " << d
                  << " m, drift after " << res.drift_after << " m, speed after " << res.speed_after
                  << " m/s, max |M_r|/(μ_r R F_n) " << res.torque_ratio_max);
    if (verbose())
      std::printf("epsd eta %.1f: d %.6f pred %.6f drift %.3e speed %.3e torque ratio %.12f\n", eta,
                  res.distance, d, res.drift_after, res.speed_after, res.torque_ratio_max);
    CHECK(rel_diff(res.distance, d) < 0.02);
    CHECK(res.drift_after < 1e-3 * d);
    if (eta > 0) CHECK(res.speed_after < 1e-3 * v0);  // damped rocking dies out
    // Without damping the total torque is the spring torque, capped at full mobilisation.
    // (With η_r > 0 the dashpot adds to the spring below the cap, so no bound on the sum.)
    if (eta == 0.0) CHECK(res.torque_ratio_max <= 1.0 + 1e-9);
  }
}

// ------------------------------------------------------------------------------------------
// A settled bed: spheres (R 4 and 6 mm) dropped into an 8 × 8 cm box settle under gravity.
// Checked once the translational kinetic energy is below 1e-9 M g R̄ (Σ m a is then
// negligible): the sum of all wall forces equals the weight within 1 %, horizontally it
// is ≈ 0. With frictionless side walls, which can only push horizontally, the floor alone
// carries the weight (1 %) and the side walls' vertical force is exactly zero.
// Rolling model EPSD (type C): no ω dither, so a bed comes fully to rest. Only the
// translational energy is used: EPSD, like Hertz–Mindlin, has no twisting resistance, so a
// sphere with a single frictional contact (alone on the floor, or held by frictionless
// walls) keeps spinning about that contact's normal for ever — ~1e-5 M g R̄ of rotational
// energy that exerts no force. (The standard model opposes any spin but dithers, leaving a
// kinetic-energy floor of ~5e-8 M g R̄ in the 300-sphere bed.)
namespace {
struct BedForces {
  double weight = 0;          ///< N
  double floor = 0;           ///< vertical load on the floor, N
  Vec3 total = Vec3::Zero();  ///< sum of all wall forces (on the walls), N
  double side_vertical = 0;   ///< Σ |vertical force| on the side walls, N
  double side_support = 0;    ///< Σ downward force on the side walls (wall friction), N
  double time = 0;            ///< s, when settled
  bool settled = false;
};

BedForces settle_bed(std::size_t count, double side_friction, double box, double fill_height) {
  MaterialTable table;
  const auto soil = table.add(to_material(kSoil));
  Elastic side_el = kSoil;
  side_el.name = "side";
  Elastic floor_el = kSoil;
  floor_el.name = "floor";
  const auto side = table.add(to_material(side_el));
  const auto floor = table.add(to_material(floor_el));
  table.set_interaction(soil, soil, {0.5, 0.05, 0.3});
  table.set_interaction(soil, floor, {0.5, 0.05, 0.3});
  table.set_interaction(soil, side, {side_friction, 0.0, 0.3});
  table.finalize(0.3);

  SolverSettings set;
  set.domain.lo = Vec3(0, 0, 0);
  set.domain.hi = Vec3(box, box, 2 * fill_height);
  set.walls = box_walls(set.domain, side, /*open_top=*/true);
  for (Plane& p : set.walls)
    if (p.normal.z() > 0.5) p.material = floor;  // the floor is frictional
  ParticleState s;
  InsertionSettings ins;
  ins.region_lo = Vec3(0, 0, 0);
  ins.region_hi = Vec3(box, box, fill_height);
  ins.density = kSoil.density;
  ins.material = soil;
  ins.seed = 7;
  insert_random(s, {{0.004, 0.5}, {0.006, 0.5}}, count, ins);
  BedForces out;
  double rbar = 0;
  for (std::size_t i = 0; i < s.size(); ++i) {
    out.weight += s.mass[i] * kG;
    rbar += s.radius[i] / static_cast<double>(s.size());
  }
  set.dt = kDefaultRayleighFraction * rayleigh_time_step(0.004, to_material(kSoil));
  set.skin = 0.001;
  set.rolling = RollingModel::kEpsd;
  Solver solver(set, table, s);

  const double ke_tiny = 1e-9 * out.weight * rbar;
  auto translational_energy = [&solver]() {
    const ParticleState& p = solver.state();
    double e = 0;
    for (std::size_t i = 0; i < p.size(); ++i) e += 0.5 * p.mass[i] * p.velocity[i].squaredNorm();
    return e;
  };
  const auto chunk = static_cast<long>(0.02 / set.dt);
  while (solver.time() < 3.0 && !out.settled) {
    for (long k = 0; k < chunk; ++k) solver.step();
    out.settled = translational_energy() < ke_tiny;
  }
  solver.check_health();
  for (std::size_t w = 0; w < solver.settings().walls.size(); ++w) {
    const Vec3 f = solver.wall_force(w);
    out.total += f;
    if (solver.settings().walls[w].normal.z() > 0.5) {
      out.floor = -f.z();  // particles push down
    } else {
      out.side_vertical += std::abs(f.z());
      out.side_support -= f.z();
    }
  }
  out.time = solver.time();
  return out;
}
}  // namespace

TEST_CASE("A settled bed: the floor carries the weight", "[dem][analytic][bed]") {
  const ScopedThreads one_thread(1);
  SECTION("frictionless side walls: the floor alone carries it") {
    const BedForces b = settle_bed(300, 0.0, 0.08, 0.15);
    INFO("settled at t = " << b.time << " s; weight " << b.weight << " N, floor " << b.floor
                           << " N, all walls " << b.total.transpose() << " N");
    if (verbose())
      std::printf("bed: t %.3f weight %.6f floor %.6f total z %.6f side vertical %.3e horiz %.3e\n",
                  b.time, b.weight, b.floor, -b.total.z(), b.side_vertical,
                  b.total.head<2>().norm());
    REQUIRE(b.settled);
    CHECK(rel_diff(b.floor, b.weight) < 0.01);
    CHECK(rel_diff(-b.total.z(), b.weight) < 0.01);
    CHECK(b.side_vertical == 0.0);  // frictionless planes push along their normals only
    CHECK(b.total.head<2>().norm() < 0.01 * b.weight);
  }
  SECTION("frictional side walls (μ 0.5): floor and walls together carry it") {
    const BedForces b = settle_bed(300, 0.5, 0.08, 0.15);
    INFO("settled at t = " << b.time << " s; weight " << b.weight << " N, floor " << b.floor
                           << " N, side walls (up) " << b.side_support << " N");
    if (verbose())
      std::printf(
          "bed (frictional walls): t %.3f weight %.6f floor %.6f side support %.6f total z %.6f\n",
          b.time, b.weight, b.floor, b.side_support, -b.total.z());
    REQUIRE(b.settled);
    CHECK(rel_diff(-b.total.z(), b.weight) < 0.01);
    CHECK(rel_diff(b.floor + b.side_support, b.weight) < 0.01);
    CHECK(b.total.head<2>().norm() < 0.01 * b.weight);
  }
}

// A deep bed (1500 spheres, about 9 layers) with frictional side walls (μ 0.5): the walls
// may carry part of the weight by friction (how much, and even its sign, depends on the
// last relative motion), but all wall forces together balance it within 1 %.
TEST_CASE("A deep bed with frictional walls: all walls together carry the weight",
          "[dem][analytic][bed][validation]") {
  const BedForces b = settle_bed(1500, 0.5, 0.08, 0.45);
  INFO("settled at t = " << b.time << " s; weight " << b.weight << " N, floor " << b.floor
                         << " N, side walls (up) " << b.side_support << " N, all walls "
                         << b.total.transpose() << " N");
  if (verbose())
    std::printf(
        "deep bed: t %.3f weight %.6f floor %.6f side support %.6f total z %.6f horiz %.3e\n",
        b.time, b.weight, b.floor, b.side_support, -b.total.z(), b.total.head<2>().norm());
  REQUIRE(b.settled);
  CHECK(rel_diff(-b.total.z(), b.weight) < 0.01);
  CHECK(rel_diff(b.floor + b.side_support, b.weight) < 0.01);
  CHECK(b.total.head<2>().norm() < 0.01 * b.weight);
}

// ------------------------------------------------------------------------------------------
// Elastic impacts (e = 1, μ = 0) conserve kinetic energy: velocity Verlet is symplectic,
// and with no force before and after, the energy before and after an impact agree to the
// integration error of one contact. Measured orders: head-on impacts lose ∝ dt^3.5 (the
// δ^{3/2} force is not smooth at touch; 5e-8 at t_c/200), oblique sphere–sphere impacts
// ∝ dt² (1.1e-6 at t_c/200, 3.3e-7 at t_c/400 — the same numbers as an independent
// velocity-Verlet integration of the central Hertz force). Hence t_c/200 for the wall
// impacts (their normal stays fixed) and t_c/400 for the oblique pair; tolerance 1e-6.
TEST_CASE("Elastic frictionless impacts conserve energy", "[dem][analytic][energy]") {
  const PairInteraction in{0.0, 0.0, 1.0};
  const double r = 0.01, v = 0.5;
  auto ke = [](const ref::Body& b) {
    return 0.5 * b.mass * (b.vx * b.vx + b.vy * b.vy) + 0.5 * b.inertia * b.w * b.w;
  };
  SECTION("sphere on a wall, normal and oblique") {
    for (double deg : {0.0, 30.0, 60.0}) {
      const double th = deg * kPi / 180.0;
      ref::Body a = ref::solid_sphere(r, kSoil.density, 0, r);
      a.vx = v * std::sin(th);
      a.vy = -v * std::cos(th);
      a.w = 3.0;
      const double dt =
          hertz_impact(effective_youngs(kSoil, kSoil), r, a.mass, v * std::cos(th)).duration / 200;
      const ImpactOutcome out = run_dem_impact({a, std::nullopt, kSoil, kSoil, in, dt});
      INFO("incidence " << deg << "°: KE " << ke(a) << " → " << ke(out.a));
      CHECK(std::abs(ke(out.a) / ke(a) - 1) < 1e-6);
      CHECK(out.a.w == a.w);  // frictionless: no torque at all
    }
  }
  SECTION("two spheres") {
    ref::Body a = ref::solid_sphere(r, kSoil.density, -r, 0);
    ref::Body b = ref::solid_sphere(1.5 * r, kSoil.density, 1.5 * r, 0);
    a.vx = v;
    a.vy = 0.2;
    b.vx = -0.3 * v;
    const double m_eff = a.mass * b.mass / (a.mass + b.mass);
    const double dt =
        hertz_impact(effective_youngs(kSoil, kSoil), 0.6 * r, m_eff, 1.3 * v).duration / 400;
    const ImpactOutcome out = run_dem_impact({a, b, kSoil, kSoil, in, dt});
    const double before = ke(a) + ke(b), after = ke(out.a) + ke(out.b);
    INFO("KE " << before << " → " << after);
    CHECK(std::abs(after / before - 1) < 1e-6);
    // Momentum is conserved exactly up to rounding (equal and opposite pair forces).
    CHECK(std::abs(a.mass * a.vx + b.mass * b.vx - out.a.mass * out.a.vx - out.b.mass * out.b.vx) <
          1e-12 * a.mass * v);
  }
}

// Repeated bounces under gravity: between contacts velocity Verlet conserves
// ½ m v² + m g z exactly (constant force); each elastic contact may change it only by its
// integration error (∝ dt^3.5 for these normal impacts, see above). Over 10 bounces from
// 1 cm at t_c/400 the total energy stays within 1e-6.
TEST_CASE("A frictionless elastic sphere keeps its energy over repeated bounces",
          "[dem][analytic][energy]") {
  const ScopedThreads one_thread(1);
  FloorCase c;
  c.interaction = {0.0, 0.0, 1.0};
  FloorRun run = floor_run(c);
  // Restart from 2 cm above the floor at rest: rebuild a solver with that state.
  ParticleState s = run.solver.state();
  s.position[0] = Vec3(0, 0, c.r + 0.01);
  s.velocity[0] = Vec3(0.05, 0, 0);  // some drift along x
  s.angular_velocity[0] = Vec3(0, 0, 2.0);
  const double v_impact = std::sqrt(2 * kG * 0.01);
  SolverSettings set = run.solver.settings();
  set.dt = hertz_impact(effective_youngs(kSoil, kSoil), c.r, run.mass, v_impact).duration / 400;
  Solver solver(set, run.solver.materials(), s);
  auto energy = [&]() {
    const ParticleState& p = solver.state();
    return solver.kinetic_energy() + run.mass * kG * p.position[0].z();
  };
  const double e0 = energy();
  int bounces = 0;
  bool in_contact = false;
  double worst = 0;
  while (bounces < 10 && solver.time() < 10.0) {
    solver.step();
    const bool contact = solver.state().position[0].z() < c.r;
    if (in_contact && !contact) ++bounces;
    in_contact = contact;
    if (!contact) worst = std::max(worst, std::abs(energy() / e0 - 1));
  }
  INFO(bounces << " bounces, worst relative energy change " << worst);
  if (verbose()) std::printf("bounces %d worst %.3e\n", bounces, worst);
  REQUIRE(bounces == 10);
  CHECK(worst < 1e-6);
  CHECK(solver.state().angular_velocity[0].z() == 2.0);  // frictionless: the spin is untouched
}

// ------------------------------------------------------------------------------------------
// Determinism: the force sums have a fixed order, so one and two threads give bit-identical
// states (compared by stable id, since the particle order changes at rebuilds).
TEST_CASE("Results are bit-identical with 1 and 2 threads", "[dem][determinism]") {
  MaterialTable table;
  const auto soil = table.add(to_material(kSoil));
  table.set_interaction(soil, soil, {0.5, 0.05, 0.3});
  table.finalize(0.3);
  SolverSettings set;
  set.domain.lo = Vec3(0, 0, 0);
  set.domain.hi = Vec3(0.06, 0.06, 0.12);
  set.domain.periodic = {true, false, false};
  set.walls = box_walls(set.domain, soil, /*open_top=*/true);
  ParticleState s;
  InsertionSettings ins;
  ins.region_lo = Vec3(0, 0, 0);
  ins.region_hi = Vec3(0.06, 0.06, 0.08);
  ins.density = kSoil.density;
  ins.material = soil;
  ins.velocity = Vec3(0.3, 0, -0.5);
  ins.seed = 42;
  insert_random(s, {{0.003, 0.6}, {0.004, 0.4}}, 400, ins);
  set.dt = kDefaultRayleighFraction * rayleigh_time_step(s, table);
  set.skin = 0.0005;

  for (RollingModel model : {RollingModel::kStandard, RollingModel::kEpsd}) {
    set.rolling = model;
    auto run = [&](int threads) {
      const ScopedThreads scoped(threads);
      Solver solver(set, table, s);
      for (int k = 0; k < 3000; ++k) solver.step();
      return solver;
    };
    const Solver one = run(1);
    const Solver two = run(2);
    INFO("rolling model " << static_cast<int>(model) << ", neighbour builds "
                          << one.neighbor_builds());
    CHECK(one.neighbor_builds() > 2);  // the comparison spans re-sorts
    CHECK(one.contact_count() > 50);   // a colliding bed, not free flight
    const ParticleState& a = one.state();
    const ParticleState& b = two.state();
    REQUIRE(a.size() == b.size());
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::size_t j = index_of_id(b, a.id[i]);
      if (a.position[i] != b.position[j] || a.velocity[i] != b.velocity[j] ||
          a.angular_velocity[i] != b.angular_velocity[j])
        ++mismatches;
    }
    CHECK(mismatches == 0);
    CHECK(one.kinetic_energy() == two.kinetic_energy());
  }
}

// ------------------------------------------------------------------------------------------
// The time-step guard and the Rayleigh step, T_R = π R √(ρ/G)/(0.1631 ν + 0.8766).
// The study's clay (E 1 GPa, ν 0.4, ρ 1689, R 1 mm): G = E/(2(1+ν)) = 3.571e8 Pa and
// T_R = π·1e-3·√(1689/3.571e8)/0.94184 = 7.254 µs.
TEST_CASE("Rayleigh time step and the stability guard", "[dem][timestep]") {
  const Elastic clay{"clay", 1e9, 0.4, 1689};
  const Material m = to_material(clay);
  CHECK(m.shear_modulus == Approx(3.571e8).epsilon(1e-3));
  const double tr = kPi * 1e-3 * std::sqrt(1689.0 / m.shear_modulus) / (0.1631 * 0.4 + 0.8766);
  CHECK(rayleigh_time_step(1e-3, m) == Approx(tr).epsilon(1e-12));
  CHECK(rayleigh_time_step(1e-3, m) == Approx(7.25e-6).epsilon(1e-3));

  // Over a particle set: the smallest particle's step.
  MaterialTable table;
  const auto id = table.add(m);
  ParticleState s;
  s.add_sphere(Vec3::Zero(), 2e-3, clay.density, id);
  s.add_sphere(Vec3::Ones(), 1e-3, clay.density, id);
  s.add_sphere(Vec3::Constant(2), 1.5e-3, clay.density, id);
  CHECK(rayleigh_time_step(s, table) == Approx(tr).epsilon(1e-12));

  // Accepted up to 0.4 T_R, refused above with a message stating the limit.
  CHECK(choose_time_step(0.39 * tr, kDefaultRayleighFraction, tr) == 0.39 * tr);
  CHECK(choose_time_step(0.0, kDefaultRayleighFraction, tr) == Approx(0.2 * tr).epsilon(1e-15));
  const double too_big = 0.41 * tr;
  std::string message;
  try {
    (void)choose_time_step(too_big, kDefaultRayleighFraction, tr);
  } catch (const std::invalid_argument& e) {
    message = e.what();
  }
  INFO("message: " << message);
  REQUIRE_FALSE(message.empty());
  const auto at = message.find("stable limit ");
  REQUIRE(at != std::string::npos);
  const double stated = std::stod(message.substr(at + 13));
  CHECK(stated == Approx(0.4 * tr).epsilon(1e-3));  // printed to 4 significant digits
  CHECK_THROWS_AS(choose_time_step(0.0, 0.5, tr), std::invalid_argument);  // fraction above 40 %
}

// ------------------------------------------------------------------------------------------
// Mixing rules of the pair table, recomputed here: 1/E* = (1−ν₁²)/E₁ + (1−ν₂²)/E₂,
// 1/G* = (2−ν₁)/G₁ + (2−ν₂)/G₂, β = ln e/√(ln²e + π²).
TEST_CASE("Pair table mixing rules", "[dem][materials]") {
  const std::vector<Elastic> mats{
      {"clay", 1e9, 0.4, 1689}, {"steel", 210e9, 0.29, 7850}, {"rubber", 5e6, 0.49, 1100}};
  MaterialTable table;
  for (const auto& e : mats) table.add(to_material(e));
  const double es[3][3] = {{0.3, 0.5, 0.7}, {0.5, 0.9, 0.2}, {0.7, 0.2, 1.0}};
  for (std::uint16_t a = 0; a < 3; ++a)
    for (std::uint16_t b = a; b < 3; ++b)
      table.set_interaction(a, b, {0.1 * (a + b + 1), 0.01 * (a + 1), es[a][b]});
  table.finalize(0.25);
  for (std::uint16_t a = 0; a < 3; ++a) {
    for (std::uint16_t b = 0; b < 3; ++b) {
      const Elastic &ma = mats[a], &mb = mats[b];
      const double ga = ma.youngs / (2 * (1 + ma.poisson)), gb = mb.youngs / (2 * (1 + mb.poisson));
      const double e_star = 1.0 / ((1 - ma.poisson * ma.poisson) / ma.youngs +
                                   (1 - mb.poisson * mb.poisson) / mb.youngs);
      const double g_star = 1.0 / ((2 - ma.poisson) / ga + (2 - mb.poisson) / gb);
      const double e = es[std::min(a, b)][std::max(a, b)];
      const double beta =
          e < 1 ? std::log(e) / std::sqrt(std::log(e) * std::log(e) + kPi * kPi) : 0.0;
      const PairParams& p = table.pair(a, b);
      INFO("pair " << ma.name << "-" << mb.name);
      CHECK(p.e_star == Approx(e_star).epsilon(1e-13));
      CHECK(p.g_star == Approx(g_star).epsilon(1e-13));
      CHECK(p.beta == Approx(beta).epsilon(1e-13).margin(1e-300));
      CHECK(p.static_friction == 0.1 * (std::min(a, b) + std::max(a, b) + 1));
      CHECK(p.rolling_damping == 0.25);
      CHECK(p.e_star == table.pair(b, a).e_star);  // symmetric
    }
  }
  // The same for identical materials: E* = E/(2(1−ν²)), G* = G/(2(2−ν)).
  const double g = mats[0].youngs / 2.8;
  CHECK(table.pair(0, 0).e_star == Approx(1e9 / (2 * (1 - 0.16))).epsilon(1e-13));
  CHECK(table.pair(0, 0).g_star == Approx(g / (2 * 1.6)).epsilon(1e-13));
}

// ------------------------------------------------------------------------------------------
// Periodic images: a pair in contact across the periodic x face behaves exactly as the same
// pair in the interior (the same relative geometry and motion), including while both drift
// across the face. Compared after 2000 steps to 1e-9 of the natural scales.
TEST_CASE("A pair across a periodic face feels the interior pair's forces", "[dem][periodic]") {
  const ScopedThreads one_thread(1);
  MaterialTable table;
  const auto soil = table.add(to_material(kSoil));
  table.set_interaction(soil, soil, {0.4, 0.05, 0.5});
  table.finalize(0.3);
  const double r = 1e-3, len = 0.01;
  SolverSettings set;
  set.domain.lo = Vec3(0, -0.01, -0.01);
  set.domain.hi = Vec3(len, 0.01, 0.01);
  set.domain.periodic = {true, false, false};
  set.gravity = Vec3::Zero();
  set.dt = kDefaultRayleighFraction * rayleigh_time_step(r, to_material(kSoil));
  set.skin = 0.1 * r;
  set.rolling = RollingModel::kEpsd;
  // A − B = (1.9 mm, 0.2 mm, 0): overlap ≈ 0.09 mm.
  auto make = [&](double xa, double xb) {
    ParticleState s;
    s.add_sphere(Vec3(xa, 0.2e-3, 0), r, kSoil.density, soil);
    s.add_sphere(Vec3(xb, 0, 0), r, kSoil.density, soil);
    s.velocity[0] = Vec3(0.3, 0.05, 0.02);  // both drift along +x; relative sliding and pressing
    s.velocity[1] = Vec3(0.35, -0.05, 0);
    s.angular_velocity[0] = Vec3(0, 0, 20);
    s.angular_velocity[1] = Vec3(5, 0, -10);
    return Solver(set, table, s);
  };
  Solver across = make(0.4e-3, len - 1.5e-3);  // A just inside lo, B just inside hi
  Solver inside = make(len / 2 + 0.95e-3, len / 2 - 0.95e-3);
  const double f0 = inside.state().force[0].norm();  // the initial contact force, the scale
  REQUIRE(f0 > 0);
  double worst_force = 0, worst_torque = 0;
  for (int k = 0; k <= 2000; ++k) {
    const ParticleState& p = across.state();
    const ParticleState& q = inside.state();
    for (std::uint32_t id = 0; id < 2; ++id) {
      const std::size_t i = index_of_id(p, id), j = index_of_id(q, id);
      worst_force = std::max(worst_force, (p.force[i] - q.force[j]).norm() / f0);
      worst_torque = std::max(worst_torque, (p.torque[i] - q.torque[j]).norm() / (f0 * r));
    }
    if (k < 2000) {
      across.step();
      inside.step();
    }
  }
  INFO("worst force difference " << worst_force << " F0, torque " << worst_torque << " F0 R");
  CHECK(worst_force < 1e-9);
  CHECK(worst_torque < 1e-9);
  const ParticleState& p = across.state();
  const ParticleState& q = inside.state();
  for (std::uint32_t id = 0; id < 2; ++id) {
    const std::size_t i = index_of_id(p, id), j = index_of_id(q, id);
    CHECK((p.velocity[i] - q.velocity[j]).norm() < 1e-9 * 0.3);
    CHECK((p.angular_velocity[i] - q.angular_velocity[j]).norm() < 1e-9 * 20);
  }
  const Vec3 dp =
      set.domain.minimum_image(p.position[index_of_id(p, 0)] - p.position[index_of_id(p, 1)]);
  const Vec3 dq = q.position[index_of_id(q, 0)] - q.position[index_of_id(q, 1)];
  CHECK((dp - dq).norm() < 1e-9 * r);
  // B has crossed the face and been wrapped (0.35 m/s × 2000 dt ≫ 1.5 mm).
  CHECK(p.position[index_of_id(p, 1)].x() < 0.5 * len);
  // And the contact happened: the spheres' relative velocity changed.
  CHECK((q.velocity[index_of_id(q, 0)] - Vec3(0.3, 0.05, 0.02)).norm() > 1e-3);
}

// ------------------------------------------------------------------------------------------
// Contact history survives neighbour-list rebuilds: a large sphere sliding over a row of
// small ones under gravity, with a skin so small that the lists are rebuilt every few
// steps, follows the same trajectory as with a skin so large that they are never rebuilt,
// to 1e-9 of the natural scales. Sensitivity: dropping the history every 50 steps (by
// restarting a solver from the state) moves the result by far more than that.
TEST_CASE("Contact history survives neighbour-list rebuilds", "[dem][history]") {
  const ScopedThreads one_thread(1);
  MaterialTable table;
  const auto soil = table.add(to_material(kSoil));
  table.set_interaction(soil, soil, {0.3, 0.0, 0.5});
  table.finalize(0.0);
  const double r = 0.005, big = 0.01, v0 = 0.3;
  ParticleState s;
  const double row_z = r - static_overlap(kSoil, r, sphere_mass(r, kSoil.density) * kG);
  for (int k = 0; k < 10; ++k) s.add_sphere(Vec3(2 * r * k, 0, row_z), r, kSoil.density, soil);
  // The slider rests in the first gap (touching spheres 0 and 1, slightly pressed).
  const double h = std::sqrt((big + r) * (big + r) - r * r) - 2e-6;
  const std::size_t slider = s.add_sphere(Vec3(r, 0, row_z + h), big, kSoil.density, soil);
  s.velocity[slider] = Vec3(v0, 0, 0);
  const std::uint32_t slider_id = s.id[slider];
  SolverSettings set;
  set.domain.lo = Vec3(-0.1, -0.1, -0.05);
  set.domain.hi = Vec3(0.3, 0.1, 0.15);
  Plane floor;
  floor.material = soil;
  set.walls.push_back(floor);
  set.dt = kDefaultRayleighFraction * rayleigh_time_step(r, to_material(kSoil));
  set.rolling = RollingModel::kNone;
  const long steps = static_cast<long>(0.15 / set.dt);

  struct Track {
    std::vector<Vec3> x, v, w;
    std::uint64_t builds = 0;
  };
  auto run = [&](double skin, long restart_every) {
    set.skin = skin;
    Track t;
    auto solver = std::make_unique<Solver>(set, table, s);
    for (long k = 1; k <= steps; ++k) {
      solver->step();
      if (restart_every > 0 && k % restart_every == 0)
        solver = std::make_unique<Solver>(set, table, solver->state());  // history lost
      if (k % 100 == 0) {
        const ParticleState& p = solver->state();
        const std::size_t i = index_of_id(p, slider_id);
        t.x.push_back(p.position[i]);
        t.v.push_back(p.velocity[i]);
        t.w.push_back(p.angular_velocity[i]);
      }
    }
    t.builds = solver->neighbor_builds();
    return t;
  };
  const Track small = run(0.01 * r, 0);
  const Track large = run(0.1, 0);
  const Track lossy = run(0.1, 50);
  auto worst_diff = [&](const Track& a, const Track& b) {
    double d = 0;
    for (std::size_t k = 0; k < a.x.size(); ++k) {
      d = std::max(d, (a.x[k] - b.x[k]).norm() / big);
      d = std::max(d, (a.v[k] - b.v[k]).norm() / v0);
      d = std::max(d, (a.w[k] - b.w[k]).norm() * big / v0);
    }
    return d;
  };
  const double diff = worst_diff(small, large), lossy_diff = worst_diff(lossy, large);
  INFO("builds: small skin " << small.builds << ", large skin " << large.builds
                             << "; worst relative "
                             << "difference " << diff << " (history dropped: " << lossy_diff
                             << ")");
  if (verbose())
    std::printf("history: builds %llu/%llu diff %.3e lossy %.3e travel %.4f\n",
                static_cast<unsigned long long>(small.builds),
                static_cast<unsigned long long>(large.builds), diff, lossy_diff,
                small.x.back().x() - r);
  CHECK(large.builds == 1);
  CHECK(small.builds > 100);
  CHECK(small.x.back().x() - r > 2 * r);  // it has moved over at least one sphere
  CHECK(diff < 1e-9);
  CHECK(lossy_diff > 1e-6);  // the comparison would see lost history
}
