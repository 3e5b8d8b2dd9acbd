// Bonds combined with the base contact in the real Solver: while bonded the bond force adds
// to Hertz–Mindlin + JKR, after breakage only the base acts, the base can be switched off
// while bonded, and a bond survives neighbour rebuilds when it stretches far beyond the skin.
//
// The pair is pulled apart at a constant speed: both particles are made so heavy (density
// 10¹⁶ kg/m³) that the contact forces change their velocities by < 10⁻⁹ of the pull speed,
// and restitution is 1 (no damping), so the force on a particle at each step is the sum of
// the laws at that separation — compared with the JKR curve (solved here by bisection) and
// the bond's −S_n A (d − d₀) written from the physics.
#include <catch2/catch.hpp>

#include "dem/particle_generation.h"
#include "dem/solver.h"
#include "dem/time_step.h"
#include "dem_test_support.h"

#include <cmath>
#include <limits>
#include <numbers>

using namespace furrow::dem;
using furrow::dem::test::ScopedThreads;

namespace {

constexpr double kPi = std::numbers::pi;

double jkr_delta(double a, double r, double e, double g) {
  return a * a / r - std::sqrt(4 * kPi * g * a / e);
}
double jkr_force(double a, double r, double e, double g) {
  return 4 * e * a * a * a / (3 * r) - 4 * std::sqrt(kPi * g * e * a * a * a);
}
double jkr_force_at(double delta, double r, double e, double g) {
  double lo = std::cbrt(kPi * g * r * r / (4 * e));  // tear-off radius
  double hi = lo + std::sqrt(r * std::abs(delta)) + 4 * std::cbrt(4 * kPi * g * r * r / e);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (jkr_delta(mid, r, e, g) < delta ? lo : hi) = mid;
  }
  return jkr_force(0.5 * (lo + hi), r, e, g);
}
double jkr_tear_off(double r, double e, double g) {
  return -std::cbrt(27 * kPi * kPi * g * g * r / (16 * e * e));
}

struct PullCase {
  double normal_stiffness;  // S_n, N/m³
  double normal_strength;   // σ_c, Pa
  bool base_while_bonded = true;
  double pull_distance;  // m, total
};

struct PullRecord {
  std::vector<double> gap;     // −δ = d − (R_i + R_j), m
  std::vector<double> force;   // on the upper particle along +z, N
  std::vector<double> intact;  // bonds intact after the step
  std::uint64_t builds = 0;    // neighbour rebuilds during the pull
  double e_star = 0, gamma = 0, r_eff = 0, area = 0, d0 = 0, skin = 0;
  std::vector<BondBreak> breaks;
};

PullRecord pull(const PullCase& c) {
  const ScopedThreads one(1);
  const double r = 1e-3, rho = 1e16, u = 0.1, dt = 1e-7;
  MaterialTable t;
  const auto clay = t.add({"clay", rho, 2.8e7, 0.4, 1e7});
  const double gamma = 6.52;
  t.set_interaction(clay, clay, {0.5, 0.0, 1.0, gamma});
  t.finalize(0.0);
  SolverSettings st;
  st.domain.lo = Vec3(-0.01, -0.01, -0.01);
  st.domain.hi = Vec3(0.01, 0.01, 0.02);
  st.gravity = Vec3::Zero();
  st.dt = dt;
  st.skin = 0.05 * r;
  st.normal = NormalModel::kJkr;
  st.rolling = RollingModel::kNone;
  BondSettings b;
  b.material_count = 1;
  BondPairSettings bp;
  bp.enabled = true;
  bp.normal_stiffness = c.normal_stiffness;
  bp.shear_stiffness = 0.5 * c.normal_stiffness;
  bp.normal_strength = c.normal_strength;
  bp.shear_strength = 1e12;
  b.pairs = {bp};
  st.bonds = b;
  st.base_contact_while_bonded = c.base_while_bonded;
  const double d0 = 2 * r - 2e-6;  // touching with 2 µm overlap: bonds form, JKR touches
  ParticleState s;
  s.add_sphere(Vec3(0, 0, d0), r, rho, clay);
  s.add_sphere(Vec3(0, 0, 0), r, rho, clay);
  s.velocity[0] = Vec3(0, 0, u / 2);
  s.velocity[1] = Vec3(0, 0, -u / 2);
  Solver solver(st, t, s);
  PullRecord out;
  out.e_star = t.pair(0, 0).e_star;
  out.gamma = gamma;
  out.r_eff = r / 2;
  out.area = kPi * (1.1 * r) * (1.1 * r);
  out.d0 = d0;
  out.skin = st.skin;
  REQUIRE(solver.bonds() != nullptr);
  REQUIRE(solver.bonds()->size() == 1);
  const std::uint64_t builds0 = solver.neighbor_builds();
  const auto steps = static_cast<int>(c.pull_distance / (u * dt));
  for (int k = 0; k < steps; ++k) {
    solver.step();
    const ParticleState& q = solver.state();
    const std::size_t top = q.position[0].z() > q.position[1].z() ? 0 : 1;
    out.gap.push_back(q.position[top].z() - q.position[1 - top].z() - 2 * r);
    out.force.push_back(q.force[top].z());
    out.intact.push_back(static_cast<double>(solver.bonds()->intact_count()));
  }
  out.builds = solver.neighbor_builds() - builds0;
  out.breaks = solver.bonds()->breaks();
  return out;
}

}  // namespace

