// Particle–mesh contacts: the closest-point geometry, one contact per touching patch,
// history carried across triangles, prescribed motion, and the exact wrench balance.
//
// References are independent of dem/: brute-force sampling of a triangle, the analytic
// plane of the same solver (the patch rule must make a mesh plane feel exactly like it),
// rigid-body kinematics, and Newton's third law summed from the particles' side.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <random>

#include "dem/mesh_forces.h"
#include "dem/mesh_topology.h"
#include "dem/particle_generation.h"
#include "dem_test_support.h"
#include "mesh_test_support.h"

namespace {

using namespace furrow::dem;
using namespace furrow::dem::test;
constexpr double kPi = std::numbers::pi;

// Clay-like soft spheres on steel, as in the study (G = 1e7 Pa keeps steps large).
MaterialTable soft_table(double mu, double e, double mu_r = 0.0) {
  MaterialTable t;
  Material clay;
  clay.name = "clay";
  clay.density = 1689;
  clay.poisson = 0.4;
  clay.shear_modulus = 1e7;
  clay.youngs_modulus = 2 * (1 + clay.poisson) * clay.shear_modulus;
  Material steel;
  steel.name = "steel";
  steel.density = 7850;
  steel.poisson = 0.3;
  steel.youngs_modulus = 7.9e10;
  steel.shear_modulus = steel.youngs_modulus / 2.6;
  const auto c = t.add(clay), s = t.add(steel);
  t.set_interaction(c, c, {mu, mu_r, e});
  t.set_interaction(c, s, {mu, mu_r, e});
  t.set_interaction(s, s, {mu, mu_r, e});
  t.finalize(0.3);
  return t;
}

}  // namespace

TEST_CASE("closest point on a triangle matches brute-force sampling", "[dem][mesh]") {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Vec3 p0(0, 0, 0), p1(1, 0.1, 0), p2(0.2, 0.9, 0.3);
  const std::array<std::uint32_t, 3> v{10, 11, 12};
  int counts[3] = {0, 0, 0};
  for (int trial = 0; trial < 300; ++trial) {
    const Vec3 x(2 * u(rng), 2 * u(rng), u(rng));
    const ClosestPoint cp = closest_point_on_triangle(x, p0, p1, p2, v);
    // Brute force: the nearest of 400² barycentric samples (spacing 1/400).
    double best = 1e300;
    for (int i = 0; i <= 400; ++i)
      for (int j = 0; i + j <= 400; ++j) {
        const Vec3 q = p0 + (i / 400.0) * (p1 - p0) + (j / 400.0) * (p2 - p0);
        best = std::min(best, (x - q).norm());
      }
    const double d = (x - cp.point).norm();
    INFO("trial " << trial);
    CHECK(d <= best + 1e-12);  // never farther than any sample
    CHECK(d >= best - 3e-3);   // and within the sampling spacing of the nearest one
    ++counts[cp.feature.kind];
    // The feature is where the point lies.
    if (cp.feature.kind == TriangleFeature::kVertex) {
      const Vec3& pv = cp.feature.a == 10 ? p0 : cp.feature.a == 11 ? p1 : p2;
      CHECK((cp.point - pv).norm() == 0.0);
    }
  }
  CHECK(counts[0] > 0);  // the sample hits all three kinds of region
  CHECK(counts[1] > 0);
  CHECK(counts[2] > 0);
}

