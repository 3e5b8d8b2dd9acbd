// The synthesize step's store of truth runs (diagnosis/synthetic.h): each run named by what it
// runs, not by how its file is written; and the checker.
#include "diagnosis/synthetic.h"
#include "scenarios/config_reader.h"
#include "support/read_text.h"
#include "support/replace_once.h"
#include "support/temp_dir.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <set>
#include <sstream>
#include <string>
#include <vector>

using namespace furrow;

TEST_CASE("each truth run is kept by its identity: resolved configuration, condition and seed",
          "[diagnosis]") {
  const std::string dir = std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/";
  // The harness' base, its relative model paths made absolute so that copies load elsewhere.
  std::string base = test::read_text(dir + "furrow_coarse.yaml");
  base = test::replace_once(base, "../../models/planter",
                            std::string(FURROW_SOURCE_DIR) + "/models/planter");
  base = test::replace_once(base, "../../models/meshes",
                            std::string(FURROW_SOURCE_DIR) + "/models/meshes");
  const test::TempDir tmp;
  diagnosis::SyntheticConfig cfg;
  cfg.scenario = tmp.write("a.yaml", base);
  cfg.set = {"materials_set[1]=interactions[0].rolling_friction=0.3"};
  cfg.conditions = {{"uphill", 15.0, 5.0, 30.0}, {"downhill", -15.0, 5.0, 30.0}};
  cfg.repeats = 2;
  cfg.seed = 101;
  const std::vector<std::filesystem::path> dirs = diagnosis::truth_run_dirs(cfg, "OUT");
  // (uphill, downhill) × passes 1, 2, in generator order; per condition (the default), uphill
  // on 100101, 100102 and downhill on 101, 102 (diagnosis/bed_seeds.h).
  REQUIRE(dirs.size() == 4);
  for (const auto& d : dirs) {
    CHECK(d.parent_path() == std::filesystem::path("OUT/truth_runs"));
    CHECK(d.filename().string().rfind("run-", 0) == 0);
  }
  CHECK(std::set<std::filesystem::path>(dirs.begin(), dirs.end()).size() == 4);

  auto with = [&](auto change) {
    diagnosis::SyntheticConfig c = cfg;
    change(c);
    return diagnosis::truth_run_dirs(c, "OUT");
  };
  // The same file edited (the resolved configuration names its source, so the path stays): a
  // comment and a value written differently run the same truth, the same runs.
  const std::string same =
      test::replace_once(test::replace_once(base, "slope_deg: 15", "slope_deg: 15.0  # edited"),
                         "kind: furrow", "# a new comment\nkind: furrow");
  CHECK(with([&](auto& c) { c.scenario = tmp.write("a.yaml", same); }) == dirs);
  // Another value, another override or none is another truth: every run is new.
  const auto all_new = [&](const std::vector<std::filesystem::path>& other) {
    for (const auto& d : other)
      if (std::find(dirs.begin(), dirs.end(), d) != dirs.end()) return false;
    return other.size() == dirs.size();
  };
  CHECK(all_new(with([&](auto& c) {
    c.scenario = tmp.write("a.yaml", test::replace_once(base, "slope_deg: 15", "slope_deg: 10"));
  })));
  tmp.write("a.yaml", base);  // back to the truth the remaining checks vary
  CHECK(all_new(
      with([](auto& c) { c.set = {"materials_set[1]=interactions[0].rolling_friction=0.25"}; })));
  CHECK(all_new(with([](auto& c) { c.set.clear(); })));
  // Another seed: the beds that moved are new runs, the bed both use is the same run (102, and
  // 100102 uphill).
  const auto moved = with([](auto& c) { c.seed = 102; });
  CHECK(moved[0] == dirs[1]);
  CHECK(moved[2] == dirs[3]);
  CHECK(std::find(dirs.begin(), dirs.end(), moved[1]) == dirs.end());
  // A third pass adds runs and keeps the first two.
  const auto more = with([](auto& c) { c.repeats = 3; });
  REQUIRE(more.size() == 6);
  CHECK(more[0] == dirs[0]);
  CHECK(more[1] == dirs[1]);
  CHECK(more[3] == dirs[2]);
  // Shared beds: downhill keeps its beds (rank 0), uphill's move to 101, 102: new runs.
  const auto shared = with([](auto& c) { c.beds = diagnosis::BedSharing::shared; });
  CHECK(shared[2] == dirs[2]);
  CHECK(shared[3] == dirs[3]);
  CHECK(std::find(dirs.begin(), dirs.end(), shared[0]) == dirs.end());
  CHECK(std::find(dirs.begin(), dirs.end(), shared[1]) == dirs.end());
  // A bad override is refused here, before any truth run starts.
  CHECK_THROWS_AS(with([](auto& c) { c.set = {"bin.no_such_key=1"}; }), scenarios::ConfigError);
}