TEST_CASE("a bond adds to JKR while intact — after it breaks only JKR acts, until tear-off",
          "[dem][bond][jkr]") {
  // S_n = 10¹⁰ N/m³, σ_c = 3×10⁴ Pa: the bond breaks at a stretch σ_c/S_n = 3 µm (gap 1 µm),
  // inside the JKR tear-off gap (|δ_c| ≈ 10.8 µm), so JKR still holds after the break.
  const PullCase c{1e10, 3e4, true, 20e-6};
  const PullRecord p = pull(c);
  const double dc = jkr_tear_off(p.r_eff, p.e_star, p.gamma);
  const double stretch_break = c.normal_strength / c.normal_stiffness;
  REQUIRE(p.breaks.size() == 1);
  CHECK(p.breaks[0].mode == BondBreakMode::kTensionBending);
  CHECK(std::abs(p.breaks[0].position.z() - p.d0 / 2) < 20e-6);  // the bond centre
  double worst = 0;
  bool saw_jkr_only = false, saw_free = false;
  for (std::size_t k = 0; k < p.gap.size(); ++k) {
    const double delta = -p.gap[k];
    const double stretch = p.gap[k] + 2e-6;  // d − d₀
    const bool bonded = p.intact[k] > 0;
    const double f_jkr = delta >= dc ? jkr_force_at(delta, p.r_eff, p.e_star, p.gamma) : 0.0;
    const double f_bond = bonded ? -c.normal_stiffness * p.area * stretch : 0.0;
    if (bonded) {
      // Breaks within one step's stretch (10⁻⁸ m) of σ_c/S_n.
      CHECK(stretch < stretch_break + 1e-8 * 1.01);
    } else {
      CHECK(stretch > stretch_break - 1e-8 * 1.01);
      if (delta >= dc) saw_jkr_only = true;
      if (delta < dc * 1.001) saw_free = true;
    }
    worst =
        std::max(worst, std::abs(p.force[k] - (f_jkr + f_bond)) / (3 * kPi * p.gamma * p.r_eff));
  }
  CHECK(worst < 1e-6);
  CHECK(saw_jkr_only);
  CHECK(saw_free);
}

TEST_CASE("with the base contact off while bonded, a bonded pair feels the bond alone",
          "[dem][bond][jkr]") {
  const PullCase c{1e10, 3e4, false, 8e-6};
  const PullRecord p = pull(c);
  REQUIRE(p.breaks.size() == 1);
  double worst = 0;
  for (std::size_t k = 0; k < p.gap.size(); ++k) {
    const double stretch = p.gap[k] + 2e-6;
    // Bonded: the bond only. Broken: the pair is at negative overlap and, never having
    // touched as a base contact, JKR's approach rule gives no force either.
    const double f = p.intact[k] > 0 ? -c.normal_stiffness * p.area * stretch : 0.0;
    worst = std::max(worst, std::abs(p.force[k] - f));
  }
  CHECK(worst < 1e-9 * c.normal_strength * p.area);
}

TEST_CASE("a bond stretched far beyond the neighbour skin keeps pulling across rebuilds",
          "[dem][bond]") {
  // Soft bond (S_n A ≈ 38 N/m) stretched 0.6 mm: 12 skins, many neighbour rebuilds.
  const PullCase c{1e7, 1e5, true, 0.6e-3};
  const PullRecord p = pull(c);
  CHECK(p.builds >= 10);
  REQUIRE(p.breaks.empty());
  const std::size_t last = p.gap.size() - 1;
  const double stretch = p.gap[last] + 2e-6;
  CHECK(stretch > 11.9 * p.skin);  // pulled 0.6 mm = 12 skins, less the initial overlap
  CHECK(p.force[last] == Approx(-c.normal_stiffness * p.area * stretch).epsilon(1e-9));
}