TEST_CASE("mesh motion: constant velocity, rotation about an axis, piecewise path", "[dem][mesh]") {
  Pose start;
  start.position = Vec3(1, 2, 3);
  start.orientation = Quat(Eigen::AngleAxisd(0.3, Vec3(1, 1, 0).normalized()));
  Pose p;
  Twist w;
  SECTION("constant velocity") {
    MeshMotion m;
    m.segments.push_back(
        {std::numeric_limits<double>::infinity(), Vec3(0.5, 0, -0.1), Vec3::Zero(), Vec3::Zero()});
    m.evaluate(start, 2.0, p, w);
    CHECK((p.position - Vec3(2, 2, 2.8)).norm() < 1e-14);
    CHECK(p.orientation.angularDistance(start.orientation) < 1e-14);
    CHECK((w.linear - Vec3(0.5, 0, -0.1)).norm() < 1e-14);
  }
  SECTION("rotation about a fixed axis through a body point") {
    MeshMotion m;
    const Vec3 pivot_body(0.2, 0, 0);
    const Vec3 axis_point = start.to_world(pivot_body);
    m.segments.push_back({10.0, Vec3::Zero(), Vec3(0, 0, kPi / 4), pivot_body});
    m.evaluate(start, 2.0, p, w);  // a quarter turn about z through the pivot
    const Eigen::AngleAxisd quarter(kPi / 2, Vec3::UnitZ());
    CHECK((p.position - (axis_point + quarter * (start.position - axis_point))).norm() < 1e-12);
    CHECK(p.orientation.angularDistance(Quat(quarter) * start.orientation) < 1e-12);
    CHECK((p.to_world(pivot_body) - axis_point).norm() < 1e-12);  // the pivot stays put
    // Twist: the pivot's velocity is zero.
    CHECK(w.point_velocity(p, axis_point).norm() < 1e-12);
    m.evaluate(start, 12.0, p, w);  // after the segment: at rest, 10 s of turning done
    CHECK(w.angular.norm() == 0.0);
  }
  SECTION("piecewise path: continuous, twist equals the pose's derivative") {
    MeshMotion m;
    m.segments.push_back({0.5, Vec3(1, 0, 0), Vec3::Zero(), Vec3::Zero()});
    m.segments.push_back({1.0, Vec3(0, 0, -0.2), Vec3(0.1, 0.2, 0.3), Vec3(0.1, 0, 0)});
    for (double t : {0.25, 0.5 - 1e-9, 0.5 + 1e-9, 1.1}) {
      const double h = 1e-7;
      Pose a, b;
      Twist wa, wb;
      m.evaluate(start, t - h, a, wa);
      m.evaluate(start, t + h, b, wb);
      m.evaluate(start, t, p, w);
      INFO("t = " << t);
      CHECK((b.position - a.position).norm() < 1.2 * 2 * h * 1.1);  // continuous
      if (std::abs(t - 0.5) > 1e-6) {
        CHECK(((b.position - a.position) / (2 * h) - w.linear).norm() < 1e-6);
        const Eigen::AngleAxisd d(b.orientation * a.orientation.conjugate());
        CHECK((d.angle() / (2 * h) * d.axis() - w.angular).norm() < 1e-6);
      }
    }
  }
}

// A resting sphere on a plane of triangles feels the same force, and settles at the same
// height, as on the analytic plane — wherever it sits relative to edges and vertices.
TEST_CASE("a sphere settling on a mesh plane comes to the analytic plane's rest", "[dem][mesh]") {
  const ScopedThreads one(1);
  const double r = 0.005;
  const double h = 2 * r;  // grid step: the contact is far smaller than a triangle
  struct Spot {
    const char* name;
    double u, v;
  };
  const Spot spots[] = {{"face", 0.3, 0.6},
                        {"grid edge", 0.5, 0.0},
                        {"diagonal", 0.5, 0.5},
                        {"six-fold vertex", 0.0, 0.0},
                        {"near an edge", 0.5, 0.02}};
  auto run = [&](const Spot* spot) {
    MaterialTable t = soft_table(0.5, 0.3);
    ParticleState s;
    s.add_sphere(Vec3(0, 0, r * 1.2), r, 1689, 0);
    SolverSettings st;
    st.domain.lo = Vec3(-0.05, -0.05, -0.01);
    st.domain.hi = Vec3(0.05, 0.05, 0.05);
    st.gravity = Vec3(0, 0, -9.81);
    st.dt = 2e-6;
    st.skin = 0.2 * r;
    if (spot) {
      MeshBodySettings b;
      b.name = "plate";
      b.mesh = grid_plate(8, 8, 8 * h, 8 * h);
      b.material = 1;
      b.pose.position = Vec3(-spot->u * h, -spot->v * h, 0);  // the spot under the sphere
      st.meshes.push_back(b);
    } else {
      Plane p;
      p.material = 1;
      st.walls.push_back(p);
    }
    Solver solver(st, t, s);
    for (int k = 0; k < 40000; ++k) solver.step();  // 0.08 s: at rest
    const double fz = spot ? solver.mesh_wrench(0).force.z() : solver.wall_force(0).z();
    return std::pair{solver.state().position[0].z(), fz};
  };
  const auto [z_plane, f_plane] = run(nullptr);
  const double weight = sphere_mass(r, 1689) * 9.81;
  CHECK(std::abs(-f_plane - weight) < 1e-6 * weight);  // at rest on the plane
  for (const Spot& spot : spots) {
    const auto [z, f] = run(&spot);
    INFO(spot.name << ": rest height " << z << " vs plane " << z_plane << ", force " << f << " vs "
                   << f_plane);
    CHECK(std::abs(z - z_plane) < 1e-9 * r);
    CHECK(std::abs(f - f_plane) < 1e-6 * weight);
  }
}

