// JKR cohesion (EDEM version 2): the contact radius solve, the force–overlap curve of real
// collisions against the analytic curve, pull-off and tear-off, the hysteresis energy, and a
// particle hanging under a mesh ceiling. The analytic values are written here from the JKR
// relations (F(a), δ(a)) and solved by bisection, independently of dem/jkr.h's closed form.
#include <catch2/catch.hpp>

#include "dem/contact_law.h"
#include "dem/jkr.h"
#include "dem/solver.h"
#include "dem_test_support.h"
#include "mesh_test_support.h"

#include <cmath>
#include <numbers>
#include <vector>

using namespace furrow::dem;
using furrow::dem::test::ScopedThreads;
using furrow::dem::test::sphere_mass;

namespace {

constexpr double kPi = std::numbers::pi;

// The JKR relations, parametrised by the contact radius a.
double delta_of_a(double a, double r, double e, double gamma) {
  return a * a / r - std::sqrt(4.0 * kPi * gamma * a / e);
}
double force_of_a(double a, double r, double e, double gamma) {
  return 4.0 * e * a * a * a / (3.0 * r) - 4.0 * std::sqrt(kPi * gamma * e * a * a * a);
}
// Tear-off radius, where dδ/da = 0: a_c³ = πγR²/(4E).
double a_tear(double r, double e, double gamma) { return std::cbrt(kPi * gamma * r * r / (4 * e)); }

// Stable-branch a for an overlap δ ≥ δ(a_c), by bisection on the increasing branch a ≥ a_c.
double a_of_delta(double delta, double r, double e, double gamma) {
  double lo = a_tear(r, e, gamma);
  double hi = lo + std::sqrt(r * std::abs(delta)) + 4 * std::cbrt(4 * kPi * gamma * r * r / e);
  for (int it = 0; it < 200; ++it) {
    const double mid = 0.5 * (lo + hi);
    (delta_of_a(mid, r, e, gamma) < delta ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The clay of the study's material file (reduced shear modulus) and 65Mn.
struct Clay {
  double g = 1e7, nu = 0.4, rho = 1689;
  [[nodiscard]] double e() const { return 2 * (1 + nu) * g; }
};

MaterialTable jkr_table(double gamma_cc, double gamma_cs, double e_cc = 1.0, double mu = 0.5) {
  MaterialTable t;
  const Clay c;
  Material clay{"clay", c.rho, c.e(), c.nu, c.g};
  Material steel{"steel_65Mn", 7850, 7.9e10, 0.3, 7.9e10 / 2.6};
  const auto ic = t.add(clay), is = t.add(steel);
  PairInteraction cc{mu, 0.0, e_cc, gamma_cc};
  PairInteraction cs{mu, 0.0, e_cc, gamma_cs};
  t.set_interaction(ic, ic, cc);
  t.set_interaction(ic, is, cs);
  t.set_interaction(is, is, {mu, 0.0, 1.0, 0.0});
  t.finalize(0.0);
  return t;
}

}  // namespace

TEST_CASE("JKR contact radius: the closed form solves delta(a) on the stable branch",
          "[dem][jkr]") {
  const double r = 5e-4, e = 1.67e7;
  for (double gamma : {1e-6, 0.05, 2.798, 6.52, 50.0}) {
    const double a0 = std::cbrt(4 * kPi * gamma * r * r / e);
    const double scale = a0 * a0 / r;  // the overlap unit
    const double dc = jkr_tear_off_overlap(r, e, gamma);
    INFO("gamma " << gamma);
    CHECK(dc == Approx(delta_of_a(a_tear(r, e, gamma), r, e, gamma)).epsilon(1e-12));
    // From just above tear-off to overlaps 10^8 times the JKR scale.
    std::vector<double> ds;
    for (double u = 1e-9; u < 1.0; u *= 3) ds.push_back(dc * (1 - u));
    for (double x = -0.3; x < 1e8; x = x < 0.1 ? x + 0.05 : x * 1.7) ds.push_back(x * scale);
    for (double delta : ds) {
      const double a = jkr_contact_radius(delta, r, e, gamma);
      const double ref = a_of_delta(delta, r, e, gamma);
      INFO("delta " << delta << " (" << delta / scale << " scales), a " << a << " vs " << ref);
      REQUIRE(std::isfinite(a));
      // Near tear-off δ(a) is flat: compare the overlap the radius reproduces, not a itself.
      const double tol = std::max(1e-9 * std::abs(delta), 1e-12 * scale);
      CHECK(std::abs(delta_of_a(a, r, e, gamma) - delta) < tol);
      CHECK(a >= a_tear(r, e, gamma) * (1 - 1e-12));
      CHECK(std::abs(a - ref) < 1e-6 * ref + 1e-7 * a0);
    }
    // Below tear-off: the tear-off radius, finite.
    CHECK(jkr_contact_radius(2 * dc, r, e, gamma) == Approx(a_tear(r, e, gamma)).epsilon(1e-12));
  }
  // γ = 0: Hertz, a = √(R δ).
  CHECK(jkr_contact_radius(1e-6, r, e, 0.0) == Approx(std::sqrt(r * 1e-6)).epsilon(1e-15));
  CHECK(jkr_contact_radius(-1e-6, r, e, 0.0) == 0.0);
}

TEST_CASE("JKR with zero surface energy is Hertz-Mindlin", "[dem][jkr]") {
  const MaterialTable t = jkr_table(0.0, 0.0, 0.4);
  const PairParams& p = t.pair(0, 0);
  ContactGeometry g{};
  g.normal = Vec3(0.3, -0.2, 0.9).normalized();
  g.overlap = 3e-6;
  g.r_eff = 5e-4;
  g.m_eff = 3e-6;
  g.v_rel = Vec3(0.01, 0.02, -0.03);
  g.omega_i = Vec3(1, 2, 3);
  g.omega_j = Vec3(-1, 0, 2);
  g.arm_i = g.arm_j = 1e-3;
  g.inertia_i = g.inertia_j = 1e-12;
  g.dt = 1e-6;
  JkrStandardRolling::History hj{};
  HertzMindlinStandardRolling::History hh{};
  for (int k = 0; k < 5; ++k) {
    const ContactResult rj = JkrStandardRolling::compute(p, g, hj);
    const ContactResult rh = HertzMindlinStandardRolling::compute(p, g, hh);
    CHECK((rj.force - rh.force).norm() < 1e-12 * rh.force.norm());
    CHECK((rj.torque_i - rh.torque_i).norm() <= 1e-12 * rh.torque_i.norm());
    g.overlap *= 1.1;
  }
}

TEST_CASE("JKR friction is limited by the repulsive part of the normal force", "[dem][jkr]") {
  const MaterialTable t = jkr_table(6.52, 2.798, 1.0, 0.5);
  const PairParams& p = t.pair(0, 0);
  ContactGeometry g{};
  g.normal = Vec3::UnitZ();
  g.r_eff = 5e-4;
  g.m_eff = 3e-6;
  g.v_rel = Vec3(1.0, 0, 0);  // fast sliding: the spring saturates at once
  g.omega_i = g.omega_j = Vec3::Zero();
  g.arm_i = g.arm_j = 1e-3;
  g.inertia_i = g.inertia_j = 1e-12;
  g.dt = 1e-3;
  const double e = p.e_star, gamma = p.surface_energy;
  for (double delta : {-0.5e-6, 0.0, 2e-6, 2e-5}) {
    JkrNoRolling::History h{};
    h.normal.touching = true;
    g.overlap = delta;
    const ContactResult res = JkrNoRolling::compute(p, g, h);
    const double a = a_of_delta(delta, g.r_eff, e, gamma);
    const double repulsive = 4 * e * a * a * a / (3 * g.r_eff);
    INFO("delta " << delta);
    CHECK(res.normal_force == Approx(force_of_a(a, g.r_eff, e, gamma)).epsilon(1e-8));
    const Vec3 ft = res.force - res.normal_force * g.normal;
    CHECK(ft.norm() == Approx(0.5 * repulsive).epsilon(1e-8));
    CHECK(ft.x() < 0);
  }
}

TEST_CASE("JKR with the net-load option limits friction and rolling by the net normal force",
          "[dem][jkr]") {
  const MaterialTable t = jkr_table(6.52, 2.798, 1.0, 0.5);
  PairParams p = t.pair(0, 0);
  p.rolling_friction = 0.1;
  ContactGeometry g{};
  g.normal = Vec3::UnitZ();
  g.r_eff = 5e-4;
  g.m_eff = 3e-6;
  g.v_rel = Vec3(1.0, 0, 0);  // fast sliding: the spring saturates at once
  g.omega_i = Vec3(0, 10.0, 0);
  g.omega_j = Vec3::Zero();
  g.arm_i = g.arm_j = 1e-3;
  g.inertia_i = g.inertia_j = 1e-12;
  g.dt = 1e-3;
  const double e = p.e_star, gamma = p.surface_energy;
  // At δ ≤ 0 the adhesion exceeds the elastic part (net < 0): no friction and no rolling
  // torque, where the repulsive law still has both; at δ > 0 here the net force is > 0.
  for (double delta : {-0.5e-6, 0.0, 2e-6, 2e-5}) {
    JkrNetStandardRolling::History h{};
    JkrStandardRolling::History hr{};
    h.normal.touching = hr.normal.touching = true;
    g.overlap = delta;
    const ContactResult res = JkrNetStandardRolling::compute(p, g, h);
    const ContactResult rep = JkrStandardRolling::compute(p, g, hr);
    const double a = a_of_delta(delta, g.r_eff, e, gamma);
    const double net = force_of_a(a, g.r_eff, e, gamma);
    INFO("delta " << delta << " net " << net);
    CHECK(res.normal_force == Approx(net).epsilon(1e-8));
    CHECK(res.normal_force == rep.normal_force);  // the normal force itself is unchanged
    const Vec3 ft = res.force - res.normal_force * g.normal;
    CHECK(ft.norm() == Approx(0.5 * std::max(net, 0.0)).margin(1e-12));
    // Rolling torque on i: the tangential lever plus −μ_r F R ω̂ (standard model).
    const Vec3 lever = -g.arm_i * g.normal.cross(ft);
    const Vec3 rolling = res.torque_i - lever;
    CHECK(rolling.norm() == Approx(0.1 * std::max(net, 0.0) * g.arm_i).margin(1e-15));
  }
}

namespace {

// One slow collision without damping (e = 1): a particle meets a partner (another particle,
// a plane or a mesh plate), loads, unloads and tears off. Records (overlap, force) per step.
struct Collision {
  std::vector<double> overlap, force;
  double ke_before = 0, ke_after = 0;
  double r_eff = 0;
  bool separated = false;
};

enum class Partner { kParticle, kPlane, kMesh };

Collision collide(Partner partner, double gamma, double speed_factor, double skin_factor) {
  const ScopedThreads one(1);
  const double r = 1e-3;
  const Clay c;
  MaterialTable t = jkr_table(gamma, gamma);
  const double e_star = t.pair(0, partner == Partner::kParticle ? 0 : 1).e_star;
  const double r_eff = partner == Partner::kParticle ? r / 2 : r;
  const double m = sphere_mass(r, c.rho);
  const double m_eff = partner == Partner::kParticle ? m / 2 : m;
  // Hysteresis energy, to pick a speed that tears the pair apart (see the energy test).
  const double dc = delta_of_a(a_tear(r_eff, e_star, gamma), r_eff, e_star, gamma);
  ParticleState s;
  SolverSettings st;
  st.domain.lo = Vec3(-0.02, -0.02, -0.02);
  st.domain.hi = Vec3(0.02, 0.02, 0.02);
  st.gravity = Vec3::Zero();
  st.dt = 2e-8;
  st.skin = skin_factor * std::abs(dc);
  st.normal = NormalModel::kJkr;
  st.rolling = RollingModel::kNone;
  const double gap0 = 0.5 * std::abs(dc);  // starts inside the tear-off gap: no force yet
  s.add_sphere(Vec3(0, 0, r + gap0), r, c.rho, 0);
  if (partner == Partner::kParticle) {
    s.add_sphere(Vec3(0, 0, -r), r, c.rho, 0);
  } else if (partner == Partner::kPlane) {
    Plane p;
    p.material = 1;
    st.walls.push_back(p);
  } else {
    MeshBodySettings b;
    b.name = "plate";
    b.mesh = furrow::dem::test::grid_plate(4, 4, 8 * r, 8 * r);
    b.material = 1;
    b.pose.position = Vec3(0.3 * r, 0.1 * r, 0);  // the contact inside a face
    st.meshes.push_back(b);
  }
  // Approach speed on the JKR energy scale πγR*|δ_c| (the loss is about 2.5 of it).
  const double u = speed_factor * std::sqrt(kPi * gamma * r_eff * std::abs(dc) / m_eff);
  s.velocity[0] = Vec3(0, 0, partner == Partner::kParticle ? -u / 2 : -u);
  if (partner == Partner::kParticle) s.velocity[1] = Vec3(0, 0, u / 2);
  Collision out;
  out.r_eff = r_eff;
  Solver solver(st, t, s);
  out.ke_before = solver.kinetic_energy();
  for (int k = 0; k < 400000; ++k) {
    solver.step();
    const ParticleState& q = solver.state();
    // Particles may be re-sorted: find the upper one by position.
    const std::size_t top = q.position[0].z() > (q.size() > 1 ? q.position[1].z() : -1) ? 0 : 1;
    const double zc = partner == Partner::kParticle ? q.position[1 - top].z() : -r;
    const double delta = 2 * r - (q.position[top].z() - zc);
    out.overlap.push_back(delta);
    out.force.push_back(q.force[top].z());
    if (delta < 2 * dc) {
      out.separated = true;
      break;
    }
  }
  out.ke_after = solver.kinetic_energy();
  return out;
}

// Energy lost in one V2 cycle: loading and unloading follow the same curve, but the
// attraction from δ = 0 down to tear-off, met on the way out, was absent on the way in:
// W = −∫_{δc}^{0} F dδ = −∫_{a_c}^{a_0} F(a) δ'(a) da (Simpson, in a).
double hysteresis_energy(double r, double e, double gamma) {
  const double ac = a_tear(r, e, gamma), a0 = std::cbrt(4 * kPi * gamma * r * r / e);
  const int n = 20000;
  const double h = (a0 - ac) / n;
  auto integrand = [&](double a) {
    const double ddelta = 2 * a / r - 0.5 * std::sqrt(4 * kPi * gamma / (e * a));
    return force_of_a(a, r, e, gamma) * ddelta;
  };
  double sum = integrand(ac) + integrand(a0);
  for (int k = 1; k < n; ++k) sum += (k % 2 ? 4 : 2) * integrand(ac + k * h);
  return -sum * h / 3;
}

}  // namespace

TEST_CASE("JKR V2 collision: the analytic curve, pull-off, tear-off and hysteresis energy",
          "[dem][jkr]") {
  const double gamma = 6.52;
  const Partner partners[] = {Partner::kParticle, Partner::kPlane, Partner::kMesh};
  const char* names[] = {"particle", "plane", "mesh plate"};
  for (int pi = 0; pi < 3; ++pi) {
    const Partner partner = partners[pi];
    // Skin smaller than the tear-off gap: the neighbour lists must reach the gap themselves.
    const Collision col = collide(partner, gamma, 3.0, 0.1);
    const MaterialTable t = jkr_table(gamma, gamma);
    const double e = t.pair(0, partner == Partner::kParticle ? 0 : 1).e_star;
    const double r = col.r_eff;
    const double dc = delta_of_a(a_tear(r, e, gamma), r, e, gamma);
    INFO(names[pi]);
    REQUIRE(col.separated);
    // Approach: no force until first touch, though the pair is inside the tear-off gap.
    std::size_t k = 0;
    for (; k < col.overlap.size() && col.overlap[k] <= 0; ++k) REQUIRE(col.force[k] == 0.0);
    REQUIRE(k < col.overlap.size());
    // First touch: onto the curve near F(0) = −(8/3)πγR*.
    CHECK(col.force[k] == Approx(-8.0 / 3.0 * kPi * gamma * r).epsilon(0.01));
    // The force on every later step in contact is the analytic F(δ) (no damping).
    double fmin = 0, delta_last = 0, worst = 0;
    for (std::size_t q = k; q < col.overlap.size(); ++q) {
      if (col.force[q] == 0.0) break;  // torn off
      const double a = a_of_delta(col.overlap[q], r, e, gamma);
      const double f_ref = force_of_a(a, r, e, gamma);
      worst = std::max(worst, std::abs(col.force[q] - f_ref) / (3 * kPi * gamma * r));
      fmin = std::min(fmin, col.force[q]);
      delta_last = col.overlap[q];
    }
    CHECK(worst < 1e-6);  // relative to the pull-off force
    // Pull-off: the force minimum along the curve is −3πγR*.
    CHECK(fmin == Approx(-3 * kPi * gamma * r).epsilon(1e-4));
    // Tear-off at δ_c, within one step's travel (≲ 1e-3 |δ_c| here).
    CHECK(delta_last == Approx(dc).epsilon(2e-3));
    CHECK(delta_last >= dc);
    // Energy: what was lost is the analytic hysteresis (1 %: the jump at first touch and
    // the last step before tear-off are resolved to a step's travel).
    const double w = hysteresis_energy(r, e, gamma);
    CHECK(col.ke_before - col.ke_after == Approx(w).epsilon(0.01));
  }
}

TEST_CASE("a clay sphere hangs under a 65Mn mesh ceiling when its weight is below the pull-off",
          "[dem][jkr][mesh]") {
  const ScopedThreads one(1);
  // R = 1 mm clay sphere under a flat plate: R* = R, pull-off 3πγR; it hangs iff
  // m g < 3πγR, i.e. γ > γ* = m g / (3πR). Gravity is raised 10⁴× so that γ* is of the order
  // of the study's values and the test exercises the same regime as a bed under the opener.
  const double r = 1e-3, g = 9.81e4;
  const Clay c;
  const double m = sphere_mass(r, c.rho);
  const double gamma_star = m * g / (3 * kPi * r);
  auto hangs = [&](double gamma) {
    MaterialTable t = jkr_table(gamma, gamma, 0.3);
    ParticleState s;
    s.add_sphere(Vec3(0, 0, -r + 1e-9), r, c.rho, 0);  // just touching the ceiling z = 0
    SolverSettings st;
    st.domain.lo = Vec3(-0.02, -0.02, -0.2);
    st.domain.hi = Vec3(0.02, 0.02, 0.01);
    st.gravity = Vec3(0, 0, -g);
    st.dt = 2e-7;
    st.skin = 0.1 * r;
    st.normal = NormalModel::kJkr;
    st.rolling = RollingModel::kNone;
    MeshBodySettings b;
    b.name = "ceiling";
    b.mesh = furrow::dem::test::grid_plate(4, 4, 8 * r, 8 * r);
    b.material = 1;
    b.pose.orientation = Quat(Eigen::AngleAxisd(kPi, Vec3::UnitX()));  // facing down
    st.meshes.push_back(b);
    Solver solver(st, t, s);
    for (int k = 0; k < 5000; ++k)
      solver.step();  // 1 ms: several contact periods; a free
                      // fall would cover 49 mm
    return solver.state().position[0].z() > -r - 1e-4;
  };
  INFO("gamma* = " << gamma_star << " J/m^2");
  CHECK(hangs(1.15 * gamma_star));
  CHECK_FALSE(hangs(0.85 * gamma_star));
}
