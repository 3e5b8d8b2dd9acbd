// furrowsim command line: `furrowsim run SCENARIO.yaml [--out DIR] [--set key=value]...
// [--threads N] [--quiet]`. The scenario's `kind` selects the runner: settle (DEM),
// planter (the row unit alone against a prescribed soil force), furrow (the co-simulation).
// `furrowsim sweep SWEEP.yaml …` runs many cases (app/sweep_command.h).
#include "app/sweep_command.h"
#include "dem/solver.h"
#include "furrow_version.h"
#include "scenarios/config_reader.h"
#include "scenarios/direct_shear_config.h"
#include "scenarios/direct_shear_run.h"
#include "scenarios/field_comparison.h"
#include "scenarios/furrow_compare.h"
#include "scenarios/furrow_config.h"
#include "scenarios/furrow_run.h"
#include "scenarios/planter_config.h"
#include "scenarios/planter_run.h"
#include "scenarios/settle_config.h"
#include "scenarios/settle_scene.h"

#include <omp.h>
#include <yaml-cpp/yaml.h>
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

namespace {

// The scenario's kind, read before the full schema check so the right schema applies.
std::string scenario_kind(const std::string& path) {
  auto src = furrow::scenarios::load_config_file(path);
  if (!src.root.IsMap() || !src.root["kind"])
    throw furrow::scenarios::ConfigError(
        path + ": missing required key 'kind' (allowed: settle, planter, furrow, direct_shear)",
        path, 1, 1, "kind");
  return src.root["kind"].as<std::string>();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"furrowsim: open MBD-DEM co-simulation of a furrow opener in sticky clay"};
  app.set_version_flag("--version",
                       std::string(furrow::kVersion) + " (" + furrow::kGitVersion + ")");
  app.require_subcommand(1);

  auto* run = app.add_subcommand("run", "Run a scenario file");
  std::string scenario;
  std::string out_dir;
  std::vector<std::string> sets;
  int threads = 0;
  bool quiet = false;
  run->add_option("scenario", scenario, "Scenario YAML file")->required()->check(CLI::ExistingFile);
  run->add_option("--out", out_dir, "Output directory (default: out/<scenario name>)");
  run->add_option("--set", sets, "Override a key: --set time.duration_s=0.1 (repeatable)");
  run->add_option("--threads", threads, "OpenMP threads (default: all cores)")
      ->check(CLI::Range(1, 1024));
  run->add_flag("--quiet", quiet, "No progress line");

  const auto sweep = furrow::app::add_sweep_command(app);  // furrowsim sweep: docs/sweeps.md
  auto* compare = app.add_subcommand(
      "compare", "Compare furrow runs with field measurements (the study's table, profiles)");
  std::vector<std::string> run_dirs;
  std::string field_file = furrow::scenarios::default_field_file().string();
  std::string compare_out = "out/comparison";
  compare->add_option("runs", run_dirs, "Output directories of furrow runs")->required();
  compare->add_option("--field", field_file, "Field measurement file (default: the study's)");
  compare->add_option("--out", compare_out, "Where comparison.json and profiles.svg/.png go");

  CLI11_PARSE(app, argc, argv);
  if (sweep.parsed()) return sweep.run();

  if (compare->parsed()) {
    try {
      std::string table;
      furrow::scenarios::compare_furrow_runs({run_dirs.begin(), run_dirs.end()}, field_file,
                                             compare_out, table);
      std::cout << table << "  (comparison.json and profiles.svg/.png in " << compare_out << ")\n";
      return 0;
    } catch (const furrow::scenarios::ConfigError& e) {
      std::cerr << "error: " << e.what() << "\n";
      return 2;
    } catch (const std::exception& e) {
      std::cerr << "error: " << e.what() << "\n";
      return 1;
    }
  }

  try {
    if (threads > 0) omp_set_num_threads(threads);
    if (out_dir.empty()) out_dir = "out/" + std::filesystem::path(scenario).stem().string();
    const std::string kind = scenario_kind(scenario);
    if (kind == "settle") {
      const auto cfg = furrow::scenarios::load_settle_config(scenario, sets);
      const auto summary = furrow::scenarios::run_settle(cfg, out_dir, quiet);
      std::cout << summary.to_text() << "  outputs in " << out_dir
                << " (run.h5, series.csv, particles/particles.pvd, summary.json, config.yaml)\n";
    } else if (kind == "furrow") {
      const auto cfg = furrow::scenarios::load_furrow_config(scenario, sets);
      const auto summary = furrow::scenarios::run_furrow(cfg, out_dir, quiet);
      std::cout << summary.to_text() << "  outputs in " << out_dir
                << " (run.h5, series.csv, particles/, meshes/, depth, forces and "
                   "profile .svg/.png, summary.json, config.yaml)\n";
    } else if (kind == "planter") {
      const auto cfg = furrow::scenarios::load_planter_config(scenario, sets);
      const auto summary = furrow::scenarios::run_planter(cfg, out_dir, quiet);
      std::cout << summary.to_text() << "  outputs in " << out_dir
                << " (run.h5, series.csv, plot.svg/.png, summary.json, config.yaml)\n";
    } else if (kind == "direct_shear") {
      const auto cfg = furrow::scenarios::load_direct_shear_config(scenario, sets);
      const auto summary = furrow::scenarios::run_direct_shear(cfg, out_dir, quiet);
      std::cout << summary.to_text()
                << furrow::scenarios::measurement_line(cfg.measured, "peak_shear_stress_kPa", "kPa",
                                                       summary.peak_shear_stress / 1e3)
                << "\n  outputs in " << out_dir
                << " (shear_curve.csv/.svg/.png, consolidation.svg/.png, series.csv, particles/, "
                   "meshes/, summary.json, config.yaml)\n";
    } else {
      std::cerr << "error: " << scenario << ": key 'kind' = '" << kind
                << "': unknown scenario kind (allowed: settle, planter, furrow, direct_shear)\n";
      return 2;
    }
  } catch (const furrow::scenarios::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const furrow::dem::InstabilityError& e) {
    std::cerr << "simulation stopped, unstable: " << e.what()
              << "\n(outputs written so far stay readable in " << out_dir << ")\n";
    return 3;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
