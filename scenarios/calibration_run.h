// Running a calibration (calibration_config.h): the design's cases through the sweep
// machinery (resumable: finished cases are not rerun), the response read from each case's
// summary.json, the response surface fitted (doe/response_surface.h), optimised to the goal
// (doe/optimise.h), the test rerun at the optimum and its error reported. Layout of OUT:
// docs/calibration.md.
#pragma once

#include "doe/optimise.h"
#include "doe/response_surface.h"
#include "scenarios/calibration_config.h"

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>
#include <vector>

namespace furrow::scenarios {

struct CalibrationRunOptions {
  std::filesystem::path out_dir;  ///< OUT: design.tsv, cases/, verify/, calibration.json, …
  std::string executable;         ///< the furrowsim binary the cases run
  int jobs = 1;                   ///< cases at once
  int threads = 1;                ///< OpenMP threads per case
  bool force = false;             ///< rerun cases whose case.json no longer matches
};

struct CalibrationResult {
  std::size_t cases = 0;
  std::vector<std::size_t> failed;  ///< design cases that failed (then nothing is fitted)
  std::vector<double> responses;    ///< per case in run order, response units
  std::optional<doe::ResponseSurfaceFit> fit;
  std::optional<doe::OptimiseResult> optimum;
  /// The response the test gave when rerun at the optimum (verify; the mean of its
  /// replicates), response units.
  std::optional<double> verified;
  std::vector<double> verified_runs;  ///< each verification run's response
  double verified_sd = 0.0;           ///< their sample standard deviation (0 for one run)
  std::string verify_failure;         ///< why there is no verified value, if verification ran
  std::string report;                 ///< the readable report (also OUT/calibration.txt)
};

/// The response `key` ("a.b" for nested objects) of a summary.json, if it is a number.
std::optional<double> summary_number(const std::filesystem::path& summary_json,
                                     const std::string& key);

/// Runs (or resumes) the calibration. Writes OUT/design.tsv, OUT/cases/NNNN/…,
/// OUT/responses.tsv, OUT/fit.json, OUT/calibration.json, OUT/calibration.txt,
/// OUT/plots/parity.svg/.png and, with verify, OUT/verify/cases/0000/…. Throws ConfigError
/// if a case directory belongs to another calibration, std::runtime_error if a finished
/// case's summary lacks the response.
CalibrationResult run_calibration(const CalibrationConfig& cfg, const CalibrationRunOptions& opts,
                                  std::ostream& progress);

}  // namespace furrow::scenarios
