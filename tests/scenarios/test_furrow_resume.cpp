// Checkpoint and restart of the whole coupled furrow run (DEM bin, DART machine, coupling,
// outputs), through the command line as a user meets it: a run killed with SIGKILL at a
// random point and resumed with --resume ends bit for bit as an uninterrupted one, with no
// output row lost or written twice; likewise a run that dies while writing a checkpoint.
#include <catch2/catch.hpp>

#include "io/checkpoint_file.h"
#include "scenarios/child_process.h"
#include "support/read_text.h"
#include "support/temp_dir.h"

#include <signal.h>
#include <nlohmann/json.hpp>

#include <chrono>
#include <random>
#include <string>
#include <thread>
#include <vector>

using furrow::scenarios::ChildExit;
using furrow::scenarios::ChildProcess;
namespace fs = std::filesystem;

namespace {

// A coarse, short bin (as in test_furrow_run.cpp), checkpoints every 0.02 s of simulated time.
std::vector<std::string> run_args(const std::string& scenario_name, const std::string& cache) {
  std::vector<std::string> a = {FURROW_CLI_PATH, "run",
                                std::string(FURROW_SOURCE_DIR) + "/scenarios/" + scenario_name};
  for (const std::string& s : std::vector<std::string>{
           "bin.particle_scale=5", "bin.length_mm=380", "bin.depth_mm=100", "bin.settle_s=0.2",
           "travel.start_mm=150", "travel.steady_start_mm=250", "travel.steady_end_mm=330",
           "output.vtk=true", "output.snapshot_interval_s=0.05", "output.plots=false",
           "checkpoint.interval_s=0.02", "bin.cache_dir=" + cache}) {
    a.push_back("--set");
    a.push_back(s);
  }
  a.push_back("--threads");
  a.push_back("2");
  a.push_back("--quiet");
  return a;
}

std::vector<std::string> with(std::vector<std::string> a, const std::string& opt,
                              const std::string& value) {
  a.push_back(opt);
  a.push_back(value);
  return a;
}

// summary.json without the fields that measure wall time or where the bed came from.
nlohmann::json physics_of(const fs::path& dir) {
  auto j = nlohmann::json::parse(furrow::test::read_text(dir / "summary.json"));
  for (const char* k : {"wall_time_s", "bed_wall_time_s", "bed_from_cache"}) j.erase(k);
  return j;
}

void check_same_results(const fs::path& a, const fs::path& b) {
  CHECK(physics_of(a) == physics_of(b));
  for (const char* f : {"series.csv", "bond_breaks.csv", "depth_samples.csv", "profile.csv",
                        "particles/particles.pvd", "meshes/opener.pvd"}) {
    INFO(f);
    CHECK(furrow::test::read_text(a / f) == furrow::test::read_text(b / f));
  }
  // Every particle snapshot the uninterrupted run wrote, the resumed one has, identical.
  for (const auto& e : fs::directory_iterator(a / "particles")) {
    INFO(e.path().filename());
    REQUIRE(fs::exists(b / "particles" / e.path().filename()));
    CHECK(furrow::test::read_text(e.path()) ==
          furrow::test::read_text(b / "particles" / e.path().filename()));
  }
}

}  // namespace

