// The virtual angle-of-repose test (kind: repose): the boundary extraction on synthetic
// cones of known angle, a reduced end-to-end run (a pile that stands at a physical angle,
// every grain accounted for), and the configuration errors.
#include <catch2/catch.hpp>

#include "config_test_util.h"
#include "scenarios/pile_profile.h"
#include "scenarios/repose_config.h"
#include "scenarios/repose_run.h"

#include <omp.h>

#include <cmath>
#include <numbers>
#include <random>
#include <string>
#include <vector>

using namespace furrow::scenarios;
using furrow::scenarios::test::config_error_of;
using furrow::scenarios::test::TempDir;

namespace {

constexpr double kPi = std::numbers::pi;

struct Cloud {
  std::vector<double> x, y, z, r;
};

// A cone of base radius rb and angle phi on z = 0 built as a pile is: a packed surface layer
// of grains of radius r touching the cone from inside (rings 2r apart along the slant, grains
// 2r apart around each ring, each ring turned at random), every grain then moved by up to
// ±jitter·r along each axis; grains that would cut the plate resting on it (z = r); a toe of
// loose grains spread on the plate beyond the base; and an interior fill at a solid fraction
// of 0.6. The profile must see the surface through all of that.
Cloud cone(double phi_deg, double rb, double r, double jitter, unsigned seed) {
  const double phi = phi_deg * kPi / 180.0, t = std::tan(phi), h = rb * t;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0), u01(0.0, 1.0);
  Cloud c;
  const auto add = [&](double x, double y, double z) {
    c.x.push_back(x + jitter * r * u(rng));
    c.y.push_back(y + jitter * r * u(rng));
    c.z.push_back(std::max(z + jitter * r * u(rng), r));
    c.r.push_back(r);
  };
  const double slant = rb / std::cos(phi);
  for (double s = r; s < slant; s += 2.0 * r) {
    const double rho = s * std::cos(phi);  // surface point at (rho, h − s sin φ)
    const int n = std::max(1, static_cast<int>(2.0 * kPi * rho / (2.0 * r)));
    const double turn = 2.0 * kPi * u01(rng);
    for (int k = 0; k < n; ++k) {
      const double az = turn + 2.0 * kPi * k / n;
      // Centre one radius inside along the outward normal (cos az sin φ, sin az sin φ, cos φ).
      const double rc = rho - r * std::sin(phi);
      add(rc * std::cos(az), rc * std::sin(az), h - s * std::sin(phi) - r * std::cos(phi));
    }
  }
  for (double rho = rb + r; rho < rb + 6.0 * r; rho += 2.0 * r)  // the toe: loose grains
    for (int k = 0; k < 40; ++k) {
      const double az = 2.0 * kPi * u01(rng);
      add(rho * std::cos(az), rho * std::sin(az), r);
    }
  const double volume = kPi * rb * rb * h / 3.0;
  const auto n_inside = static_cast<std::size_t>(0.6 * volume / (4.0 / 3.0 * kPi * r * r * r));
  for (std::size_t k = 0; k < n_inside;) {
    const double x = rb * u(rng), y = rb * u(rng), z = h * u01(rng);
    if (z < r || z > h - t * std::hypot(x, y) - 3.0 * r / std::cos(phi)) continue;
    add(x, y, z);
    ++k;
  }
  return c;
}

PileProfileSettings settings_for(double r) {
  PileProfileSettings s;
  s.slab_half_width = 2.0 * r;
  s.bin_width = 0.5 * r;
  s.below_plate_tolerance = r;
  s.toe_height = 3.0 * r;
  return s;
}

}  // namespace

TEST_CASE("repose: a line fit recovers slope, intercept and R^2", "[lab][repose]") {
  const std::vector<double> x{0, 1, 2, 3, 4}, z{1, 3, 5, 7, 9};
  const FlankFit f = fit_line(x, z);
  REQUIRE(f.valid);
  CHECK(f.slope == Approx(2.0));
  CHECK(f.intercept == Approx(1.0));
  CHECK(f.r2 == Approx(1.0));
  CHECK(f.angle_deg == Approx(std::atan(2.0) * 180.0 / kPi));
  CHECK_FALSE(fit_line({0, 1}, {0, 1}).valid);  // two points: no fit
}

TEST_CASE("repose: the boundary extraction recovers the angle of synthetic cones",
          "[lab][repose]") {
  // Cones of 25°, 35° and 45° (base radius 120 mm = 48 r, grains of r = 2.5 mm, jitter
  // ±0.3 r), three seeds each. The profile's highest tops sit off the true surface by a random
  // amount that does not depend on the position along the flank, which moves the fitted line and
  // not its slope: tolerance 1° on each cone's mean angle, 2° on each flank.
  for (const double phi : {25.0, 35.0, 45.0}) {
    for (unsigned seed = 1; seed <= 3; ++seed) {
      const Cloud c = cone(phi, 0.120, 0.0025, 0.3, seed);
      const PileProfile p = extract_pile_profile(c.x, c.y, c.z, c.r, settings_for(0.0025));
      INFO("phi " << phi << " seed " << seed << ": left " << p.left.angle_deg << " right "
                  << p.right.angle_deg);
      REQUIRE(p.left.valid);
      REQUIRE(p.right.valid);
      CHECK(p.angle_deg == Approx(phi).margin(1.0));
      CHECK(p.left.angle_deg == Approx(phi).margin(2.0));
      CHECK(p.right.angle_deg == Approx(phi).margin(2.0));
      CHECK(p.left.slope > 0.0);
      CHECK(p.right.slope < 0.0);
      CHECK(p.left.r2 > 0.9);
      CHECK(p.right.r2 > 0.9);
      CHECK(p.height == Approx(0.120 * std::tan(phi * kPi / 180.0)).margin(0.005));
    }
  }
}

