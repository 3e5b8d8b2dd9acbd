#include "app/diagnose_command.h"

#include "diagnosis/diagnose.h"
#include "diagnosis/features_document.h"
#include "diagnosis/held_out_check.h"
#include "diagnosis/number_text.h"
#include "diagnosis/synthetic.h"
#include "furrow_version.h"
#include "io/recording.h"
#include "scenarios/config_reader.h"
#include "scenarios/furrow_config.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <thread>

namespace furrow::app {

namespace fs = std::filesystem;

struct DiagnoseOptionsCli {
  std::string scenario;
  std::vector<std::string> recordings;
  std::string out_dir;
  std::string runs_dir;
  int budget = 0;
  int jobs = 0;
  int threads = 1;
  bool force = false;
  bool no_leave_one_out = false;
  bool no_held_out_check = false;
  int attempts = 1;
  int fit_beds = 1;
  std::string beds = "per_condition";
  double max_permutation_p = diagnosis::NamingGates{}.max_permutation_p;
  double entry_mm = -1.0;
  double steady_end_mm = -1.0;
  std::vector<std::string> fit_on, set, mechanisms, probes;
  int probe_levels = 1;
  bool correlated_noise = false;
  double threshold = diagnosis::NamingGates{}.threshold_sigma;  // the library's defaults, once
  double min_delta_bic = diagnosis::RankSettings{}.min_delta_bic;
  // synthesize
  std::string generator;
  // check
  std::string truth, diagnosis;
};

DiagnoseCommands add_diagnose_commands(CLI::App& app) {
  auto o = std::make_shared<DiagnoseOptionsCli>();
  auto* d = app.add_subcommand(
      "diagnose",
      "Compare recordings with the simulation of the same conditions: locate the mismatch, "
      "rank candidate missing mechanisms, fit the leading one, report before/after");
  d->add_option("--scenario", o->scenario, "The base furrow scenario (kind: furrow)")
      ->required()
      ->check(CLI::ExistingFile);
  d->add_option("--recordings", o->recordings,
                "Recording files (.csv, .h5) or directories of them (docs/recordings.md)")
      ->required();
  d->add_option("--budget", o->budget,
                "Runs allowed (0: 2 seeds per condition and 3 fit levels); more seeds and fit "
                "levels buy confidence")
      ->check(CLI::Range(0, 100000));
  d->add_option("--fit-beds", o->fit_beds,
                "Beds each fit level runs on, 1 to the plan's seeds (default 1; each run is "
                "taken less the base run on its own bed): more average the levels' remaining "
                "noise, and with 2 or more the interval also covers what "
                "leaving each bed out moves the fit by (a jackknife; fit levels × fitted "
                "conditions × this runs per attempt, in the budget)")
      ->check(CLI::Range(1, diagnosis::kMaxSeeds));
  d->add_option("--out", o->out_dir, "Output directory (default: out/diagnosis)");
  d->add_option("--runs", o->runs_dir,
                "Where the runs go (default OUT/runs); diagnoses on one base scenario may share "
                "it and reuse each other's identical runs");
  d->add_option("--jobs", o->jobs, "Runs at once (default: the core count)")
      ->check(CLI::Range(1, 1024));
  d->add_option("--threads", o->threads, "OpenMP threads per run")->check(CLI::Range(1, 1024));
  d->add_option("--fit-on", o->fit_on,
                "Condition(s) to fit on; the others are held out (default: the first)");
  d->add_option("--set", o->set, "key=value override of every run (e.g. bin.particle_scale=5)");
  d->add_option("--mechanisms", o->mechanisms, "Registry ids to consider (default: all)");
  d->add_option("--probe", o->probes,
                "id=value: probe that mechanism at this value (its parameter's unit) instead of "
                "the registry's, e.g. clay_steel_adhesion=14");
  d->add_option(
       "--probe-levels", o->probe_levels,
       "Probe levels per mechanism: 1, or 2 for a far probe halfway from the probe to "
       "the range's end (piecewise-linear signatures; a far run per mechanism, condition and seed "
       "more runs)")
      ->check(CLI::Range(1, 2));
  d->add_option(
       "--beds", o->beds,
       "The simulated beds: per_condition (each condition its own seeds, as a field "
       "trial's passes run over other ground in each condition; two conditions' features are "
       "then independent by design, and the bed-to-bed correlation is estimated within each "
       "condition only) or shared (bed s of "
       "every condition on one seed: the same grains, settled under each slope; the "
       "layout until 2026-12-25; for recordings whose passes ran over the same ground in every "
       "condition)")
      ->check(CLI::IsMember({"per_condition", "shared"}));
  d->add_flag("--correlated-noise", o->correlated_noise,
              "Rank with the features' bed-to-bed correlation, estimated from the recorded "
              "passes and the simulated beds (default: the features independent)");
  d->add_option("--threshold-sigma", o->threshold, "|z| reported as significant")
      ->check(CLI::Range(1.0, 100.0));
  d->add_option("--min-delta-bic", o->min_delta_bic,
                "BIC margin over 'nothing missing' needed to name a mechanism")
      ->check(CLI::Range(0.0, 1000.0));
  d->add_flag("--no-leave-one-out", o->no_leave_one_out,
              "Name the leading mechanism even if leaving one recorded pass or simulated bed "
              "out puts another first (the check is still reported)");
  d->add_flag("--no-held-out-check", o->no_held_out_check,
              "Name the leading mechanism even if the reruns at its fitted value bring the "
              "held-out conditions no closer by at least " +
                  diagnosis::num(diagnosis::kHeldOutMinDrop) +
                  " in their mismatch (Σ z², or zᵀC⁻¹z with --correlated-noise; the check is "
                  "still reported)");
  d->add_option("--attempts", o->attempts,
                "Leaders fitted at most, 1 to the number of mechanisms: after one is withdrawn "
                "by the held-out check, rank again without it and fit the next (each attempt's "
                "fit and final runs are in the budget)")
      ->check(CLI::Range(1, 100));
  d->add_option("--max-permutation-p", o->max_permutation_p,
                "Name a mechanism only if relabelling the recorded passes and simulated beds "
                "matches its ΔBIC in at most this share of the splits (1: report only)")
      ->check(CLI::Range(1e-6, 1.0));
  d->add_option("--entry-mm", o->entry_mm,
                "mm of travel before the steady region scored as the entry segment (0: no entry "
                "segment; default: min(60, half the travel before the steady region))")
      ->check(CLI::Range(0.0, 1000.0));
  d->add_option("--steady-end-mm", o->steady_end_mm,
                "mm of tip travel where the scored steady region ends: after the scenario's "
                "travel.steady_start_mm, at or before its steady_end_mm (default: the "
                "scenario's)")
      ->check(CLI::Range(0.0, 1e5));
  d->add_flag("--force", o->force, "Rerun runs whose identity changed instead of refusing");

  auto* s =
      app.add_subcommand("synthesize",
                         "Make recordings from a truth model with a concealed effect, noise and "
                         "nuisances (the blinded harness' generator)");
  s->add_option("generator", o->generator, "Generator YAML (kind: synthetic_recordings)")
      ->required()
      ->check(CLI::ExistingFile);
  s->add_option("--out", o->out_dir, "Output directory (recordings/, truth.json)")->required();
  s->add_option("--jobs", o->jobs, "Runs at once")->check(CLI::Range(1, 1024));

  auto* c = app.add_subcommand("diagnose-check",
                               "Score a diagnosis against the truth of synthesized recordings");
  c->add_option("--truth", o->truth, "truth.json from synthesize")
      ->required()
      ->check(CLI::ExistingFile);
  c->add_option("--diagnosis", o->diagnosis, "diagnosis.json from diagnose")
      ->required()
      ->check(CLI::ExistingFile);

  auto* f = app.add_subcommand(
      "features",
      "Print the features a diagnosis scores recordings by (per recording and per condition), "
      "as JSON");
  f->add_option("--scenario", o->scenario,
                "The base furrow scenario whose steady region the features use (kind: furrow)")
      ->required()
      ->check(CLI::ExistingFile);
  f->add_option("--recordings", o->recordings,
                "Recording files (.csv, .h5) or directories of them (docs/recordings.md)")
      ->required();
  f->add_option("--set", o->set, "key=value override of the scenario");
  f->add_option("--entry-mm", o->entry_mm, "As diagnose's --entry-mm")
      ->check(CLI::Range(0.0, 1000.0));
  f->add_option("--steady-end-mm", o->steady_end_mm, "As diagnose's --steady-end-mm")
      ->check(CLI::Range(0.0, 1e5));
  f->add_option("--out", o->out_dir, "JSON file to write (default: standard output)");
  return DiagnoseCommands(d, s, c, f, o);
}

int DiagnoseCommands::run() const {
  const DiagnoseOptionsCli& o = *opts_;
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  try {
    if (diagnose_->parsed()) {
      diagnosis::DiagnoseOptions d;
      d.scenario = o.scenario;
      for (const std::string& r : o.recordings) d.recordings.emplace_back(r);
      d.out_dir = fs::absolute(o.out_dir.empty() ? fs::path("out/diagnosis") : fs::path(o.out_dir));
      if (!o.runs_dir.empty()) d.runs_dir = fs::absolute(o.runs_dir);
      d.budget = o.budget;
      d.fit_beds = o.fit_beds;
      d.jobs = o.jobs > 0 ? o.jobs : cores;
      d.threads = o.threads;
      d.executable = fs::read_symlink("/proc/self/exe").string();
      d.force = o.force;
      d.fit_conditions = o.fit_on;
      d.set = o.set;
      d.mechanisms = o.mechanisms;
      d.probes = o.probes;
      d.probe_levels = o.probe_levels;
      d.naming.threshold_sigma = o.threshold;
      d.naming.rank.min_delta_bic = o.min_delta_bic;
      d.naming.rank.correlated = o.correlated_noise;
      d.naming.leave_one_out = !o.no_leave_one_out;
      d.held_out_check = !o.no_held_out_check;
      d.attempts = o.attempts;
      d.beds =
          o.beds == "shared" ? diagnosis::BedSharing::shared : diagnosis::BedSharing::per_condition;
      d.naming.max_permutation_p = o.max_permutation_p;
      d.entry_mm = o.entry_mm;
      d.steady_end_mm = o.steady_end_mm;
      const diagnosis::DiagnosisResult r = diagnosis::run_diagnosis(d, std::cout);
      std::cout << r.summary << "  report: " << r.report_path.string()
                << "\n  json: " << r.json_path.string() << "\n";
      return 0;
    }
    if (synthesize_->parsed()) {
      const diagnosis::SyntheticConfig cfg = diagnosis::load_synthetic_config(o.generator, cores);
      diagnosis::SyntheticConfig c2 = cfg;
      if (o.jobs > 0) c2.jobs = o.jobs;
      diagnosis::generate_recordings(c2, fs::absolute(o.out_dir),
                                     fs::read_symlink("/proc/self/exe").string(), std::cout);
      return 0;
    }
    if (features_->parsed()) {
      diagnosis::DiagnoseOptions d;
      d.scenario = o.scenario;
      d.entry_mm = o.entry_mm;
      d.steady_end_mm = o.steady_end_mm;
      std::vector<fs::path> paths(o.recordings.begin(), o.recordings.end());
      const std::vector<io::Recording> recs = io::load_recordings(paths);
      const scenarios::FurrowConfig base = scenarios::load_furrow_config(o.scenario, o.set);
      nlohmann::ordered_json doc;
      doc["furrowsim_version"] = std::string(kVersionText);
      doc["scenario"] = fs::absolute(o.scenario).lexically_normal().string();
      doc["set"] = o.set;
      doc.update(diagnosis::features_document(recs, diagnosis::feature_settings(base, d)));
      if (o.out_dir.empty()) {
        std::cout << doc.dump(1) << "\n";
      } else {
        std::ofstream out(o.out_dir);
        if (!(out << doc.dump(1) << "\n"))  // a path the user gave: bad input, exit 2
          throw std::invalid_argument("--out " + o.out_dir + ": cannot be written (" +
                                      std::strerror(errno) + ")");
      }
      return 0;
    }
    const diagnosis::CheckOutcome c = diagnosis::check_diagnosis(o.truth, o.diagnosis);
    std::cout << c.text << (c.passed ? "harness case passed\n" : "harness case FAILED\n");
    return c.passed ? 0 : 1;
  } catch (const std::exception& e) {
    std::cerr << "error: " << e.what() << "\n";
    // Bad input (a scenario key, a recording, an option) is 2; a run that failed is 1.
    const bool input = dynamic_cast<const scenarios::ConfigError*>(&e) != nullptr ||
                       dynamic_cast<const io::RecordingError*>(&e) != nullptr ||
                       dynamic_cast<const std::invalid_argument*>(&e) != nullptr;
    return input ? 2 : 1;
  }
}

}  // namespace furrow::app
