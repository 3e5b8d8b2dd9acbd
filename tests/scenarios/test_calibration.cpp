// `furrowsim calibrate`: the calibration file's checks, the design turned into sweep cases
// (values, run order, material-set overrides that reach the scenario), and the response
// read from a summary. The end-to-end calibration of a virtual test is in
// test_calibration_run.cpp.
#include <catch2/catch.hpp>

#include "doe/design.h"
#include "scenarios/calibration_config.h"
#include "scenarios/calibration_run.h"
#include "scenarios/furrow_config.h"
#include "scenarios/sweep_run.h"
#include "support/temp_dir.h"
#include "tests/scenarios/config_test_util.h"

#include <cmath>
#include <map>
#include <string>

namespace fs = std::filesystem;
using furrow::scenarios::CalibrationConfig;
using furrow::scenarios::test::config_error_of;
using furrow::test::TempDir;

namespace {

const std::string kUphill = std::string(FURROW_SOURCE_DIR) + "/scenarios/furrow_uphill.yaml";

std::string calibration(const std::string& factors, const std::string& extra = "") {
  return "kind: calibration\n"
         "scenario: " +
         kUphill +
         "\n"
         "response: mean_depth_mm\n"
         "target: 50\n"
         "factors:\n" +
         factors + extra;
}

const std::string kThree =
    "  - {name: mu_s, material_key: 'interactions[0].static_friction', low: 0.2, high: 0.9}\n"
    "  - {name: gamma, material_key: 'interactions[0].surface_energy_jm2', low: 6, high: 10}\n"
    "  - {name: preload_mm, key: planter.spring_precompression_mm, low: 20, high: 40}\n";

// The value after the last '=' of a --set argument, without a closing quote.
double set_value(const std::string& s) {
  std::string v = s.substr(s.rfind('=') + 1);
  if (!v.empty() && v.back() == '\'') v.pop_back();
  return std::stod(v);
}

}  // namespace

TEST_CASE("a calibration design becomes sweep cases in run order with the decoded values",
          "[calibration]") {
  TempDir dir;
  const CalibrationConfig cfg =
      furrow::scenarios::load_calibration_config(dir.write("c.yaml", calibration(kThree)), 2);
  CHECK(cfg.design.type == furrow::doe::DesignType::BoxBehnken);  // default for 3 factors
  CHECK(cfg.design.centre_points == 3);
  CHECK(cfg.materials_set_base == 1);  // furrow_uphill.yaml has one materials_set entry
  const furrow::doe::Design design = furrow::doe::make_design(cfg.design);
  REQUIRE(design.runs() == 15);
  const auto sweep = furrow::scenarios::design_sweep(cfg, design);
  const auto cases = furrow::scenarios::enumerate_cases(sweep);
  REQUIRE(cases.size() == 15);
  const auto factors = furrow::scenarios::design_factors(cfg);
  for (std::size_t r = 0; r < cases.size(); ++r) {
    const auto& sets = cases[r].sets;
    REQUIRE(sets.size() == 3);
    // Material factors append to the scenario's materials_set after its own entry.
    CHECK(sets[0].rfind("materials_set[1]='interactions[0].static_friction=", 0) == 0);
    CHECK(sets[1].rfind("materials_set[2]='interactions[0].surface_energy_jm2=", 0) == 0);
    CHECK(sets[2].rfind("planter.spring_precompression_mm=", 0) == 0);
    const auto s = static_cast<Eigen::Index>(design.run_order[r]);
    for (std::size_t j = 0; j < 3; ++j)
      CHECK(set_value(sets[j]) ==
            Approx(furrow::doe::decode(design.coded(s, static_cast<Eigen::Index>(j)), factors[j]))
                .epsilon(1e-15));
  }
  // Randomised: the run order is not the standard order.
  bool shuffled = false;
  for (std::size_t r = 0; r < design.runs(); ++r) shuffled |= design.run_order[r] != r;
  CHECK(shuffled);
}

TEST_CASE("calibration overrides reach the scenario's material set", "[calibration]") {
  TempDir dir;
  const CalibrationConfig cfg =
      furrow::scenarios::load_calibration_config(dir.write("c.yaml", calibration(kThree)), 2);
  const auto point = furrow::scenarios::point_sweep(cfg, {0.55, 7.25, 33.0});
  const auto cases = furrow::scenarios::enumerate_cases(point);
  REQUIRE(cases.size() == 1);
  const auto furrow = furrow::scenarios::load_furrow_config(kUphill, cases[0].sets);
  const auto* clay = furrow.material_set.interaction("clay", "clay");
  REQUIRE(clay != nullptr);
  CHECK(clay->static_friction == 0.55);
  CHECK(clay->surface_energy == 7.25);
  CHECK(furrow.model.spring.precompression == Approx(0.033).epsilon(1e-12));
  // The scenario's own materials_set entry (the study's modulus) still applies.
  const int k = furrow.material_set.index_of("clay");
  CHECK(furrow.material_set.materials.at(static_cast<std::size_t>(k)).shear_modulus ==
        Approx(3.571e8));
}

