// The direct-shear test (kind direct_shear): the lid servo on a synthetic spring against
// its analytic response, the peak extraction on synthetic curves, configuration errors, and
// a reduced end-to-end run checked for what physics requires of it.
#include <catch2/catch.hpp>

#include "config_test_util.h"
#include "scenarios/direct_shear_config.h"
#include "scenarios/direct_shear_run.h"
#include "scenarios/servo_lid.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

using furrow::scenarios::ConfigError;
using furrow::scenarios::find_shear_peak;
using furrow::scenarios::moving_average;
using furrow::scenarios::ServoLid;
using furrow::scenarios::ServoLidSettings;
using furrow::scenarios::test::config_error_of;
using furrow::scenarios::test::TempDir;

namespace {

std::string scenario(const std::string& name) {
  return std::string(FURROW_SOURCE_DIR) + "/scenarios/" + name;
}

// A lid pressing a linear spring of stiffness k (N/m) that starts touching after a free
// gap; the spring's far end moves by `base_speed` (m/s, > 0 away from the lid: a dilating
// sample). Returns the force history, one entry per step.
struct SpringRun {
  std::vector<double> force;  // N
  double max_speed = 0.0;     // m/s, largest |commanded speed|
};
SpringRun run_on_spring(ServoLid& servo, double k, double gap, double dt, int steps,
                        double base_speed = 0.0) {
  SpringRun r;
  double lid = 0.0, base = gap, force = 0.0;  // m: positions along the loading direction
  for (int n = 0; n < steps; ++n) {
    const double v = servo.update(force, dt);
    r.max_speed = std::max(r.max_speed, std::abs(v));
    lid += v * dt;
    base += base_speed * dt;
    force = k * std::max(0.0, lid - base);
    r.force.push_back(force);
  }
  return r;
}

}  // namespace

TEST_CASE("the servo lid reaches the target force on a spring without overshoot",
          "[lab][direct_shear]") {
  // The default rig: 200 kPa on 60 x 60 mm (720 N); the default gain, speed limit and
  // filter; the default run's step. The sample's stiffness under the lid while it is loaded,
  // from the consolidation record of the default run (100 → 200 kPa over 0.85 mm of lid
  // travel), is 4e5 N/m; the spring here is 2.5 times stiffer.
  const double target = 720.0, k = 1e6, dt = 2e-6, band = 0.05;
  ServoLidSettings s;
  s.target_force = target;
  s.gain = 2.0;
  s.max_speed = 0.3;
  s.filter_time = 5e-5;
  ServoLid servo(s);
  const double gap = 1e-3;  // m of free travel before contact
  const SpringRun r = run_on_spring(servo, k, gap, dt, 100000);
  // Free travel at the speed limit, never faster.
  CHECK(r.max_speed == Approx(s.max_speed));
  const double peak = *std::max_element(r.force.begin(), r.force.end());
  // Linearised, the loop is a damped oscillator with ζ = 1 / (2 √(τ g k / F_t)) = 1.34:
  // overdamped, so it does not overshoot; the band is the stated guarantee.
  CHECK(peak <= target * (1.0 + band));
  CHECK(r.force.back() == Approx(target).epsilon(1e-6));
  // In the band after the approach (1 mm at 0.3 m/s), the speed-limited loading (the spring
  // rises at k v_max) and at most ten loop time constants F_t / (g k) = 0.36 ms.
  const auto in_band = std::find_if(r.force.begin(), r.force.end(), [&](double f) {
    return std::abs(f - target) <= band * target;
  });
  REQUIRE(in_band != r.force.end());
  const double t_band = static_cast<double>(in_band - r.force.begin()) * dt;
  CHECK(t_band > gap / s.max_speed);
  CHECK(t_band < gap / s.max_speed + target / (k * s.max_speed) + 10.0 * target / (s.gain * k));
}

TEST_CASE("a servo whose filter is too slow overshoots, as its analysis predicts",
          "[lab][direct_shear]") {
  // ζ = 1 / (2 √(τ g k / F_t)): τ = 5 ms on a stiff 1e7 N/m sample gives ζ = 0.04, a
  // ringing loop — the test above would fail with it.
  ServoLidSettings s{720.0, 2.0, 0.3, 5e-3};
  ServoLid servo(s);
  const SpringRun r = run_on_spring(servo, 1e7, 0.0, 2e-6, 50000);
  CHECK(*std::max_element(r.force.begin(), r.force.end()) > 1.5 * s.target_force);
}

TEST_CASE("the servo follows a dilating sample with the steady error v / gain",
          "[lab][direct_shear]") {
  // Proportional control of a ramp: the lid must move at the base speed w, so
  // g (F_t − F) / F_t = w, i.e. a relative error −w / g.
  ServoLidSettings s{720.0, 2.0, 0.3, 5e-5};
  ServoLid servo(s);
  const double w = 0.02;  // m/s, e.g. 0.2 mm of rise per mm of shear at 100 mm/s
  const SpringRun r = run_on_spring(servo, 1e7, 0.0, 2e-6, 200000, w);
  CHECK((r.force.back() - s.target_force) / s.target_force == Approx(-w / s.gain).epsilon(1e-3));
}