// Rolling down a tilted plane of triangles, a sphere crosses edges and vertices while its
// tangential spring carries the static friction force (rolling without slip needs
// F_t = 2/7 m g sin θ). A history reset at an edge would drop that force to zero for a
// step; the run must match the analytic plane's step by step.
TEST_CASE("rolling across shared edges: continuous forces, history carried over", "[dem][mesh]") {
  const ScopedThreads one(1);
  const double r = 0.004, theta = 10.0 * kPi / 180.0;
  const Vec3 g = 9.81 * Vec3(std::sin(theta), 0, -std::cos(theta));  // tilted gravity
  auto make = [&](bool mesh) {
    ParticleState s;
    s.add_sphere(Vec3(-0.03, 0.0013, r - 1e-6), r, 1689, 0);
    SolverSettings st;
    st.domain.lo = Vec3(-0.05, -0.05, -0.01);
    st.domain.hi = Vec3(0.05, 0.05, 0.05);
    st.gravity = g;
    st.dt = 2e-6;
    st.skin = 0.2 * r;
    st.rolling = RollingModel::kNone;
    if (mesh) {
      MeshBodySettings b;
      b.name = "plate";
      b.mesh = grid_plate(90, 90, 0.09, 0.09);  // 1 mm triangles: many crossings
      b.material = 1;
      st.meshes.push_back(b);
    } else {
      Plane p;
      p.material = 1;
      st.walls.push_back(p);
    }
    return Solver(st, soft_table(0.5, 0.3), s);
  };
  Solver plane = make(false), mesh = make(true);
  double max_ft_diff = 0, max_fn_diff = 0, ft_steady = 0, fn_steady = 0;
  for (int k = 0; k < 50000; ++k) {  // 0.1 s, ~6 mm of rolling
    plane.step();
    mesh.step();
    const Vec3 fp = plane.wall_force(0), fm = mesh.mesh_wrench(0).force;
    if (k > 5000) {  // after the landing transient
      max_fn_diff = std::max(max_fn_diff, std::abs(fm.z() - fp.z()));
      max_ft_diff = std::max(max_ft_diff, (fm - fp).head<2>().norm());
      ft_steady = std::abs(fp.x());
      fn_steady = std::abs(fp.z());
    }
  }
  const double m = sphere_mass(r, 1689);
  INFO("tangential force " << ft_steady
                           << " N (2/7 m g sinθ = " << 2.0 / 7 * m * 9.81 * std::sin(theta)
                           << "), max difference mesh−plane " << max_ft_diff << " N");
  CHECK(std::abs(ft_steady - 2.0 / 7 * m * 9.81 * std::sin(theta)) < 0.02 * ft_steady);
  CHECK(max_ft_diff < 1e-6 * ft_steady);
  CHECK(max_fn_diff < 1e-6 * fn_steady);
  // It really crossed triangles (1 mm grid): it rolled more than 4 mm.
  CHECK(mesh.state().position[0].x() > -0.03 + 0.004);
  CHECK(std::abs(mesh.state().position[0].x() - plane.state().position[0].x()) < 1e-9);
}