TEST_CASE("bond stiffness enters the stable time step", "[dem][bond]") {
  ParticleState s;
  s.add_sphere(Vec3::Zero(), 1e-3, 1689, 0);
  s.add_sphere(Vec3(0.1, 0, 0), 2e-3, 1689, 0);
  BondSettings b;
  b.material_count = 1;
  BondPairSettings bp;
  bp.enabled = true;
  bp.normal_stiffness = 1e13;
  bp.shear_stiffness = 1e12;
  bp.normal_strength = bp.shear_strength = 1e6;
  b.pairs = {bp};
  // The smallest particle: m = 7.075e-6 kg; R_b = 1.1 mm, A = 3.801e-6 m²; stretch
  // dominates (S_n A/m = 5.37e12 s⁻² against 3.5 S_t A/m = 1.88e12, bending S_n I_b/I_p =
  // S_n π λ⁴ r²/(1.6 m) = 4.06e12); 12 bonds at contact_radius_ratio 1:
  // T_b = 2/√(12 · 5.37e12) = 2.49e-7 s.
  const double m = 1689 * 4.0 / 3.0 * kPi * 1e-9;
  const double w2 = 12 * 1e13 * kPi * 1.21e-6 / m;
  const double tb = bond_time_step(s, b);
  CHECK(tb == Approx(2 / std::sqrt(w2)).epsilon(1e-12));
  // Bonds formed out to 1.5 (R_i + R_j): 12 · 1.5³ bonds.
  BondSettings wide = b;
  wide.contact_radius_ratio = 1.5;
  CHECK(bond_time_step(s, wide) == Approx(tb / std::sqrt(1.5 * 1.5 * 1.5)).epsilon(1e-12));
  const double tr = 4.3e-5;  // a Rayleigh step far above it
  CHECK(choose_time_step(0.0, 0.2, tr, tb) == Approx(0.2 * tb).epsilon(1e-12));
  CHECK_THROWS_WITH(choose_time_step(1e-6, 0.2, tr, tb),
                    Catch::Contains("bond step") && Catch::Contains("1e-06"));
  CHECK(choose_time_step(0.3 * tb, 0.2, tr, tb) == 0.3 * tb);
  // Without enabled pairs there is no bond limit.
  b.pairs[0].enabled = false;
  CHECK(bond_time_step(s, b) == std::numeric_limits<double>::infinity());
}

// The solver's fused bond pass has a fixed summation order, and whether a bond is intact
// changes only between passes: one and two threads give bit-identical states with JKR and
// bonds, bonds breaking, the base contact on and off (compared by stable id).
TEST_CASE("JKR and bonds: bit-identical at 1 and 2 threads, with bonds breaking",
          "[dem][bond][jkr][determinism]") {
  MaterialTable table;
  const auto soil = table.add({"clay", 1689, 2.8e7, 0.4, 1e7});
  table.set_interaction(soil, soil, {0.5, 0.05, 0.3, 6.52});
  table.finalize(0.3);
  SolverSettings set;
  set.domain.lo = Vec3(0, 0, 0);
  set.domain.hi = Vec3(0.04, 0.04, 0.08);
  set.domain.periodic = {true, false, false};
  set.walls = box_walls(set.domain, soil, /*open_top=*/true);
  set.normal = NormalModel::kJkr;
  ParticleState s;
  InsertionSettings ins;
  ins.region_lo = Vec3(0, 0, 0);
  ins.region_hi = Vec3(0.04, 0.04, 0.06);
  ins.density = 1689;
  ins.material = soil;
  ins.velocity = Vec3(0.2, 0, -0.5);
  ins.seed = 7;
  insert_random(s, {{0.002, 0.6}, {0.003, 0.4}}, 400, ins);
  set.dt = 0.2 * rayleigh_time_step(s, table);
  set.skin = 0.0004;
  BondSettings b;
  b.material_count = 1;
  b.contact_radius_ratio = 1.05;
  BondPairSettings bp;
  bp.enabled = true;
  bp.normal_stiffness = 4.71e7;
  bp.shear_stiffness = 2.32e6;
  bp.normal_strength = 2e4;  // weak: the falling bed breaks some
  bp.shear_strength = 300;
  b.pairs = {bp};
  set.bonds = b;
  set.bond_formation_time = 600 * set.dt;  // mid-fall: the later impacts break bonds
  for (bool base : {true, false}) {
    set.base_contact_while_bonded = base;
    auto run = [&](int threads) {
      const ScopedThreads scoped(threads);
      Solver solver(set, table, s);
      for (int k = 0; k < 2000; ++k) solver.step();
      return solver;
    };
    const Solver one = run(1);
    const Solver two = run(2);
    INFO("base contact while bonded " << base << ": " << one.bonds()->size() << " bonds, "
                                      << one.bonds()->broken_count() << " broken, "
                                      << one.neighbor_builds() << " neighbour builds");
    CHECK(one.bonds()->size() > 100);
    CHECK(one.bonds()->broken_count() > 5);
    CHECK(one.neighbor_builds() > 2);
    CHECK(one.bonds()->broken_count() == two.bonds()->broken_count());
    const ParticleState& a = one.state();
    const ParticleState& c = two.state();
    REQUIRE(a.size() == c.size());
    std::size_t mismatches = 0;
    for (std::size_t i = 0; i < a.size(); ++i) {
      const std::size_t j = furrow::dem::test::index_of_id(c, a.id[i]);
      if (a.position[i] != c.position[j] || a.velocity[i] != c.velocity[j] ||
          a.angular_velocity[i] != c.angular_velocity[j])
        ++mismatches;
    }
    CHECK(mismatches == 0);
  }
}