namespace {

// A diagnosis.json with what the checker reads: the leading mechanism, one located residual
// per (condition, channel, z), the held-out improvements, and the fit (or none); and the
// located channels' χ² (`channels`, a JSON array, written since 2026-12-24; "": absent, as
// in a diagnosis.json from before).
std::string diagnosis_json(const std::string& leading, const std::string& residuals,
                           const std::string& improvement, const std::string& fit,
                           const std::string& channels = "") {
  std::string located = R"("located": {"threshold_sigma": 3, "residuals": [)" + residuals + "]";
  if (!channels.empty()) located += R"(, "channels": )" + channels;
  return R"({"ranking": {"leading": ")" + leading + R"(", "supported": true, "verdict": "v"},
 )" + located +
         R"(},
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
  CHECK_THAT(untestable.text,
             Catch::Contains("FAIL held-out error halved: not testable: no held-out channel's "
                             "base-model mismatch reaches 3σ, in one feature or over its features "
                             "(held-out RMS z down draft 3.8 -> 1.5)"));
  CHECK_THAT(untestable.text, Catch::Contains("PASS ranked first"));
  CHECK_THAT(untestable.text, Catch::Contains("PASS truth within interval"));
  // A mismatch spread over a channel's features: four at |z| = 2.2, none at 3σ, but Σ z² =
  // 19.4 on 4 has P = 0.00067 ≤ 0.0027 (3σ's two-sided tail): a key channel. Four at 1.5
  // (Σ z² = 9, P = 0.061) are not. One at 3.1 beside four at 0.5 (Σ z² = 10.6 on 5, P = 0.060)
  // is key by the one-feature rule alone.
  auto four = [](double z) {
    std::string out;
    for (int k = 0; k < 4; ++k)
      out += std::string(k ? ", " : "") + R"({"scored": true, "z": )" +
             std::to_string(k % 2 ? -z : z) + R"(, "condition": "down", "channel": "draft"})";
    return out;
  };
  const auto spread = check(diagnosis_json("m", four(2.2), down_draft, fit));
  CHECK(spread.passed);
  CHECK_THAT(spread.text,
             Catch::Contains("PASS held-out error halved: down draft RMS z 3.8 -> 1.5"));
  CHECK_FALSE(check(diagnosis_json("m", four(1.5), down_draft, fit)).passed);
  CHECK(check(diagnosis_json("m",
                             four(0.5) + R"(, {"scored": true, "z": 3.1, "condition": "down", )"
                                         R"("channel": "draft"})",
                             down_draft, fit))
            .passed);
  // With the located channels' χ² (what diagnose writes now) the correlated tail decides,
  // not Σ z². The four at 2.2σ (Σ z² 19.36) with zᵀC⁻¹z = 11.67 (P 0.02), as windows that
  // share one bed offset give: not key. The four at 1.5σ (Σ z² 9, P 0.061) with zᵀC⁻¹z =
  // 18.47 (P 0.001): their alternating signs go against a positive correlation: key.
  auto channel = [](int n, double chi2, double p, double chi2_c, double p_c) {
    std::ostringstream os;
    os << R"([{"condition": "down", "channel": "draft", "features": )" << n << R"(, "chi2": )"
       << chi2 << R"(, "p": )" << p << R"(, "chi2_correlated": )" << chi2_c
       << R"(, "p_correlated": )" << p_c << "}]";
    return os.str();
  };
  const auto together = check(
      diagnosis_json("m", four(2.2), down_draft, fit, channel(4, 19.36, 0.00067, 11.67, 0.02)));
  CHECK_FALSE(together.passed);
  CHECK_THAT(together.text, Catch::Contains("FAIL held-out error halved: not testable"));
  CHECK(check(diagnosis_json("m", four(1.5), down_draft, fit, channel(4, 9.0, 0.061, 18.47, 0.001)))
            .passed);
  // The one-feature rule does not depend on the channel's χ² (3.1 beside four at 0.5:
  // Σ z² 10.6 on 5, P 0.060; correlated, say, 3.0, P 0.70).
  CHECK(check(diagnosis_json("m",
                             four(0.5) + R"(, {"scored": true, "z": 3.1, "condition": "down", )"
                                         R"("channel": "draft"})",
                             down_draft, fit, channel(5, 10.61, 0.060, 3.0, 0.70)))
            .passed);
  // No fit at all: no held-out errors, no interval.
  const auto none = check(diagnosis_json("none", "", "", "null"));
  CHECK_FALSE(none.passed);
  CHECK_THAT(none.text,
             Catch::Contains("FAIL held-out error halved: no fit, so no held-out errors"));
  CHECK_THAT(none.text, Catch::Contains("FAIL truth within interval: no fit"));
  // A fit whose name was withdrawn (ranking.leading "none", diagnosis/held_out_check.h):
  // its errors and interval are not a named mechanism's, so neither criterion is met, though
  // the same fit and residuals pass when named.
  const auto withdrawn = check(diagnosis_json(
      "none", R"({"scored": true, "z": -4.1, "condition": "down", "channel": "draft"})", down_draft,
      fit));
  CHECK_FALSE(withdrawn.passed);
  CHECK_THAT(withdrawn.text, Catch::Contains("FAIL held-out error halved: the fitted m is not "
                                             "named (withdrawn"));
  CHECK_THAT(withdrawn.text, Catch::Contains("FAIL truth within interval: the fitted m is not "
                                             "named"));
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

TEST_CASE("a truth run that fails is a lost pass and a condition without any pass is an error",
          "[diagnosis]") {
  const test::TempDir tmp;
  // The real binary, except that the run on bed 102 fails, as a pass in the field may.
  const std::string fake = tmp.write("furrowsim_fails_on_102.sh",
                                     "#!/bin/sh\ncase \"$*\" in *seed=102*) echo 'struck a stone' "
                                     ">&2; exit 3;; esac\nexec " +
                                         std::string(FURROW_CLI_PATH) + " \"$@\"\n");
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  diagnosis::SyntheticConfig cfg;
  cfg.scenario = std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml";
  cfg.conditions = {{"uphill", 15.0, 5.0, 30.0}};
  cfg.repeats = 2;
  cfg.seed = 101;
  cfg.jobs = 2;
  std::ostringstream progress;
  diagnosis::generate_recordings(cfg, tmp.path() / "out", fake, progress);
  INFO(progress.str());
  CHECK_THAT(progress.str(), Catch::Contains("uphill pass 2 failed"));
  CHECK(std::filesystem::exists(tmp.path() / "out/recordings/uphill_1.csv"));
  CHECK_FALSE(std::filesystem::exists(tmp.path() / "out/recordings/uphill_2.csv"));
  const auto truth = nlohmann::json::parse(test::read_text(tmp.path() / "out/truth.json"));
  REQUIRE(truth["lost_passes"].size() == 1);
  CHECK(truth["lost_passes"][0]["condition"] == "uphill");
  CHECK(truth["lost_passes"][0]["repeat"] == 2);
  CHECK(truth["beds"] == "per_condition");
  CHECK(truth["seeds"] == nlohmann::json::parse(R"({"uphill": [101, 102]})"));

  // Only the lost bed: the one pass there is failed (exit 3, unstable), and the store keeps it
  // failed without running it again (SweepRunOptions::keep_unstable); nothing can be recorded.
  cfg.repeats = 1;
  cfg.seed = 102;
  std::ostringstream again;
  CHECK_THROWS_WITH(diagnosis::generate_recordings(cfg, tmp.path() / "out", fake, again),
                    Catch::Contains("every truth run of condition 'uphill' failed"));
  CHECK_THAT(again.str(), Catch::Contains("stopped unstable earlier with this binary"));
}

TEST_CASE("each condition's passes run over beds of their own unless the generator says shared",
          "[diagnosis]") {
  const test::TempDir tmp;
  // A binary that only notes each truth run's arguments and fails: no run is made.
  const std::string fake =
      tmp.write("furrowsim_notes.sh",
                "#!/bin/sh\necho \"$*\" >> " + (tmp.path() / "args").string() + "\nexit 3\n");
  std::filesystem::permissions(fake, std::filesystem::perms::owner_all);
  auto beds_run = [&](diagnosis::BedSharing beds) {
    std::filesystem::remove(tmp.path() / "args");
    diagnosis::SyntheticConfig cfg;
    cfg.scenario = std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml";
    // Listed uphill first: the beds follow the names' order, not the file's.
    cfg.conditions = {{"uphill", 15.0, 5.0, 30.0}, {"downhill", -15.0, 5.0, 30.0}};
    cfg.repeats = 2;
    cfg.seed = 101;
    cfg.beds = beds;
    std::ostringstream progress;
    CHECK_THROWS_WITH(diagnosis::generate_recordings(
                          cfg, tmp.path() / diagnosis::bed_sharing_name(beds), fake, progress),
                      Catch::Contains("every truth run of condition"));
    std::set<std::string> seen;  // "slope seed" of every run
    std::istringstream args(test::read_text(tmp.path() / "args"));
    for (std::string line; std::getline(args, line);) {
      const auto value = [&](const std::string& key) {
        const auto at = line.find(key + "=");
        REQUIRE(at != std::string::npos);
        const auto from = at + key.size() + 1;
        return line.substr(from, line.find(' ', from) - from);
      };
      seen.insert(value("slope_deg") + " " + value("seed"));
    }
    return seen;
  };
  CHECK(beds_run(diagnosis::BedSharing::per_condition) ==
        std::set<std::string>{"15 100101", "15 100102", "-15 101", "-15 102"});
  CHECK(beds_run(diagnosis::BedSharing::shared) ==
        std::set<std::string>{"15 101", "15 102", "-15 101", "-15 102"});
}

TEST_CASE("a generator file's beds must be per_condition or shared", "[diagnosis]") {
  const test::TempDir tmp;
  const std::string base =
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml";
  const std::string file =
      tmp.write("g.yaml", "kind: synthetic_recordings\nscenario: " + base +
                              "\ntruth: {mechanism: none}\nconditions:\n  - {name: uphill, "
                              "slope_deg: 15}\nbeds: sideways\n");
  try {
    (void)diagnosis::load_synthetic_config(file, 1);
    FAIL("loaded");
  } catch (const scenarios::ConfigError& e) {
    CHECK_THAT(e.what(), Catch::Contains("g.yaml") && Catch::Contains("beds") &&
                             Catch::Contains("sideways") && Catch::Contains("per_condition") &&
                             Catch::Contains("shared"));
  }
  tmp.write("g.yaml", test::replace_once(test::read_text(file), "sideways", "shared"));
  CHECK(diagnosis::load_synthetic_config(file, 1).beds == diagnosis::BedSharing::shared);
  tmp.write("g.yaml", test::replace_once(test::read_text(file), "beds: shared\n", ""));
  CHECK(diagnosis::load_synthetic_config(file, 1).beds == diagnosis::BedSharing::per_condition);
}
