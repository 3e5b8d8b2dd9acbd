// `furrowsim sweep`: case enumeration, sweep-file errors, local parallel runs of real
// `furrowsim run` children (the planter scenario, 0.2 s each), resume, the table against
// each case's own summary.json, --case / --merge / --list, and a run under mpirun -n 2.
#include <catch2/catch.hpp>

#include "scenarios/child_process.h"
#include "scenarios/config_reader.h"
#include "scenarios/sweep_config.h"
#include "scenarios/sweep_run.h"
#include "support/read_text.h"
#include "support/temp_dir.h"
#include "tests/scenarios/config_test_util.h"

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using furrow::scenarios::CaseStatus;
using furrow::scenarios::ChildProcess;
using furrow::scenarios::ConfigError;
using furrow::scenarios::SweepConfig;
using furrow::scenarios::test::config_error_of;
using furrow::test::read_text;
using furrow::test::TempDir;
using nlohmann::json;

namespace {

const std::string kPlanter = std::string(FURROW_SOURCE_DIR) + "/scenarios/planter.yaml";

// A 2 × 2 planter sweep (speed × slope), short and light: 0.2 s, no HDF5 / CSV.
std::string planter_sweep(const std::string& speeds = "[3, 6]",
                          const std::string& slopes = "[10, -10]") {
  return "kind: sweep\n"
         "scenarios: [" +
         kPlanter +
         "]\n"
         "variables:\n"
         "  - {key: towing.speed_kmh, values: " +
         speeds +
         "}\n"
         "  - {key: slope_deg, values: " +
         slopes +
         "}\n"
         "set: [time.duration_s=0.2, time.settle_s=0.1, output.hdf5=false, output.csv=false]\n"
         "parallel: {jobs: 2, threads_per_job: 1}\n";
}

json read_json(const fs::path& p) { return json::parse(read_text(p)); }

furrow::scenarios::SweepRunOptions local_options(const fs::path& out) {
  furrow::scenarios::SweepRunOptions o;
  o.out_dir = out;
  o.executable = FURROW_CLI_PATH;
  o.jobs = 2;
  o.threads = 1;
  return o;
}

std::vector<std::size_t> all_cases(const SweepConfig& cfg) {
  std::vector<std::size_t> v(furrow::scenarios::case_count(cfg));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = i;
  return v;
}

// Runs a program to completion; its output (stdout + stderr) in `log`.
int run_program(const std::vector<std::string>& argv, const fs::path& log) {
  return ChildProcess::spawn(argv, log, {"OMP_NUM_THREADS=1"}).wait().exit_code;
}

std::string find_in_path(const std::string& name) {
  const char* path = std::getenv("PATH");
  std::stringstream ss(path != nullptr ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(ss, dir, ':')) {
    const fs::path p = fs::path(dir) / name;
    std::error_code ec;
    if (!dir.empty() && fs::is_regular_file(p, ec)) return p.string();
  }
  return "";
}

}  // namespace

TEST_CASE("sweep cases are enumerated scenario-major, the last variable fastest", "[sweep]") {
  TempDir dir;
  dir.write("a.yaml", "kind: planter\n");
  dir.write("b.yaml", "kind: planter\n");
  const auto path = dir.write("s.yaml",
                              "kind: sweep\n"
                              "scenarios: [a.yaml, b.yaml]\n"
                              "variables:\n"
                              "  - {key: towing.speed_kmh, values: [3, 5, 7]}\n"
                              "  - key: model_set[1]\n"
                              "    name: precompression_mm\n"
                              "    values: [20, 40]\n"
                              "    template: \"spring.precompression_mm={}\"\n"
                              "  - {key: soil.law, values: [constant]}\n"
                              "set: [\"time.duration_s=1\"]\n");
  const SweepConfig cfg = furrow::scenarios::load_sweep_config(path, 3);
  CHECK(cfg.jobs == 3);  // the default: the caller's core count
  CHECK(cfg.threads_per_job == 1);
  REQUIRE(cfg.variables.size() == 3);
  CHECK(cfg.variables[0].numeric);
  CHECK(cfg.variables[0].name == "towing.speed_kmh");
  CHECK(cfg.variables[0].numbers == std::vector<double>{3, 5, 7});
  CHECK(cfg.variables[1].numeric);  // the template does not make it text
  CHECK(cfg.variables[1].name == "precompression_mm");
  CHECK_FALSE(cfg.variables[2].numeric);
  CHECK(cfg.scenarios[1].path == (dir.path() / "b.yaml").lexically_normal().string());

  const auto cases = furrow::scenarios::enumerate_cases(cfg);
  REQUIRE(cases.size() == 12);
  CHECK(furrow::scenarios::case_count(cfg) == 12);
  for (std::size_t i = 0; i < cases.size(); ++i) {
    CHECK(cases[i].index == i);
    CHECK(cases[i].scenario == i / 6);
    CHECK(cases[i].value_index == std::vector<std::size_t>{(i / 2) % 3, i % 2, 0});
  }
  CHECK(cases[7].sets == std::vector<std::string>{"time.duration_s=1", "towing.speed_kmh=3",
                                                  "model_set[1]=spring.precompression_mm=40",
                                                  "soil.law=constant"});
  CHECK(furrow::scenarios::case_dir_name(7, 12) == "0007");
  CHECK(furrow::scenarios::case_dir_name(12345, 20000) == "12345");
  CHECK(furrow::scenarios::case_dir_name(3, 100000) == "00003");
}

