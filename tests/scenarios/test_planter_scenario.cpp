// The standalone planter scenario end to end: a short run writes readable outputs, the
// resolved config reproduces it, bad keys are named, and the working depth under the
// depth-proportional soil force is the one the moment balance predicts.
#include <hdf5.h>
#include <catch2/catch.hpp>

#include "../mbd/reference/parallelogram_reference.h"
#include "mbd/slope_gravity.h"
#include "scenarios/config_test_util.h"
#include "scenarios/planter_config.h"
#include "scenarios/planter_run.h"
#include "support/png_size.h"
#include "support/read_text.h"

#include <fstream>
#include <sstream>

using namespace furrow::scenarios;
using furrow::scenarios::test::config_error_of;
using furrow::scenarios::test::TempDir;
using furrow::test::read_text;

namespace {

const std::string kScenario = std::string(FURROW_SOURCE_DIR) + "/scenarios/planter.yaml";

}  // namespace

TEST_CASE("a short planter run writes HDF5, CSV, plot, summary and config", "[scenario][planter]") {
  TempDir dir;
  const auto cfg = load_planter_config(kScenario, {"time.duration_s=0.2", "time.settle_s=0.1"});
  const PlanterSummary sum = run_planter(cfg, dir.path(), true);
  CHECK(sum.steps == 2000);
  CHECK(sum.samples == 101);  // rows every 1 ms from 0.1 s to 0.2 s

  const std::string csv = read_text(dir.path() / "series.csv");
  CHECK(csv.rfind("time_s,depth_m,", 0) == 0);
  CHECK(csv.find("spring_force_N") != std::string::npos);
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1 + 201);

  const std::string svg = read_text(dir.path() / "plot.svg");
  CHECK(svg.find("<svg") == 0);
  CHECK(svg.find("opener depth (mm)") != std::string::npos);
  CHECK(svg.find("spring force (N)") != std::string::npos);
  CHECK(svg.find("</svg>") != std::string::npos);
  // The same plot as PNG, the SVG's size: three 260 px panels under the 40 px title.
  CHECK(furrow::test::png_size(dir.path() / "plot.png") ==
        std::pair<std::uint32_t, std::uint32_t>{900, 820});

  const hid_t f = H5Fopen((dir.path() / "run.h5").c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(f >= 0);
  const hid_t d = H5Dopen2(f, "/timeseries/spring_force", H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t space = H5Dget_space(d);
  hsize_t n = 0;
  H5Sget_simple_extent_dims(space, &n, nullptr);
  CHECK(n == 201);
  CHECK(H5Aexists(d, "units") > 0);
  H5Sclose(space);
  H5Dclose(d);
  H5Fclose(f);

  // The resolved config (model embedded) loads back and gives the same run.
  const std::string resolved = (dir.path() / "config.yaml").string();
  const auto again = load_planter_config(resolved);
  TempDir dir2;
  const PlanterSummary sum2 = run_planter(again, dir2.path(), true);
  CHECK(sum2.mean_depth == sum.mean_depth);
  CHECK(sum2.mean_spring_force == sum.mean_spring_force);
}

TEST_CASE("planter scenario keys are checked", "[scenario][planter]") {
  auto e = config_error_of([] { load_planter_config(kScenario, {"soil.draft_n=100"}); });
  CHECK(e.key_path() == "soil.draft_n");
  CHECK(std::string(e.what()).find("only for law: constant") != std::string::npos);
  e = config_error_of([] { load_planter_config(kScenario, {"slope_deg=60"}); });
  CHECK(e.key_path() == "slope_deg");
  e = config_error_of([] { load_planter_config(kScenario, {"model=nowhere.yaml"}); });
  CHECK(e.key_path() == "model");
  CHECK(std::string(e.what()).find("not found") != std::string::npos);
  // A bad model override is reported against the model file's key.
  e = config_error_of([] { load_planter_config(kScenario, {"model_set=[\"shank.mass_kg=-1\"]"}); });
  CHECK(e.key_path() == "shank.mass_kg");
}

TEST_CASE("the working depth is the one the force balance predicts", "[scenario][planter]") {
  // Depth-proportional soil force on the tip: draft −kd·d along x, lift kv·d along z, with
  // d(φ) = d0 + L sin φ. Steady state at constant speed solves
  //   G(φ) + S(φ) + F(φ)·L u'(φ) = 0.
  const double slope_deg = GENERATE(0.0, 15.0, -15.0);
  CAPTURE(slope_deg);
  // Heavy spring damping (ζ ≈ 0.5 with the soil's stiffness) so the drop-in transient is
  // gone (< 1e-8 m) by the 3 s window; the balance itself does not depend on damping.
  const auto cfg = load_planter_config(
      kScenario, {"time.duration_s=3.5", "time.settle_s=3", "towing.fluctuation_kmh=0",
                  "slope_deg=" + std::to_string(slope_deg),
                  "model_set=[\"initial_angle_deg=-9.6\", \"spring.damping_nspm=2000\"]"});
  TempDir dir;
  const PlanterSummary sum = run_planter(cfg, dir.path(), true);

  const Eigen::Vector3d g = furrow::mbd::bin_gravity(cfg.slope, cfg.gravity);
  const furrow::mbd::reference::ParallelogramReference ref{cfg.model, g};
  const double l = ref.L();
  const double tip0 = (cfg.model.lower_frame_pin + cfg.model.tip).z();  // tip z at φ = 0
  const auto depth = [&](double phi) { return -(tip0 - l * std::sin(phi)); };
  const auto q = [&](double phi) {
    const double d = std::max(0.0, depth(phi));
    const Eigen::Vector3d f(-cfg.soil.draft_per_depth * d, 0, cfg.soil.lift_per_depth * d);
    return ref.gravity_moment(phi) + ref.spring_moment(phi) + f.dot(l * ref.du(phi));
  };
  double a = cfg.model.min_angle, b = cfg.model.max_angle;
  REQUIRE(q(a) * q(b) < 0);
  for (int i = 0; i < 100; ++i) ((q(0.5 * (a + b)) > 0) == (q(a) > 0) ? a : b) = 0.5 * (a + b);
  const double depth_ref = depth(0.5 * (a + b));
  CHECK(sum.mean_depth == Approx(depth_ref).margin(1e-6));
  CHECK(sum.depth_cv < 1e-5);
  CHECK(sum.mean_soil_draft == Approx(cfg.soil.draft_per_depth * depth_ref).epsilon(1e-4));
  // Towing: weight along the slope + draft.
  const double weight_along =
      furrow::mbd::total_mass(cfg.model) * cfg.gravity * std::sin(cfg.slope);
  CHECK(sum.mean_towing_force == Approx(weight_along + sum.mean_soil_draft).margin(0.05));
}
