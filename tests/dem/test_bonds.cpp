// Checks of the parallel bond (dem/bond_law.h) and the bond set (dem/bond_set.h):
// breakage in each mode, the elastic stiffness of each mode, frame indifference, a bonded
// cantilever against beam theory, creation, re-forming, reordering, validation and thread
// independence.
//
// The particles are driven here, not by the solver: either kinematically (velocities and
// positions prescribed, then BondSet::compute) or with the integrator (kick_drift, forces,
// kick). Every expected value is written from the physics in the comments, never taken
// from the code under test; each check states its tolerance.
#include <catch2/catch.hpp>

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <numbers>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "dem/bond_set.h"
#include "dem/integrator.h"
#include "dem_test_support.h"

namespace {

using namespace furrow::dem;
using furrow::dem::test::index_of_id;
using furrow::dem::test::ScopedThreads;

constexpr double kPi = std::numbers::pi;
constexpr double kInf = std::numeric_limits<double>::infinity();

// The study's calibrated clay bond (clay-furrow-study.md, "Calibrated parameters").
constexpr double kSn = 4.71e7;     // N/m³
constexpr double kSt = 2.32e6;     // N/m³
constexpr double kSigma = 2.75e6;  // Pa
constexpr double kTau = 23080.0;   // Pa
constexpr double kLambda = 1.1;
constexpr double kRho = 1689.0;  // kg/m³, clay
constexpr double kR = 1e-3;      // m

// Disk properties written from the definitions: R_b = λR, A = πR_b², I = πR_b⁴/4, J = πR_b⁴/2.
constexpr double kRb = kLambda * kR;
const double kA = kPi * kRb * kRb;
const double kI = kPi * kRb * kRb * kRb * kRb / 4.0;
const double kJ = kPi * kRb * kRb * kRb * kRb / 2.0;

BondPairSettings clay_pair(double sn = kSn, double st = kSt, double sigma = kSigma,
                           double tau = kTau, double zeta = 0.0) {
  BondPairSettings p;
  p.enabled = true;
  p.normal_stiffness = sn;
  p.shear_stiffness = st;
  p.normal_strength = sigma;
  p.shear_strength = tau;
  p.damping_ratio = zeta;
  return p;
}

BondSettings one_material(const BondPairSettings& p, double contact_ratio = 1.01) {
  BondSettings s;
  s.disk_radius_ratio = kLambda;
  s.contact_radius_ratio = contact_ratio;
  s.material_count = 1;
  s.pairs = {p};
  return s;
}

Domain open_box(double half) {
  Domain d;
  d.lo = Vec3::Constant(-half);
  d.hi = Vec3::Constant(half);
  return d;
}

/// Two equal spheres touching along x: particle 0 (id 0, the bond's i) at (2R, 0, 0),
/// particle 1 (id 1, j) at the origin, so the bond normal n (j → i) is +x and the contact
/// point is at (R, 0, 0).
struct BondedPair {
  ParticleState s;
  Domain d = open_box(1.0);
  BondSet bonds;
  double time = 0.0;

  explicit BondedPair(const BondPairSettings& p) : bonds(one_material(p)) {
    s.add_sphere(Vec3(2.0 * kR, 0, 0), kR, kRho, 0);
    s.add_sphere(Vec3::Zero(), kR, kRho, 0);
    REQUIRE(bonds.create(s, d, 0.0) == 1);
    REQUIRE(bonds.index_i(0) == 0);
    REQUIRE(bonds.index_j(0) == 1);
  }