TEST_CASE("a designed set's empty value leaves its key unset in that case", "[sweep]") {
  SweepConfig cfg;
  cfg.scenarios.push_back({"a", "/a.yaml"});
  cfg.set = {"time.duration_s=1"};
  cfg.variables.resize(2);
  cfg.variables[0].key = "bin.undulation_amplitude_mm";
  cfg.variables[0].set_values = {"0", "10"};
  cfg.variables[1].key = "bin.undulation_depth_from";
  cfg.variables[1].set_values = {"", "local_surface"};
  cfg.rows = {{0, 0}, {1, 1}};
  const auto cases = furrow::scenarios::enumerate_cases(cfg);
  REQUIRE(cases.size() == 2);
  CHECK(cases[0].sets ==
        std::vector<std::string>{"time.duration_s=1", "bin.undulation_amplitude_mm=0"});
  CHECK(cases[1].sets == std::vector<std::string>{"time.duration_s=1",
                                                  "bin.undulation_amplitude_mm=10",
                                                  "bin.undulation_depth_from=local_surface"});
}

TEST_CASE("sweep without variables: one case per scenario", "[sweep]") {
  TempDir dir;
  dir.write("a.yaml", "kind: planter\n");
  const auto path = dir.write("s.yaml", "kind: sweep\nscenarios: [a.yaml]\n");
  const auto cases =
      furrow::scenarios::enumerate_cases(furrow::scenarios::load_sweep_config(path, 1));
  REQUIRE(cases.size() == 1);
  CHECK(cases[0].sets.empty());
}