// Over a convex fold the contact moves from one face through the edge to the other: the
// normal force must stay continuous (no spike, no double count, no gap).
TEST_CASE("sliding over a convex edge: the normal force is continuous", "[dem][mesh]") {
  const ScopedThreads one(1);
  const double r = 0.004, v = 0.02, fold = 4.0 * kPi / 180.0;
  ParticleState s;
  s.add_sphere(Vec3(-0.01, 0.0007, r), r, 1689, 0);
  s.velocity[0] = Vec3(v, 0, 0);
  SolverSettings st;
  st.domain.lo = Vec3(-0.05, -0.05, -0.02);
  st.domain.hi = Vec3(0.05, 0.05, 0.05);
  st.gravity = Vec3(0, 0, -9.81);
  st.dt = 2e-6;
  st.skin = 0.2 * r;
  st.rolling = RollingModel::kNone;
  MeshBodySettings b;
  b.name = "fold";
  b.mesh = folded_plate(6, 6, 0.03, 0.03, fold);
  b.material = 1;
  st.meshes.push_back(b);
  Solver solver(st, soft_table(0.0, 0.3), s);     // frictionless: slides at constant speed
  for (int k = 0; k < 20000; ++k) solver.step();  // settle the landing (0.04 s)
  const double weight = sphere_mass(r, 1689) * 9.81;
  double prev = solver.mesh_wrench(0).force.norm(), max_jump = 0, max_f = 0, min_f = 1e300;
  const double x0 = solver.state().position[0].x();
  for (int k = 0; k < 400000 && solver.state().position[0].x() < 0.012; ++k) {
    solver.step();
    const double f = solver.mesh_wrench(0).force.norm();
    max_jump = std::max(max_jump, std::abs(f - prev));
    max_f = std::max(max_f, f);
    min_f = std::min(min_f, f);
    prev = f;
    CHECK(solver.mesh_contact_stats().contacts == 1);
  }
  INFO("from x = " << x0 << " m: force between " << min_f << " and " << max_f << " N (weight "
                   << weight << " N), largest step-to-step change " << max_jump << " N");
  CHECK(solver.state().position[0].x() >= 0.012);  // it crossed the fold at x = 0
  CHECK(max_jump < 0.01 * weight);                 // stated: 1 % of the steady force per step
  CHECK(max_f < 1.05 * weight);                    // no double count at the edge
  CHECK(min_f > 0.7 * weight);                     // no gap (centripetal dip v²/r = 0.01 g)
}

namespace {

/// A closed cube of side a centred on the origin, outward normals (12 triangles).
std::shared_ptr<TriangleMesh> cube(double a) {
  auto m = std::make_shared<TriangleMesh>();
  m->name = "test cube";
  for (int k = 0; k < 8; ++k)
    m->vertices.emplace_back(a * ((k & 1) - 0.5), a * (((k >> 1) & 1) - 0.5),
                             a * (((k >> 2) & 1) - 0.5));
  const std::array<std::array<std::uint32_t, 4>, 6> faces{
      {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}}};
  for (const auto& f : faces) {  // each quad wound counter-clockwise seen from outside
    m->triangles.push_back({f[0], f[1], f[2]});
    m->triangles.push_back({f[0], f[2], f[3]});
  }
  return m;
}

ParticleState random_cluster(std::size_t n, const Vec3& lo, const Vec3& hi, double r,
                             std::uint64_t seed) {
  ParticleState s;
  InsertionSettings ins;
  ins.region_lo = lo;
  ins.region_hi = hi;
  ins.density = 1689;
  ins.material = 0;
  ins.seed = seed;
  insert_random(s, {{r, 0.5}, {0.6 * r, 0.5}}, n, ins);
  return s;
}

}  // namespace