  /// One kinematic step: positions advance with the prescribed velocities, then the bond.
  void step(double dt) {
    for (std::size_t p = 0; p < s.size(); ++p) s.position[p] += dt * s.velocity[p];
    time += dt;
    bonds.compute(s, d, dt, time);
  }
};

// ------------------------------------------------------------------------------------------
// 1–3: breakage in each mode, within one step's increment.

TEST_CASE("bond breaks in pure tension when -F_n reaches sigma_c A", "[bond][unit]") {
  const ScopedThreads one(1);
  BondedPair b(clay_pair());
  // i recedes along n at v: the normal spring stretches by v dt per step, so after k steps
  // F_n = −S_n A v dt k, and σ = −F_n/A = S_n v dt k. v is chosen so that σ_c is reached
  // between increments (at k = 1000.5), i.e. the bond breaks at step k* = 1001.
  const double dt = 1e-6;
  const double v = kSigma / (1000.5 * kSn * dt);
  const double dsigma = kSn * v * dt;  // stress increment per step, Pa
  b.s.velocity[0] = Vec3(v, 0, 0);
  double last_fn = 0.0;
  int steps = 0;
  while (b.bonds.intact_count() == 1 && steps < 2000) {
    last_fn = b.bonds.history(0).normal_force;
    b.step(dt);
    ++steps;
  }
  REQUIRE(b.bonds.broken_count() == 1);
  CHECK(steps == 1001);
  // The last intact force lies within one increment below σ_c A.
  CHECK(-last_fn < kSigma * kA);
  CHECK(-last_fn > (kSigma - dsigma) * kA * (1 - 1e-12));
  const BondBreak& br = b.bonds.breaks().at(0);
  CHECK(br.mode == BondBreakMode::kTensionBending);
  CHECK(br.normal_stress >= kSigma);
  CHECK(br.normal_stress <= (kSigma + dsigma) * (1 + 1e-12));
  CHECK(br.shear_stress == Approx(0.0).margin(1e-9 * kTau));
  CHECK(br.time == Approx(1001 * dt).epsilon(1e-12));
  CHECK(br.id_i == 0);
  CHECK(br.id_j == 1);
  // Equal spheres: the bond centre is midway between the centres (tolerance 1e-12 m).
  const Vec3 mid = 0.5 * (b.s.position[0] + b.s.position[1]);
  CHECK((br.position - mid).norm() < 1e-12);
  // From the breaking step on, no force.
  CHECK(b.bonds.force(0).norm() == 0.0);
  CHECK_FALSE(b.bonds.bonded(0, 1));
  b.s.force.assign(2, Vec3::Zero());
  b.s.torque.assign(2, Vec3::Zero());
  b.step(dt);
  b.bonds.add_forces(b.s);
  CHECK(b.s.force[0].norm() == 0.0);
  CHECK(b.s.torque[1].norm() == 0.0);
  CHECK(b.bonds.breaks().size() == 1);
}

TEST_CASE("bond does not break in compression, then breaks after sigma_c/S_n net stretch",
          "[bond][unit]") {
  const ScopedThreads one(1);
  // A stiff bond (so the compression stays a small fraction of R): S_n = 1e10 N/m³,
  // σ_c = 1e5 Pa. Compress to 3σ_c (F_n = 3σ_c A > 0, σ = −3σ_c): Potyondy–Cundall's σ
  // counts tension only, so the bond holds. Then pull: F_n = S_n A (compression − stretch),
  // so it breaks once the net stretch from the creation distance reaches σ_c/S_n.
  const double sn = 1e10, sigma = 1e5;
  BondedPair b(clay_pair(sn, kSt, sigma, kTau));
  const double dt = 1e-6;
  const double v = 1e-3;                                                  // m/s
  const double du = v * dt;                                               // m per step
  const int n_in = static_cast<int>(std::ceil(3.0 * sigma / (sn * du)));  // to 3σ_c
  b.s.velocity[0] = Vec3(-v, 0, 0);
  for (int k = 0; k < n_in; ++k) b.step(dt);
  CHECK(b.bonds.intact_count() == 1);
  CHECK(b.bonds.history(0).normal_force >= 3.0 * sigma * kA * (1 - 1e-9));
  CHECK(b.bonds.normal_stress(0) <= -3.0 * sigma * (1 - 1e-9));
  b.s.velocity[0] = Vec3(v, 0, 0);
  int n_out = 0;
  while (b.bonds.intact_count() == 1 && n_out < 10 * n_in) {
    b.step(dt);
    ++n_out;
  }
  REQUIRE(b.bonds.broken_count() == 1);
  // Net stretch at breakage: (n_out − n_in) du ∈ [σ_c/S_n, σ_c/S_n + du] (one increment,
  // plus 1e-6 relative for the rounding of the accumulated sum).
  const double stretch = (n_out - n_in) * du;
  CHECK(stretch >= sigma / sn * (1 - 1e-6));
  CHECK(stretch <= sigma / sn + du * (1 + 1e-6));
}

TEST_CASE("bond breaks in shear when |F_t| reaches tau_c A (centres at fixed distance)",
          "[bond][unit]") {
  const ScopedThreads one(1);
  BondedPair b(clay_pair());
  // j fixed at the origin; i orbits it about y at rate Ω without spinning, at the fixed
  // distance d = 2R. Then v_rel = v_i = Ω × x_i, purely tangential with |v_t| = Ω d, and
  // ω_rel = 0. In the frame turning with the pair every increment −S_t A v_t dt points the
  // same way, so |F_t| = S_t A Ω d dt k after k steps, provided the stored force turns with
  // n: the orbit turns the pair by ~5 rad before it breaks, with the study's soft S_t. (In
  // a planar motion re-projecting F_t onto the new tangent plane would do as well; the
  // 3-D case is the rigid-rotation test below.) Ω puts τ_c between increments: break at step 1001.
  const double dt = 1e-6;
  const double d = 2.0 * kR;
  const double omega = kTau / (1000.5 * kSt * d * dt);
  const double dtau = kSt * omega * d * dt;  // shear stress increment per step, Pa
  const Vec3 axis = Vec3::UnitY();
  const Vec3 x0(d, 0, 0);
  int steps = 0;
  double last_ft = 0.0;
  double worst_normal_part = 0.0, worst_alignment = 0.0;
  while (b.bonds.intact_count() == 1 && steps < 2000) {
    last_ft = b.bonds.history(0).shear_force.norm();
    ++steps;
    const double t = steps * dt;
    b.s.position[0] = Eigen::AngleAxisd(omega * t, axis) * x0;
    b.s.velocity[0] = (omega * axis).cross(b.s.position[0]);
    b.time = t;
    b.bonds.compute(b.s, b.d, dt, t);
    if (b.bonds.intact(0)) {
      const Vec3 n = b.s.position[0].normalized();
      const Vec3 ft = b.bonds.history(0).shear_force;
      worst_normal_part = std::max(worst_normal_part, std::abs(ft.dot(n)) / ft.norm());
      // F_t opposes i's tangential velocity: 1 + cos(angle) should be 0.
      worst_alignment =
          std::max(worst_alignment, 1.0 + ft.normalized().dot(b.s.velocity[0].normalized()));
      CHECK(std::abs(b.bonds.history(0).normal_force) < 1e-9 * kTau * kA);
    }
  }
  REQUIRE(b.bonds.broken_count() == 1);
  CHECK(steps == 1001);
  CHECK(last_ft < kTau * kA);
  CHECK(last_ft > (kTau - dtau) * kA * (1 - 1e-9));
  const BondBreak& br = b.bonds.breaks().at(0);
  CHECK(br.mode == BondBreakMode::kShearTwist);
  CHECK(br.shear_stress >= kTau);
  CHECK(br.shear_stress <= (kTau + dtau) * (1 + 1e-9));
  CHECK(worst_normal_part < 1e-12);
  CHECK(worst_alignment < 1e-10);
}

TEST_CASE("bond breaks in twist at M_n = tau_c J / R_b and in bending at |M_t| = sigma_c I / R_b",
          "[bond][unit]") {
  const ScopedThreads one(1);
  const double dt = 1e-6;
  SECTION("twist") {
    BondedPair b(clay_pair());
    // i spins about n at ω, j held: M_n = −S_t J ω dt k; τ = |M_n| R_b/J = S_t R_b ω dt k.
    const double w = kTau / (1000.5 * kSt * kRb * dt);
    const double dm = kSt * kJ * w * dt;  // moment increment, N·m
    b.s.angular_velocity[0] = w * Vec3::UnitX();
    double last = 0.0;
    int steps = 0;
    while (b.bonds.intact_count() == 1 && steps < 2000) {
      last = b.bonds.history(0).twist_moment;
      b.step(dt);
      ++steps;
    }
    REQUIRE(b.bonds.broken_count() == 1);
    CHECK(steps == 1001);
    CHECK(last < 0.0);  // resists the spin
    CHECK(-last < kTau * kJ / kRb);
    CHECK(-last > kTau * kJ / kRb - dm * (1 + 1e-9));
    CHECK(b.bonds.breaks().at(0).mode == BondBreakMode::kShearTwist);
  }
  SECTION("bending") {
    BondedPair b(clay_pair());
    // ω_i = ω y, ω_j = −ω y with equal arms: the contact points do not move relative to each
    // other (v_rel = −R(ω_i + ω_j) × n = 0), ω_rel = 2ω y: M_t = −S_n I 2ω dt k, and
    // σ = |M_t| R_b/I = 2 S_n R_b ω dt k.
    const double w = kSigma / (1000.5 * 2.0 * kSn * kRb * dt);
    const double dm = kSn * kI * 2.0 * w * dt;
    b.s.angular_velocity[0] = w * Vec3::UnitY();
    b.s.angular_velocity[1] = -w * Vec3::UnitY();
    double last = 0.0;
    int steps = 0;
    while (b.bonds.intact_count() == 1 && steps < 2000) {
      last = b.bonds.history(0).bend_moment.norm();
      CHECK(b.bonds.history(0).shear_force.norm() == 0.0);
      b.step(dt);
      ++steps;
    }
    REQUIRE(b.bonds.broken_count() == 1);
    CHECK(steps == 1001);
    CHECK(last < kSigma * kI / kRb);
    CHECK(last > kSigma * kI / kRb - dm * (1 + 1e-9));
    CHECK(b.bonds.breaks().at(0).mode == BondBreakMode::kTensionBending);
  }
}

// ------------------------------------------------------------------------------------------
// 4: elastic stiffness of each mode, and the signs of forces and torques.

TEST_CASE("bond stiffness in each mode is S_n A, S_t A, S_t J, S_n I", "[bond][unit]") {
  const ScopedThreads one(1);
  // Unbreakable, so only the springs matter. Small motions (1e-4 R or rad per run) over 100
  // steps; the incremental law is exact for these fixed-axis motions, so the tolerance is
  // 1e-9 relative (rounding of the accumulated sums).
  const double dt = 1e-6;
  const int steps = 100;
  const double tol = 1e-9;
  BondedPair b(clay_pair(kSn, kSt, kInf, kInf));
  auto run = [&] {
    for (int k = 0; k < steps; ++k) b.step(dt);
    b.s.force.assign(2, Vec3::Zero());
    b.s.torque.assign(2, Vec3::Zero());
    b.bonds.add_forces(b.s);
  };
  // Angular momentum balance about the origin: Σ x × F + τ = 0 (an internal interaction).
  auto angular_balance = [&] {
    Vec3 l = Vec3::Zero();
    for (int p = 0; p < 2; ++p) l += b.s.position[p].cross(b.s.force[p]) + b.s.torque[p];
    return l.norm();
  };
  SECTION("normal: F_n / stretch = -S_n A") {
    const double v = 1e-4 * kR / (steps * dt);
    b.s.velocity[0] = Vec3(v, 0, 0);
    run();
    const double stretch = v * dt * steps;
    // Tension pulls i back towards j (−x) and j towards i.
    CHECK(b.s.force[0].x() / stretch == Approx(-kSn * kA).epsilon(tol));
    CHECK(b.s.force[1].x() / stretch == Approx(kSn * kA).epsilon(tol));
    CHECK(b.s.torque[0].norm() == 0.0);
  }
  SECTION("shear: F_t / slip = -S_t A; lever torques resist the spins") {
    // ω_i = ω_j = ω y with the centres held: i's surface point at c (c − x_i = −R x) moves
    // at ω y × (−R x) = Rω z, j's (c − x_j = +R x) at ω y × (R x) = −Rω z. So the slip rate
    // is v_rel = 2Rω z, with no relative rotation (no bending). Slip u = 2Rω t; the force on
    // i is F_t = −S_t A u z.
    const double w = 1e-4 / (steps * dt);
    b.s.angular_velocity[0] = w * Vec3::UnitY();
    b.s.angular_velocity[1] = w * Vec3::UnitY();
    run();
    const double slip = 2.0 * kR * w * dt * steps;
    CHECK(b.s.force[0].z() / slip == Approx(-kSt * kA).epsilon(tol));
    CHECK(b.s.force[1].z() / slip == Approx(kSt * kA).epsilon(tol));
    CHECK(std::abs(b.s.force[0].x()) < tol * kSt * kA * slip);
    // Free body: F_t = −S_t A u z acts on i at c − x_i = −R x: τ_i = (−R x) × (−S_t A u z)
    // = −R S_t A u y. On j, −F_t at c − x_j = +R x: τ_j = R x × (S_t A u z) = −R S_t A u y.
    // Both oppose the spins (+y), as the slip resists them.
    CHECK(b.s.torque[0].y() == Approx(-kR * kSt * kA * slip).epsilon(tol));
    CHECK(b.s.torque[1].y() == Approx(-kR * kSt * kA * slip).epsilon(tol));
    CHECK(b.bonds.history(0).bend_moment.norm() == 0.0);
    CHECK(angular_balance() < tol * kR * kSt * kA * slip);
  }
  SECTION("twist: M_n / angle = -S_t J") {
    const double w = 1e-4 / (steps * dt);
    b.s.angular_velocity[0] = w * Vec3::UnitX();
    run();
    const double angle = w * dt * steps;
    CHECK(b.s.torque[0].x() / angle == Approx(-kSt * kJ).epsilon(tol));
    CHECK(b.s.torque[1].x() / angle == Approx(kSt * kJ).epsilon(tol));
    CHECK(b.s.force[0].norm() == 0.0);
    CHECK(angular_balance() < tol * kSt * kJ * angle);
  }
  SECTION("bending: |M_t| / relative angle = S_n I") {
    // ω_i = ω z, ω_j = −ω z: no slip at the contact point, relative rotation 2ω t about z.
    const double w = 1e-4 / (steps * dt);
    b.s.angular_velocity[0] = w * Vec3::UnitZ();
    b.s.angular_velocity[1] = -w * Vec3::UnitZ();
    run();
    const double angle = 2.0 * w * dt * steps;
    CHECK(b.s.torque[0].z() / angle == Approx(-kSn * kI).epsilon(tol));
    CHECK(b.s.torque[1].z() / angle == Approx(kSn * kI).epsilon(tol));
    CHECK(b.s.force[0].norm() == 0.0);
    CHECK(angular_balance() < tol * kSn * kI * angle);
  }
}

TEST_CASE("bond dashpot: damped normal oscillation decays by exp(-2 pi zeta / sqrt(1-zeta^2))",
          "[bond][unit]") {
  const ScopedThreads one(1);
  // j held (inv mass 0), i free along n: a single degree of freedom m ẍ + c ẋ + k x = 0 with
  // k = S_n A and c = 2ζ√(m k) (m* = m_i). Undamped period 2π√(m/k); with damping the
  // peaks of successive cycles shrink by exp(−2πζ/√(1−ζ²)). The integrator is velocity
  // Verlet with ω_0 dt = 0.01 (period error ~1e-5); peaks are sampled at steps (±dt over
  // ≥ 4 periods: ≤ 4e-4 of the period; amplitude error ~(ω_0 dt)²/8); the dashpot sees
  // half-step velocities (an O((ω_0 dt)²) shift of the effective damping). Tolerance 1e-3
  // on the period and on the decrement per period.
  for (double zeta : {0.0, 0.05}) {
    BondedPair b(clay_pair(kSn, kSt, kInf, kInf, zeta));
    b.s.inv_mass[1] = 0.0;
    b.s.inv_inertia[1] = 0.0;
    const double m = b.s.mass[0];
    const double k = kSn * kA;
    const double w0 = std::sqrt(k / m);
    const double dt = 0.01 / w0;
    b.s.velocity[0] = Vec3(1e-3, 0, 0);
    const double x_rest = b.s.position[0].x();
    std::vector<double> peak_t, peak_x;
    double prev2 = 0.0, prev1 = 0.0;
    double t = 0.0;
    for (int step = 0; step < 5 * 629; ++step) {
      kick_drift(b.s, dt);
      t += dt;
      b.s.force.assign(2, Vec3::Zero());
      b.s.torque.assign(2, Vec3::Zero());
      b.bonds.compute(b.s, b.d, dt, t);
      b.bonds.add_forces(b.s);
      kick(b.s, dt);
      const double x = b.s.position[0].x() - x_rest;
      if (step >= 2 && prev1 > prev2 && prev1 >= x && prev1 > 0) {
        peak_t.push_back(t - dt);
        peak_x.push_back(prev1);
      }
      prev2 = prev1;
      prev1 = x;
    }
    REQUIRE(peak_x.size() >= 4);
    const double periods = static_cast<double>(peak_x.size() - 1);
    const double period = (peak_t.back() - peak_t.front()) / periods;
    const double td = 2.0 * kPi / (w0 * std::sqrt(1.0 - zeta * zeta));
    CHECK(period == Approx(td).epsilon(1e-3));
    const double decrement = std::pow(peak_x.back() / peak_x.front(), 1.0 / periods);
    const double expected = std::exp(-2.0 * kPi * zeta / std::sqrt(1.0 - zeta * zeta));
    CHECK(decrement == Approx(expected).epsilon(1e-3));
  }
}

// ------------------------------------------------------------------------------------------
// 5: frame indifference.

/// Worst deviations seen while a pre-loaded pair turns rigidly by one full turn.
struct RigidTurn {
  double length = 0.0;     ///< max | |F_t|/|F_t0| − 1 |, same for M_t
  double direction = 0.0;  ///< max |F_t − Q F_t0| / |F_t0|, same for M_t
  double normal = 0.0;     ///< max |F_t·n| / |F_t0|, same for M_t
  double scalars = 0.0;    ///< max |M_n/M_n0 − 1|, and |F_n| / |F_t0|
};

RigidTurn rigid_turn(int steps) {
  BondedPair b(clay_pair(kSn, kSt, kInf, kInf));
  const double dt = 1e-6;
  // Pre-load: shear (both spin about y: slip along z), bending (about z) and twist (about
  // x), 100 steps each, as in the stiffness test.
  const double w = 1.0;  // rad/s
  auto load = [&](const Vec3& wi, const Vec3& wj) {
    b.s.angular_velocity[0] = wi;
    b.s.angular_velocity[1] = wj;
    for (int k = 0; k < 100; ++k) b.step(dt);
  };
  load(w * Vec3::UnitY(), w * Vec3::UnitY());
  load(w * Vec3::UnitZ(), -w * Vec3::UnitZ());
  load(w * Vec3::UnitX(), Vec3::Zero());
  const BondLaw::History h0 = b.bonds.history(0);
  REQUIRE(h0.shear_force.norm() > 0.0);
  REQUIRE(h0.bend_moment.norm() > 0.0);
  REQUIRE(h0.twist_moment != 0.0);
  const Vec3 axis = Vec3(0.3, 0.5, 0.8).normalized();
  const double omega = 2.0 * kPi / (steps * dt);
  const Vec3 c = 0.5 * (b.s.position[0] + b.s.position[1]);
  const Vec3 r0 = b.s.position[0] - c, r1 = b.s.position[1] - c;
  const double ft0 = h0.shear_force.norm(), mt0 = h0.bend_moment.norm();
  RigidTurn e;
  for (int k = 1; k <= steps; ++k) {
    const double t = k * dt;
    const Eigen::Matrix3d q = Eigen::AngleAxisd(omega * t, axis).toRotationMatrix();
    b.s.position[0] = c + q * r0;
    b.s.position[1] = c + q * r1;
    for (int p = 0; p < 2; ++p) {
      b.s.angular_velocity[p] = omega * axis;
      b.s.velocity[p] = (omega * axis).cross(b.s.position[p] - c);
    }
    b.bonds.compute(b.s, b.d, dt, t);
    const BondLaw::History& h = b.bonds.history(0);
    const Vec3 n = (b.s.position[0] - b.s.position[1]).normalized();
    e.length = std::max({e.length, std::abs(h.shear_force.norm() / ft0 - 1.0),
                         std::abs(h.bend_moment.norm() / mt0 - 1.0)});
    e.direction = std::max({e.direction, (h.shear_force - q * h0.shear_force).norm() / ft0,
                            (h.bend_moment - q * h0.bend_moment).norm() / mt0});
    e.normal = std::max(
        {e.normal, std::abs(h.shear_force.dot(n)) / ft0, std::abs(h.bend_moment.dot(n)) / mt0});
    e.scalars = std::max({e.scalars, std::abs(h.twist_moment / h0.twist_moment - 1.0),
                          std::abs(h.normal_force) / ft0});
  }
  return e;
}

TEST_CASE("bond under rigid rotation keeps its loads and turns them with the pair",
          "[bond][unit]") {
  const ScopedThreads one(1);
  // A pair pre-loaded in shear, bending and twist turns rigidly about its centre c at Ω
  // along a skew axis (with parts along and across n): x_p(t) = c + Q(t)(x_p(0) − c),
  // v_p = Ω × (x_p − c), ω_p = Ω. Then v_rel = Ω × (x_i − x_j) − (R Ω + R Ω) × n = 0 and
  // ω_rel = 0: no increments. A frame-indifferent bond keeps F_n, M_n, |F_t|, |M_t|, keeps
  // F_t and M_t in the tangent plane, and has F_t(t) = Q(t) F_t(0), M_t(t) = Q(t) M_t(0).
  // Tilt then spin reproduce a rotation by w = Ω dt to O(|w|³) per step (bond_law.h), so
  // after a full turn in N steps the direction error is O(N w³) = O(2π w²): second order in
  // dt. Tolerances: 1e-4 on the direction at N = 2000 (w = π/1000, 2π w² = 6e-5), and
  // halving the step must cut the error by 4 (between 3 and 5: second-order convergence;
  // an update that dropped the spin about n or the tilt would be wrong by O(1) and not
  // converge). Lengths and scalars: 1e-9 (rounding of N updates); tangent plane: 1e-12.
  const RigidTurn coarse = rigid_turn(2000);
  const RigidTurn fine = rigid_turn(4000);
  CHECK(coarse.length < 1e-9);
  CHECK(coarse.normal < 1e-12);
  CHECK(coarse.scalars < 1e-9);
  CHECK(coarse.direction < 1e-4);
  CHECK(fine.direction < coarse.direction / 3.0);
  CHECK(fine.direction > coarse.direction / 5.0);
}

// ------------------------------------------------------------------------------------------
// 6: bonded cantilever against beam theory.

TEST_CASE("bonded chain cantilever deflects as the Timoshenko beam of EI = S_n I L, GA = S_t A L",
          "[bond][unit]") {
  const ScopedThreads one(1);
  // N equal spheres of radius R on the x axis, centres 2R apart (bond length L = 2R),
  // sphere 0 held fixed (inv mass and inertia 0), a small load P along +z on the last.
  // Small deflections, statics. Bond e joins spheres e and e+1; its contact point is at
  // x_c = (2e+1)R; the tip is at x_tip = 2(N−1)R. Let w_k be the deflection and φ_k the
  // slope rotation (rotation about −y) of sphere k.
  //   Shear: the free body beyond bond e carries P, so bond e's shear force is P. Its slip
  //   is the displacement of e+1's contact point minus e's: (w_{e+1} − Rφ_{e+1}) −
  //   (w_e + Rφ_e) = P/(S_t A).
  //   Bending: bond e transmits the moment of P about its contact point,
  //   M_e = P (x_tip − x_c) = P R (2N − 3 − 2e), and φ_{e+1} − φ_e = M_e/(S_n I).
  // With w_0 = φ_0 = 0 this recurrence is the exact discrete-chain result. In closed form:
  // M is linear in x and sampled at the midpoints of the bonds, so φ at the centres equals
  // the continuum slope of a beam with EI = S_n I L: φ(x) = P(L_b x − x²/2)/EI, L_b = 2R(N−1)
  // (tip rotation P L_b²/(2EI) exactly). w sums R(φ_e + φ_{e+1}) — the trapezoidal rule on
  // the quadratic φ, low by L_b h² P/(12 EI) with h = 2R — plus (N−1) P/(S_t A) = P L_b/GA
  // with GA = S_t A L. So
  //   w_tip = P L_b³/(3EI) (1 − 1/(4(N−1)²)) + P L_b/(GA),
  // the Euler–Bernoulli + Timoshenko-shear cantilever less 0.25 % of the bending part at
  // N = 11. With the study's soft S_t the shear term is 4 % of the total.
  //
  // Dynamics: velocity Verlet from rest with the load applied at once, plus mass- and
  // inertia-proportional viscous damping (−c m v, −c I ω, no static effect) with c = 2ζ₁ω₁,
  // ζ₁ = 0.7 on the first bending mode ω₁ = 3.516 √(EI/(μ L_b⁴)), μ = m/L. Every mode then
  // decays at c/2 ≈ 34 /s; 0.6 s leaves e^{-20} of the transient. Deflection w_tip/L_b = 1e-4,
  // so geometric nonlinearity is ~1e-8. Tolerance: 1e-5 relative on the tip deflection and
  // rotation against the discrete result (seen: 1e-8), 0.5 % against the continuum
  // Timoshenko beam (which is 0.24 % stiffer in bending, as derived).
  const int n = 11;
  ParticleState s;
  for (int k = 0; k < n; ++k) s.add_sphere(Vec3(2.0 * kR * k, 0, 0), kR, kRho, 0);
  s.inv_mass[0] = 0.0;
  s.inv_inertia[0] = 0.0;
  Domain d = open_box(1.0);
  BondSet bonds(one_material(clay_pair()));
  REQUIRE(bonds.create(s, d, 0.0) == static_cast<std::size_t>(n - 1));

  const double L = 2.0 * kR;
  const double lb = L * (n - 1);
  const double ei = kSn * kI * L;
  const double ga = kSt * kA * L;
  const double w_continuum = lb * lb * lb / (3.0 * ei) + lb / ga;  // per unit P
  const double p_load = 1e-4 * lb / w_continuum;

  // Discrete-chain recurrence, per the derivation above.
  double w = 0.0, phi = 0.0;
  for (int e = 0; e < n - 1; ++e) {
    const double phi_next = phi + p_load * kR * (2 * n - 3 - 2 * e) / (kSn * kI);
    w += kR * (phi + phi_next) + p_load / (kSt * kA);
    phi = phi_next;
  }
  const double w_discrete = w, phi_discrete = phi;
  // The closed form agrees with the recurrence (checks the algebra, 1e-12).
  const double w_closed =
      p_load * lb * lb * lb / (3.0 * ei) * (1.0 - 1.0 / (4.0 * (n - 1) * (n - 1))) +
      p_load * lb / ga;
  CHECK(w_discrete == Approx(w_closed).epsilon(1e-12));
  CHECK(phi_discrete == Approx(p_load * lb * lb / (2.0 * ei)).epsilon(1e-12));

  const double m = s.mass[1];
  const double inertia = 0.4 * m * kR * kR;
  const double w1 = 3.516 * std::sqrt(ei / (m / L * lb * lb * lb * lb));
  const double c = 2.0 * 0.7 * w1;
  const double dt = 1e-5;  // highest chain frequency ~1e4 rad/s: ω dt ≈ 0.1
  double t = 0.0;
  for (int step = 0; step < 60000; ++step) {
    kick_drift(s, dt);
    t += dt;
    for (int k = 0; k < n; ++k) {
      s.force[k] = -c * m * s.velocity[k];
      s.torque[k] = -c * inertia * s.angular_velocity[k];
    }
    s.force[n - 1].z() += p_load;
    bonds.compute(s, d, dt, t);
    bonds.add_forces(s);
    kick(s, dt);
  }
  REQUIRE(bonds.intact_count() == static_cast<std::size_t>(n - 1));
  const double tip_w = s.position[n - 1].z();
  // Slope rotation is about −y: the orientation's rotation angle about y, negated.
  const Eigen::AngleAxisd aa(s.orientation[n - 1]);
  const double tip_phi = -(aa.angle() * aa.axis()).y();
  CHECK(tip_w == Approx(w_discrete).epsilon(1e-5));
  CHECK(tip_phi == Approx(phi_discrete).epsilon(1e-5));
  CHECK(tip_w == Approx(p_load * w_continuum).epsilon(5e-3));
  CHECK(s.velocity[n - 1].norm() < 1e-6 * tip_w / dt);
}

// ------------------------------------------------------------------------------------------
// 7–9: creation, no re-forming, reordering.

TEST_CASE("a broken bond never re-forms", "[bond][unit]") {
  const ScopedThreads one(1);
  BondedPair b(clay_pair(1e10, kSt, 1e5, kTau));
  const double dt = 1e-6;
  b.s.velocity[0] = Vec3(1.0, 0, 0);
  for (int k = 0; k < 1000 && b.bonds.intact_count() == 1; ++k) b.step(dt);
  REQUIRE(b.bonds.broken_count() == 1);
  // Push them back closer than contact (overlapping by 1 % of R), well inside the
  // formation distance 1.01 · 2R.
  b.s.velocity[0].setZero();
  b.s.position[0] = Vec3(1.99 * kR, 0, 0);
  CHECK(b.bonds.create(b.s, b.d, b.time) == 0);
  CHECK(b.bonds.broken_count() == 1);
  CHECK(b.bonds.intact_count() == 0);
  CHECK(b.bonds.size() == 1);
  CHECK_FALSE(b.bonds.bonded(0, 1));
  // And an intact bond is not doubled by a second create().
  BondedPair fresh(clay_pair());
  CHECK(fresh.bonds.create(fresh.s, fresh.d, 0.0) == 0);
  CHECK(fresh.bonds.size() == 1);
}

/// Random spheres in a box; radii in [0.8, 1.2] R, materials 0 or 1.
ParticleState random_spheres(std::size_t count, const Domain& d, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ParticleState s;
  for (std::size_t p = 0; p < count; ++p) {
    Vec3 x;
    for (int k = 0; k < 3; ++k) x[k] = d.lo[k] + u(rng) * (d.hi[k] - d.lo[k]);
    s.add_sphere(x, kR * (0.8 + 0.4 * u(rng)), kRho, static_cast<std::uint16_t>(u(rng) < 0.5));
  }
  return s;
}

BondSettings two_materials(double contact_ratio, bool cross_enabled) {
  BondSettings bs;
  bs.disk_radius_ratio = kLambda;
  bs.contact_radius_ratio = contact_ratio;
  bs.material_count = 2;
  bs.pairs.assign(4, clay_pair());
  bs.pairs[1].enabled = bs.pairs[2].enabled = cross_enabled;
  return bs;
}

TEST_CASE("create() finds all and only the pairs within ratio (R_i + R_j), across periodic faces",
          "[bond][unit]") {
  const ScopedThreads one(1);
  SECTION("random set against a brute-force search") {
    // Periodic in x and y, closed in z; one box 3 cells wide in x (the stencil then covers
    // the whole axis: no pair may be found twice).
    Domain d;
    d.lo = Vec3(0, 0, 0);
    d.hi = Vec3(7.5 * kR, 30 * kR, 20 * kR);
    d.periodic = {true, true, false};
    const double ratio = 1.2;
    for (std::uint32_t seed : {1u, 2u}) {
      ParticleState s = random_spheres(400, d, seed);
      BondSet bonds(two_materials(ratio, false));
      const std::size_t formed = bonds.create(s, d, 0.5);
      std::set<std::pair<std::uint32_t, std::uint32_t>> expected, got;
      for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j) {
          const double cut = ratio * (s.radius[i] + s.radius[j]);
          if (s.material[i] != s.material[j]) continue;  // cross pair disabled
          if (d.minimum_image(s.position[i] - s.position[j]).norm() < cut)
            expected.insert({std::min(s.id[i], s.id[j]), std::max(s.id[i], s.id[j])});
        }
      for (std::size_t k = 0; k < bonds.size(); ++k) {
        CHECK(bonds.id_i(k) < bonds.id_j(k));
        CHECK(s.id[bonds.index_i(k)] == bonds.id_i(k));
        CHECK(bonds.created_at(k) == 0.5);
        // R_b = λ min(R_i, R_j), 1e-15 relative.
        CHECK(bonds.params(k).radius ==
              Approx(kLambda * std::min(s.radius[bonds.index_i(k)], s.radius[bonds.index_j(k)]))
                  .epsilon(1e-15));
        got.insert({bonds.id_i(k), bonds.id_j(k)});
      }
      REQUIRE(expected.size() > 50);
      CHECK(formed == expected.size());
      CHECK(got.size() == bonds.size());  // no duplicates
      CHECK(got == expected);
      // With the cross pair enabled, the remaining cross pairs are added.
      BondSet all(two_materials(ratio, true));
      std::size_t expected_all = 0;
      for (std::size_t i = 0; i < s.size(); ++i)
        for (std::size_t j = i + 1; j < s.size(); ++j)
          if (d.minimum_image(s.position[i] - s.position[j]).norm() <
              ratio * (s.radius[i] + s.radius[j]))
            ++expected_all;
      CHECK(all.create(s, d, 0.0) == expected_all);
    }
  }
  SECTION("pairs across a periodic face, not across a closed one; the distance is strict") {
    Domain d;
    d.lo = Vec3::Zero();
    d.hi = Vec3(50 * kR, 50 * kR, 50 * kR);
    d.periodic = {true, false, false};
    ParticleState s;
    // Across the periodic x faces: 1.1 R apart through the face (< 1.01 · 2R): bonds.
    s.add_sphere(Vec3(0.5 * kR, 10 * kR, 10 * kR), kR, kRho, 0);
    s.add_sphere(Vec3(50 * kR - 0.6 * kR, 10 * kR, 10 * kR), kR, kRho, 0);
    // Near the closed y faces, 1.1 R apart only through the face: no bond.
    s.add_sphere(Vec3(25 * kR, 0.5 * kR, 30 * kR), kR, kRho, 0);
    s.add_sphere(Vec3(25 * kR, 50 * kR - 0.6 * kR, 30 * kR), kR, kRho, 0);
    // Just inside and just outside 1.01 · 2R.
    s.add_sphere(Vec3(10 * kR, 30 * kR, 40 * kR), kR, kRho, 0);
    s.add_sphere(Vec3(10 * kR + 2.0199 * kR, 30 * kR, 40 * kR), kR, kRho, 0);
    s.add_sphere(Vec3(30 * kR, 30 * kR, 40 * kR), kR, kRho, 0);
    s.add_sphere(Vec3(30 * kR + 2.0201 * kR, 30 * kR, 40 * kR), kR, kRho, 0);
    BondSet bonds(one_material(clay_pair()));
    CHECK(bonds.create(s, d, 0.0) == 2);
    CHECK(bonds.bonded(0, 1));
    CHECK(bonds.bonded(1, 0));
    CHECK_FALSE(bonds.bonded(2, 3));
    CHECK(bonds.bonded(4, 5));
    CHECK_FALSE(bonds.bonded(6, 7));
    // The periodic bond is unstressed at creation and pulls across the face when stretched.
    s.velocity[0] = Vec3(1e-3, 0, 0);  // id 0 = i moves away from id 1 (at the far face)
    const double dt = 1e-6;
    for (std::size_t p = 0; p < s.size(); ++p) s.position[p] += dt * s.velocity[p];
    bonds.compute(s, d, dt, dt);
    const double expected_fn = -kSn * kA * 1e-3 * dt;
    CHECK(bonds.history(0).normal_force == Approx(expected_fn).epsilon(1e-6));
    CHECK(bonds.force(0).x() == Approx(expected_fn).epsilon(1e-6));  // n = +x through the face
  }
  SECTION("disabled material pairs are skipped") {
    Domain d = open_box(1.0);
    ParticleState s;
    s.add_sphere(Vec3(0, 0, 0), kR, kRho, 0);
    s.add_sphere(Vec3(2 * kR, 0, 0), kR, kRho, 1);
    s.add_sphere(Vec3(4 * kR, 0, 0), kR, kRho, 1);
    BondSet bonds(two_materials(1.01, false));
    CHECK(bonds.create(s, d, 0.0) == 1);
    CHECK_FALSE(bonds.bonded(0, 1));
    CHECK(bonds.bonded(1, 2));
    s.material[2] = 2;  // outside the table
    BondSet other(two_materials(1.01, false));
    CHECK_THROWS_AS(other.create(s, d, 0.0), std::invalid_argument);
  }
}

