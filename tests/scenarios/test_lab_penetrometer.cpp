// Tests of the cone-penetrometer lab test (scenarios/penetrometer_config.h,
// penetrometer_run.h, lab_bed.h): the section area and the force readings against analytic
// and synthetic records, the schema's errors, the bond-parameter overrides a calibration
// uses, and a reduced end-to-end run checked for physics (not for the study's number).
#include <catch2/catch.hpp>

#include "scenarios/lab_bed.h"
#include "scenarios/penetrometer_config.h"
#include "scenarios/penetrometer_run.h"
#include "tests/scenarios/config_test_util.h"
#include "tests/support/replace_once.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <sstream>
#include <string>
#include <vector>

using Catch::Matchers::Contains;
using furrow::scenarios::bin_by_depth;
using furrow::scenarios::cone_section_area;
using furrow::scenarios::ConePenetrometerSettings;
using furrow::scenarios::force_at_depth;
using furrow::scenarios::load_penetrometer_config;
using furrow::scenarios::PenetrometerConfig;
using furrow::scenarios::test::config_error_of;
using furrow::scenarios::test::TempDir;
using furrow::test::replace_once;

namespace {

constexpr double kPi = std::numbers::pi;

// A reduced scenario: one size class of 3 mm radius, a 50 x 50 x 60 mm tank, the study's
// cone stopping at 30 mm (30 mm above the floor: 5 particle diameters), at the step the
// shipped scenario uses (a quarter of the usual: the bonded JKR bed needs it).
const std::string kReduced =
    "kind: penetrometer\n"
    "seed: 7\n"
    "materials: clay_study\n"
    "time: {rayleigh_fraction: 0.05}\n"
    "particles:\n"
    "  particle_scale: 1\n"
    "  size_classes: [{radius_mm: 3, mass_fraction: 1}]\n"
    "tank: {width_mm: 50, depth_mm: 60, settle_s: 0.15, relax_s: 0.02}\n"
    "cone: {final_depth_mm: 30, report_depth_mm: 20, force_window_mm: 5, start_gap_mm: 5}\n"
    "measured: {value_kPa: 310.7, source: study}\n"
    "output: {vtk: false, hdf5: false, plots: true, series_interval_s: 0.005}\n";

}  // namespace

TEST_CASE("cone section at the surface follows the cone's geometry", "[lab][penetrometer]") {
  const ConePenetrometerSettings study;  // 125 mm x 10 mm, shaft 10 mm
  CHECK(cone_section_area(study, -0.001) == 0.0);
  CHECK(cone_section_area(study, 0.0) == 0.0);
  // Tip 50 mm down: the section radius is 5 mm x 50 / 125 = 2 mm.
  CHECK(cone_section_area(study, 0.050) == Approx(kPi * 0.002 * 0.002).epsilon(1e-12));
  CHECK(cone_section_area(study, 0.125) == Approx(kPi * 0.005 * 0.005).epsilon(1e-12));
  // Radius grows linearly with depth, so the area quadruples from d to 2d.
  CHECK(cone_section_area(study, 0.060) ==
        Approx(4.0 * cone_section_area(study, 0.030)).epsilon(1e-12));
  ConePenetrometerSettings thin = study;
  thin.shaft_diameter = 0.006;  // a shaft narrower than the cone: its section once buried
  CHECK(cone_section_area(thin, 0.130) == Approx(kPi * 0.003 * 0.003).epsilon(1e-12));
}

TEST_CASE("force readings from a synthetic force-depth record", "[lab][penetrometer]") {
  // F = k d sampled every 0.1 mm from -5 mm to 125 mm; zero above the surface.
  const double k = 2000.0;  // N/m
  std::vector<double> depth, force;
  for (int i = -50; i <= 1250; ++i) {
    const double d = i * 1e-4;
    depth.push_back(d);
    force.push_back(d > 0.0 ? k * d : 0.0);
  }
  // The trailing window [d - w, d] of a linear record averages to k (d - w/2).
  CHECK(force_at_depth(depth, force, 0.125, 0.005) == Approx(k * 0.1225).epsilon(1e-9));
  CHECK(force_at_depth(depth, force, 0.050, 0.005) == Approx(k * 0.0475).epsilon(1e-9));
  // Pressure at full embedment from it: F / (pi R^2).
  const ConePenetrometerSettings study;
  const double p = force_at_depth(depth, force, 0.125, 0.005) / cone_section_area(study, 0.125);
  CHECK(p == Approx(k * 0.1225 / (kPi * 25e-6)).epsilon(1e-9));

  std::vector<double> centres;
  const std::vector<double> bins = bin_by_depth(depth, force, 0.001, 0.125, centres);
  REQUIRE(bins.size() == 125);
  CHECK(centres[0] == Approx(0.0005));
  CHECK(bins[10] == Approx(k * 0.01045).epsilon(1e-6));  // samples 10.0 .. 10.9 mm
  CHECK(bins[124] == Approx(k * 0.1245).epsilon(1e-6));  // 124.0 .. 125.0 mm (the end too)

  CHECK_THROWS_AS(force_at_depth(depth, force, 0.2, 0.005), std::invalid_argument);
  CHECK_THROWS_AS(force_at_depth({0.0}, {1.0, 2.0}, 0.0, 0.1), std::invalid_argument);
  CHECK_THROWS_AS(force_at_depth(depth, force, 0.05, 0.0), std::invalid_argument);
}