// Newton's third law, from the particles' side: with gravity off and no other walls, the
// sum of all particle forces is what the mesh applied (pair forces cancel), and so is the
// sum of moments about the reference point (pair moments cancel for laws whose torques
// are equal and opposite: no rolling, or type-C rolling). The wrench the mesh reports
// must be exactly minus that, every step, to round-off (1e-9 of the sums of magnitudes).
TEST_CASE("a moving mesh's wrench is minus what it applies to the particles, every step",
          "[dem][mesh]") {
  const ScopedThreads one(1);  // small systems: barriers cost more than the work
  for (RollingModel rolling : {RollingModel::kNone, RollingModel::kEpsd}) {
    const double r = 0.002;
    ParticleState s = random_cluster(150, Vec3(0, -0.01, -0.01), Vec3(0.02, 0.01, 0.01), r, 3);
    SolverSettings st;
    st.domain.lo = Vec3(-0.05, -0.05, -0.05);
    st.domain.hi = Vec3(0.08, 0.05, 0.05);
    st.gravity = Vec3::Zero();
    st.dt = 5e-6;
    st.skin = 0.2 * 0.6 * r;
    st.rolling = rolling;
    MeshBodySettings b;
    b.name = "pusher";
    b.mesh = cube(0.012);
    b.material = 1;
    b.pose.position = Vec3(-0.0075, 0.002, 0.001);
    b.reference_point_body = Vec3(0.003, -0.001, 0.002);
    b.has_motion = true;  // pushes along +x while turning about z through its centre
    b.motion.segments.push_back({1.0, Vec3(0.5, 0, 0), Vec3(0, 0, 3.0), Vec3::Zero()});
    st.meshes.push_back(b);
    Solver solver(st, soft_table(0.5, 0.3, 0.1), s);
    double worst_f = 0, worst_t = 0;
    std::size_t steps_in_contact = 0;
    for (int k = 0; k < 4000; ++k) {  // 10 mm of travel into the cluster
      solver.step();
      const ParticleState& p = solver.state();
      const Wrench& w = solver.mesh_wrench(0);
      Vec3 f = Vec3::Zero(), t = Vec3::Zero();
      double f_scale = 0, t_scale = 0;
      for (std::size_t i = 0; i < p.size(); ++i) {
        f += p.force[i];
        t += (p.position[i] - w.point).cross(p.force[i]) + p.torque[i];
        f_scale += p.force[i].norm();
        t_scale += (p.position[i] - w.point).norm() * p.force[i].norm() + p.torque[i].norm();
      }
      if (w.force.norm() > 0) ++steps_in_contact;
      if (f_scale > 0) {
        worst_f = std::max(worst_f, (f + w.force).norm() / f_scale);
        worst_t = std::max(worst_t, (t + w.torque).norm() / t_scale);
      }
    }
    const Pose pose = solver.meshes().pose(0);
    INFO("rolling model " << int(rolling) << ": " << steps_in_contact
                          << " steps in contact; worst relative imbalance: force " << worst_f
                          << ", torque " << worst_t);
    CHECK(steps_in_contact > 2000);
    CHECK(worst_f < 1e-9);
    CHECK(worst_t < 1e-9);
    CHECK((solver.mesh_wrench(0).point - pose.to_world(b.reference_point_body)).norm() < 1e-15);
    CHECK(solver.max_relative_overlap() < 0.1);  // the candidates kept up with the motion
    CHECK(solver.mesh_candidate_builds() > solver.neighbor_builds());  // mesh-only rebuilds
  }
}

