// furrowsim command line: `furrowsim run SCENARIO.yaml [--out DIR] [--set key=value]...
// [--threads N] [--quiet]`. The scenario's `kind` selects the runner: settle (DEM),
// planter (the row unit alone against a prescribed soil force), furrow (the co-simulation),
// and the calibration lab's repose, rolling, penetrometer and direct_shear (kKinds below).
// `furrowsim sweep SWEEP.yaml …` runs many cases (app/sweep_command.h); `furrowsim doe …`
// designs, fits and optimises experiments (app/doe_command.h); `furrowsim calibrate CALIB.yaml`
// calibrates a virtual test with them (app/calibrate_command.h).
#include "app/calibrate_command.h"
#include "app/diagnose_command.h"
#include "app/doe_command.h"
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
#include "scenarios/penetrometer_config.h"
#include "scenarios/penetrometer_run.h"
#include "scenarios/planter_config.h"
#include "scenarios/planter_run.h"
#include "scenarios/repose_config.h"
#include "scenarios/repose_run.h"
#include "scenarios/rolling_config.h"
#include "scenarios/rolling_run.h"
#include "scenarios/settle_config.h"
#include "scenarios/settle_scene.h"
#include "scenarios/sweep_run.h"

#include <omp.h>
#include <yaml-cpp/yaml.h>
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

namespace {

namespace sc = furrow::scenarios;
using Sets = std::vector<std::string>;

// A runnable scenario kind: loads its configuration (checking it against its schema), runs
// it into `out`, returns its summary text; `outputs` lists what it writes.
struct Kind {
  const char* name;
  const char* outputs;
  std::string (*run)(const std::string& scenario, const Sets& sets, const std::string& out,
                     bool quiet);
  /// Continues a run in `out` from its newest checkpoint; nullptr: the kind has none.
  std::string (*resume)(const std::string& scenario, const Sets& sets, const std::string& out,
                        bool quiet) = nullptr;
};

const Kind kKinds[] = {
    {"settle", "run.h5, series.csv, particles/particles.pvd, summary.json, config.yaml",
     [](const std::string& f, const Sets& s, const std::string& o, bool q) {
       return sc::run_settle(sc::load_settle_config(f, s), o, q).to_text();
     }},
    {"planter", "run.h5, series.csv, plot.svg/.png, summary.json, config.yaml",
     [](const std::string& f, const Sets& s, const std::string& o, bool q) {
       return sc::run_planter(sc::load_planter_config(f, s), o, q).to_text();
     }},
    {"furrow",
     "run.h5, series.csv, particles/, meshes/, depth, forces and profile .svg/.png, "
     "summary.json, config.yaml",
     [](const std::string& f, const Sets& s, const std::string& o, bool q) {
       return sc::run_furrow(sc::load_furrow_config(f, s), o, q).to_text();
     },
     [](const std::string& f, const Sets& s, const std::string& o, bool q) {
       return sc::run_furrow(sc::load_furrow_config(f, s), o, q, true).to_text();
     }},
    {"repose",
     "pile.svg/.png, profile.csv, series.csv, run.h5, particles/, meshes/, summary.json, "
     "config.yaml",
     [](const std::string& f, const Sets& s, const std::string& o, bool q) {
       return sc::run_repose(sc::load_repose_config(f, s), o, q).to_text();
     }},
    {"rolling",
     "trajectory.csv, path.svg/.png, series.csv, run.h5, particles/, summary.json, config.yaml",
     [](const std::string& f, const Sets& s, const std::string& o, bool q) {
       return sc::run_rolling(sc::load_rolling_config(f, s), o, q).to_text();
     }},
    {"penetrometer",
     "summary.json, config.yaml, series.csv, force_depth.csv, force_depth and pressure_depth "
     ".svg/.png, run.h5, particles/, meshes/",
     [](const std::string& f, const Sets& s, const std::string& o, bool q) {
       return sc::run_penetrometer(sc::load_penetrometer_config(f, s), o, q).to_text();
     }},
    {"direct_shear",
     "shear_curve.csv/.svg/.png, consolidation.svg/.png, series.csv, particles/, meshes/, "
     "summary.json, config.yaml",
     [](const std::string& f, const Sets& s, const std::string& o, bool q) {
       const auto cfg = sc::load_direct_shear_config(f, s);
       const auto summary = sc::run_direct_shear(cfg, o, q);
       return summary.to_text() +
              sc::measurement_line(cfg.measured, "peak_shear_stress_kPa", "kPa",
                                   summary.peak_shear_stress / 1e3) +
              "\n";
     }},
};

const Kind* find_kind(const std::string& name) {
  for (const Kind& k : kKinds)
    if (name == k.name) return &k;
  return nullptr;
}

std::string allowed_kinds() {
  std::string s;
  for (const Kind& k : kKinds) s += (s.empty() ? "" : ", ") + std::string(k.name);
  return s;
}

// The scenario's kind, read before the full schema check so the right schema applies.
std::string scenario_kind(const std::string& path) {
  auto src = furrow::scenarios::load_config_file(path);
  if (!src.root.IsMap() || !src.root["kind"])
    throw furrow::scenarios::ConfigError(
        path + ": missing required key 'kind' (allowed: " + allowed_kinds() + ")", path, 1, 1,
        "kind");
  const YAML::Node kind = src.root["kind"];
  if (!kind.IsScalar())
    throw furrow::scenarios::ConfigError(
        path + ":" + std::to_string(kind.Mark().line + 1) + ":" +
            std::to_string(kind.Mark().column + 1) +
            ": key 'kind' must be a name (allowed: " + allowed_kinds() + "), not a " +
            (kind.IsMap()        ? "map"
             : kind.IsSequence() ? "list"
                                 : "null"),
        path, kind.Mark().line + 1, kind.Mark().column + 1, "kind");
  return kind.as<std::string>();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"furrowsim: open MBD-DEM co-simulation of a furrow opener in sticky clay"};
  app.set_version_flag("--version", std::string(furrow::kVersionText));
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
  std::string resume_dir;
  run->add_option("--resume", resume_dir,
                  "Continue the run in DIR (its --out) from its newest valid checkpoint; give "
                  "the scenario and --set options it was started with (kind furrow)")
      ->excludes(run->get_option("--out"));

