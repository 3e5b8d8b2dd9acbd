// Configuration of a calibration (`kind: calibration`, `furrowsim calibrate CALIB.yaml`):
// one virtual test (any scenario kind whose summary.json holds the response), the factors
// to vary with their ranges, the design, the fitted model and the goal (a measured target,
// or a minimum or maximum). Keys: docs/calibration.md. The calibration composes
// `furrowsim run` cases through the sweep machinery (sweep_run.h): it knows nothing of the
// test it calibrates.
#pragma once

#include "doe/design.h"
#include "doe/response_surface.h"
#include "scenarios/sweep_config.h"

#include <optional>
#include <string>
#include <vector>

namespace furrow::scenarios {

/// One calibrated parameter, set per case either as a scenario key (`--set key=value`) or
/// as a key of the scenario's material-set file (appended to its `materials_set` list).
struct CalibrationFactor {
  std::string name;          ///< table column and report name, e.g. "gamma_J_m2"
  std::string key;           ///< scenario key path, e.g. "particles.particle_scale"; or ""
  std::string material_key;  ///< material-set key, e.g. "interactions[0].static_friction"; or ""
  double low = 0.0;          ///< natural value at coded −1, in the key's unit
  double high = 0.0;         ///< natural value at coded +1, > low
};

enum class CalibrationGoal { target, minimize, maximize };

struct CalibrationConfig {
  std::string source_path;       ///< the calibration file as given
  SweepScenario scenario;        ///< the virtual test (absolute path)
  std::vector<std::string> set;  ///< `key=value` applied to every case first
  std::string response;          ///< summary.json key of the result ("a.b" nested)
  CalibrationGoal goal = CalibrationGoal::target;
  double target = 0.0;                     ///< the measured value, in the response's unit
  std::vector<CalibrationFactor> factors;  ///< 1 to 20, distinct names and keys
  doe::DesignSpec design;                  ///< factors = factors.size()
  doe::ModelOrder model = doe::ModelOrder::Quadratic;
  /// Scenario key of the run's random seed (e.g. "seed"): when set, run r of the design gets
  /// seed r + 1, so replicated points differ by their particle packing as repeated lab
  /// tests differ by their sample, and the pure error measures that scatter. Empty: every
  /// run uses the scenario's seed (replicates of a deterministic test then agree exactly).
  std::string seed_key;
  bool verify = true;  ///< rerun the test at the optimum and report its error
  /// Runs at the optimum, with seeds after the design's (needs seed_key when > 1): their
  /// mean is the verified value, their spread its uncertainty. ≥ 1.
  int verify_replicates = 1;
  int jobs = 1;  ///< cases at once (local processes)
  int threads_per_job = 1;
  /// Entries the scenario file's own `materials_set` list has: material factors append
  /// after them (materials_set[n0 + j]).
  std::size_t materials_set_base = 0;
};

/// Loads and checks a calibration file (unknown keys, ranges with low ≥ high, a factor with
/// both or neither of key and material_key, duplicate names or keys, a design the factor
/// count does not allow, a model the design cannot estimate, a missing scenario file):
/// ConfigError naming the file, key, value and what is allowed. `parallel.jobs` defaults to
/// `default_jobs`.
CalibrationConfig load_calibration_config(const std::string& path, int default_jobs);

/// The doe factors (name, low, high) of the calibration.
std::vector<doe::Factor> design_factors(const CalibrationConfig& cfg);

/// The sweep that runs `design` (rows in run order): one variable per factor whose values are
/// the distinct natural levels the design uses, and each row's indices into them.
SweepConfig design_sweep(const CalibrationConfig& cfg, const doe::Design& design);

/// The verification sweep: cfg.verify_replicates runs of the test at `natural` (per factor);
/// with seed_key, replicate i gets seed design_runs + 1 + i (a sample no design run used).
SweepConfig point_sweep(const CalibrationConfig& cfg, const std::vector<double>& natural,
                        std::size_t design_runs = 0);

/// The `--set` text of a natural value: the shortest decimal that reads back exactly.
std::string value_text(double x);

/// Entries of a scenario file's own `materials_set` list (0 without one): factors that set
/// material keys append after them (`materials_set[n + j]`).
std::size_t materials_set_entries(const std::string& scenario_path);

}  // namespace furrow::scenarios
