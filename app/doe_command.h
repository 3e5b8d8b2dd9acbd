// `furrowsim doe design|fit|optimize|steepest …`: the design-of-experiments library (doe/)
// on the command line — generate a design table, fit a response surface with its ANOVA,
// optimise it toward a target or min/max, and follow the steepest-ascent path. docs/doe.md.
#pragma once

#include <CLI/CLI.hpp>

#include <memory>

namespace furrow::app {

struct DoeOptions;

/// The `doe` subcommand and its four subcommands, registered on an app; run() after
/// parsing if parsed().
class DoeCommand {
 public:
  DoeCommand(CLI::App* sub, std::shared_ptr<DoeOptions> opts) : sub_(sub), opts_(std::move(opts)) {}
  [[nodiscard]] bool parsed() const { return sub_->parsed(); }
  /// Runs the chosen subcommand; returns the exit code (0 done, 2 bad input — a missing
  /// column, a non-numeric cell, an unknown type, too few runs — with the error printed, 1
  /// anything else).
  [[nodiscard]] int run() const;

 private:
  CLI::App* sub_;
  std::shared_ptr<DoeOptions> opts_;
};

DoeCommand add_doe_command(CLI::App& app);

}  // namespace furrow::app
