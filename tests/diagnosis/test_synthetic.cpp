// The synthesize step's run cache (diagnosis/synthetic.h): named by what the truth runs, not by
// how its file is written.
#include "diagnosis/synthetic.h"
#include "scenarios/config_reader.h"
#include "support/read_text.h"
#include "support/replace_once.h"
#include "support/temp_dir.h"

#include <catch2/catch.hpp>

#include <string>
#include <vector>

using namespace furrow;

TEST_CASE("the truth's run cache is keyed by its resolved configuration", "[diagnosis]") {
  const std::string dir = std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/";
  // The harness' base, its relative model paths made absolute so that copies load elsewhere.
  std::string base = test::read_text(dir + "furrow_coarse.yaml");
  base = test::replace_once(base, "../../models/planter",
                            std::string(FURROW_SOURCE_DIR) + "/models/planter");
  base = test::replace_once(base, "../../models/meshes",
                            std::string(FURROW_SOURCE_DIR) + "/models/meshes");
  const test::TempDir tmp;
  const std::vector<std::string> set = {"materials_set[1]=interactions[0].rolling_friction=0.3"};
  const std::string name = diagnosis::truth_runs_name(tmp.write("a.yaml", base), set);
  CHECK(name.rfind("truth_runs-", 0) == 0);

  // The same file edited (the resolved configuration names its source, so the path stays): a
  // comment and a value written differently run the same truth, the same runs.
  const std::string same =
      test::replace_once(test::replace_once(base, "slope_deg: 15", "slope_deg: 15.0  # edited"),
                         "kind: furrow", "# a new comment\nkind: furrow");
  CHECK(diagnosis::truth_runs_name(tmp.write("a.yaml", same), set) == name);
  // Another value, or another override, is another truth.
  CHECK(diagnosis::truth_runs_name(
            tmp.write("a.yaml", test::replace_once(base, "slope_deg: 15", "slope_deg: 10")), set) !=
        name);
  CHECK(diagnosis::truth_runs_name(tmp.write("a.yaml", base),
                                   {"materials_set[1]=interactions[0].rolling_friction=0.25"}) !=
        name);
  CHECK(diagnosis::truth_runs_name(tmp.write("a.yaml", base), {}) != name);
  // A bad override is refused here, before any truth run starts.
  CHECK_THROWS_AS(diagnosis::truth_runs_name(tmp.write("a.yaml", base), {"bin.no_such_key=1"}),
                  scenarios::ConfigError);
}

namespace {

// A diagnosis.json with what the checker reads: the leading mechanism, one located residual
// per (condition, channel, z), the held-out improvements, and the fit (or none).
std::string diagnosis_json(const std::string& leading, const std::string& residuals,
                           const std::string& improvement, const std::string& fit) {
  return R"({"ranking": {"leading": ")" + leading + R"(", "supported": true, "verdict": "v"},
 "located": {"threshold_sigma": 3, "residuals": [)" +
         residuals + R"(]},
 "errors": {"improvement": [)" +
         improvement + R"(]}, "fit": )" + fit + "}";
}

}  // namespace

TEST_CASE("the checker says why the held-out criterion was not met", "[diagnosis]") {
  const test::TempDir tmp;
  const std::string truth = tmp.write("truth.json", R"({"mechanism": "m", "value": 0.3})");
  const std::string fit = R"({"mechanism": "m", "theta": 0.31, "interval": [0.28, 0.34]})";
  const std::string down_draft = R"({"set": "held_out", "condition": "down", "channel": "draft",
      "rms_z_before": 3.8, "rms_z_after": 1.5, "ratio": 0.3947})";
  auto check = [&](const std::string& diagnosis) {
    return diagnosis::check_diagnosis(truth, tmp.write("diagnosis.json", diagnosis));
  };
  // A significant held-out mismatch that the fit more than halves: every criterion passes.
  const auto ok = check(
      diagnosis_json("m", R"({"scored": true, "z": -4.1, "condition": "down", "channel": "draft"})",
                     down_draft, fit));
  CHECK(ok.passed);
  CHECK_THAT(ok.text, Catch::Contains("PASS held-out error halved: down draft RMS z 3.8 -> 1.5"));
  // The same, but the base model is within noise held out: nothing to halve, not a pass, and
  // said as untestable with the numbers rather than as "no fit".
  const auto untestable = check(
      diagnosis_json("m", R"({"scored": true, "z": 1.2, "condition": "down", "channel": "draft"})",
                     down_draft, fit));
  CHECK_FALSE(untestable.passed);
  CHECK_THAT(
      untestable.text,
      Catch::Contains("FAIL held-out error halved: not testable: no held-out channel's "
                      "base-model mismatch reaches 3σ (held-out RMS z down draft 3.8 -> 1.5)"));
  CHECK_THAT(untestable.text, Catch::Contains("PASS ranked first"));
  CHECK_THAT(untestable.text, Catch::Contains("PASS truth within interval"));
  // No fit at all: no held-out errors, no interval.
  const auto none = check(diagnosis_json("none", "", "", "null"));
  CHECK_FALSE(none.passed);
  CHECK_THAT(none.text,
             Catch::Contains("FAIL held-out error halved: no fit, so no held-out errors"));
  CHECK_THAT(none.text, Catch::Contains("FAIL truth within interval: no fit"));
  // A key channel the fit does not halve fails with its ratio.
  const std::string worse = R"({"set": "held_out", "condition": "down", "channel": "draft",
      "rms_z_before": 3.8, "rms_z_after": 2.5, "ratio": 0.6579})";
  const auto short_of = check(diagnosis_json(
      "m", R"({"scored": true, "z": 4.1, "condition": "down", "channel": "draft"})", worse, fit));
  CHECK_FALSE(short_of.passed);
  CHECK_THAT(
      short_of.text,
      Catch::Contains("FAIL held-out error halved: down draft RMS z 3.8 -> 2.5 (ratio 0.6579)"));
}
