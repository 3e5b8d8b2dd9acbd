// The DEM checkpoint (Solver::save_state / restore_state) and the whole-state hash: a run
// restored from a checkpoint continues bit for bit as the uninterrupted one, at 1 and 2
// threads; a checkpoint of another kind of run is refused by name.
#include <catch2/catch.hpp>

#include "dem/particle_generation.h"
#include "dem/solver.h"
#include "dem/time_step.h"
#include "dem_test_support.h"
#include "mesh_test_support.h"

using namespace furrow::dem;
using furrow::dem::test::ScopedThreads;

namespace {

// A falling cohesive bed with bonds forming mid-fall (some break on impact) and a plate
// mesh sweeping through it: every piece of state the checkpoint must carry is in use —
// tangential and JKR history, wall and mesh contacts, intact and broken bonds, rebuilds.
struct Scene {
  SolverSettings settings;
  MaterialTable table;
  ParticleState particles;
};

Scene make_scene(RollingModel rolling = RollingModel::kStandard, bool bonds = true) {
  Scene sc;
  MaterialTable& table = sc.table;
  const auto soil = table.add({"clay", 1689, 2.8e7, 0.4, 1e7});
  const auto steel = table.add({"steel", 7800, 2e9, 0.3, 7.9e8});
  table.set_interaction(soil, soil, {0.5, 0.05, 0.3, 6.52});
  table.set_interaction(soil, steel, {0.4, 0.3, 0.2, 2.0});
  table.finalize(0.3);
  SolverSettings& set = sc.settings;
  set.domain.lo = Vec3(0, 0, 0);
  set.domain.hi = Vec3(0.04, 0.04, 0.08);
  set.domain.periodic = {true, false, false};
  set.walls = box_walls(set.domain, soil, /*open_top=*/true);
  set.normal = NormalModel::kJkr;
  set.rolling = rolling;
  InsertionSettings ins;
  ins.region_lo = Vec3(0, 0, 0);
  ins.region_hi = Vec3(0.04, 0.04, 0.06);
  ins.density = 1689;
  ins.material = soil;
  ins.velocity = Vec3(0.2, 0, -0.5);
  ins.seed = 11;
  insert_random(sc.particles, {{0.002, 0.6}, {0.003, 0.4}}, 400, ins);
  set.dt = 0.2 * rayleigh_time_step(sc.particles, table);
  set.skin = 0.0004;
  if (bonds) {
    BondSettings b;
    b.material_count = table.size();
    b.contact_radius_ratio = 1.05;
    BondPairSettings bp;
    bp.enabled = true;
    bp.normal_stiffness = 4.71e7;
    bp.shear_stiffness = 2.32e6;
    bp.normal_strength = 2e4;  // weak: the falling bed breaks some
    bp.shear_strength = 300;
    b.pairs.assign(table.size() * table.size(), BondPairSettings{});
    b.pairs[soil * table.size() + soil] = bp;
    set.bonds = b;
    set.bond_formation_time = 600 * set.dt;
  }
  MeshBodySettings plate;
  plate.name = "plate";
  plate.mesh = test::grid_plate(4, 4, 0.02, 0.036);
  plate.material = steel;
  plate.two_sided = true;
  plate.pose.position = Vec3(0.01, 0.02, 0.012);
  plate.pose.orientation = Quat(Eigen::AngleAxisd(1.2, Vec3::UnitY()));
  plate.twist.linear = Vec3(0.5, 0, 0);
  set.meshes = {plate};
  return sc;
}

Solver start(const Scene& sc) { return Solver(sc.settings, sc.table, sc.particles); }

// The fields in which two solvers' states differ (for the failure message).
std::string differing_fields(const Solver& a, const Solver& b) {
  StateArchive x, y;
  a.save_state(x);
  b.save_state(y);
  std::string out;
  for (const auto& [name, blob] : x) {
    const auto it = y.find(name);
    if (it == y.end() || it->second.bytes != blob.bytes) out += name + " ";
  }
  return out.empty() ? "none" : out;
}

}  // namespace