// A bed settled in a box of five meshed plates (floor and four walls, each a body) stands
// on them as it stands on the analytic box: the plates carry its weight, and the floor's
// share matches the plane box's.
TEST_CASE("a box made of meshes holds a settled bed: floor force equals its weight",
          "[dem][mesh]") {
  const ScopedThreads one(1);
  const double r = 0.002, a = 0.04;
  auto settle = [&](bool meshes) {
    ParticleState s = random_cluster(400, Vec3(-a / 2, -a / 2, 0), Vec3(a / 2, a / 2, 0.03), r, 11);
    SolverSettings st;
    st.domain.lo = Vec3(-a / 2, -a / 2, 0);
    st.domain.hi = Vec3(a / 2, a / 2, 0.06);
    st.gravity = Vec3(0, 0, -9.81);
    st.dt = 1.5e-5;
    st.skin = 0.3 * 0.6 * r;
    if (meshes) {
      auto plate = grid_plate(8, 12, a, 0.06);  // 5 mm squares, deeper than the bed
      const Vec3 normals[] = {Vec3::UnitZ(), Vec3::UnitX(), -Vec3::UnitX(), Vec3::UnitY(),
                              -Vec3::UnitY()};
      for (int w = 0; w < 5; ++w) {
        MeshBodySettings b;
        b.name = "plate" + std::to_string(w);
        b.mesh = w == 0 ? grid_plate(8, 8, a, a) : plate;
        b.material = 1;
        if (w == 0) {
          b.pose.orientation = Quat::Identity();
        } else {  // plate z → the inward normal, plate y (its long side) → up
          Eigen::Matrix3d rot;
          rot.col(1) = Vec3::UnitZ();
          rot.col(2) = normals[w];
          rot.col(0) = rot.col(1).cross(rot.col(2));
          b.pose.orientation = Quat(rot);
        }
        // Each plate through its face of the domain; walls stand on the floor.
        b.pose.position =
            w == 0 ? Vec3(Vec3::Zero()) : Vec3(-normals[w] * (a / 2) + Vec3(0, 0, 0.03));
        st.meshes.push_back(b);
      }
    } else {
      st.walls = box_walls(st.domain, 1, true);
    }
    Solver solver(st, soft_table(0.5, 0.1, 0.05), s);
    for (int k = 0; k < 24000; ++k) solver.step();  // 0.36 s: at rest (KE < 1e-8 J by 0.3 s)
    double weight = 0;
    for (double m : solver.state().mass) weight += m * 9.81;
    double floor = 0, total = 0;
    if (meshes) {
      floor = -solver.mesh_wrench(0).force.z();
      for (int w = 0; w < 5; ++w) total -= solver.mesh_wrench(w).force.z();
    } else {
      for (std::size_t w = 0; w < st.walls.size(); ++w) {
        const double fz = -solver.wall_force(w).z();
        total += fz;
        if (st.walls[w].normal.z() > 0.5) floor = fz;
      }
    }
    return std::tuple{floor / weight, total / weight, solver.kinetic_energy()};
  };
  const auto [floor_p, total_p, ke_p] = settle(false);
  const auto [floor_m, total_m, ke_m] = settle(true);
  INFO("planes: floor/weight " << floor_p << ", all walls " << total_p << ", KE " << ke_p
                               << " J; meshes: " << floor_m << ", " << total_m << ", KE " << ke_m);
  CHECK(ke_m < 1e-8);  // at rest
  CHECK(std::abs(total_m - 1.0) < 0.005);
  CHECK(floor_m > 0.9);                       // the floor carries (almost) all of it
  CHECK(std::abs(floor_m - floor_p) < 0.02);  // as the analytic floor does
}

// At a sharp convex edge of a closed (one-sided) solid — a 40° wedge, like the opener's
// cutting edge — the edge's normal cone spans 140°: a centre near one face's normal is
// more than 90° from the other face's. Such a particle is in front of the solid and must
// feel the edge, whichever of the two faces holds the contact.
TEST_CASE("a sharp convex edge of a closed mesh pushes from its whole normal cone", "[dem][mesh]") {
  const ScopedThreads one(1);
  const double half = 20.0 * kPi / 180.0, h = 0.02, len = 0.02, r = 0.002;
  auto wedge = std::make_shared<TriangleMesh>();
  wedge->name = "40° wedge";
  const double b = h * std::tan(half);
  // 0,1: the edge (y = ∓len/2, at the origin); 2,3: base −x side; 4,5: base +x side.
  wedge->vertices = {Vec3(0, -len / 2, 0),  Vec3(0, len / 2, 0),   Vec3(-b, -len / 2, -h),
                     Vec3(-b, len / 2, -h), Vec3(b, -len / 2, -h), Vec3(b, len / 2, -h)};
  wedge->triangles = {{0, 1, 3}, {0, 3, 2}, {0, 4, 5}, {0, 5, 1},
                      {2, 3, 5}, {2, 5, 4}, {0, 2, 4}, {1, 5, 3}};
  const MeshTopology topo = analyse_mesh(*wedge);
  REQUIRE(topo.closed_outward());
  const Vec3 n_plus(std::cos(half), 0, std::sin(half));
  const Vec3 n_minus(-std::cos(half), 0, std::sin(half));
  for (const Vec3& toward : {n_plus, n_minus, Vec3(Vec3::UnitZ())}) {
    // 5° inside the cone from `toward`, towards +z.
    const Vec3 dir = (toward + 0.09 * Vec3::UnitZ()).normalized();
    ParticleState s;
    s.add_sphere(0.99 * r * dir, r, 1689, 0);  // overlapping the edge by 1 % of r
    SolverSettings st;
    st.domain.lo = Vec3::Constant(-0.05);
    st.domain.hi = Vec3::Constant(0.05);
    st.gravity = Vec3::Zero();
    st.dt = 1e-6;
    st.skin = 0.2 * r;
    MeshBodySettings body;
    body.name = "wedge";
    body.mesh = wedge;
    body.material = 1;
    st.meshes.push_back(body);
    const Solver solver(st, soft_table(0.5, 0.3), s);  // forces at construction
    INFO("direction " << dir.transpose());
    CHECK(solver.mesh_contact_stats().contacts == 1);
    const Vec3 f = -solver.mesh_wrench(0).force;  // on the particle
    CHECK(f.norm() > 0);
    CHECK(f.normalized().dot(dir) > 1 - 1e-12);  // along the edge's outward direction
  }
}