TEST_CASE("the servo refuses non-physical settings", "[lab][direct_shear]") {
  CHECK_THROWS_AS(ServoLid(ServoLidSettings{0.0, 1.0, 1.0, 0.0}), std::invalid_argument);
  CHECK_THROWS_AS(ServoLid(ServoLidSettings{1.0, -1.0, 1.0, 0.0}), std::invalid_argument);
  CHECK_THROWS_AS(ServoLid(ServoLidSettings{1.0, 1.0, 0.0, 0.0}), std::invalid_argument);
  CHECK_THROWS_AS(ServoLid(ServoLidSettings{1.0, 1.0, 1.0, -1e-3}), std::invalid_argument);
}

TEST_CASE("the peak of a synthetic shear curve is found through the noise", "[lab][direct_shear]") {
  // τ(x) = τ_p (x / x_p) exp(1 − x / x_p): peak τ_p at x_p, softening after it; plus a
  // fast oscillation of amplitude 8 % that the raw maximum would add to the peak.
  const double tau_p = 104.0, x_p = 2.0;
  std::vector<double> x, y;
  for (int i = 0; i <= 600; ++i) {
    const double d = 0.01 * i;  // mm
    x.push_back(d);
    y.push_back(tau_p * d / x_p * std::exp(1.0 - d / x_p) +
                0.08 * tau_p * std::sin(2.0 * std::numbers::pi * d / 0.1));
  }
  const auto raw = find_shear_peak(x, y, 0.0);
  CHECK(raw.value > 1.05 * tau_p);  // the bias the smoothing removes
  const auto p = find_shear_peak(x, y, 0.3);
  // The window spans three whole periods: the oscillation averages out; the curvature of
  // the smooth curve lowers the average by τ_p w² / (24 x_p²) = 0.2 %.
  CHECK(p.value == Approx(tau_p).epsilon(0.005));
  CHECK(p.displacement == Approx(x_p).margin(0.1));
  CHECK(p.past_peak);
}

TEST_CASE("a curve still rising at the end has its peak at the end and no softening",
          "[lab][direct_shear]") {
  std::vector<double> x, y;
  for (int i = 0; i <= 100; ++i) {
    x.push_back(0.05 * i);
    y.push_back(50.0 * (1.0 - std::exp(-x.back())));
  }
  const auto p = find_shear_peak(x, y, 0.2);
  CHECK(p.index >= 95);
  CHECK_FALSE(p.past_peak);
  // The moving average of a straight line is the line itself, away from the ends.
  std::vector<double> line;
  for (double xi : x) line.push_back(3.0 * xi + 1.0);
  const auto m = moving_average(x, line, 0.5);
  for (std::size_t i = 10; i + 10 < x.size(); ++i) CHECK(m[i] == Approx(line[i]).epsilon(1e-12));
}

TEST_CASE("the peak extraction refuses malformed curves", "[lab][direct_shear]") {
  CHECK_THROWS_AS(find_shear_peak({}, {}, 0.1), std::invalid_argument);
  CHECK_THROWS_AS(find_shear_peak({0.0, 1.0}, {1.0}, 0.1), std::invalid_argument);
  CHECK_THROWS_AS(find_shear_peak({1.0, 0.0}, {1.0, 2.0}, 0.1), std::invalid_argument);
  CHECK_THROWS_AS(find_shear_peak({0.0, 1.0}, {1.0, NAN}, 0.1), std::invalid_argument);
  CHECK_THROWS_AS(find_shear_peak({0.0, 1.0}, {1.0, 2.0}, -1.0), std::invalid_argument);
}