TEST_CASE("levelling keeps only particles wholly below the level", "[lab][penetrometer]") {
  furrow::dem::ParticleState s;
  for (double z : {-0.010, -0.002, 0.0, 0.004}) {
    s.add_sphere({0.0, 0.0, z}, 0.002, 1000.0, 0);
  }
  std::size_t removed = 0;
  const furrow::dem::ParticleState out = furrow::scenarios::level_bed(s, 0.0, removed);
  CHECK(removed == 2);  // centre + radius: -0.008 and 0 kept; 0.002 and 0.006 removed
  REQUIRE(out.size() == 2);
  for (std::size_t i = 0; i < out.size(); ++i) CHECK(out.position[i].z() + out.radius[i] <= 0.0);
}

TEST_CASE("penetrometer config errors name the key and what is allowed",
          "[lab][penetrometer][config]") {
  TempDir dir;
  {
    const auto e = config_error_of([&] {
      load_penetrometer_config(
          dir.write("a.yaml", replace_once(kReduced, "depth_mm: 60", "depth_mm: 35")));
    });
    CHECK(e.key_path() == "tank.depth_mm");
    CHECK_THAT(std::string(e.what()), Contains("too shallow") && Contains("depth_mm >= 36"));
  }
  {
    const auto e = config_error_of([&] {
      load_penetrometer_config(dir.write(
          "b.yaml", replace_once(kReduced, "report_depth_mm: 20", "report_depth_mm: 45")));
    });
    CHECK(e.key_path() == "cone.report_depth_mm");
    CHECK_THAT(std::string(e.what()), Contains("report_depth_mm <= final_depth_mm"));
  }
  {
    const auto e = config_error_of([&] {
      load_penetrometer_config(
          dir.write("c.yaml", replace_once(kReduced, "final_depth_mm: 30", "final_depth_mm: 180")));
    });
    CHECK(e.key_path() == "cone.final_depth_mm");
  }
  {
    const auto e = config_error_of([&] {
      load_penetrometer_config(
          dir.write("d.yaml", replace_once(kReduced, "width_mm: 50", "width_mm: 12")));
    });
    CHECK(e.key_path() == "tank.width_mm");
  }
  {
    const auto e = config_error_of(
        [&] { load_penetrometer_config(dir.write("e.yaml", kReduced), {"cone.speed_mps=-1"}); });
    CHECK(e.key_path() == "cone.speed_mps");
    CHECK_THAT(std::string(e.what()), Contains("--set"));
  }
  {
    const auto e = config_error_of(
        [&] { load_penetrometer_config(dir.write("f.yaml", kReduced + "cone_speed: 1\n")); });
    CHECK_THAT(std::string(e.what()), Contains("cone_speed"));
  }
  {
    const auto e = config_error_of([&] {
      load_penetrometer_config(dir.write("g.yaml", kReduced), {"cone.material=granite"});
    });
    CHECK(e.key_path() == "cone.material");
  }
}

TEST_CASE("bond parameters are overridden through materials_set", "[lab][penetrometer][config]") {
  TempDir dir;
  const std::string path = dir.write("s.yaml", kReduced);
  const PenetrometerConfig base = load_penetrometer_config(path);
  const auto* self = base.soil.material_set.interaction("clay", "clay");
  REQUIRE(self != nullptr);
  REQUIRE(self->bond.has_value());
  CHECK(self->bond->normal_stiffness == Approx(4.71e7));  // Table 16
  REQUIRE(base.soil.bonds.has_value());                   // on by default for this kind

  const PenetrometerConfig cal = load_penetrometer_config(
      path, {"materials_set=[\"interactions[0].bond.normal_stiffness_npm3=3e7\", "
             "\"interactions[0].bond.shear_stiffness_npm3=1e6\", "
             "\"interactions[0].bond.normal_strength_pa=1e6\", "
             "\"interactions[0].bond.shear_strength_pa=5e4\"]"});
  const auto* b = cal.soil.material_set.interaction("clay", "clay");
  REQUIRE(b->bond.has_value());
  CHECK(b->bond->normal_stiffness == 3e7);
  CHECK(b->bond->shear_stiffness == 1e6);
  CHECK(b->bond->normal_strength == 1e6);
  CHECK(b->bond->shear_strength == 5e4);
  // The resolved configuration embeds the overridden set, so it reruns as it ran.
  CHECK_THAT(cal.resolved_yaml, Contains("30000000") || Contains("3e+07") || Contains("3e7"));
}