  const auto sweep = furrow::app::add_sweep_command(app);  // furrowsim sweep: docs/sweeps.md
  const auto doe = furrow::app::add_doe_command(app);      // furrowsim doe: docs/doe.md
  const auto calibrate = furrow::app::add_calibrate_command(app);  // docs/calibration.md
  const auto diagnose = furrow::app::add_diagnose_commands(app);   // docs/diagnosis.md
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
  if (doe.parsed()) return doe.run();
  if (calibrate.parsed()) return calibrate.run();
  if (diagnose.parsed()) return diagnose.run();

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
    if (!resume_dir.empty()) out_dir = resume_dir;
    if (out_dir.empty()) out_dir = "out/" + std::filesystem::path(scenario).stem().string();
    const std::string kind = scenario_kind(scenario);
    const Kind* k = find_kind(kind);
    if (k == nullptr) {
      std::cerr << "error: " << scenario << ": key 'kind' = '" << kind
                << "': unknown scenario kind (allowed: " << allowed_kinds() << ")\n";
      return 2;
    }
    if (!resume_dir.empty() && k->resume == nullptr) {
      std::cerr << "error: --resume: kind '" << kind
                << "' writes no checkpoints (its runs take minutes; rerun it); kinds with "
                   "checkpoints: furrow\n";
      return 2;
    }
    const std::string text = resume_dir.empty() ? k->run(scenario, sets, out_dir, quiet)
                                                : k->resume(scenario, sets, out_dir, quiet);
    std::cout << text << "  outputs in " << out_dir << " (" << k->outputs << ")\n";
  } catch (const furrow::scenarios::ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const furrow::dem::InstabilityError& e) {
    std::cerr << "simulation stopped, unstable: " << e.what()
              << "\n(outputs written so far stay readable in " << out_dir << ")\n";
    return furrow::scenarios::kUnstableExitCode;  // the stores keep such a run (keep_unstable)
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
