#include "app/calibrate_command.h"

#include "doe/design.h"
#include "doe/response_surface.h"
#include "scenarios/calibration_config.h"
#include "scenarios/calibration_run.h"
#include "scenarios/config_reader.h"

#include <algorithm>
#include <filesystem>
#include <iostream>
#include <string>
#include <thread>

namespace furrow::app {

namespace fs = std::filesystem;
using namespace furrow::scenarios;

struct CalibrateOptions {
  std::string file;
  std::string out_dir;
  int jobs = 0;     // 0: the file's parallel.jobs
  int threads = 0;  // 0: the file's parallel.threads_per_job
  bool force = false;
};

CalibrateCommand add_calibrate_command(CLI::App& app) {
  auto opts = std::make_shared<CalibrateOptions>();
  auto* sub = app.add_subcommand(
      "calibrate",
      "Calibrate a virtual test: run a design of experiments over chosen parameters "
      "(resumable), fit a response surface, optimise it to the measured target, rerun there");
  sub->add_option("calibration", opts->file, "Calibration YAML file (kind: calibration)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", opts->out_dir, "Output directory (default: out/<calibration name>)");
  sub->add_option("--jobs", opts->jobs, "Cases run at once (default: parallel.jobs)")
      ->check(CLI::Range(1, 1024));
  sub->add_option("--threads", opts->threads,
                  "OpenMP threads per case (default: parallel.threads_per_job)")
      ->check(CLI::Range(1, 1024));
  sub->add_flag("--force", opts->force,
                "Rerun cases whose case.json no longer matches the calibration file");
  return CalibrateCommand(sub, opts);
}

int CalibrateCommand::run() const {
  const CalibrateOptions& o = *opts_;
  try {
    const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
    const CalibrationConfig cfg = load_calibration_config(o.file, static_cast<int>(cores));
    CalibrationRunOptions ro;
    ro.out_dir = fs::absolute(o.out_dir.empty() ? fs::path("out") / fs::path(o.file).stem()
                                                : fs::path(o.out_dir));
    ro.executable = fs::read_symlink("/proc/self/exe").string();
    ro.jobs = o.jobs > 0 ? o.jobs : cfg.jobs;
    ro.threads = o.threads > 0 ? o.threads : cfg.threads_per_job;
    ro.force = o.force;
    const CalibrationResult r = run_calibration(cfg, ro, std::cout);
    std::cout << r.report << "  outputs in " << ro.out_dir.string()
              << " (design.tsv, responses.tsv, calibration.json/.txt, plots/, cases/, verify/)\n";
    if (!r.fit) return 1;
    if (cfg.verify && !r.verified) return 1;
    return 0;
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const doe::DesignError& e) {
    std::cerr << "error: " << o.file << ": design: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace furrow::app
