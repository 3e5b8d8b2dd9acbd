// The furrow scenario's switchable "missing physics" keys (issue 8): linkage friction and
// damping reach the machine model, the surface undulation is cut into the bed exactly as
// s(x) says and stays out of the bed's cache key, the plough pan strengthens exactly the
// bonds below its depth, and bad values are refused naming the key.
#include <catch2/catch.hpp>

#include "dem/bond_set.h"
#include "dem/particle_state.h"
#include "scenarios/config_reader.h"
#include "scenarios/furrow_config.h"
#include "scenarios/soil_bin.h"

#include <cmath>
#include <numbers>
#include <string>
#include <vector>

using namespace furrow;

namespace {

std::string uphill() { return std::string(FURROW_SOURCE_DIR) + "/scenarios/furrow_uphill.yaml"; }

// A regular lattice of 5 mm spheres filling x ∈ [0, 0.5], z ∈ [−0.09, 0] (centres 5 mm
// below the surface at the top), as a stand-in for a levelled bed.
dem::ParticleState lattice() {
  dem::ParticleState s;
  const double r = 0.005;
  for (double x = r; x < 0.5; x += 2 * r)
    for (double y = -0.02; y <= 0.02 + 1e-12; y += 2 * r)
      for (double z = -r; z > -0.09; z -= 2 * r) s.add_sphere({x, y, z}, r, 2600.0, 0);
  return s;
}

void fails(const std::vector<std::string>& sets, const std::string& key, const std::string& words) {
  try {
    (void)scenarios::load_furrow_config(uphill(), sets);
    FAIL("accepted " << sets.front());
  } catch (const scenarios::ConfigError& e) {
    INFO(e.what());
    CHECK(e.key_path() == key);
    CHECK(std::string(e.what()).find(words) != std::string::npos);
  }
}

}  // namespace

TEST_CASE("furrow: the mechanism keys are off by default and reach the model when set",
          "[furrow][mechanisms]") {
  const auto base = scenarios::load_furrow_config(uphill());
  CHECK(base.model.linkage_friction.coulomb_torque == 0.0);
  CHECK(base.model.linkage_friction.viscous == 0.0);
  CHECK(base.undulation.amplitude == 0.0);
  CHECK(base.undulation.wavelength == Approx(0.2));
  CHECK(base.undulation.phase == 0.0);
  CHECK(base.pan.strength_factor == 1.0);

  const auto set = scenarios::load_furrow_config(
      uphill(),
      {"planter.linkage_friction_nm=20", "planter.linkage_damping_nms=3.5",
       "bin.undulation_amplitude_mm=15", "bin.undulation_wavelength_mm=250",
       "bin.undulation_phase_deg=90", "bin.pan_depth_mm=40", "bin.pan_strength_factor=3"});
  CHECK(set.model.linkage_friction.coulomb_torque == 20.0);
  CHECK(set.model.linkage_friction.viscous == 3.5);
  CHECK(set.undulation.amplitude == Approx(0.015));
  CHECK(set.undulation.wavelength == Approx(0.25));
  CHECK(set.undulation.phase == Approx(0.5 * std::numbers::pi));
  CHECK(set.pan.depth == Approx(0.04));
  CHECK(set.pan.strength_factor == 3.0);
  // The undulation and the pan act at the run's start: the cached flat bed is the same one.
  CHECK(scenarios::soil_bin_key(set) == scenarios::soil_bin_key(base));
  // The resolved configuration records them, so a checkpoint of one cannot resume the other.
  CHECK(set.resolved_yaml != base.resolved_yaml);
  // The depth datum: read (and recorded) only where the field undulates or it is stated.
  CHECK_FALSE(set.undulation.depth_from_crests);
  CHECK(set.resolved_yaml.find("undulation_depth_from: local_surface") != std::string::npos);
  CHECK(base.resolved_yaml.find("undulation_depth_from") == std::string::npos);
  const auto crests = scenarios::load_furrow_config(
      uphill(), {"bin.undulation_amplitude_mm=15", "bin.undulation_depth_from=crests"});
  CHECK(crests.undulation.depth_from_crests);
  fails({"bin.undulation_amplitude_mm=15", "bin.undulation_depth_from=trough"},
        "bin.undulation_depth_from", "local_surface");
}

TEST_CASE("furrow: the depth is recorded below the local surface of an undulating field",
          "[furrow][mechanisms]") {
  scenarios::SurfaceUndulationSpec flat;
  CHECK(flat.recorded_depth(0.123, -0.05) == 0.05);  // −z exactly on a flat field
  scenarios::SurfaceUndulationSpec u;
  u.amplitude = 0.02;
  u.wavelength = 0.15;
  const double trough = 0.075;  // half a wavelength from the crest at x = 0
  REQUIRE(u.surface(trough) == Approx(-0.02));
  // A tip 18 mm below the crests' plane: 18 mm deep under a crest, −2 mm (above the
  // ground) over a trough, 8 mm at a quarter wave, where the surface is 10 mm down.
  CHECK(u.recorded_depth(0.0, -0.018) == Approx(0.018));
  CHECK(u.recorded_depth(trough, -0.018) == Approx(-0.002));
  CHECK(u.recorded_depth(0.0375, -0.018) == Approx(0.008));
  u.depth_from_crests = true;
  CHECK(u.recorded_depth(trough, -0.018) == Approx(0.018));
}