TEST_CASE("calibration file errors name the key and what is allowed", "[calibration]") {
  TempDir dir;
  auto error = [&](const std::string& text) {
    const auto p = dir.write("bad.yaml", text);
    return std::string(
        config_error_of([&] { (void)furrow::scenarios::load_calibration_config(p, 2); }).what());
  };
  const std::string one =
      "  - {name: a, key: planter.spring_precompression_mm, low: 20, high: 40}\n";
  CHECK_THAT(error(calibration(
                 "  - {name: a, key: planter.spring_precompression_mm, low: 40, high: 20}\n")),
             Catch::Contains("factors[0].high") && Catch::Contains("high > low"));
  CHECK_THAT(error(calibration("  - {name: a, key: x.y, material_key: z, low: 0, high: 1}\n")),
             Catch::Contains("exactly one of key and material_key"));
  CHECK_THAT(error(calibration(kThree + "  - {name: mu_s, key: slope_deg, low: 0, high: 1}\n")),
             Catch::Contains("duplicate factor name"));
  CHECK_THAT(error(calibration(kThree, "design: {type: taguchi}\n")),
             Catch::Contains("design.type") && Catch::Contains("bbd"));
  // A two-level screening design cannot estimate curvature.
  CHECK_THAT(error(calibration(kThree, "design: {type: pb}\nmodel: quadratic\n")),
             Catch::Contains("model") && Catch::Contains("cannot estimate"));
  CHECK_THAT(error(calibration(one, "set: ['materials_set=[]']\n")),
             Catch::Contains("set[0]") && Catch::Contains("materials_set"));
  CHECK_THAT(error(calibration(one, "goal: maximize\n")), Catch::Contains("target"));
  CHECK_THAT(error("kind: calibration\nscenario: nowhere.yaml\nresponse: x\ntarget: 1\n"
                   "factors: [{name: a, key: b, low: 0, high: 1}]\n"),
             Catch::Contains("scenario") && Catch::Contains("not found"));
}

TEST_CASE("the response is read from a summary by a dotted key", "[calibration]") {
  TempDir dir;
  const auto p =
      dir.write("summary.json", R"({"a": 1.5, "nested": {"b": -2}, "text": "x", "none": null})");
  CHECK(furrow::scenarios::summary_number(p, "a") == 1.5);
  CHECK(furrow::scenarios::summary_number(p, "nested.b") == -2.0);
  CHECK_FALSE(furrow::scenarios::summary_number(p, "text"));
  CHECK_FALSE(furrow::scenarios::summary_number(p, "none"));
  CHECK_FALSE(furrow::scenarios::summary_number(p, "nested.c"));
  CHECK_FALSE(furrow::scenarios::summary_number(dir.path() / "absent.json", "a"));
}

TEST_CASE("seed_per_run gives run r the seed r + 1, so replicates differ by their sample",
          "[calibration]") {
  TempDir dir;
  const CalibrationConfig cfg = furrow::scenarios::load_calibration_config(
      dir.write("c.yaml", calibration(kThree,
                                      "design: {type: bbd, center_points: 2, "
                                      "seed_per_run: seed}\n")),
      2);
  const auto design = furrow::doe::make_design(cfg.design);
  const auto cases =
      furrow::scenarios::enumerate_cases(furrow::scenarios::design_sweep(cfg, design));
  REQUIRE(cases.size() == 14);
  for (std::size_t r = 0; r < cases.size(); ++r)
    CHECK(cases[r].sets.back() == "seed=" + std::to_string(r + 1));
  // The verification's replicates take seeds after the design's.
  const CalibrationConfig three = furrow::scenarios::load_calibration_config(
      dir.write("v.yaml", calibration(kThree,
                                      "design: {type: bbd, center_points: 2, "
                                      "seed_per_run: seed}\nverify_replicates: 3\n")),
      2);
  const auto verify = furrow::scenarios::enumerate_cases(
      furrow::scenarios::point_sweep(three, {0.5, 7.0, 30.0}, cases.size()));
  REQUIRE(verify.size() == 3);
  for (std::size_t i = 0; i < 3; ++i) {
    CHECK(verify[i].sets.back() == "seed=" + std::to_string(cases.size() + 1 + i));
    CHECK(verify[i].sets[2] == "planter.spring_precompression_mm=30");
  }
  CHECK_THAT(config_error_of([&] {
               (void)furrow::scenarios::load_calibration_config(
                   dir.write("r.yaml", calibration(kThree, "verify_replicates: 3\n")), 2);
             }).what(),
             Catch::Contains("verify_replicates") && Catch::Contains("seed_per_run"));
  CHECK_THAT(config_error_of([&] {
               (void)furrow::scenarios::load_calibration_config(
                   dir.write("bad.yaml", calibration(kThree,
                                                     "design: {seed_per_run: "
                                                     "planter.spring_precompression_mm}\n")),
                   2);
             }).what(),
             Catch::Contains("design.seed_per_run") && Catch::Contains("factor"));
}
