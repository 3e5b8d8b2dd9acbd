// The diagnosis' feature settings and option checks (diagnosis/diagnose.h).
#include "diagnosis/diagnose.h"
#include "io/recording.h"
#include "scenarios/furrow_config.h"
#include "support/depth_recording.h"
#include "support/temp_dir.h"

#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

using namespace furrow;
namespace fs = std::filesystem;

namespace {

const fs::path kCoarse = fs::path(FURROW_SOURCE_DIR) / "scenarios/diagnosis/furrow_coarse.yaml";

}  // namespace

TEST_CASE("the steady end is the scenario's unless moved inside its steady region", "[diagnosis]") {
  // furrow_coarse.yaml: travel.start_mm 150, steady_start_mm 250, steady_end_mm 370
  const scenarios::FurrowConfig base = scenarios::load_furrow_config(kCoarse.string(), {});
  diagnosis::DiagnoseOptions o;
  o.scenario = kCoarse;
  auto f = diagnosis::feature_settings(base, o);
  CHECK(f.steady_start_mm == Approx(250.0));
  CHECK(f.steady_end_mm == Approx(370.0));
  CHECK(f.entry_mm == Approx(50.0));  // min(60, half of 250 − 150)
  o.steady_end_mm = 340.0;
  CHECK(diagnosis::feature_settings(base, o).steady_end_mm == Approx(340.0));
  o.steady_end_mm = 370.0;  // the scenario's own end is allowed
  CHECK(diagnosis::feature_settings(base, o).steady_end_mm == Approx(370.0));
  for (double bad : {380.0, 250.0, 100.0, std::nan("")}) {
    o.steady_end_mm = bad;
    try {
      (void)diagnosis::feature_settings(base, o);
      FAIL("steady end " << bad << " was accepted");
    } catch (const std::invalid_argument& e) {
      const std::string what = e.what();
      CHECK(what.find("--steady-end-mm ") == 0);
      CHECK(what.find("(250, 370] mm") != std::string::npos);
      CHECK(what.find("furrow_coarse.yaml") != std::string::npos);
    }
  }
  o.steady_end_mm = 380.0;
  CHECK_THROWS_WITH(diagnosis::feature_settings(base, o),
                    Catch::StartsWith("--steady-end-mm 380: must lie in"));
}

TEST_CASE("a bad steady end or an unreadable recording is refused before any run", "[diagnosis]") {
  const test::TempDir dir;
  fs::create_directories(dir.path() / "recordings");
  io::write_recording_csv(test::depth_recording("uphill", 1, [](double) { return 20.0; }),
                          dir.path() / "recordings" / "uphill_1.csv");
  diagnosis::DiagnoseOptions o;
  o.scenario = kCoarse;
  o.recordings = {dir.path() / "recordings"};
  o.out_dir = dir.path() / "out";
  std::ostringstream progress;
  o.steady_end_mm = 380.0;
  CHECK_THROWS_AS(diagnosis::run_diagnosis(o, progress), std::invalid_argument);
  // 250.5 is inside the region but leaves batches of 0.06 mm (and half their slack at the
  // entry's start): the 1 mm recording cannot fill them, said now, by the recording's name
  // (it was said after the base runs)
  o.steady_end_mm = 250.5;
  CHECK_THROWS_WITH(diagnosis::run_diagnosis(o, progress), Catch::Contains("uphill_1.csv"));
  o.steady_end_mm = -1.0;
  o.probe_levels = 3;
  CHECK_THROWS_WITH(diagnosis::run_diagnosis(o, progress),
                    Catch::Contains("--probe-levels 3: allowed 1") && Catch::Contains("or 2"));
  o.probe_levels = 1;
  // More attempts than the eight candidates, refused even where they would not be used (with
  // the check off, or, as here, nothing held out: the one condition is fitted).
  o.attempts = 9;
  for (const bool check : {true, false}) {
    o.held_out_check = check;
    CHECK_THROWS_WITH(diagnosis::run_diagnosis(o, progress),
                      Catch::Contains("--attempts 9: allowed 1") && Catch::Contains("to 8"));
  }
  CHECK_FALSE(fs::exists(dir.path() / "out" / "runs"));
}

