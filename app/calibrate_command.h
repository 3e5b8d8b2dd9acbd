// `furrowsim calibrate CALIB.yaml [--out DIR] [--jobs N] [--threads T] [--force]`: a
// designed set of runs of one virtual test, fitted, optimised to the measured target and
// checked by a rerun at the optimum (scenarios/calibration_run.h, docs/calibration.md).
#pragma once

#include <CLI/CLI.hpp>

#include <memory>

namespace furrow::app {

struct CalibrateOptions;

class CalibrateCommand {
 public:
  CalibrateCommand(CLI::App* sub, std::shared_ptr<CalibrateOptions> opts)
      : sub_(sub), opts_(std::move(opts)) {}
  [[nodiscard]] bool parsed() const { return sub_->parsed(); }
  /// Runs the calibration; returns the exit code (0 done and verified, 1 a case or the
  /// verification failed, 2 bad input) after printing any error.
  [[nodiscard]] int run() const;

 private:
  CLI::App* sub_;
  std::shared_ptr<CalibrateOptions> opts_;
};

CalibrateCommand add_calibrate_command(CLI::App& app);

}  // namespace furrow::app