/// Random velocities and spins, for the reorder and thread tests.
void randomise_motion(ParticleState& s, std::uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  for (std::size_t p = 0; p < s.size(); ++p) {
    s.velocity[p] = 1e-3 * Vec3(g(rng), g(rng), g(rng));
    s.angular_velocity[p] = 1.0 * Vec3(g(rng), g(rng), g(rng));
  }
}

void kinematic_steps(ParticleState& s, BondSet& bonds, const Domain& d, int steps, double dt) {
  for (int k = 0; k < steps; ++k) {
    for (std::size_t p = 0; p < s.size(); ++p) s.position[p] += dt * s.velocity[p];
    bonds.compute(s, d, dt, (k + 1) * dt);
  }
}

TEST_CASE("bonds survive a reorder of the particles", "[bond][unit]") {
  const ScopedThreads one(1);
  // A dense random cluster with a generous contact radius, so that every particle has
  // several bonds. Run both copies, permute one (state and bonds with the same order),
  // step both once more: every particle's force and torque must be bit-identical, since
  // the bond order — and so each particle's summation order — does not change.
  Domain d;
  d.lo = Vec3::Zero();
  d.hi = Vec3::Constant(8 * kR);
  ParticleState a = random_spheres(40, d, 7);
  BondSet ba(two_materials(1.5, true));
  REQUIRE(ba.create(a, d, 0.0) > 40);
  randomise_motion(a, 8);
  const double dt = 1e-5;
  kinematic_steps(a, ba, d, 20, dt);
  ParticleState b = a;
  BondSet bb = ba;
  std::vector<std::uint32_t> order(a.size());
  for (std::uint32_t k = 0; k < order.size(); ++k) order[k] = k;
  std::shuffle(order.begin(), order.end(), std::mt19937(9));
  b.permute(order);
  // Permuting without telling the bonds is caught.
  BondSet stale = bb;
  CHECK_THROWS_AS(stale.compute(b, d, dt, 0.0), std::logic_error);
  bb.reorder(order);
  for (std::size_t k = 0; k < bb.size(); ++k) {
    CHECK(b.id[bb.index_i(k)] == bb.id_i(k));
    CHECK(b.id[bb.index_j(k)] == bb.id_j(k));
    CHECK(bb.bonded(bb.index_j(k), bb.index_i(k)));
  }
  kinematic_steps(a, ba, d, 1, dt);
  kinematic_steps(b, bb, d, 1, dt);
  for (auto* st : {&a, &b}) {
    st->force.assign(st->size(), Vec3::Zero());
    st->torque.assign(st->size(), Vec3::Zero());
  }
  ba.add_forces(a);
  bb.add_forces(b);
  bool any = false;
  for (std::size_t p = 0; p < a.size(); ++p) {
    const std::size_t q = index_of_id(b, a.id[p]);
    CHECK(a.force[p] == b.force[q]);
    CHECK(a.torque[p] == b.torque[q]);
    any = any || a.force[p].norm() > 0.0;
  }
  CHECK(any);
  CHECK_THROWS_AS(bb.reorder(std::vector<std::uint32_t>(a.size(), 0)), std::invalid_argument);
}