TEST_CASE("the whole DEM state hashes the same at 1 and 2 threads",
          "[dem][checkpoint][determinism]") {
  const Scene sc = make_scene();
  auto run = [&](int threads) {
    const ScopedThreads scoped(threads);
    Solver s = start(sc);
    for (int k = 0; k < 1500; ++k) s.step();
    return s;
  };
  const Solver one = run(1);
  const Solver two = run(2);
  INFO(one.bonds()->size() << " bonds, " << one.bonds()->broken_count() << " broken, "
                           << one.neighbor_builds() << " neighbour builds, "
                           << one.mesh_contact_stats().contacts << " mesh contacts");
  REQUIRE(one.bonds()->broken_count() > 0);
  REQUIRE(one.neighbor_builds() > 2);
  INFO("fields that differ: " << differing_fields(one, two));
  CHECK(one.state_hash() == two.state_hash());
  // The hash sees a one-ulp change anywhere.
  StateArchive a;
  one.save_state(a);
  auto& v = a.at("dem/particles/velocity").bytes;
  v[8 * 5] ^= std::byte{1};
  CHECK(archive_hash(a) != one.state_hash());
}

TEST_CASE("a solver restored from a checkpoint continues bit for bit",
          "[dem][checkpoint][determinism]") {
  const Scene sc = make_scene();
  constexpr int kSave = 800;  // after the bonds formed (600), before most breakage
  constexpr int kTotal = 1600;
  Solver straight = start(sc);
  StateArchive saved;
  std::uint64_t hash_at_save = 0;
  for (int k = 0; k < kTotal; ++k) {
    if (k == kSave) {
      straight.save_state(saved);
      hash_at_save = straight.state_hash();
    }
    straight.step();
  }
  REQUIRE(straight.bonds()->broken_count() > 0);
  for (int threads : {1, 2}) {
    const ScopedThreads scoped(threads);
    Solver resumed = start(sc);  // a fresh run of the same configuration
    CHECK(resumed.state_hash() != hash_at_save);
    resumed.restore_state(saved);
    CHECK(resumed.state_hash() == hash_at_save);
    CHECK(resumed.step_count() == static_cast<std::uint64_t>(kSave));
    for (int k = kSave; k < kTotal; ++k) resumed.step();
    INFO(threads << " thread(s)");
    CHECK(resumed.time() == straight.time());
    CHECK(resumed.bonds()->broken_count() == straight.bonds()->broken_count());
    CHECK(resumed.neighbor_builds() == straight.neighbor_builds());
    CHECK(resumed.mesh_wrench(0).force == straight.mesh_wrench(0).force);
    INFO("fields that differ: " << differing_fields(resumed, straight));
    CHECK(resumed.state_hash() == straight.state_hash());
  }
}

TEST_CASE("a checkpoint of another kind of run is refused, naming the field", "[dem][checkpoint]") {
  const Scene sc = make_scene();
  Solver s = start(sc);
  for (int k = 0; k < 700; ++k) s.step();
  StateArchive saved;
  s.save_state(saved);
  {
    Solver other = start(make_scene(RollingModel::kEpsd));
    CHECK_THROWS_AS(other.restore_state(saved), ArchiveError);
    CHECK_THROWS_WITH(other.restore_state(saved), Catch::Contains("dem/engine"));
  }
  {
    Solver other = start(make_scene(RollingModel::kStandard, false));
    CHECK_THROWS_AS(other.restore_state(saved), ArchiveError);
    CHECK_THROWS_WITH(other.restore_state(saved), Catch::Contains("dem/has_bonds"));
  }
  {
    StateArchive broken = saved;
    broken.erase("dem/particles/torque");
    Solver other = start(sc);
    CHECK_THROWS_AS(other.restore_state(broken), ArchiveError);
    CHECK_THROWS_WITH(other.restore_state(broken), Catch::Contains("dem/particles/torque"));
  }
  {
    StateArchive grown = saved;  // a History that grew a field in another build
    grown.at("dem/register/history/tangential/displacement").element_size += 8;
    Solver other = start(sc);
    CHECK_THROWS_AS(other.restore_state(grown), ArchiveError);
    CHECK_THROWS_WITH(other.restore_state(grown), Catch::Contains("dem/register/history/tangential/displacement") &&
                                                      Catch::Contains("different build"));
  }
}