TEST_CASE("a mechanism with failed signature runs is ranked while each condition keeps three beds",
          "[diagnosis]") {
  using diagnosis::signature_coverage;
  const std::vector<std::string> conds{"downhill", "uphill", "uphill_7kmh"};
  CHECK(diagnosis::min_signature_beds(1) == 1);
  CHECK(diagnosis::min_signature_beds(2) == 2);
  CHECK(diagnosis::min_signature_beds(6) == 3);
  // Every run ran: ranked, nothing to say.
  const auto all = signature_coverage("adhesion", conds, 6, {});
  CHECK(all.ranked);
  CHECK(all.note.empty());
  // One of 18 failed: ranked on the five beds that ran there, and the note says so.
  const auto one = signature_coverage("adhesion", conds, 6, {{"downhill", 16, "runs/x/log.txt"}});
  CHECK(one.ranked);
  CHECK_THAT(one.note, Catch::Contains("1 of its 18 signature runs failed (downhill seed 16, see "
                                       "runs/x/log.txt)"));
  CHECK_THAT(one.note, Catch::Contains("averages the beds that ran (5 of 6 in downhill)"));
  // Three lost in one condition leaves three: still ranked; four leave two: not.
  std::vector<diagnosis::FailedRun> lost;
  for (const std::uint64_t seed : std::initializer_list<std::uint64_t>{11, 13, 15})
    lost.push_back({"uphill", seed, "log"});
  CHECK(signature_coverage("adhesion", conds, 6, lost).ranked);
  lost.push_back({"uphill", 16, "log"});
  lost.push_back({"downhill", 12, "log"});
  const auto four = signature_coverage("adhesion", conds, 6, lost);
  CHECK_FALSE(four.ranked);
  CHECK_THAT(four.note, Catch::Contains("5 of its 18 signature runs failed"));
  CHECK_THAT(four.note, Catch::Contains("; 2 more)"));
  CHECK_THAT(four.note, Catch::Contains("not ranked: uphill keeps fewer than the 3 beds"));
  CHECK_THAT(four.note, Catch::Contains("(5 of 6 in downhill, 2 of 6 in uphill)"));
  // Losses are counted per condition: one in each of three conditions leaves every one 3 of 4.
  const auto spread = signature_coverage(
      "m", conds, 4, {{"downhill", 11, "a"}, {"uphill", 12, "b"}, {"uphill_7kmh", 13, "c"}});
  CHECK(spread.ranked);
  CHECK_THAT(spread.note, Catch::Contains("(3 of 4 in downhill, 3 of 4 in uphill, 3 of 4 in "
                                          "uphill_7kmh)"));
  // Two or three beds: none may be lost (two beds must stay, or three for leave one out).
  CHECK_FALSE(signature_coverage("m", conds, 2, {{"uphill", 12, "log"}}).ranked);
  CHECK_FALSE(signature_coverage("m", conds, 3, {{"uphill", 11, "log"}}).ranked);
  CHECK(signature_coverage("m", conds, 4, {{"uphill", 11, "log"}}).ranked);
}

TEST_CASE("a far probe level with too few beds is left out, not its mechanism", "[diagnosis]") {
  using diagnosis::signature_coverage;
  const std::vector<std::string> conds{"downhill", "uphill"};
  const auto one = signature_coverage("m", conds, 6, {{"uphill", 12, "log"}}, true);
  CHECK(one.ranked);
  CHECK_THAT(one.note, Catch::Contains("1 of its 12 far-probe runs failed"));
  CHECK_THAT(one.note, Catch::Contains("its far level averages the beds that ran (5 of 6"));
  std::vector<diagnosis::FailedRun> lost;
  for (const std::uint64_t seed : std::initializer_list<std::uint64_t>{11, 12, 13, 14})
    lost.push_back({"uphill", seed, "log"});
  const auto four = signature_coverage("m", conds, 6, lost, true);
  CHECK_FALSE(four.ranked);
  CHECK_THAT(four.note, Catch::Contains("so its far level is left out (its signature is linear "
                                        "through the near probe): uphill keeps fewer"));
  CHECK_THAT(four.note, !Catch::Contains("not ranked"));
}

TEST_CASE("the diagnosis runs each condition on beds of its own unless told shared",
          "[diagnosis]") {
  const test::TempDir dir;
  fs::create_directories(dir.path() / "recordings");
  for (const char* c : {"uphill", "downhill"})
    for (int r = 1; r <= 2; ++r) {
      io::Recording rec = test::depth_recording(c, r, [](double) { return 20.0; });
      if (std::string(c) == "downhill") rec.conditions.slope_deg = -15.0;
      io::write_recording_csv(rec, dir.path() / "recordings" / (rec.id + ".csv"));
    }
  // A binary that notes each run's slope and seed and fails: the base phase stops there.
  const fs::path calls = dir.path() / "calls";
  const fs::path fake = dir.path() / "furrowsim_notes.sh";
  {
    std::ofstream f(fake);
    f << "#!/bin/sh\necho \"$*\" >> " << calls.string() << "\nexit 1\n";
  }
  fs::permissions(fake, fs::perms::owner_all);
  auto seeds_run = [&](diagnosis::BedSharing beds) {
    fs::remove(calls);
    diagnosis::DiagnoseOptions o;
    o.scenario = kCoarse;
    o.recordings = {dir.path() / "recordings"};
    o.out_dir = dir.path() / diagnosis::bed_sharing_name(beds);
    o.executable = fake.string();
    o.beds = beds;
    std::ostringstream progress;
    CHECK_THROWS_WITH(diagnosis::run_diagnosis(o, progress), Catch::Contains("the base run of"));
    std::set<std::string> seen;  // "slope seed"
    std::ifstream in(calls);
    int n = 0;
    for (std::string line; std::getline(in, line); ++n) {
      auto value = [&](const std::string& key) {
        const auto at = line.find(" " + key + "=");
        REQUIRE(at != std::string::npos);
        const auto from = at + key.size() + 2;
        return line.substr(from, line.find(' ', from) - from);
      };
      seen.insert(value("slope_deg") + " " + value("seed"));
    }
    CHECK(n == 4);  // each base run once: two conditions × two seeds
    return seen;
  };
  // The default budget: two seeds. The scenario's seed is 11; downhill ranks first by name.
  CHECK(seeds_run(diagnosis::BedSharing::per_condition) ==
        std::set<std::string>{"-15 11", "-15 12", "15 100011", "15 100012"});
  CHECK(seeds_run(diagnosis::BedSharing::shared) ==
        std::set<std::string>{"-15 11", "-15 12", "15 11", "15 12"});
}
