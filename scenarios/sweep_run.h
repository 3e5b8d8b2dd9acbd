// Running a sweep: enumerating its cases, running each as a `furrowsim run` child process in
// its own directory (at most `jobs` at once, or this rank's share under MPI), skipping the
// cases finished earlier, and merging the finished cases' summary.json files into one table
// (sweep.csv, sweep.json) and one SVG plot per (metric, variable). Layout and semantics:
// docs/sweeps.md. Nothing here knows of MPI: the caller passes its rank and the rank count.
#pragma once

#include "scenarios/sweep_config.h"

#include <cstddef>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace furrow::scenarios {

/// One case: a scenario file and one value of each variable.
struct SweepCase {
  std::size_t index = 0;                 ///< 0-based, in enumeration order
  std::size_t scenario = 0;              ///< index into SweepConfig::scenarios
  std::vector<std::size_t> value_index;  ///< per variable, index into its values
  std::vector<std::string> sets;  ///< the child's `--set` arguments: sweep set, then variables
};

/// Writes `text` to `p` through a temporary name (with this process's id) and a rename, so
/// that a reader never sees half a file; creates the parent directories. Throws
/// std::runtime_error naming the file it cannot write.
void write_text_atomic(const std::filesystem::path& p, const std::string& text);

/// Every case, in the documented order: scenarios outermost (file order), then the variables
/// in file order, the last varying fastest (nested loops). Count = scenarios × Π values.
/// With cfg.rows (a designed set), scenarios outermost, then the rows in order.
std::vector<SweepCase> enumerate_cases(const SweepConfig& cfg);

/// scenarios × Π values, or scenarios × rows (enumerate_cases(cfg).size() without building
/// them).
std::size_t case_count(const SweepConfig& cfg);

/// "0007": the case directory's name under OUT/cases/ (4 digits, more if count needs them).
std::string case_dir_name(std::size_t index, std::size_t count);

/// The case's identity as written to its case.json (index, scenario name and path, the
/// variables' values, the full --set list), pretty-printed JSON.
std::string case_record_json(const SweepConfig& cfg, const SweepCase& c);

enum class CaseStatus {
  missing,   ///< no summary.json (never ran, still running, or stopped before the end)
  finished,  ///< summary.json readable, case.json matches, and the run did not fail
  failed,    ///< the child run exited non-zero (run_info.json records how)
};
const char* to_string(CaseStatus s);

/// The status of case `c` in `out_dir`. Throws ConfigError (naming the sweep file, the case
/// directory and both identities) when the directory holds a case.json of another case.
CaseStatus case_status(const SweepConfig& cfg, const SweepCase& c,
                       const std::filesystem::path& out_dir);

struct SweepRunOptions {
  std::filesystem::path out_dir;  ///< OUT: cases/NNNN/ below it (unused with case_dirs)
  std::string executable;         ///< the furrowsim binary the children run
  int jobs = 1;                   ///< children at once
  int threads = 1;                ///< --threads (and OMP_NUM_THREADS) of each child
  bool force = false;             ///< rerun cases whose case.json mismatches, instead of error
  std::string prefix;             ///< put before each progress line, e.g. "[rank 1/2] "
  int rank = 0;                   ///< MPI rank running these cases (recorded in run_info.json)
  int ranks = 1;                  ///< MPI world size (1 when not under MPI)
  /// Per case index, the directory the case runs in instead of OUT/cases/NNNN: a store of
  /// runs shared by several sweeps (the diagnosis' phases, docs/diagnosis.md#runs-and-resuming).
  /// There a case is identified by its scenario and `--set` list, not by its index, so the
  /// same run made as another sweep's case counts as finished. Empty: OUT/cases/NNNN. The
  /// selected cases' directories must differ (std::invalid_argument otherwise).
  std::vector<std::filesystem::path> case_dirs;
  /// Keep a case whose last run stopped unstable (exit code kUnstableExitCode: the run's own
  /// diagnosis, the same for the same input, binary and thread count) as failed, without
  /// running it again, when that run was made by this very executable (same size and
  /// modification time: run_info.json's `executable_id`) with the same `threads`. A run
  /// killed, or failed otherwise, is retried as before. For stores of runs whose identity is
  /// their whole input (the diagnosis, the blinded generator); a sweep retries every failure.
  bool keep_unstable = false;
};

/// The exit code of `furrowsim run` for a simulation stopped unstable (InstabilityError).
inline constexpr int kUnstableExitCode = 3;

struct SweepRunResult {              // case indices, each list increasing
  std::vector<std::size_t> ran;      ///< cases run now and finished
  std::vector<std::size_t> skipped;  ///< finished earlier: not rerun
  std::vector<std::size_t> failed;   ///< failed (exit code, log in run_info.json): run now, or
                                     ///< kept from before (keep_unstable)
  std::vector<std::size_t> failed_earlier;  ///< of `failed`, those kept and not run now
};

/// Runs those of `which` (case indices) not finished yet (nor kept failed: keep_unstable),
/// `jobs` at a time, each as
/// `executable run SCENARIO --out OUT/cases/NNNN --threads T --quiet --set ...` with
/// stdout and stderr in OUT/cases/NNNN/log.txt. Checks every selected case directory first
/// (a mismatching case.json: ConfigError, or with `force` the directory is emptied and the
/// case rerun). A failed case is reported on `progress` with its exit code, log path and
/// the log's last lines; the others continue. Throws std::out_of_range for an index >= count.
SweepRunResult run_sweep_cases(const SweepConfig& cfg, const std::vector<std::size_t>& which,
                               const SweepRunOptions& opts, std::ostream& progress);

struct SweepMergeResult {
  std::size_t cases = 0;
  std::vector<std::size_t> finished, failed, missing;
  std::vector<std::string> metrics;  ///< the table's metric columns, in order
  std::vector<std::filesystem::path> plots;
};

/// Builds OUT/sweep.csv, OUT/sweep.json (one row per case: index, scenario, each variable,
/// status, each metric; empty / null where a case has no value) and OUT/plots/*.svg from
/// whatever cases are finished. Metrics: cfg.metrics, or every numeric leaf of the finished
/// summaries (nested objects flattened as "a.b"), in first-seen order. A listed metric found
/// in no finished summary: ConfigError naming the sweep file, metrics[i] and the keys present.
SweepMergeResult merge_sweep(const SweepConfig& cfg, const std::filesystem::path& out_dir);

}  // namespace furrow::scenarios