TEST_CASE("sweep file errors name the file and key and value and what is allowed", "[sweep]") {
  TempDir dir;
  dir.write("a.yaml", "kind: planter\n");
  auto error_for = [&](const std::string& body) {
    const auto path = dir.write("bad.yaml", "kind: sweep\n" + body);
    return std::string(
        config_error_of([&] { furrow::scenarios::load_sweep_config(path, 1); }).what());
  };
  auto contains_all = [](const std::string& msg, std::initializer_list<const char*> parts) {
    for (const char* p : parts) {
      INFO(msg);
      CHECK(msg.find(p) != std::string::npos);
    }
  };
  contains_all(error_for("scenarios: [a.yaml]\nvariable: []\n"),
               {"bad.yaml", "variable", "unknown key", "did you mean 'variables'"});
  contains_all(error_for("scenarios: [a.yaml]\nvariables: [{key: slope_deg, values: []}]\n"),
               {"bad.yaml:3", "variables[0].values", "wrong length", "at least 1"});
  contains_all(error_for("scenarios: [a.yaml]\nvariables:\n  - {key: slope_deg, values: [1]}\n"
                         "  - {key: slope_deg, values: [2]}\n"),
               {"bad.yaml:5", "variables[1].key", "duplicate variable key", "slope_deg"});
  contains_all(error_for("scenarios: [nothere.yaml]\n"),
               {"bad.yaml:2", "scenarios[0]", "scenario file not found", "nothere.yaml",
                "relative to the sweep file"});
  contains_all(error_for("scenarios: []\n"), {"scenarios", "wrong length", "at least 1"});
  contains_all(error_for("variables: []\n"), {"missing required key", "scenarios"});
  contains_all(error_for("scenarios: [a.yaml]\nvariables: [{key: slope_deg, values: [1, 1]}]\n"),
               {"variables[0].values[1]", "duplicate value"});
  contains_all(error_for("scenarios: [a.yaml]\nvariables: [{key: slope_deg, values: [1, ~]}]\n"),
               {"variables[0].values[1]", "empty value"});
  contains_all(error_for("scenarios: [a.yaml]\nvariables: [{key: \"a..b\", values: [1]}]\n"),
               {"variables[0].key", "malformed key", "'a..b'", "dotted scenario key path"});
  contains_all(error_for("scenarios: [a.yaml]\nvariables: [{key: slope_deg, values: [1]}]\n"
                         "set: [slope_deg=3]\n"),
               {"set[0]", "also a swept variable", "slope_deg=3"});
  contains_all(error_for("scenarios: [a.yaml]\nvariables: [{key: a, values: [1], template: x}]\n"),
               {"variables[0].template", "malformed template", "'x'", "exactly one {}"});
  contains_all(error_for("scenarios: [a.yaml]\nset: [time.duration_s]\n"),
               {"set[0]", "malformed override", "key.path=value"});
  contains_all(error_for("scenarios: [a.yaml]\nparallel: {jobs: 0}\n"),
               {"parallel.jobs", "out of range", "'0'"});
  contains_all(error_for("kind: settle\nscenarios: [a.yaml]\n"), {"duplicate key", "kind"});
  const auto path = dir.write("kind.yaml", "kind: planter\nscenarios: [a.yaml]\n");
  const std::string msg =
      config_error_of([&] { furrow::scenarios::load_sweep_config(path, 1); }).what();
  CHECK(msg.find("kind.yaml:1:7: kind") != std::string::npos);
  CHECK(msg.find("sweep") != std::string::npos);
}

