// The furrow pipeline end to end on a small, coarse bin (scenarios/furrow_uphill.yaml and
// furrow_downhill.yaml with overrides): bed preparation and its cache, the co-simulation,
// depth statistics within physical bounds, readable outputs, and uphill vs downhill
// differing the way the slope's gravity acts on the machine. Plus the scenario's bad input.
#include <catch2/catch.hpp>

#include "io/hdf5_snapshot_reader.h"
#include "mbd/planter_model.h"
#include "scenarios/config_reader.h"
#include "scenarios/furrow_compare.h"
#include "scenarios/furrow_config.h"
#include "scenarios/furrow_run.h"
#include "scenarios/soil_bin.h"
#include "support/read_text.h"
#include "support/temp_dir.h"

#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <numbers>
#include <string>
#include <vector>

using namespace furrow;

namespace {

std::string scenario(const std::string& name) {
  return std::string(FURROW_SOURCE_DIR) + "/scenarios/" + name;
}

// A coarse, short bin: radii 25/15/5 mm, 380 mm long; the steady region 250–330 mm.
std::vector<std::string> small_bin(const std::string& cache) {
  return {"bin.particle_scale=5",     "bin.length_mm=380",   "bin.depth_mm=100",
          "bin.settle_s=0.2",         "travel.start_mm=150", "travel.steady_start_mm=250",
          "travel.steady_end_mm=330", "output.vtk=false",    "output.snapshot_interval_s=0.5",
          "bin.cache_dir=" + cache};
}

double steady_mean(const std::filesystem::path& csv, const std::string& column, double x0,
                   double x1) {
  std::ifstream in(csv);
  std::string line;
  std::vector<std::string> header;
  double sum = 0.0;
  int n = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::vector<std::string> cells;
    std::size_t a = 0;
    for (std::size_t b; (b = line.find(',', a)) != std::string::npos; a = b + 1)
      cells.push_back(line.substr(a, b - a));
    cells.push_back(line.substr(a));
    if (header.empty()) {
      header = cells;
      continue;
    }
    auto col = [&](const std::string& name) {
      for (std::size_t k = 0; k < header.size(); ++k)
        if (header[k].rfind(name + "_", 0) == 0 || header[k] == name) return std::stod(cells[k]);
      throw std::runtime_error("no column " + name);
    };
    const double x = col("tip_x");
    if (x >= x0 && x <= x1) {
      sum += col(column);
      ++n;
    }
  }
  REQUIRE(n > 10);
  return sum / n;
}

}  // namespace

TEST_CASE("furrow: uphill and downhill runs end to end on a coarse bin", "[furrow]") {
  const test::TempDir dir;
  const std::string cache = dir.file("beds");
  const auto up_cfg =
      scenarios::load_furrow_config(scenario("furrow_uphill.yaml"), small_bin(cache));
  const auto down_cfg =
      scenarios::load_furrow_config(scenario("furrow_downhill.yaml"), small_bin(cache));
  const auto up = scenarios::run_furrow(up_cfg, dir.path() / "up", true);
  const auto down = scenarios::run_furrow(down_cfg, dir.path() / "down", true);

  for (const scenarios::FurrowSummary* s : {&up, &down}) {
    INFO("slope " << s->slope_deg << ": depth " << s->depth_mean_mm << " mm, CV " << s->cv_pct);
    CHECK(s->depth_samples == 9);  // 250, 260, …, 330 mm
    // Physical bounds: on average in the soil; never below the bin floor nor above where
    // the linkage's upper stop holds the tip (the coarse 25 mm grains may bounce it out).
    const double top_stop_mm =
        -1e3 *
        (up_cfg.model.lower_frame_pin.z() -
         up_cfg.model.lower_link.length * std::sin(up_cfg.model.min_angle) + up_cfg.model.tip.z());
    CHECK(s->depth_mean_mm > 0.0);
    CHECK(s->depth_min_mm > top_stop_mm);
    CHECK(s->depth_max_mm < 100.0);
    CHECK(s->depth_mean_mm >= s->depth_min_mm);
    CHECK(s->depth_mean_mm <= s->depth_max_mm);
    CHECK(std::isfinite(s->cv_pct));
    CHECK(s->cv_pct >= 0.0);
    CHECK(s->qualified_rate_pct >= 0.0);
    CHECK(s->qualified_rate_pct <= 100.0);
    CHECK(s->draft_mean_N > 0.0);     // the soil resists travel
    CHECK(s->vertical_mean_N > 0.0);  // and pushes the opener up
    CHECK(s->bonds_formed > 0);
    // Work across the interface: the soil takes energy from the machine on both sides.
    CHECK(s->interface_work_soil_J < 0.0);
    CHECK(s->interface_work_machine_J < 0.0);
  }
  // Uphill the tow also lifts the machine's weight along the slope; downhill the weight
  // pushes: the towing force differs by about 2 M g sin θ, less what the soil changes.
  const double up_tow = steady_mean(dir.path() / "up" / "series.csv", "towing_force", 0.25, 0.33);
  const double down_tow =
      steady_mean(dir.path() / "down" / "series.csv", "towing_force", 0.25, 0.33);
  const double weight_share =
      mbd::total_mass(up_cfg.model) * 9.80665 * std::sin(15.0 * std::numbers::pi / 180.0);
  INFO("towing uphill " << up_tow << " N, downhill " << down_tow << " N, M g sin θ " << weight_share
                        << " N");
  CHECK(up_tow - down_tow > weight_share);

  // Outputs readable: summary.json, the HDF5 file's config and snapshots, the comparison.
  const auto j = nlohmann::json::parse(test::read_text(dir.path() / "up" / "summary.json"));
  CHECK(j.at("depth_mean_mm").get<double>() == Approx(up.depth_mean_mm));
  for (const char* key : {"qualified_rate_pct", "cv_pct", "draft_mean_N", "vertical_mean_N",
                          "furrow_width_mm", "ridge_height_mm"})
    CHECK(j.contains(key));
  CHECK(io::read_hdf5_config(dir.path() / "up" / "run.h5") == up_cfg.resolved_yaml);
  CHECK(io::read_hdf5_snapshot_count(dir.path() / "up" / "run.h5") >= 1);
  std::string table;
  scenarios::compare_furrow_runs(
      {dir.path() / "up", dir.path() / "down"},
      std::string(FURROW_SOURCE_DIR) + "/models/field/clay_study_field.yaml", dir.path() / "cmp",
      table);
  CHECK(table.find("51.58") != std::string::npos);  // the uphill field mean
  CHECK(std::filesystem::exists(dir.path() / "cmp" / "comparison.json"));
}

