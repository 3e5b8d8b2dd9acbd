// The diagnosis commands (diagnosis/, docs/diagnosis.md):
//   furrowsim diagnose --scenario S.yaml --recordings DIR_OR_FILES... [--budget RUNS]
//                      [--out DIR] [--jobs N] [--fit-on COND]... [--set k=v]...
//   furrowsim synthesize GEN.yaml --out DIR      (recordings from a concealed truth)
//   furrowsim diagnose-check --truth T.json --diagnosis D.json   (the blinded harness' score)
//   furrowsim features --scenario S.yaml --recordings DIR_OR_FILES... [--out F.json]
//                      (the features a diagnosis scores, per recording and per condition)
#pragma once

#include <CLI/CLI.hpp>

#include <memory>

namespace furrow::app {

struct DiagnoseOptionsCli;

class DiagnoseCommands {
 public:
  DiagnoseCommands(CLI::App* diagnose, CLI::App* synthesize, CLI::App* check, CLI::App* features,
                   std::shared_ptr<DiagnoseOptionsCli> opts)
      : diagnose_(diagnose),
        synthesize_(synthesize),
        check_(check),
        features_(features),
        opts_(std::move(opts)) {}
  [[nodiscard]] bool parsed() const {
    return diagnose_->parsed() || synthesize_->parsed() || check_->parsed() || features_->parsed();
  }
  /// Runs the parsed command; the exit code: 0 done (check: every criterion passed), 1 a run
  /// or criterion failed, 2 bad input.
  [[nodiscard]] int run() const;

 private:
  CLI::App* diagnose_;
  CLI::App* synthesize_;
  CLI::App* check_;
  CLI::App* features_;
  std::shared_ptr<DiagnoseOptionsCli> opts_;
};

DiagnoseCommands add_diagnose_commands(CLI::App& app);

}  // namespace furrow::app