TEST_CASE("local sweep: the table matches each case's summary.json and a rerun reruns nothing",
          "[sweep]") {
  TempDir dir;
  const auto path = dir.write("s.yaml", planter_sweep());
  const SweepConfig cfg = furrow::scenarios::load_sweep_config(path, 2);
  const fs::path out = dir.path() / "out";
  std::ostringstream progress;
  const auto first =
      furrow::scenarios::run_sweep_cases(cfg, all_cases(cfg), local_options(out), progress);
  INFO(progress.str());
  REQUIRE(first.failed.empty());
  CHECK(first.ran.size() == 4);
  CHECK(first.skipped.empty());

  const auto merged = furrow::scenarios::merge_sweep(cfg, out);
  CHECK(merged.finished.size() == 4);
  CHECK(merged.missing.empty());
  REQUIRE_FALSE(merged.metrics.empty());
  CHECK(std::find(merged.metrics.begin(), merged.metrics.end(), "mean_depth_m") !=
        merged.metrics.end());
  // One plot per (metric, variable).
  CHECK(merged.plots.size() == merged.metrics.size() * 2);
  for (const auto& p : merged.plots) CHECK(fs::file_size(p) > 0);

  const json table = read_json(out / "sweep.json");
  REQUIRE(table["cases"].size() == 4);
  const double speeds[] = {3, 3, 6, 6};
  const double slopes[] = {10, -10, 10, -10};
  std::vector<double> depths;
  for (std::size_t i = 0; i < 4; ++i) {
    const json& row = table["cases"][i];
    const fs::path cdir = out / "cases" / ("000" + std::to_string(i));
    const json summary = read_json(cdir / "summary.json");
    const json record = read_json(cdir / "case.json");
    CHECK(row["index"] == i);
    CHECK(row["status"] == "finished");
    CHECK(row["variables"]["towing.speed_kmh"].get<double>() == speeds[i]);
    CHECK(row["variables"]["slope_deg"].get<double>() == slopes[i]);
    CHECK(record["set"].back() == "slope_deg=" + std::to_string(static_cast<int>(slopes[i])));
    for (const std::string& m : merged.metrics)
      CHECK(row["metrics"][m].get<double>() == summary[m].get<double>());
    depths.push_back(summary["mean_depth_m"].get<double>());
  }
  // The cases really differ (the overrides reached the runs): uphill and downhill differ.
  CHECK(depths[0] != depths[1]);

  // sweep.csv: header, then the same numbers.
  std::istringstream csv(read_text(out / "sweep.csv"));
  std::string header, line;
  std::getline(csv, header);
  CHECK(header.rfind("index,scenario,towing.speed_kmh,slope_deg,status,", 0) == 0);
  std::vector<std::string> cols;
  {
    std::stringstream hs(header);
    for (std::string c; std::getline(hs, c, ',');) cols.push_back(c);
  }
  const auto depth_col =
      static_cast<std::size_t>(std::find(cols.begin(), cols.end(), "mean_depth_m") - cols.begin());
  REQUIRE(depth_col < cols.size());
  for (std::size_t i = 0; i < 4; ++i) {
    REQUIRE(std::getline(csv, line));
    std::vector<std::string> cells;
    std::stringstream ls(line);
    for (std::string c; std::getline(ls, c, ',');) cells.push_back(c);
    REQUIRE(cells.size() == cols.size());
    CHECK(cells[4] == "finished");
    CHECK(std::stod(cells[depth_col]) == depths[i]);
  }

  // Resume: nothing reruns, the outputs are untouched.
  std::vector<fs::file_time_type> mtimes;
  for (std::size_t i = 0; i < 4; ++i)
    mtimes.push_back(
        fs::last_write_time(out / "cases" / ("000" + std::to_string(i)) / "summary.json"));
  const auto second =
      furrow::scenarios::run_sweep_cases(cfg, all_cases(cfg), local_options(out), progress);
  CHECK(second.ran.empty());
  CHECK(second.failed.empty());
  CHECK(second.skipped.size() == 4);
  for (std::size_t i = 0; i < 4; ++i)
    CHECK(fs::last_write_time(out / "cases" / ("000" + std::to_string(i)) / "summary.json") ==
          mtimes[i]);

  // A changed sweep file: the case directories no longer match, an error naming one;
  // --force reruns exactly the changed cases.
  const auto changed = dir.write("s.yaml", planter_sweep("[3, 6]", "[10, -5]"));
  const SweepConfig cfg2 = furrow::scenarios::load_sweep_config(changed, 2);
  const std::string msg =
      config_error_of([&] {
        furrow::scenarios::run_sweep_cases(cfg2, all_cases(cfg2), local_options(out), progress);
      }).what();
  CHECK(msg.find("cases/0001/case.json") != std::string::npos);
  CHECK(msg.find("slope_deg=-5") != std::string::npos);
  CHECK(msg.find("--force") != std::string::npos);
  auto forced = local_options(out);
  forced.force = true;
  const auto third = furrow::scenarios::run_sweep_cases(cfg2, all_cases(cfg2), forced, progress);
  CHECK(third.ran == std::vector<std::size_t>{1, 3});
  CHECK(third.skipped == std::vector<std::size_t>{0, 2});
}

