#include "app/sweep_command.h"

#include "app/mpi_ranks.h"
#include "scenarios/config_reader.h"
#include "scenarios/sweep_config.h"
#include "scenarios/sweep_run.h"

#include <filesystem>
#include <iostream>
#include <limits>
#include <optional>
#include <string>
#include <thread>

namespace furrow::app {

namespace fs = std::filesystem;
using namespace furrow::scenarios;

struct SweepOptions {
  std::string sweep_file;
  std::string out_dir;
  int jobs = 0;     // 0: the file's parallel.jobs
  int threads = 0;  // 0: the file's parallel.threads_per_job
  long long case_index = -1;
  bool merge = false;
  bool list = false;
  bool force = false;
};

namespace {

std::string join_indices(const SweepConfig& cfg, const std::vector<std::size_t>& ids) {
  std::string s;
  const std::size_t n = case_count(cfg);
  for (std::size_t i : ids) s += (s.empty() ? "" : " ") + case_dir_name(i, n);
  return s;
}

// Prints the merge result; returns 0 when every case is finished, else 1.
int report_merge(const SweepConfig& cfg, const SweepMergeResult& m, const fs::path& out) {
  std::cout << "sweep: " << m.cases << " cases: " << m.finished.size() << " finished, "
            << m.failed.size() << " failed, " << m.missing.size() << " missing; table "
            << (out / "sweep.csv").string() << " and sweep.json, " << m.plots.size()
            << " plot(s) in " << (out / "plots").string() << "\n";
  if (!m.failed.empty())
    std::cout << "  failed (log.txt in each case dir): " << join_indices(cfg, m.failed) << "\n";
  if (!m.missing.empty())
    std::cout << "  missing (not run or not finished): " << join_indices(cfg, m.missing) << "\n";
  return m.failed.empty() && m.missing.empty() ? 0 : 1;
}

int run_sweep(const SweepOptions& o) {
  std::optional<MpiWorld> world;
  if (launched_by_mpi()) world.emplace();
  const bool ranked = world && world->size() > 1;
  if (ranked && (o.list || o.merge || o.case_index >= 0)) {
    if (world->rank() == 0)
      std::cerr << "error: --case, --merge and --list run in one process; got them under an "
                   "MPI launcher with "
                << world->size() << " ranks (expected: without mpirun, or -n 1)\n";
    return 2;
  }
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const SweepConfig cfg = load_sweep_config(o.sweep_file, static_cast<int>(cores));
  const std::vector<SweepCase> cases = enumerate_cases(cfg);
  const fs::path out = fs::absolute(
      o.out_dir.empty() ? fs::path("out") / fs::path(o.sweep_file).stem() : fs::path(o.out_dir));

  if (o.list) {
    std::cout << cases.size() << " cases (index scenario key=value ...):\n";
    for (const SweepCase& c : cases) {
      std::cout << case_dir_name(c.index, cases.size()) << " " << cfg.scenarios[c.scenario].name;
      for (std::size_t v = 0; v < cfg.variables.size(); ++v)
        std::cout << " " << cfg.variables[v].name << "="
                  << cfg.variables[v].values[c.value_index[v]];
      std::cout << "\n";
    }
    return 0;
  }
  if (o.merge) return report_merge(cfg, merge_sweep(cfg, out), out);

  SweepRunOptions ro;
  ro.out_dir = out;
  ro.executable = fs::read_symlink("/proc/self/exe").string();
  ro.jobs = o.jobs > 0 ? o.jobs : cfg.jobs;
  ro.threads = o.threads > 0 ? o.threads : cfg.threads_per_job;
  ro.force = o.force;

  if (o.case_index >= 0) {  // one case: a Slurm array task
    if (static_cast<std::size_t>(o.case_index) >= cases.size()) {
      std::cerr << "error: " << o.sweep_file << ": --case " << o.case_index
                << ": out of range; expected a case index in [0, " << cases.size() - 1
                << "] (the sweep has " << cases.size() << " cases)\n";
      return 2;
    }
    ro.jobs = 1;
    const auto r = run_sweep_cases(cfg, {static_cast<std::size_t>(o.case_index)}, ro, std::cout);
    return r.failed.empty() ? 0 : 1;
  }

  std::vector<std::size_t> all(cases.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = i;
  if (!ranked) {  // local: `jobs` children at once
    const auto r = run_sweep_cases(cfg, all, ro, std::cout);
    const int merged = report_merge(cfg, merge_sweep(cfg, out), out);
    return r.failed.empty() ? merged : 1;
  }

  // Under mpirun: rank r runs the cases i with i % size == r, one at a time; rank 0 writes
  // the table once every rank is done. Every collective below is reached by every rank,
  // whatever fails, so one rank's error cannot leave the others waiting forever.
  const MpiWorld& w = *world;
  ro.rank = w.rank();
  ro.ranks = w.size();
  ro.jobs = 1;
  ro.prefix = "[rank " + std::to_string(w.rank()) + "/" + std::to_string(w.size()) + "] ";
  // Every rank checks every case directory first: a changed sweep file stops all of them.
  int bad = 0;
  if (!o.force) {
    try {
      for (const SweepCase& c : cases) (void)case_status(cfg, c, out);
    } catch (const ConfigError& e) {
      if (w.rank() == 0) std::cerr << "error: " << e.what() << "\n";
      bad = 1;
    }
  }
  if (w.max(bad) != 0) return 2;
  std::vector<std::size_t> mine;
  for (std::size_t i = static_cast<std::size_t>(w.rank()); i < cases.size();
       i += static_cast<std::size_t>(w.size()))
    mine.push_back(i);
  int failed = 0;
  int error = 0;
  try {
    failed = static_cast<int>(run_sweep_cases(cfg, mine, ro, std::cout).failed.size());
  } catch (const std::exception& e) {
    std::cerr << ro.prefix << "error: " << e.what() << "\n";
    error = 1;
  }
  w.barrier();
  const int any_failed = w.sum(failed);
  const int any_error = w.max(error);
  int code = any_error != 0 ? 2 : (any_failed != 0 ? 1 : 0);
  if (w.rank() == 0 && any_error == 0) {
    const int merged = report_merge(cfg, merge_sweep(cfg, out), out);
    if (code == 0) code = merged;
  }
  return code;
}

}  // namespace

SweepCommand add_sweep_command(CLI::App& app) {
  auto opts = std::make_shared<SweepOptions>();
  auto* sub = app.add_subcommand(
      "sweep",
      "Run a parameter sweep: every case locally in parallel, or under mpirun, or one "
      "case (--case) per Slurm array task, then --merge");
  sub->add_option("sweep", opts->sweep_file, "Sweep YAML file (kind: sweep)")
      ->required()
      ->check(CLI::ExistingFile);
  sub->add_option("--out", opts->out_dir, "Output directory (default: out/<sweep name>)");
  sub->add_option("--jobs", opts->jobs, "Cases run at once (default: parallel.jobs)")
      ->check(CLI::Range(1, 1024));
  sub->add_option("--threads", opts->threads,
                  "OpenMP threads per case (default: parallel.threads_per_job)")
      ->check(CLI::Range(1, 1024));
  auto* one = sub->add_option("--case", opts->case_index, "Run only case N (0-based)")
                  ->check(CLI::NonNegativeNumber);
  auto* merge = sub->add_flag("--merge", opts->merge,
                              "Only build the table from the finished cases; list missing ones");
  auto* list = sub->add_flag("--list", opts->list, "Print the cases and exit");
  one->excludes(merge)->excludes(list);
  merge->excludes(list);
  sub->add_flag("--force", opts->force,
                "Rerun cases whose case.json no longer matches the sweep file");
  return SweepCommand(sub, opts);
}

int SweepCommand::run() const {
  try {
    return run_sweep(*opts_);
  } catch (const ConfigError& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    return 1;
  }
}

}  // namespace furrow::app