// ------------------------------------------------------------------------------------------
// 10–11: validation, thread independence.

TEST_CASE("BondSettings::validate names the bad key and value", "[bond][unit]") {
  auto message = [](const BondSettings& s) {
    try {
      s.validate();
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  auto contains = [](const std::string& text, const std::string& part) {
    INFO(text);
    return text.find(part) != std::string::npos;
  };
  const BondSettings good = one_material(clay_pair());
  CHECK(message(good).empty());
  {
    BondSettings s = good;
    s.disk_radius_ratio = -1.0;
    const std::string m = message(s);
    CHECK(contains(m, "disk_radius_ratio"));
    CHECK(contains(m, "-1"));
    CHECK(contains(m, "> 0"));
    CHECK_THROWS_AS(BondSet(s), std::invalid_argument);
  }
  {
    BondSettings s = good;
    s.contact_radius_ratio = 0.9;
    const std::string m = message(s);
    CHECK(contains(m, "contact_radius_ratio"));
    CHECK(contains(m, "0.9"));
    CHECK(contains(m, ">= 1"));
  }
  struct Field {
    double BondPairSettings::*member;
    const char* name;
    double bad;
  };
  for (const Field& f : {Field{&BondPairSettings::normal_stiffness, "normal_stiffness", 0.0},
                         Field{&BondPairSettings::shear_stiffness, "shear_stiffness", -5.0},
                         Field{&BondPairSettings::shear_stiffness, "shear_stiffness",
                               std::numeric_limits<double>::quiet_NaN()},
                         Field{&BondPairSettings::normal_stiffness, "normal_stiffness", kInf},
                         Field{&BondPairSettings::normal_strength, "normal_strength", 0.0},
                         Field{&BondPairSettings::shear_strength, "shear_strength", -2.5},
                         Field{&BondPairSettings::damping_ratio, "damping_ratio", -0.1}}) {
    BondSettings s = good;
    s.pairs[0].*f.member = f.bad;
    const std::string m = message(s);
    CHECK(contains(m, std::string("pairs[0,0].") + f.name));
    char value[32];
    std::snprintf(value, sizeof value, "%g", f.bad);
    CHECK(contains(m, value));
    // A disabled pair is not checked.
    s.pairs[0].enabled = false;
    CHECK(message(s).empty());
  }
  {
    BondSettings s = two_materials(1.0, true);
    s.pairs[1].shear_strength = 1.0;  // (0,1) differs from (1,0)
    const std::string m = message(s);
    CHECK(contains(m, "pairs[0,1]"));
    CHECK(contains(m, "symmetric"));
    s = two_materials(1.0, true);
    s.pairs.pop_back();
    CHECK(contains(message(s), "pairs has 3 entries"));
  }
  CHECK_THROWS_AS(good.pair(0, 1), std::out_of_range);
}

TEST_CASE("bond forces are bit-identical at 1 and 2 threads", "[bond][unit]") {
  Domain d;
  d.lo = Vec3::Zero();
  d.hi = Vec3::Constant(14 * kR);
  d.periodic = {true, true, true};
  const ParticleState start = [&] {
    ParticleState s = random_spheres(300, d, 21);
    randomise_motion(s, 22);
    return s;
  }();
  auto run = [&](int threads) {
    const ScopedThreads scope(threads);
    ParticleState s = start;
    BondSet bonds(two_materials(1.3, true));
    bonds.create(s, d, 0.0);
    kinematic_steps(s, bonds, d, 5, 1e-5);
    s.force.assign(s.size(), Vec3::Constant(0.125));  // add_forces adds to what is there
    s.torque.assign(s.size(), Vec3::Zero());
    bonds.add_forces(s);
    return std::make_pair(s, bonds.size());
  };
  const auto [one, count1] = run(1);
  const auto [two, count2] = run(2);
  REQUIRE(count1 > 200);
  CHECK(count1 == count2);
  std::size_t differing = 0;
  for (std::size_t p = 0; p < one.size(); ++p)
    if (one.force[p] != two.force[p] || one.torque[p] != two.torque[p]) ++differing;
  CHECK(differing == 0);
}

}  // namespace

TEST_CASE("a bond's strengths scaled by 1.5 break it in tension at 1.5 sigma_c A", "[bond][unit]") {
  const ScopedThreads one(1);
  BondedPair b(clay_pair());
  b.bonds.scale_strength(0, 1.5);
  CHECK(b.bonds.params(0).normal_strength == 1.5 * kSigma);
  CHECK(b.bonds.params(0).shear_strength == 1.5 * kTau);
  CHECK(b.bonds.params(0).normal_stiffness == kSn);  // stiffness untouched
  // As in the pure-tension case above: σ = S_n v dt k reaches 1.5 σ_c between increments
  // (at k = 1500.75), so the bond breaks at step 1501 instead of 1001.
  const double dt = 1e-6;
  const double v = 1.5 * kSigma / (1500.75 * kSn * dt);
  b.s.velocity[0] = Vec3(v, 0, 0);
  int steps = 0;
  while (b.bonds.intact_count() == 1 && steps < 3000) {
    b.step(dt);
    ++steps;
  }
  REQUIRE(b.bonds.broken_count() == 1);
  CHECK(steps == 1501);
  CHECK(b.bonds.breaks().at(0).normal_stress >= 1.5 * kSigma);
  // Bad factors and bond indices are refused.
  CHECK_THROWS_AS(b.bonds.scale_strength(0, 0.0), std::invalid_argument);
  CHECK_THROWS_AS(b.bonds.scale_strength(0, -2.0), std::invalid_argument);
  CHECK_THROWS_AS(b.bonds.scale_strength(0, kInf), std::invalid_argument);
  CHECK_THROWS_AS(b.bonds.scale_strength(1, 2.0), std::invalid_argument);
}