TEST_CASE("repose: fallen grains and the far side of the plate stay out of the profile",
          "[lab][repose]") {
  Cloud c = cone(35.0, 0.060, 0.0025, 0.0, 7);
  const PileProfile clean = extract_pile_profile(c.x, c.y, c.z, c.r, settings_for(0.0025));
  // Grains below the plate (fallen over its edge) and grains outside the slab: no effect.
  for (int k = 0; k < 50; ++k) {
    c.x.push_back(0.13 + 0.001 * k);
    c.y.push_back(0.0);
    c.z.push_back(-0.03);
    c.r.push_back(0.0025);
    c.x.push_back(0.0);
    c.y.push_back(0.02 + 0.001 * k);
    c.z.push_back(0.2);
    c.r.push_back(0.0025);
  }
  const PileProfile p = extract_pile_profile(c.x, c.y, c.z, c.r, settings_for(0.0025));
  CHECK(p.angle_deg == Approx(clean.angle_deg).epsilon(1e-12));
  CHECK(p.slab_particles == clean.slab_particles);
  CHECK_THROWS_AS(extract_pile_profile(c.x, c.y, c.z, {}, settings_for(0.0025)),
                  std::invalid_argument);
}

TEST_CASE("repose: a reduced lifted-cylinder run leaves a pile and accounts for every grain",
          "[lab][repose][slow]") {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  const ReposeConfig cfg = load_repose_config(
      std::string(FURROW_SOURCE_DIR) + "/scenarios/repose_cylinder.yaml",
      {"contact.cohesion=none", "fill.height_mm=30", "fill.settle_s=0.3", "lift.speed_mmps=50",
       "stop.max_settle_s=1", "output.hdf5=false", "output.vtk=false", "output.plots=false"});
  const TempDir dir;
  const ReposeSummary s = run_repose(cfg, dir.path(), true);
  omp_set_num_threads(threads);
  INFO(s.to_text());
  REQUIRE(s.inserted > 100);
  // Every grain is on the plate, fell off over its edge, or stuck to the lifted tube.
  CHECK(s.on_plate + s.fallen + s.carried == s.inserted);
  CHECK(s.mass_on_plate + s.mass_fallen + s.mass_carried == Approx(s.mass_inserted).epsilon(1e-12));
  CHECK(s.fallen_inside_footprint == 0);  // nothing passes through the plate
  CHECK(s.on_plate > s.inserted / 2);
  // The tube went up by the lift distance, clear of the fill.
  CHECK(s.lift_distance > s.fill_top);
  // Cohesionless grains spread beyond the tube's footprint: a pile, not a standing column.
  CHECK_FALSE(s.standing_column);
  CHECK(s.spread > 0.035 + 0.007);
  REQUIRE(s.profile.left.valid);
  REQUIRE(s.profile.right.valid);
  CHECK(s.profile.angle_deg > 0.0);
  CHECK(s.profile.angle_deg < 90.0);
  // The pile is no taller than the fill it came from.
  CHECK(s.profile.height <= s.fill_top + 1e-3);
}

TEST_CASE("repose: configuration errors name the key", "[lab][repose][config]") {
  const std::string path = std::string(FURROW_SOURCE_DIR) + "/scenarios/repose_cylinder.yaml";
  auto err = [&](std::vector<std::string> sets) {
    return config_error_of([&] { (void)load_repose_config(path, sets); });
  };
  CHECK(err({"fill.height_mm=150"}).key_path() == "fill.height_mm");
  CHECK(err({"fill.height_mm=5"}).key_path() == "fill.height_mm");
  CHECK(err({"tube.inner_diameter_mm=10"}).key_path() == "tube.inner_diameter_mm");
  CHECK(err({"plate.side_mm=60"}).key_path() == "plate.side_mm");
  CHECK(err({"plate.material=wood"}).key_path() == "plate.material");
  CHECK(err({"lift.speed_mmps=0"}).key_path() == "lift.speed_mmps");
  CHECK(err({"profile.fit_from=0.8", "profile.fit_to=0.5"}).key_path() == "profile.fit_to");
  CHECK(err({"bonds.enabled=true"}).key_path() == "bonds.enabled");
  CHECK(err({"measured.value_mm=3"}).key_path() == "measured.value_mm");
  CHECK(err({"kind=rolling"}).key_path() == "kind");
  CHECK(err({"lift.sped_mmps=3"}).key_path() == "lift.sped_mmps");
}

TEST_CASE("repose: a materials_set override reaches the clay-clay pair", "[lab][repose][config]") {
  const std::string path = std::string(FURROW_SOURCE_DIR) + "/scenarios/repose_cylinder.yaml";
  const ReposeConfig c = load_repose_config(
      path, {"materials_set=[\"interactions[0].surface_energy_jm2=8\", "
             "\"interactions[0].static_friction=0.5\", \"interactions[0].rolling_friction=0.15\", "
             "\"interactions[0].restitution=0.6\"]"});
  const InteractionSpec* cc = c.soil.material_set.interaction("clay", "clay");
  REQUIRE(cc != nullptr);
  CHECK(cc->surface_energy == 8.0);
  CHECK(cc->static_friction == 0.5);
  CHECK(cc->rolling_friction == 0.15);
  CHECK(cc->restitution == 0.6);
  const InteractionSpec* cs = c.soil.material_set.interaction("clay", "steel_65Mn");
  REQUIRE(cs != nullptr);
  CHECK(cs->surface_energy == 2.798);  // the clay–65Mn pair is untouched
}
