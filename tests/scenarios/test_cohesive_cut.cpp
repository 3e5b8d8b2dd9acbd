// A vertical cut in the study's clay: a bed settled against a wall, which is then taken away.
// Bonded (Table 16) and cohesive (JKR, Table 7), the face stands; the same particles without
// bonds and JKR slump towards their angle of repose. Built with the settle scenario builder
// (scenarios/settle_scene.h) from the project's material file, as a user's run would be.
//
// Measured 0.3 s after the wall is removed (three free-fall times of the 40 mm face):
//   the front — the largest x + r of any particle — relative to the old wall at x = 40 mm,
//   and the number of particles that have moved past x = 50 mm.
#include <catch2/catch.hpp>

#include "scenarios/settle_config.h"
#include "scenarios/settle_scene.h"
#include "support/temp_dir.h"

#include "dem/dem_test_support.h"

#include <string>

using namespace furrow::scenarios;
using furrow::dem::test::ScopedThreads;
using furrow::test::TempDir;

namespace {

std::string cut_scenario(bool cohesive) {
  std::string s = std::string("kind: settle\n") + "seed: 7\n" +
                  "materials: clay_study\n"  // the study's set, by name
                  "time: {duration_s: 0.55}\n"
                  "domain:\n"
                  "  min_m: [0, 0, 0]\n"
                  "  max_m: [0.04, 0.012, 0.12]\n"
                  "  periodic: [false, true, false]\n"
                  "  walls_material: steel_65Mn\n"
                  "particles:\n"
                  "  material: clay\n"
                  "  count: 800\n"
                  "  size_classes: [{radius_mm: 1.5, mass_fraction: 0.5}, "
                  "{radius_mm: 2.0, mass_fraction: 0.5}]\n"
                  "  insert_max_m: [0.04, 0.012, 0.11]\n"
                  "output: {hdf5: false, vtk: false, csv: false}\n";
  if (cohesive)
    s += "contact: {cohesion: jkr}\nbonds: {form_at_s: 0.25}\n";
  else
    s += "contact: {cohesion: none}\n";
  return s;
}

struct CutResult {
  double face_height = 0;  // m, bed height at the wall before removal
  double front = 0;        // m, max x + r at the end
  int past = 0;            // particles with x > 50 mm at the end
  std::size_t bonds = 0, broken = 0;
};

CutResult run_cut(bool cohesive) {
  const ScopedThreads one(1);
  TempDir dir;
  const SettleConfig cfg = load_settle_config(dir.write("cut.yaml", cut_scenario(cohesive)));
  SettleScene scene = build_settle_scene(cfg);
  furrow::dem::Solver& solver = scene.solver;
  std::size_t xmax = scene.wall_names.size();
  for (std::size_t w = 0; w < scene.wall_names.size(); ++w)
    if (scene.wall_names[w] == "xmax") xmax = w;
  REQUIRE(xmax < scene.wall_names.size());
  const double dt = solver.settings().dt;
  while (solver.time() < 0.25 - 0.5 * dt) solver.step();  // settled against the wall
  CutResult r;
  for (std::size_t i = 0; i < solver.state().size(); ++i)
    r.face_height = std::max(r.face_height, solver.state().position[i].z());
  solver.step();  // the bonds form at the start of this step
  // The wall goes: moved out of reach.
  const auto& wall = solver.settings().walls[xmax];
  solver.set_wall_motion(xmax, wall.point + furrow::dem::Vec3(1.0, 0, 0),
                         furrow::dem::Vec3::Zero());
  while (solver.time() < 0.55 - 0.5 * dt) solver.step();
  solver.check_health();
  const auto& s = solver.state();
  for (std::size_t i = 0; i < s.size(); ++i) {
    r.front = std::max(r.front, s.position[i].x() + s.radius[i]);
    if (s.position[i].x() > 0.05) ++r.past;
  }
  if (const auto* b = solver.bonds()) {
    r.bonds = b->size();
    r.broken = b->broken_count();
  }
  return r;
}

}  // namespace

TEST_CASE(
    "a bonded, cohesive clay block stands as a vertical cut — without bonds and JKR it "
    "slumps",
    "[scenario][bond][jkr]") {
  const CutResult cohesive = run_cut(true);
  const CutResult loose = run_cut(false);
  INFO("cohesive: face " << cohesive.face_height << " m, front " << cohesive.front << " m, "
                         << cohesive.past << " past 50 mm, bonds " << cohesive.bonds << " ("
                         << cohesive.broken << " broken)");
  INFO("loose: face " << loose.face_height << " m, front " << loose.front << " m, " << loose.past
                      << " past 50 mm");
  REQUIRE(cohesive.face_height > 0.03);  // a face of at least 30 mm was cut
  CHECK(cohesive.bonds > 1000);
  // The cohesive face moves less than a particle radius; the loose one runs out.
  CHECK(cohesive.front < 0.040 + 0.0015);
  CHECK(cohesive.past == 0);
  CHECK(loose.front > 0.055);
  CHECK(loose.past > 50);
}