TEST_CASE("a shared store of runs: a case is found by its set, whatever its index", "[sweep]") {
  TempDir dir;
  const fs::path store = dir.path() / "store";
  // Each slope's run has its own directory, named here by the slope (the diagnosis names it
  // by a hash of the run's identity).
  auto options = [&](const SweepConfig& cfg) {
    auto o = local_options(dir.path() / "unused");
    for (const auto& c : furrow::scenarios::enumerate_cases(cfg))
      o.case_dirs.push_back(store / ("slope" + c.sets.back().substr(c.sets.back().find('=') + 1)));
    return o;
  };
  std::ostringstream progress;
  const SweepConfig a = furrow::scenarios::load_sweep_config(
      dir.write("a.yaml", planter_sweep("[3]", "[10, -10]")), 2);
  const auto first = furrow::scenarios::run_sweep_cases(a, all_cases(a), options(a), progress);
  INFO(progress.str());
  REQUIRE(first.ran == std::vector<std::size_t>{0, 1});
  CHECK(fs::exists(store / "slope10" / "summary.json"));
  CHECK(fs::exists(store / "slope-10" / "summary.json"));
  CHECK_FALSE(fs::exists(dir.path() / "unused" / "cases"));
  const auto mtime = fs::last_write_time(store / "slope10" / "summary.json");

  // Another sweep holding both runs at other indices, and one new: only the new one runs.
  const SweepConfig b = furrow::scenarios::load_sweep_config(
      dir.write("b.yaml", planter_sweep("[3]", "[-10, -5, 10]")), 2);
  const auto second = furrow::scenarios::run_sweep_cases(b, all_cases(b), options(b), progress);
  CHECK(second.ran == std::vector<std::size_t>{1});
  CHECK(second.skipped == std::vector<std::size_t>{0, 2});
  CHECK(fs::last_write_time(store / "slope10" / "summary.json") == mtime);

  // A directory that holds another run (here: another speed) is refused, naming it; --force
  // reruns it.
  const SweepConfig c =
      furrow::scenarios::load_sweep_config(dir.write("c.yaml", planter_sweep("[6]", "[10]")), 2);
  const std::string msg = config_error_of([&] {
                            furrow::scenarios::run_sweep_cases(c, {0}, options(c), progress);
                          }).what();
  CHECK(msg.find((store / "slope10" / "case.json").string()) != std::string::npos);
  CHECK(msg.find("towing.speed_kmh=6") != std::string::npos);
  auto forced = options(c);
  forced.force = true;
  CHECK(furrow::scenarios::run_sweep_cases(c, {0}, forced, progress).ran ==
        std::vector<std::size_t>{0});
  CHECK(read_json(store / "slope10" / "case.json")["set"].dump().find("towing.speed_kmh=6") !=
        std::string::npos);

  // Two selected cases in one directory would overwrite each other: refused before any run.
  auto same = options(a);
  same.case_dirs[1] = same.case_dirs[0];
  CHECK_THROWS_AS(furrow::scenarios::run_sweep_cases(a, all_cases(a), same, progress),
                  std::invalid_argument);
  same.case_dirs.pop_back();
  CHECK_THROWS_AS(furrow::scenarios::run_sweep_cases(a, all_cases(a), same, progress),
                  std::invalid_argument);
}

TEST_CASE("local sweep: a failing case is reported, the others finish", "[sweep]") {
  TempDir dir;
  // 60 km/h is outside towing.speed_kmh's [0, 50]: those children exit with a ConfigError.
  const auto path = dir.write("s.yaml", planter_sweep("[3, 60]", "[10]"));
  const SweepConfig cfg = furrow::scenarios::load_sweep_config(path, 2);
  const fs::path out = dir.path() / "out";
  std::ostringstream progress;
  const auto r =
      furrow::scenarios::run_sweep_cases(cfg, all_cases(cfg), local_options(out), progress);
  CHECK(r.ran == std::vector<std::size_t>{0});
  CHECK(r.failed == std::vector<std::size_t>{1});
  const std::string report = progress.str();
  CHECK(report.find("FAILED (exit code 2)") != std::string::npos);
  CHECK(report.find("cases/0001/log.txt") != std::string::npos);
  CHECK(report.find("towing.speed_kmh") != std::string::npos);  // the log's last lines
  const json info = read_json(out / "cases/0001/run_info.json");
  CHECK(info["exit_code"] == 2);
  CHECK(read_text(out / "cases/0001/log.txt").find("out of range") != std::string::npos);

  const auto merged = furrow::scenarios::merge_sweep(cfg, out);
  CHECK(merged.finished == std::vector<std::size_t>{0});
  CHECK(merged.failed == std::vector<std::size_t>{1});
  const json table = read_json(out / "sweep.json");
  CHECK(table["cases"][1]["status"] == "failed");
  CHECK(table["cases"][1]["metrics"]["mean_depth_m"].is_null());
  CHECK(table["counts"]["failed"] == 1);
}