TEST_CASE("direct_shear configuration errors name the key, the value and what is allowed",
          "[lab][direct_shear][config]") {
  const std::string file = scenario("direct_shear.yaml");
  using furrow::scenarios::load_direct_shear_config;
  {
    // The halves must keep overlapping: travel beyond the rim opens the box.
    const ConfigError e =
        config_error_of([&] { load_direct_shear_config(file, {"shearing.displacement_mm=12"}); });
    CHECK(e.key_path() == "shearing.displacement_mm");
    CHECK_THAT(e.what(), Catch::Contains("wall_thickness_mm") && Catch::Contains("12"));
  }
  {
    const ConfigError e =
        config_error_of([&] { load_direct_shear_config(file, {"sample.height_mm=22"}); });
    CHECK(e.key_path() == "sample.height_mm");
    CHECK_THAT(e.what(), Catch::Contains("shear plane"));
  }
  {
    const ConfigError e = config_error_of(
        [&] { load_direct_shear_config(file, {"consolidation.normal_stress_kpa=-5"}); });
    CHECK(e.key_path() == "consolidation.normal_stress_kpa");
  }
  {
    const ConfigError e =
        config_error_of([&] { load_direct_shear_config(file, {"shear_box.side_mm=60"}); });
    CHECK_THAT(e.what(), Catch::Contains("side_mm"));
  }
  {
    const ConfigError e = config_error_of([&] { load_direct_shear_config(file, {"kind=settle"}); });
    CHECK(e.key_path() == "kind");
  }
  {
    const ConfigError e =
        config_error_of([&] { load_direct_shear_config(file, {"shear_box.material=granite"}); });
    CHECK_THAT(e.what(), Catch::Contains("steel_65Mn"));
  }
  // The shipped file loads with the study's target and its modulus override.
  const auto cfg = load_direct_shear_config(file);
  REQUIRE(cfg.measured);
  CHECK(cfg.measured->value == Approx(104.26));
  CHECK(cfg.servo.target_force == Approx(2e5 * 0.06 * 0.06));
  CHECK(cfg.soil.bonds.has_value());
  // The study's modulus, not the set's reduced one (docs: the reduced one cannot carry 200 kPa).
  CHECK(cfg.soil.material_set.materials.at(0).shear_modulus == Approx(3.571e8));

  // The resolved configuration loads back as the same configuration.
  TempDir dir;
  const auto again = load_direct_shear_config(dir.write("resolved.yaml", cfg.resolved_yaml));
  CHECK(again.servo.gain == cfg.servo.gain);
  CHECK(again.shear_speed == cfg.shear_speed);
  CHECK(again.soil.material_set.materials.at(0).shear_modulus ==
        cfg.soil.material_set.materials.at(0).shear_modulus);
  CHECK(again.soil.bonds.has_value());
  CHECK(again.soil.contact.normal_model == cfg.soil.contact.normal_model);
}

TEST_CASE("a reduced direct shear run holds the normal stress and shears physically",
          "[lab][direct_shear][scenario]") {
  // A 40 mm box of 2 mm particles (~650 particles), 3 mm of shear: every procedure step of
  // the shipped scenario, about 20 s on one thread.
  TempDir dir;
  const std::vector<std::string> small = {
      "shear_box.inner_side_mm=40",   "shear_box.lower_depth_mm=10",
      "shear_box.upper_height_mm=50", "shear_box.wall_thickness_mm=6",
      "particles.particle_scale=1",   "particles.size_classes=[{radius_mm: 2, mass_fraction: 1}]",
      "sample.height_mm=24",          "sample.settle_s=0.06",
      "shearing.displacement_mm=3",   "output.vtk=false"};
  const auto cfg =
      furrow::scenarios::load_direct_shear_config(scenario("direct_shear.yaml"), small);
  const auto sum = furrow::scenarios::run_direct_shear(cfg, dir.path(), true);
  REQUIRE(sum.curve.size() > 20);

  CHECK(sum.model == "bonds+jkr");
  CHECK(sum.particles_lost == 0);
  CHECK(sum.bonds_formed > 0);
  // The servo's band holds during shearing (interval means).
  CHECK(sum.normal_stress_max_deviation <= cfg.band);
  // Quasi-static: the lower half's reaction balances the force the held parts carry.
  CHECK(sum.equilibrium_error < 0.1);
  // The shear stress rises from (nearly) zero: the curve's first sample is the sample at
  // rest under the lid, before the lower half moves.
  CHECK(sum.curve.front().displacement == 0.0);
  CHECK(std::abs(sum.curve.front().shear_stress) < 0.1 * sum.peak_shear_stress);
  CHECK(sum.peak_shear_stress > 0.0);
  // μ-based plausibility bounds on the peak stress ratio of a sphere assembly with
  // interparticle friction μ = 0.742 (not rigorous: DEM and laboratory peak ratios of such
  // assemblies lie in 0.3–1.0; a ratio beyond 2 μ or below 0.1 means the force bookkeeping
  // is wrong — a wall's normal force counted as shear, a unit slip).
  const double mu = 0.742;
  CHECK(sum.stress_ratio_at_peak < 2.0 * mu);
  CHECK(sum.stress_ratio_at_peak > 0.1);
  // No dilation-sign check: at the solid fraction these frictional spheres reach under
  // 200 kPa (≈ 0.51–0.55) the sample is not dense, and it contracts before it dilates
  // (docs/calibration-lab.md (direct shear)).
  // Overlaps at 200 kPa with the study's modulus are small.
  CHECK(sum.mean_overlap < 0.05);

  // The outputs exist and the summary carries the result key and the comparison.
  nlohmann::json j;
  std::ifstream(dir.path() / "summary.json") >> j;
  CHECK(j["scenario"] == "direct_shear");
  CHECK(j["peak_shear_stress_kPa"].get<double>() == Approx(sum.peak_shear_stress / 1e3));
  CHECK(j.contains("relative_error"));
  CHECK(std::filesystem::exists(dir.path() / "shear_curve.csv"));
  CHECK(std::filesystem::exists(dir.path() / "shear_curve.png"));
  CHECK(std::filesystem::exists(dir.path() / "shear_curve.svg"));
  CHECK(std::filesystem::exists(dir.path() / "config.yaml"));
}
