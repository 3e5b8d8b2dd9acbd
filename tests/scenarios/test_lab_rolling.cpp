// The virtual rolling test on 65Mn (kind: rolling): the simulated ball against the study's
// energy balance S₂ = H/μ_r − S₁ cos θ (with the kink loss derived in rolling_run.h), the
// net-load JKR option against the same balance, and the configuration errors.
#include <catch2/catch.hpp>

#include "config_test_util.h"
#include "scenarios/rolling_config.h"
#include "scenarios/rolling_run.h"

#include <omp.h>

#include <cmath>
#include <string>
#include <vector>

using namespace furrow::scenarios;
using furrow::scenarios::test::config_error_of;
using furrow::scenarios::test::TempDir;

namespace {

std::string shipped() { return std::string(FURROW_SOURCE_DIR) + "/scenarios/rolling_65mn.yaml"; }

RollingSummary roll(std::vector<std::string> sets) {
  const int threads = omp_get_max_threads();
  omp_set_num_threads(1);
  sets.insert(sets.end(), {"output.hdf5=false", "output.vtk=false", "output.plots=false",
                           "output.series_interval_s=0.01"});
  const RollingConfig cfg = load_rolling_config(shipped(), sets);
  const TempDir dir;
  RollingSummary s = run_rolling(cfg, dir.path(), true);
  omp_set_num_threads(threads);
  return s;
}

}  // namespace

TEST_CASE("rolling: the energy balance and its kink correction", "[lab][rolling]") {
  // θ = asin(29/200); no rolling resistance in the impact: ((cos θ + 0.4)/1.4)².
  const double theta = std::asin(0.029 / 0.2);
  CHECK(kink_energy_ratio(theta) == Approx(0.984950).epsilon(1e-5));
  CHECK(kink_energy_ratio(0.0) == Approx(1.0));
  CHECK(rolling_energy_distance(0.029, 0.2, theta, 0.069) ==
        Approx(0.029 / 0.069 - 0.2 * std::cos(theta)));
  CHECK(rolling_distance_with_kink(0.029, 0.2, 0.0, 0.1, 0.0) == Approx(0.29 - 0.2));
  // From 0.5 m/s at μ_r = 0.07: 0.7 · 0.25 / (0.07 · 9.81).
  CHECK(flat_roll_distance(0.5, 0.07, 9.81) == Approx(0.254842).epsilon(1e-5));
}

TEST_CASE("rolling: without cohesion the ball stops where the energy balance puts it",
          "[lab][rolling]") {
  // Hertz–Mindlin, EDEM's constant-torque rolling model. Losses beyond μ_r m g per metre: the
  // kink, bounded by rolling_distance_with_kink with impulse factor 1 (bounces that decay)
  // and 1 + e (one impact), about 3 % of S₂ here; the normal damping of steady rolling is zero
  // (no normal motion) and the lever arm R − δ/2 differs from R by δ/2R ≈ 2e-4. Tolerance:
  // 0.5 % outside that band, for the time discretisation of the kink impact.
  for (const double mu_r : {0.069, 0.1}) {
    INFO("mu_r " << mu_r);
    const RollingSummary s =
        roll({"contact.cohesion=none",
              "materials_set=[\"interactions[1].rolling_friction=" + std::to_string(mu_r) + "\"]"});
    REQUIRE(s.status == "rest_on_flat");
    REQUIRE(s.distance.has_value());
    CHECK(s.mu_r == Approx(mu_r));
    const double e = 0.238;
    const double hi = rolling_distance_with_kink(s.drop, s.incline_path, s.theta, mu_r, 1.0);
    const double lo = rolling_distance_with_kink(s.drop, s.incline_path, s.theta, mu_r, 1.0 + e);
    CHECK(*s.distance > lo * 0.995);
    CHECK(*s.distance < hi * 1.005);
    // And the study's plain formula, which ignores the kink, overestimates.
    CHECK(*s.distance < rolling_energy_distance(s.drop, s.incline_path, s.theta, mu_r));
  }
}

TEST_CASE(
    "rolling: JKR with the net-load option obeys the energy balance on the incline and "
    "the flat — the repulsive-load law holds the ball",
    "[lab][rolling][jkr]") {
  const double g = 9.81;
  const RollingSummary net = roll({"contact.cohesion=jkr", "contact.jkr_friction_load=net"});
  REQUIRE(net.status == "rest_on_flat");
  const double mu_r = net.mu_r;
  // Speed with the centre over the foot: the contact point, R below the centre along the
  // incline normal, is then R tan θ up the slope from the foot.
  const double r = 0.005;
  const double s_foot = net.incline_path - r * std::tan(net.theta);
  const double drop_foot = s_foot * std::sin(net.theta);
  const double v_foot =
      std::sqrt(2.0 * g * (drop_foot - mu_r * std::cos(net.theta) * s_foot) / 1.4);
  // The net normal force of a ball resting on the incline is m g cos θ, so the rolling
  // resistance is μ_r m g cos θ as without cohesion: energy balance to 0.3 % (the release
  // transient onto the JKR equilibrium and the lever arm R − δ/2).
  CHECK(net.speed_at_foot == Approx(v_foot).epsilon(3e-3));
  // On the flat, from the probe point on: 0.7 v²/(μ_r g), to 0.5 %.
  REQUIRE(net.probe_speed > 0.0);
  CHECK(*net.distance - net.probe_x ==
        Approx(flat_roll_distance(net.probe_speed, mu_r, g)).epsilon(5e-3));

  // The repulsive part of the JKR force at rest is 12πγR* ≈ 0.53 N (y³ = 3/2 where the net
  // force is ~0), 60 times the weight: μ_r · 0.53 N exceeds m g sin θ and the ball never rolls.
  const RollingSummary rep = roll({"contact.cohesion=jkr", "contact.jkr_friction_load=repulsive"});
  CHECK(rep.status == "rest_on_incline");
  CHECK(rep.distance.value_or(-1.0) == 0.0);
}

TEST_CASE("rolling: configuration errors name the key", "[lab][rolling][config]") {
  auto err = [](std::vector<std::string> sets) {
    return config_error_of([&] { (void)load_rolling_config(shipped(), sets); });
  };
  CHECK(err({"particles.particle_scale=2"}).key_path() == "particles.particle_scale");
  CHECK(err({"particles.size_classes=[{radius_mm: 1, mass_fraction: 1}]"}).key_path() ==
        "particles.size_classes");
  CHECK(err({"bonds.enabled=true"}).key_path() == "bonds.enabled");
  CHECK(err({"rig.top_height_mm=250"}).key_path() == "rig.top_height_mm");
  CHECK(err({"rig.width_mm=8"}).key_path() == "rig.width_mm");
  CHECK(err({"rig.material=marble"}).key_path() == "rig.material");
  CHECK(err({"ball.radius_mm=-1"}).key_path() == "ball.radius_mm");
  CHECK(err({"stop.rest_hold_s=0"}).key_path() == "stop.rest_hold_s");
  CHECK(err({"contact.jkr_friction_load=thornton"}).key_path() == "contact.jkr_friction_load");
  CHECK(err({"measured.value_deg=3"}).key_path() == "measured.value_deg");
  CHECK(err({"rig.lenght_mm=3"}).key_path() == "rig.lenght_mm");
}