TEST_CASE(
    "furrow: a run killed at a random point and resumed ends bit for bit as one never "
    "interrupted, outputs neither lost nor doubled",
    "[furrow][checkpoint]") {
  const furrow::test::TempDir dir;
  const std::string cache = dir.file("beds");
  const fs::path straight = dir.path() / "straight";
  {
    const ChildExit e = ChildProcess::spawn(with(run_args("furrow_downhill.yaml", cache), "--out",
                                                 straight.string()),
                                            dir.path() / "straight.log")
                            .wait();
    INFO(furrow::test::read_text(dir.path() / "straight.log"));
    REQUIRE(e.ok());
  }

  // Killed once a randomly chosen checkpoint exists, after a random further delay; the seed
  // is printed so a failure can be replayed.
  const unsigned seed = std::random_device{}();
  std::mt19937 rng(seed);
  const int after_checkpoints = std::uniform_int_distribution<int>(1, 4)(rng);
  const int delay_ms = std::uniform_int_distribution<int>(0, 400)(rng);
  INFO("seed " << seed << ": killed after checkpoint " << after_checkpoints << " + " << delay_ms
               << " ms");
  const fs::path killed = dir.path() / "killed";
  {
    ChildProcess p =
        ChildProcess::spawn(with(run_args("furrow_downhill.yaml", cache), "--out", killed.string()),
                            dir.path() / "killed.log");
    const std::uint64_t steps_per_checkpoint = 200;  // 0.02 s / 1e-4 s
    for (;;) {
      const auto list = furrow::io::list_checkpoints(killed / "checkpoints");
      if (!list.empty() &&
          list.front() >= furrow::io::checkpoint_path(killed / "checkpoints",
                                                      after_checkpoints * steps_per_checkpoint))
        break;
      REQUIRE_FALSE(p.poll().has_value());  // it must not end before it is killed
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(delay_ms));
    REQUIRE(::kill(p.pid(), SIGKILL) == 0);
    const ChildExit e = p.wait();
    REQUIRE(e.signal == SIGKILL);
    CHECK_FALSE(fs::exists(killed / "summary.json"));
  }
  {
    const ChildExit e = ChildProcess::spawn(with(run_args("furrow_downhill.yaml", cache),
                                                 "--resume", killed.string()),
                                            dir.path() / "resumed.log")
                            .wait();
    const std::string log = furrow::test::read_text(dir.path() / "resumed.log");
    INFO(log);
    REQUIRE(e.ok());
  }
  check_same_results(straight, killed);
  // At most `keep` (2) checkpoints are left.
  CHECK(furrow::io::list_checkpoints(killed / "checkpoints").size() <= 2);

  // A crash while writing a checkpoint leaves the previous one to resume from.
  {
    const fs::path crashed = dir.path() / "crashed";
    const ChildExit e =
        ChildProcess::spawn(
            with(run_args("furrow_downhill.yaml", cache), "--out", crashed.string()),
            dir.path() / "crashed.log", {"FURROW_FAULT_CHECKPOINT_WRITE=3"})
            .wait();
    REQUIRE(e.signal == SIGKILL);
    // The half-written file is a .tmp; the two before it are whole.
    const auto list = furrow::io::list_checkpoints(crashed / "checkpoints");
    REQUIRE(list.size() == 2);
    CHECK(list.front() == furrow::io::checkpoint_path(crashed / "checkpoints", 400));
    CHECK(fs::exists(furrow::io::checkpoint_path(crashed / "checkpoints", 600).string() + ".tmp"));
    const ChildExit r = ChildProcess::spawn(with(run_args("furrow_downhill.yaml", cache),
                                                 "--resume", crashed.string()),
                                            dir.path() / "crashed_resumed.log")
                            .wait();
    INFO(furrow::test::read_text(dir.path() / "crashed_resumed.log"));
    REQUIRE(r.ok());
    check_same_results(straight, crashed);
  }
}