// The coupling layer's entry point: setting pose and twist every step (as the multibody
// side will) moves the body exactly as the same prescribed motion does, and the particles
// feel the same.
TEST_CASE("set_mesh_state each step drives a body like the prescribed motion", "[dem][mesh]") {
  const ScopedThreads one(1);
  const double r = 0.002;
  const Vec3 v(0.2, 0, -0.05), w(0, 0, 1.5);
  auto make = [&](bool prescribed) {
    ParticleState s = random_cluster(60, Vec3(0, -0.01, -0.01), Vec3(0.02, 0.01, 0.01), r, 5);
    SolverSettings st;
    st.domain.lo = Vec3::Constant(-0.05);
    st.domain.hi = Vec3::Constant(0.05);
    st.gravity = Vec3::Zero();
    st.dt = 5e-6;
    st.skin = 0.2 * 0.6 * r;
    MeshBodySettings b;
    b.name = "pusher";
    b.mesh = cube(0.01);
    b.material = 1;
    b.pose.position = Vec3(-0.005, 0, 0);  // its +x face at x = 0, the cluster's side
    if (prescribed) {
      b.has_motion = true;
      b.motion.segments.push_back({1.0, v, w, Vec3::Zero()});  // pivot: the body origin
    }
    st.meshes.push_back(b);
    return Solver(st, soft_table(0.5, 0.3), s);
  };
  Solver a = make(true), b = make(false);
  const Pose start = b.meshes().pose(0);
  double worst_pose = 0, worst_force = 0, force_scale = 0;
  for (int k = 0; k < 4000; ++k) {  // 4 mm into the cluster
    // The caller's pose at time t: the exact constant-twist motion (origin on a line).
    const double t = b.time();
    Pose p;
    p.position = start.position + v * t;
    p.orientation = Quat(Eigen::AngleAxisd(w.norm() * t, w.normalized())) * start.orientation;
    b.set_mesh_state(0, p, Twist{v, w});
    a.step();
    b.step();
    worst_pose =
        std::max(worst_pose, (a.meshes().pose(0).position - b.meshes().pose(0).position).norm());
    worst_force = std::max(worst_force, (a.mesh_wrench(0).force - b.mesh_wrench(0).force).norm());
    force_scale = std::max(force_scale, a.mesh_wrench(0).force.norm());
  }
  INFO("largest pose difference " << worst_pose << " m, force difference " << worst_force
                                  << " N of " << force_scale << " N");
  CHECK(force_scale > 0);  // it did push particles
  CHECK(worst_pose < 1e-12);
  CHECK(worst_force < 1e-6 * force_scale);
}