TEST_CASE("a store keeps a run that stopped unstable with this binary and retries the others",
          "[sweep]") {
  TempDir dir;
  const fs::path calls = dir.path() / "calls";
  // Stand-ins for furrowsim: each notes its call and fails, as an unstable run (exit 3) or
  // otherwise (exit 1), without a summary.
  auto script = [&](const std::string& name, int code) {
    const std::string p = dir.write(name, "#!/bin/sh\necho " + name + " >> " + calls.string() +
                                              "\nexit " + std::to_string(code) + "\n");
    fs::permissions(p, fs::perms::owner_all);
    return p;
  };
  const std::string unstable = script("unstable.sh", furrow::scenarios::kUnstableExitCode);
  const std::string broken = script("broken.sh", 1);
  const SweepConfig cfg =
      furrow::scenarios::load_sweep_config(dir.write("s.yaml", planter_sweep("[3]", "[10]")), 2);
  auto count_calls = [&] {
    if (!fs::exists(calls)) return 0;
    std::istringstream in(read_text(calls));
    int n = 0;
    for (std::string line; std::getline(in, line);) ++n;
    return n;
  };
  auto run = [&](const std::string& exe, bool keep, int threads, std::ostringstream& progress) {
    auto o = local_options(dir.path() / "unused");
    o.case_dirs = {dir.path() / "store" / "run"};
    o.executable = exe;
    o.keep_unstable = keep;
    o.threads = threads;
    return furrow::scenarios::run_sweep_cases(cfg, {0}, o, progress);
  };
  std::ostringstream p1, p2, p3, p4, p5, p6, p7;
  auto first = run(unstable, true, 1, p1);
  CHECK(first.failed == std::vector<std::size_t>{0});
  CHECK(first.failed_earlier.empty());
  CHECK(count_calls() == 1);
  CHECK(read_json(dir.path() / "store/run/run_info.json")["threads"] == 1);
  // Again, the same binary and threads: kept as failed, not run.
  auto again = run(unstable, true, 1, p2);
  CHECK(again.failed == std::vector<std::size_t>{0});
  CHECK(again.failed_earlier == std::vector<std::size_t>{0});
  CHECK(again.ran.empty());
  CHECK(count_calls() == 1);
  CHECK_THAT(p2.str(), Catch::Contains("1 stopped unstable earlier with this binary") &&
                           Catch::Contains("store/run/log.txt"));
  // Without keep_unstable (a sweep), with other threads, or with the binary rebuilt: run again.
  CHECK(run(unstable, false, 1, p3).failed_earlier.empty());
  CHECK(count_calls() == 2);
  CHECK(run(unstable, true, 2, p4).failed_earlier.empty());
  CHECK(count_calls() == 3);
  fs::last_write_time(unstable, fs::last_write_time(unstable) + std::chrono::seconds(5));
  CHECK(run(unstable, true, 2, p5).failed_earlier.empty());
  CHECK(count_calls() == 4);
  // A run recorded before run_info.json had executable_id (until 2026-12-25): retried.
  {
    json old = read_json(dir.path() / "store/run/run_info.json");
    old.erase("executable_id");
    std::ofstream(dir.path() / "store/run/run_info.json") << old.dump();
  }
  std::ostringstream p8;
  CHECK(run(unstable, true, 2, p8).failed_earlier.empty());
  CHECK(count_calls() == 5);
  // A run that failed otherwise (exit 1: a crash, a missing file) is always retried.
  run(broken, true, 2, p6);
  CHECK(count_calls() == 6);
  CHECK(run(broken, true, 2, p7).failed_earlier.empty());
  CHECK(count_calls() == 7);
}

TEST_CASE("sweep metrics: listed ones only and one in no summary is an error", "[sweep]") {
  TempDir dir;
  const auto path =
      dir.write("s.yaml", planter_sweep("[5]", "[0]") + "metrics: [mean_depth_m, depth_cv]\n");
  const SweepConfig cfg = furrow::scenarios::load_sweep_config(path, 1);
  const fs::path out = dir.path() / "out";
  std::ostringstream progress;
  REQUIRE(
      furrow::scenarios::run_sweep_cases(cfg, {0}, local_options(out), progress).failed.empty());
  const auto merged = furrow::scenarios::merge_sweep(cfg, out);
  CHECK(merged.metrics == std::vector<std::string>{"mean_depth_m", "depth_cv"});
  CHECK(read_text(out / "sweep.csv")
            .rfind("index,scenario,towing.speed_kmh,slope_deg,status,mean_depth_m,depth_cv\n", 0) ==
        0);

  const auto bad =
      dir.write("s.yaml", planter_sweep("[5]", "[0]") + "metrics: [mean_depth_m, depth_mean_mm]\n");
  const SweepConfig cfg_bad = furrow::scenarios::load_sweep_config(bad, 1);
  const std::string msg =
      config_error_of([&] { furrow::scenarios::merge_sweep(cfg_bad, out); }).what();
  CHECK(msg.find("metrics[1]") != std::string::npos);
  CHECK(msg.find("'depth_mean_mm'") != std::string::npos);
  CHECK(msg.find("mean_depth_m") != std::string::npos);  // among the keys present
}