TEST_CASE(
    "furrow: --resume refuses a checkpoint of another configuration and a corrupt one is "
    "skipped",
    "[furrow][checkpoint]") {
  const furrow::test::TempDir dir;
  const std::string cache = dir.file("beds");
  const fs::path out = dir.path() / "run";
  const ChildExit e =
      ChildProcess::spawn(with(with(run_args("furrow_downhill.yaml", cache), "--out", out.string()),
                               "--set", "travel.steady_end_mm=270"),
                          dir.path() / "run.log", {"FURROW_FAULT_CHECKPOINT_WRITE=3"})
          .wait();
  REQUIRE(e.signal == SIGKILL);
  // Another speed: refused, naming the differing line.
  const ChildExit other =
      ChildProcess::spawn(
          with(with(with(run_args("furrow_downhill.yaml", cache), "--resume", out.string()),
                    "--set", "travel.steady_end_mm=270"),
               "--set", "towing.speed_kmh=6"),
          dir.path() / "other.log")
          .wait();
  const std::string log = furrow::test::read_text(dir.path() / "other.log");
  INFO(log);
  CHECK(other.exit_code == 1);
  CHECK_THAT(log, Catch::Contains("another configuration") && Catch::Contains("speed_kmh"));

  // A damaged newest checkpoint: skipped with a note, the older one used.
  const auto list = furrow::io::list_checkpoints(out / "checkpoints");
  REQUIRE(list.size() == 2);
  {
    std::fstream f(list.front(), std::ios::in | std::ios::out | std::ios::binary);
    f.seekp(100);
    f.put('\x7f');
  }
  CHECK_THROWS_WITH(furrow::io::read_checkpoint(list.front()), Catch::Contains("checksum"));
  const ChildExit r =
      ChildProcess::spawn(
          with(with(run_args("furrow_downhill.yaml", cache), "--resume", out.string()), "--set",
               "travel.steady_end_mm=270"),
          dir.path() / "resumed.log")
          .wait();
  const std::string rlog = furrow::test::read_text(dir.path() / "resumed.log");
  INFO(rlog);
  REQUIRE(r.ok());
  CHECK_THAT(rlog, Catch::Contains("skipping") && Catch::Contains("checksum"));
}

TEST_CASE(
    "furrow: a DEM step far above the stable one stops with a diagnosis, a readable final "
    "checkpoint and readable outputs",
    "[furrow][checkpoint][instability]") {
  const furrow::test::TempDir dir;
  const std::string cache = dir.file("beds");
  const fs::path out = dir.path() / "run";
  auto args = run_args("furrow_uphill.yaml", cache);
  // One DEM step per coupling step: 1e-4 s, several Rayleigh steps of these grains.
  {  // refused without the explicit permission, naming the key, the value and the limit
    const ChildExit e = ChildProcess::spawn(with(with(args, "--out", out.string()), "--set",
                                                 "coupling.dem_dt_s=1e-4"),
                                            dir.path() / "refused.log")
                            .wait();
    const std::string log = furrow::test::read_text(dir.path() / "refused.log");
    INFO(log);
    CHECK(e.exit_code == 2);
    CHECK_THAT(log, Catch::Contains("coupling.dem_dt_s = 1e-04 s") &&
                        Catch::Contains("stable limit") &&
                        Catch::Contains("allow_unstable_dem_dt"));
  }
  args = with(with(with(args, "--out", out.string()), "--set", "coupling.dem_dt_s=1e-4"), "--set",
              "coupling.allow_unstable_dem_dt=true");
  const ChildExit e = ChildProcess::spawn(args, dir.path() / "run.log").wait();
  const std::string log = furrow::test::read_text(dir.path() / "run.log");
  INFO(log);
  CHECK(e.exit_code == 3);  // the CLI's "unstable" status
  CHECK_THAT(log, Catch::Contains("warning") && Catch::Contains("simulation stopped, unstable"));
  CHECK_THAT(log, Catch::Contains("particle id") && Catch::Contains("remedy"));
  // The final checkpoint holds the state it stopped in; the outputs read back whole.
  const auto cp = furrow::io::read_checkpoint(out / "checkpoints" / "unstable.fck");
  CHECK(cp.header.kind == "furrow");
  CHECK(cp.header.time > 0.0);
  CHECK(cp.state.count("dem/particles/position") == 1);
  const std::string csv = furrow::test::read_text(out / "series.csv");
  REQUIRE_FALSE(csv.empty());
  CHECK(csv.back() == '\n');  // whole lines only
  CHECK_FALSE(fs::exists(out / "summary.json"));
}