TEST_CASE("furrow: the surface undulation removes exactly the particles above s(x)",
          "[furrow][mechanisms]") {
  const dem::ParticleState bed = lattice();
  REQUIRE(bed.size() > 1000);

  scenarios::SurfaceUndulationSpec off;
  dem::ParticleState untouched = bed;
  CHECK(scenarios::cut_undulation(untouched, off) == 0);
  CHECK(untouched.position == bed.position);

  std::size_t previous = 0;
  for (const double amplitude : {0.01, 0.02, 0.04}) {
    CAPTURE(amplitude);
    scenarios::SurfaceUndulationSpec u;
    u.amplitude = amplitude;
    u.wavelength = 0.2;
    u.phase = 0.3;
    // The cut surface: crests on z = 0, troughs A below, period λ.
    CHECK(u.surface(-0.3 * 0.2 / (2 * std::numbers::pi)) == Approx(0.0).margin(1e-15));
    CHECK(u.surface((std::numbers::pi - 0.3) * 0.2 / (2 * std::numbers::pi)) == Approx(-amplitude));
    CHECK(u.surface(0.123) == Approx(u.surface(0.123 + 0.2)));

    dem::ParticleState cut = bed;
    const std::size_t removed = scenarios::cut_undulation(cut, u);
    CHECK(removed == bed.size() - cut.size());
    for (std::size_t i = 0; i < cut.size(); ++i)
      REQUIRE(cut.position[i].z() <= u.surface(cut.position[i].x()));
    // Only those above it went: every particle of the bed is either kept or above s(x).
    std::size_t above = 0;
    for (std::size_t i = 0; i < bed.size(); ++i)
      above += bed.position[i].z() > u.surface(bed.position[i].x()) ? 1 : 0;
    CHECK(removed == above);
    for (std::size_t i = 1; i < cut.size(); ++i) REQUIRE(cut.id[i] > cut.id[i - 1]);
    CHECK(removed > previous);  // deeper troughs cut more
    previous = removed;
  }
}

TEST_CASE("furrow: the plough pan multiplies the strengths of the bonds below its depth only",
          "[furrow][mechanisms]") {
  const dem::ParticleState bed = lattice();
  dem::BondPairSettings clay;
  clay.enabled = true;
  clay.normal_stiffness = 4.71e7;
  clay.shear_stiffness = 2.32e6;
  clay.normal_strength = 2.75e6;
  clay.shear_strength = 23080.0;
  dem::BondSettings bs;
  bs.contact_radius_ratio = 1.01;
  bs.material_count = 1;
  bs.pairs = {clay};
  dem::Domain d;
  d.lo = {0.0, -0.05, -0.1};
  d.hi = {0.5, 0.05, 0.1};
  dem::BondSet bonds(bs);
  REQUIRE(bonds.create(bed, d, 0.0) > 1000);

  scenarios::PloughPanSpec off;  // factor 1
  CHECK(scenarios::apply_plough_pan(bonds, bed, off) == 0);

  scenarios::PloughPanSpec pan;
  pan.depth = 0.042;  // between lattice layers (centres at −5, −15, … mm): no bond on it
  pan.strength_factor = 2.5;
  const std::size_t n = scenarios::apply_plough_pan(bonds, bed, pan);
  std::size_t below = 0;
  for (std::size_t k = 0; k < bonds.size(); ++k) {
    const double z =
        0.5 * (bed.position[bonds.index_i(k)].z() + bed.position[bonds.index_j(k)].z());
    const bool in_pan = z < -pan.depth;
    below += in_pan ? 1 : 0;
    REQUIRE(bonds.params(k).normal_strength == (in_pan ? 2.5 : 1.0) * clay.normal_strength);
    REQUIRE(bonds.params(k).shear_strength == (in_pan ? 2.5 : 1.0) * clay.shear_strength);
  }
  CHECK(n == below);
  CHECK(n > 0);
  CHECK(n < bonds.size());
}

TEST_CASE("furrow: bad mechanism values are refused with the key and what is allowed",
          "[furrow][mechanisms]") {
  fails({"planter.linkage_friction_nm=-1"}, "planter.linkage_friction_nm", "[0, inf)");
  fails({"planter.linkage_damping_nms=-0.1"}, "planter.linkage_damping_nms", "[0, inf)");
  fails({"bin.undulation_amplitude_mm=-2"}, "bin.undulation_amplitude_mm", "[0, inf)");
  // The default bin is 90 mm deep: troughs must stay above 45 mm.
  fails({"bin.undulation_amplitude_mm=45"}, "bin.undulation_amplitude_mm", "[0, 45)");
  fails({"bin.depth_mm=120", "bin.undulation_amplitude_mm=70"}, "bin.undulation_amplitude_mm",
        "[0, 60)");
  fails({"bin.undulation_wavelength_mm=0"}, "bin.undulation_wavelength_mm", "(0, inf)");
  fails({"bin.undulation_wavelength_mm=-100"}, "bin.undulation_wavelength_mm", "(0, inf)");
  fails({"bin.pan_strength_factor=0.5"}, "bin.pan_strength_factor", "[1, inf)");
  fails({"bin.pan_depth_mm=0"}, "bin.pan_depth_mm", "(0, inf)");
  fails({"bin.pan_strength_factor=2", "bin.pan_depth_mm=95"}, "bin.pan_depth_mm", "(0, 90)");
  fails({"bin.pan_strength_factor=2", "bonds.enabled=false"}, "bin.pan_strength_factor",
        "has none");
}