TEST_CASE("soil bin: prepared once, then read back identical from the cache", "[furrow]") {
  const test::TempDir dir;
  const std::vector<std::string> tiny = {
      "bin.particle_scale=3",     "bin.length_mm=160",
      "bin.width_mm=80",          "bin.depth_mm=60",
      "bin.settle_s=0.05",        "bin.relax_s=0.005",
      "travel.start_mm=10",       "travel.steady_start_mm=50",
      "travel.steady_end_mm=150", "bin.cache_dir=" + dir.file("beds")};
  const auto cfg = scenarios::load_furrow_config(scenario("furrow_uphill.yaml"), tiny);
  const scenarios::PreparedBed first = scenarios::prepare_soil_bin(cfg, true);
  const scenarios::PreparedBed second = scenarios::prepare_soil_bin(cfg, true);
  CHECK_FALSE(first.from_cache);
  CHECK(second.from_cache);
  REQUIRE(first.state.size() == second.state.size());
  REQUIRE(first.state.size() > 50);
  for (std::size_t i = 0; i < first.state.size(); ++i) {
    REQUIRE(first.state.position[i] == second.state.position[i]);
    REQUIRE(first.state.id[i] == second.state.id[i]);
    // Levelled: nothing reaches above the surface z = 0.
    REQUIRE(first.state.position[i].z() + first.state.radius[i] <= 0.0);
  }
  CHECK(first.removed > 0);
  // A different slope is a different bed (a different file).
  auto other = tiny;
  other.push_back("slope_deg=-15");
  const auto cfg2 = scenarios::load_furrow_config(scenario("furrow_uphill.yaml"), other);
  CHECK(scenarios::soil_bin_key(cfg2) != scenarios::soil_bin_key(cfg));
}

TEST_CASE("furrow scenario: bad input is refused with the key and what is allowed", "[furrow]") {
  auto fails = [](const std::vector<std::string>& sets, const std::string& key,
                  const std::string& words) {
    try {
      (void)scenarios::load_furrow_config(scenario("furrow_uphill.yaml"), sets);
      FAIL("accepted " << sets.front());
    } catch (const scenarios::ConfigError& e) {
      INFO(e.what());
      CHECK(e.key_path() == key);
      CHECK(std::string(e.what()).find(words) != std::string::npos);
    }
  };
  fails({"travel.start_mm=-10"}, "travel.start_mm", "outside the bin");
  fails({"travel.start_mm=600"}, "travel.start_mm", "outside the bin");
  fails({"travel.steady_end_mm=520"}, "travel.steady_end_mm", "inside the bin");
  fails({"towing.speed_kmh=0"}, "towing.speed_kmh", "(0, 50]");
  fails({"towing.speed_kmh=-5"}, "towing.speed_kmh", "(0, 50]");
  fails({"slope_deg=50"}, "slope_deg", "(-45, 45)");
  fails({"slope_deg=-45"}, "slope_deg", "(-45, 45)");
  fails({"bin.depth_mm=30"}, "bin.depth_mm", "largest particles");
  // A missing field file for the comparison names the path.
  std::string table;
  try {
    scenarios::compare_furrow_runs({}, "/nonexistent/field.yaml", "/tmp", table);
    FAIL("accepted a missing field file");
  } catch (const scenarios::ConfigError& e) {
    CHECK(std::string(e.what()).find("/nonexistent/field.yaml") != std::string::npos);
  }
}
