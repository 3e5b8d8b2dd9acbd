// `furrowsim calibrate` end to end on a cheap virtual test: the planter row unit against
// its prescribed soil law (0.6 s runs), calibrating the soil's lift and draft coefficients to
// a mean depth. Checks the outputs, that a second calibration with another target reruns
// no design case (resume), and that the verification run at the optimum lands on the
// target within a stated share of the observed response range.
#include <catch2/catch.hpp>

#include "scenarios/calibration_config.h"
#include "scenarios/calibration_run.h"
#include "support/read_text.h"
#include "support/temp_dir.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <string>

namespace fs = std::filesystem;
using furrow::test::read_text;
using furrow::test::TempDir;

namespace {

const std::string kPlanter = std::string(FURROW_SOURCE_DIR) + "/scenarios/planter.yaml";

std::string calibration(double target) {
  return "kind: calibration\n"
         "scenario: " +
         kPlanter +
         "\n"
         "set: [time.duration_s=0.6, time.settle_s=0.3, output.hdf5=false, output.csv=false]\n"
         "response: mean_depth_m\n"
         "target: " +
         std::to_string(target) +
         "\n"
         "factors:\n"
         "  - {name: lift_npmm, key: soil.lift_npmm, low: 5, high: 10}\n"
         "  - {name: draft_npmm, key: soil.draft_npmm, low: 8, high: 16}\n"
         "design: {type: ccf, center_points: 2, seed: 3}\n"
         "parallel: {jobs: 2, threads_per_job: 1}\n";
}

furrow::scenarios::CalibrationRunOptions options(const fs::path& out) {
  furrow::scenarios::CalibrationRunOptions o;
  o.out_dir = out;
  o.executable = FURROW_CLI_PATH;
  o.jobs = 2;
  o.threads = 1;
  return o;
}

}  // namespace

TEST_CASE("calibrate: design runs, fit, optimum, verification — a new target reruns no case",
          "[calibration]") {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  std::ostringstream progress;
  const auto first_cfg =
      furrow::scenarios::load_calibration_config(dir.write("c.yaml", calibration(0.05)), 2);
  const auto first = furrow::scenarios::run_calibration(first_cfg, options(out), progress);
  INFO(progress.str());
  REQUIRE(first.failed.empty());
  REQUIRE(first.fit);
  CHECK(first.cases == 10);  // 4 corners + 4 axial + 2 centre
  for (const char* f : {"design.tsv", "responses.tsv", "calibration.json", "calibration.txt",
                        "sweep.csv", "plots/parity.svg", "plots/parity.png"})
    CHECK(fs::file_size(out / f) > 0);
  // The two centre replicates of a deterministic run agree exactly: no pure error.
  CHECK(first.fit->pure_error.ss == Approx(0.0).margin(1e-20));
  CHECK(std::isnan(first.fit->lack_of_fit.p));  // so no lack-of-fit test is claimed

  // Deeper with a softer soil: the fitted lift effect is negative, and it dominates.
  const auto& coefs = first.fit->coefficients;
  const auto lift =
      std::find_if(coefs.begin(), coefs.end(), [](const auto& c) { return c.term == "lift_npmm"; });
  REQUIRE(lift != coefs.end());
  CHECK(lift->coded < 0.0);

  // Another target, in the middle of what the design observed: the design cases are reused
  // (none rerun), only the fit, the optimum and the verification are new.
  const auto [lo, hi] = std::minmax_element(first.responses.begin(), first.responses.end());
  const double target = 0.5 * (*lo + *hi);
  std::ostringstream progress2;
  const auto second_cfg =
      furrow::scenarios::load_calibration_config(dir.write("c.yaml", calibration(target)), 2);
  const auto second = furrow::scenarios::run_calibration(second_cfg, options(out), progress2);
  INFO(progress2.str());
  CHECK_THAT(progress2.str(), Catch::Contains("10 finished earlier, running 0"));
  REQUIRE(second.optimum);
  CHECK(second.optimum->reached);
  CHECK_FALSE(second.optimum->unique);  // two factors, one target: a curve of solutions
  REQUIRE(second.verified);
  // The check run at the optimum: within 5 % of the observed range of the target (the
  // quadratic surface's error on this smooth response; the design's R² says how good).
  CHECK(first.fit->r2 > 0.98);
  CHECK(std::abs(*second.verified - target) < 0.05 * (*hi - *lo));

  const auto j = nlohmann::json::parse(read_text(out / "calibration.json"));
  CHECK(j["target"].get<double>() == Approx(target));
  CHECK(j["verified"].get<double>() == *second.verified);
  CHECK(j["optimum"]["natural"]["lift_npmm"].get<double>() >= 5.0);
  CHECK(j["optimum"]["natural"]["lift_npmm"].get<double>() <= 10.0);
  CHECK(j["optimum"]["unique"] == false);
  CHECK_FALSE(j["optimum"]["note"].get<std::string>().empty());
}

TEST_CASE("calibrate: runs without a value for the response stop before the fit, saying so",
          "[calibration]") {
  TempDir dir;
  const fs::path out = dir.path() / "out";
  std::string text = calibration(0.05);
  text.replace(text.find("response: mean_depth_m"), 22, "response: no_such_value");
  const auto cfg = furrow::scenarios::load_calibration_config(dir.write("c.yaml", text), 2);
  std::ostringstream progress;
  const auto r = furrow::scenarios::run_calibration(cfg, options(out), progress);
  INFO(progress.str());
  CHECK(r.failed.empty());  // the runs themselves finished
  CHECK_FALSE(r.fit);
  CHECK_FALSE(r.verified);
  CHECK_THAT(r.report, Catch::Contains("finished without a number for 'no_such_value'"));
  CHECK_FALSE(fs::exists(out / "calibration.json"));
}