TEST_CASE("reduced cone penetration: contact, rising force, local bond breakage",
          "[lab][penetrometer]") {
  TempDir dir;
  const PenetrometerConfig cfg = load_penetrometer_config(dir.write("run.yaml", kReduced));
  const auto out = dir.path() / "out";
  const auto sum = furrow::scenarios::run_penetrometer(cfg, out, true);

  // Read the force–depth record from the series the run wrote.
  std::ifstream f(out / "series.csv");
  REQUIRE(f.good());
  std::string header;
  std::getline(f, header);
  while (!header.empty() && header[0] == '#') std::getline(f, header);
  std::vector<std::string> cols;
  {
    std::stringstream hs(header);
    std::string c;
    while (std::getline(hs, c, ',')) cols.push_back(c);
  }
  auto col = [&](const std::string& prefix) {
    for (std::size_t k = 0; k < cols.size(); ++k)
      if (cols[k].rfind(prefix, 0) == 0) return k;
    FAIL("no column " << prefix << " in " << header);
    return std::size_t{0};
  };
  const std::size_t cd = col("tip_depth"), cf = col("cone_force_z");
  std::vector<double> depth, force;
  for (std::string line; std::getline(f, line);) {
    std::stringstream ls(line);
    std::vector<double> v;
    for (std::string x; std::getline(ls, x, ',');) v.push_back(std::stod(x));
    depth.push_back(v.at(cd));
    force.push_back(v.at(cf));
  }
  REQUIRE(depth.size() > 50);

  // No contact before the tip reaches the levelled surface (nothing sticks out of it).
  std::size_t above = 0;
  for (std::size_t k = 0; k < depth.size(); ++k)
    if (depth[k] < 0.0) {
      ++above;
      CHECK(force[k] == 0.0);
    }
  CHECK(above >= 5);
  // The soil resists: the force at the stop is positive (upward on the cone), and it rises
  // with depth (the section grows as the depth squared): the mean over the deepest 10 mm
  // exceeds twice that over the first 10 mm.
  CHECK(sum.final_force_N > 0.0);
  CHECK(sum.cone_pressure_kPa > 0.0);
  const double shallow = force_at_depth(depth, force, 0.010, 0.010);
  const double deep = force_at_depth(depth, force, 0.030, 0.010);
  CHECK(deep > 2.0 * std::max(shallow, 0.0));
  CHECK(deep > 0.0);
  // Pressure definitions: P = F / A with A from the cone at the depth.
  CHECK(sum.cone_pressure_kPa * 1e3 ==
        Approx(sum.final_force_N / cone_section_area(cfg.cone.geometry, 0.030)).epsilon(1e-4));

  // Bonds formed throughout; any the cone breaks lie by it: none broke farther than one
  // particle diameter beyond its base radius. (At the usual step, 0.2 of the Rayleigh step,
  // beds like this one rang once the cone touched them and bonds broke all through the tank;
  // docs/calibration-lab.md (cone penetrometer).)
  CHECK(sum.bonds_formed > 500);
  CHECK(sum.zones.near_bonds > 0);
  CHECK(sum.zones.far_bonds > 0);
  CHECK(sum.zones.far_broken == 0);
  CHECK(sum.zones.near_broken >= sum.zones.far_broken);
  // No particle lost: all still in the tank.
  CHECK(sum.particles_end == sum.particles);

  // The outputs a calibration reads.
  std::ifstream js(out / "summary.json");
  REQUIRE(js.good());
  const nlohmann::json j = nlohmann::json::parse(js);
  CHECK(j.at("scenario") == "penetrometer");
  CHECK(j.at("cone_pressure_kPa").get<double>() == Approx(sum.cone_pressure_kPa));
  CHECK(j.contains("relative_error"));
  CHECK(std::filesystem::exists(out / "force_depth.csv"));
  CHECK(std::filesystem::exists(out / "force_depth.png"));
  CHECK(std::filesystem::exists(out / "pressure_depth.svg"));
  CHECK(std::filesystem::exists(out / "config.yaml"));
}

TEST_CASE("the shipped penetrometer scenario loads with the study's cone and target",
          "[lab][penetrometer][config]") {
  const PenetrometerConfig cfg = load_penetrometer_config(std::string(FURROW_SOURCE_DIR) +
                                                          "/scenarios/cone_penetrometer.yaml");
  CHECK(cfg.cone.geometry.cone_height == Approx(0.125));
  CHECK(cfg.cone.geometry.base_diameter == Approx(0.010));
  CHECK(cfg.cone.speed == Approx(0.06));
  CHECK(cfg.cone.final_depth == Approx(0.125));
  CHECK(cfg.cone.report_depth == Approx(0.050));
  REQUIRE(cfg.measured.has_value());
  CHECK(cfg.measured->value == Approx(310.7));
  CHECK(cfg.soil.bonds.has_value());
  CHECK(cfg.soil.contact.normal_model == furrow::dem::NormalModel::kJkr);
}
