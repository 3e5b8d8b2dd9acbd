// Configuration of a parameter sweep (`kind: sweep`): which scenario files to run, which keys
// to vary over which values (full factorial), overrides common to every case, the metrics
// to tabulate and how many local processes to use. Keys: docs/sweeps.md. A sweep only
// composes `furrowsim run` cases: it knows nothing of the scenario kinds it runs.
#pragma once

#include "scenarios/config_reader.h"

#include <string>
#include <vector>

namespace furrow::scenarios {

/// One swept key: `--set key=value` for each of `values`.
struct SweepVariable {
  std::string key;                  ///< dotted scenario key path, e.g. "towing.speed_kmh"
  std::string name;                 ///< the table column and plot axis: `name`, default the key
  std::vector<std::string> values;  ///< each as written (YAML flow text), in file order
  /// The `--set` value text of each value: values[i], or `template` with "{}" replaced by it.
  std::vector<std::string> set_values;
  /// Each value as a number when every value is a plain number (then numeric is true), for
  /// tables and plot axes; empty otherwise. In the key's own unit (e.g. km/h).
  std::vector<double> numbers;
  bool numeric = false;
};

struct SweepScenario {
  std::string name;  ///< as written in the sweep file (the table's `scenario` column)
  std::string path;  ///< absolute, lexically normal
};

struct SweepConfig {
  std::string source_path;               ///< the sweep file as given
  std::vector<SweepScenario> scenarios;  ///< a factor of its own, outermost in case order
  std::vector<SweepVariable> variables;  ///< full factorial, last one varies fastest
  /// A designed set of points instead of the full factorial (the calibration's design): per
  /// case, the index into each variable's values. Empty: every combination. There a variable's
  /// empty set value leaves its key unset in that case (files cannot write one).
  std::vector<std::vector<std::size_t>> rows;
  std::vector<std::string> set;      ///< `key=value` overrides applied to every case first
  std::vector<std::string> metrics;  ///< summary.json keys to tabulate; empty: all numeric
  int jobs = 1;                      ///< local child processes at once
  int threads_per_job = 1;           ///< OpenMP threads of each child run
};

/// Throws ConfigError at `key_value` unless `key` is an override key path: dotted keys, each
/// with optional list indices (the syntax apply_overrides parses; whether the scenario has
/// the key is the scenario's own check).
void check_override_key(const ConfigValue& key_value, const std::string& key);

/// Loads and checks a sweep file: unknown keys, empty or duplicate lists, duplicate variable
/// keys, a variable key also in `set`, malformed keys and missing scenario files (relative
/// to the sweep file's directory) are ConfigErrors naming the file, key, value and what is
/// allowed. `parallel.jobs` defaults to `default_jobs` (the caller's core count).
SweepConfig load_sweep_config(const std::string& path, int default_jobs);

}  // namespace furrow::scenarios
