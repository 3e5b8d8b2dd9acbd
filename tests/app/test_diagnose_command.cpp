// `furrowsim features` (app/diagnose_command.cpp): the command prints what the diagnosis
// computes from the same scenario, and a path it cannot write is a clear error.
#include "diagnosis/diagnose.h"
#include "diagnosis/features.h"
#include "io/recording.h"
#include "scenarios/child_process.h"
#include "scenarios/furrow_config.h"
#include "support/depth_recording.h"
#include "support/read_text.h"
#include "support/temp_dir.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <fstream>

using namespace furrow;
using furrow::scenarios::ChildProcess;

TEST_CASE("furrowsim features prints the diagnosis' features of each recording",
          "[cli][diagnosis]") {
  const test::TempDir dir;
  const std::string scenario =
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml";
  const io::Recording rec =
      test::depth_recording("uphill", 1, [](double x) { return 12.0 + 0.01 * x; });
  io::write_recording_csv(rec, dir.path() / "uphill_1.csv");
  const auto log = dir.path() / "features.log";
  REQUIRE(ChildProcess::spawn(
              {FURROW_CLI_PATH, "features", "--scenario", scenario, "--recordings",
               dir.file("uphill_1.csv"), "--entry-mm", "20", "--out", dir.file("f.json")},
              log)
              .wait()
              .exit_code == 0);
  std::ifstream in(dir.file("f.json"));
  const nlohmann::json doc = nlohmann::json::parse(in);
  // The scenario's steady region, --entry-mm as given: the features a diagnosis computes.
  diagnosis::DiagnoseOptions o;
  o.scenario = scenario;
  o.entry_mm = 20.0;
  const diagnosis::FeatureSettings s =
      diagnosis::feature_settings(scenarios::load_furrow_config(scenario, {}), o);
  CHECK(doc["settings"]["entry_mm"] == 20.0);
  CHECK(doc["settings"]["steady_end_mm"] == s.steady_end_mm);
  const diagnosis::FeatureSet f =
      diagnosis::recording_features(io::read_recording_csv(dir.path() / "uphill_1.csv"), s);
  REQUIRE(doc["recordings"].size() == 1);
  const auto& got = doc["recordings"][0]["features"];
  REQUIRE(got.size() == f.size());
  for (std::size_t k = 0; k < f.size(); ++k) {
    INFO(f[k].name);
    CHECK(got[k]["name"] == f[k].name);
    CHECK(got[k]["value"].get<double>() == f[k].value);
  }
  CHECK(doc.contains("furrowsim_version"));
  // An output it cannot write: exit 2, naming --out and the path.
  const auto bad =
      ChildProcess::spawn({FURROW_CLI_PATH, "features", "--scenario", scenario, "--recordings",
                           dir.file("uphill_1.csv"), "--out", dir.file("no/such/dir/f.json")},
                          dir.path() / "bad.log")
          .wait();
  CHECK(bad.exit_code == 2);
  CHECK_THAT(test::read_text(dir.path() / "bad.log"),
             Catch::Contains("--out " + dir.file("no/such/dir/f.json") + ": cannot be written"));
}