TEST_CASE("furrowsim sweep --list and --case N (Slurm array task) and --merge", "[sweep]") {
  TempDir dir;
  const auto path = dir.write("s.yaml", planter_sweep());
  const std::string out = dir.file("out");
  const std::string cli = FURROW_CLI_PATH;

  CHECK(run_program({cli, "sweep", path, "--list"}, dir.file("list.txt")) == 0);
  const std::string list = read_text(dir.file("list.txt"));
  CHECK(list.find("4 cases") != std::string::npos);
  CHECK(list.find("0003 " + kPlanter + " towing.speed_kmh=6 slope_deg=-10") != std::string::npos);

  CHECK(run_program({cli, "sweep", path, "--case", "4", "--out", out}, dir.file("oor.txt")) == 2);
  const std::string oor = read_text(dir.file("oor.txt"));
  CHECK(oor.find("--case 4") != std::string::npos);
  CHECK(oor.find("4 cases") != std::string::npos);

  CHECK(run_program({cli, "sweep", path, "--case", "2", "--out", out}, dir.file("c2.txt")) == 0);
  CHECK(fs::exists(fs::path(out) / "cases/0002/summary.json"));
  CHECK_FALSE(fs::exists(fs::path(out) / "cases/0000"));

  // Merge with cases missing: non-zero, naming them; the table holds what finished.
  CHECK(run_program({cli, "sweep", path, "--merge", "--out", out}, dir.file("m1.txt")) == 1);
  CHECK(read_text(dir.file("m1.txt")).find("missing (not run or not finished): 0000 0001 0003") !=
        std::string::npos);
  json table = read_json(fs::path(out) / "sweep.json");
  CHECK(table["counts"]["finished"] == 1);
  CHECK(table["cases"][2]["status"] == "finished");
  CHECK(table["cases"][0]["status"] == "missing");

  for (const char* n : {"0", "1", "3"})
    CHECK(run_program({cli, "sweep", path, "--case", n, "--out", out, "--threads", "1"},
                      dir.file(std::string("c") + n + ".txt")) == 0);
  CHECK(run_program({cli, "sweep", path, "--merge", "--out", out}, dir.file("m2.txt")) == 0);
  table = read_json(fs::path(out) / "sweep.json");
  CHECK(table["counts"]["finished"] == 4);
  CHECK(table["counts"]["missing"] == 0);
}

TEST_CASE("furrowsim sweep under mpirun -n 2: each rank runs its share and rank 0 the table",
          "[sweep][mpi]") {
  const std::string mpirun = find_in_path("mpirun");
  if (mpirun.empty()) {
    WARN(
        "mpirun not found in PATH: the MPI sweep test is skipped (scripts/setup.sh installs "
        "openmpi-bin)");
    return;
  }
  TempDir dir;
  const auto path = dir.write("s.yaml", planter_sweep());
  const fs::path out = dir.path() / "out";
  // The machine runs as root; OpenMPI refuses that without both variables. --oversubscribe:
  // two ranks even where fewer slots are detected.
  setenv("OMPI_ALLOW_RUN_AS_ROOT", "1", 1);
  setenv("OMPI_ALLOW_RUN_AS_ROOT_CONFIRM", "1", 1);
  const int rc = run_program(
      {mpirun, "-n", "2", "--oversubscribe", FURROW_CLI_PATH, "sweep", path, "--out", out.string()},
      dir.file("mpi.txt"));
  const std::string log = read_text(dir.file("mpi.txt"));
  INFO(log);
  REQUIRE(rc == 0);
  CHECK(log.find("[rank 0/2]") != std::string::npos);
  CHECK(log.find("[rank 1/2]") != std::string::npos);
  for (std::size_t i = 0; i < 4; ++i) {
    const json info = read_json(out / "cases" / ("000" + std::to_string(i)) / "run_info.json");
    CHECK(info["exit_code"] == 0);
    CHECK(info["ranks"] == 2);
    CHECK(info["rank"] == static_cast<int>(i % 2));
  }
  const json table = read_json(out / "sweep.json");
  CHECK(table["counts"]["finished"] == 4);
  for (std::size_t i = 0; i < 4; ++i) {
    const json summary = read_json(out / "cases" / ("000" + std::to_string(i)) / "summary.json");
    CHECK(table["cases"][i]["metrics"]["mean_depth_m"].get<double>() ==
          summary["mean_depth_m"].get<double>());
  }
}
