// `furrowsim sweep SWEEP.yaml [--out DIR] [--jobs N] [--threads T] [--case N | --merge |
// --list] [--force]`: runs a parameter sweep's cases as `furrowsim run` children (locally in
// parallel, or one share per rank under mpirun, or one case per Slurm array task) and merges
// their summaries into one table with plots. docs/sweeps.md.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>

namespace furrow::app {

struct SweepOptions;

/// The `sweep` subcommand, registered on an app; run() after parsing if parsed().
class SweepCommand {
 public:
  explicit SweepCommand(CLI::App* sub, std::shared_ptr<SweepOptions> opts)
      : sub_(sub), opts_(std::move(opts)) {}
  [[nodiscard]] bool parsed() const { return sub_->parsed(); }
  /// Runs the sweep; returns the process exit code (0 all done, 1 a case failed or is
  /// missing, 2 bad input) after printing any error.
  [[nodiscard]] int run() const;

 private:
  CLI::App* sub_;
  std::shared_ptr<SweepOptions> opts_;
};

SweepCommand add_sweep_command(CLI::App& app);

}  // namespace furrow::app