TEST_CASE("set_mesh_state refuses a non-finite pose or twist, naming the body", "[dem][mesh]") {
  ParticleState s;
  s.add_sphere(Vec3(0, 0, 0.01), 0.002, 1689, 0);
  SolverSettings st;
  st.domain.lo = Vec3::Constant(-0.05);
  st.domain.hi = Vec3::Constant(0.05);
  st.dt = 1e-6;
  st.skin = 0.0004;
  MeshBodySettings b;
  b.name = "opener";
  b.mesh = cube(0.01);
  b.material = 1;
  st.meshes.push_back(b);
  Solver solver(st, soft_table(0.5, 0.3), s);
  Pose p;
  p.position = Vec3(0, std::nan(""), 0);
  CHECK_THROWS_WITH(
      solver.set_mesh_state(0, p, Twist{}),
      Catch::Matchers::Contains("mesh body 'opener'") && Catch::Matchers::Contains("non-finite"));
  Twist w;
  w.angular = Vec3(std::numeric_limits<double>::infinity(), 0, 0);
  CHECK_THROWS_AS(solver.set_mesh_state(0, Pose{}, w), InstabilityError);
  CHECK_THROWS_AS(solver.set_mesh_state(1, Pose{}, Twist{}), std::out_of_range);
}

// A centre almost exactly above a six-fold vertex: rounding may class the point as the end
// of an edge for one triangle and as the vertex for the others. The patch rule must still
// give exactly one contact (no dropout, no double count), for any orientation of the mesh.
TEST_CASE("above a vertex, rounding never drops or doubles the contact", "[dem][mesh]") {
  const ScopedThreads one(1);
  using Law = HertzMindlinNoRolling;
  const MaterialTable table = soft_table(0.5, 0.3);
  const double r = 0.0005, h = 0.001;
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> u(-1.0, 1.0), height(0.25 * h, 0.49 * h);
  std::size_t placements = 0, wrong = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    MeshBodySettings b;
    b.name = "grid";
    b.mesh = grid_plate(10, 10, 10 * h, 10 * h);
    b.material = 1;
    b.pose.orientation =
        Quat(Eigen::AngleAxisd(3.2 * u(rng), Vec3(u(rng), u(rng), u(rng)).normalized()));
    b.pose.position = Vec3(u(rng), u(rng), u(rng)) * 1e-3;
    const MeshScene scene({b});
    const Vec3 n = b.pose.orientation * Vec3::UnitZ();
    ParticleState s;  // one particle above each interior vertex, straight along the normal
    for (std::size_t k = 0; k < b.mesh->vertices.size(); ++k) {
      const Vec3& body_v = b.mesh->vertices[k];  // interior: not on the plate's rim
      if (std::abs(body_v.x()) > 4.5 * h || std::abs(body_v.y()) > 4.5 * h) continue;
      s.add_sphere(scene.world_vertices()[k] + height(rng) * n, r, 1689, 0);
    }
    REQUIRE(s.size() == 81);
    Domain d;
    d.lo = Vec3::Constant(-0.01);
    d.hi = Vec3::Constant(0.01);
    MeshRegister<Law::History> reg;
    reg.rebuild(s, scene, d, 0.2 * r, 0.0, nullptr);
    for (std::size_t i = 0; i < s.size(); ++i) {
      Vec3 f = Vec3::Zero(), t = Vec3::Zero();
      particle_mesh_contacts<Law>(i, s, table, scene, 1e-6, 0.0, reg, f, t);
      const auto& block = reg.blocks[reg.block_of[i]];
      ++placements;
      if (block.count != 1) ++wrong;
    }
  }
  INFO(wrong << " of " << placements << " placements above a vertex had no or two contacts");
  CHECK(wrong == 0);
}

TEST_CASE("a mesh body with a degenerate triangle is refused, naming it", "[dem][mesh]") {
  MeshBodySettings b;
  b.name = "bad";
  auto mesh = cube(0.01);
  mesh->triangles.push_back({0, 0, 1});  // repeated vertex: no closest point
  b.mesh = mesh;
  CHECK_THROWS_WITH(MeshScene({b}), Catch::Matchers::Contains("mesh body 'bad'") &&
                                        Catch::Matchers::Contains("triangle 12 is degenerate"));
}
