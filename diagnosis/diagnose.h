// `furrowsim diagnose`: from recordings and the base furrow scenario to located mismatches,
// ranked candidate mechanisms, the leading one fitted with an interval, and the fit before
// and after on fitted and held-out conditions. Runs are `furrowsim run` child processes in
// phases (base, signatures, fit, final), each a sweep whose runs live in a store,
// OUT/runs/run-<hash of the run's identity>/: any diagnosis on the same base and store skips
// every run finished before (a resumed one, a bigger budget, other recordings). Writes
// OUT/diagnosis.json, OUT/report.md and OUT/plots/*.{svg,png}. docs/diagnosis.md.
#pragma once

#include "diagnosis/bed_seeds.h"
#include "diagnosis/evidence.h"
#include "diagnosis/features.h"
#include "diagnosis/mechanism.h"
#include "diagnosis/ranking.h"

#include <algorithm>
#include <cstdint>
#include <filesystem>
#include <iosfwd>
#include <string>
#include <vector>

namespace furrow::diagnosis {

struct DiagnoseOptions {
  std::filesystem::path scenario;                 ///< the base furrow scenario
  std::vector<std::filesystem::path> recordings;  ///< files or directories
  std::filesystem::path out_dir;
  /// The store of runs (default OUT/runs): each run in run-<hash of its identity>/, so
  /// diagnoses on the same base sharing one store reuse each other's identical runs.
  std::filesystem::path runs_dir;
  int budget = 0;  ///< runs allowed; 0: the default (2 seeds, 3 fit levels)
  /// Beds each fit level runs on (1 … the plan's seeds): the level's point averages them, and
  /// with two or more the fit's interval also covers the delete-one-bed jackknife's
  /// (widen_by_bed_jackknife). Costs fit levels × fitted conditions × this per attempt. 1: one
  /// run per level, the layout until 2026-12-25. Each level's run is taken less the base run
  /// on its own bed (bed_pairing.h), since the twenty-first look.
  int fit_beds = 1;
  /// The simulated beds: each condition its own (per_condition), or bed s in every condition
  /// on one seed (shared: the layout until 2026-12-25). diagnosis/bed_seeds.h.
  BedSharing beds = BedSharing::per_condition;
  int jobs = 1;            ///< runs at once
  int threads = 1;         ///< OpenMP threads per run
  std::string executable;  ///< the furrowsim binary the runs use
  bool force = false;      ///< rerun runs whose identity changed instead of refusing
  /// Conditions the parameter is fitted on; the others are held out. Empty: the first
  /// condition (in recording order).
  std::vector<std::string> fit_conditions;
  std::vector<std::string> set;         ///< `key=value` overrides of every run (e.g. fidelity)
  std::vector<std::string> mechanisms;  ///< registry ids to consider; empty: all
  /// `id=value`: that mechanism's probe θ instead of the registry's (set_probes).
  std::vector<std::string> probes;
  /// Probe levels per mechanism: 1, or 2 for a second probe halfway from the first to the end
  /// of the range (far_probe): the signature is then piecewise linear, and a mechanism that
  /// acts only past a threshold above the first probe can show in its signature (F × C × seeds
  /// more runs, F the mechanisms with a far probe: those whose probe is not at the range's end).
  int probe_levels = 1;
  /// The located residuals' threshold, the ranking's likelihood and margin, and the gates
  /// against chance (leave one out, the relabelling): diagnosis/evidence.h.
  NamingGates naming;
  /// Keep a name only if the reruns at its fitted value bring the held-out conditions closer
  /// by at least kHeldOutMinDrop (diagnosis/held_out_check.h); false: reported only.
  bool held_out_check = true;
  /// Leaders fitted at most: after a withdrawal by the held-out check, the ranking again
  /// without the withdrawn, and its leader fitted, up to this many in all (1 to the
  /// mechanisms). Each attempt's fit and final runs are in the budget (plan_budget).
  int attempts = 1;
  /// mm of travel before the steady region scored as the entry segment; 0: none; < 0: the
  /// default, min(60, half the travel from the start to the steady region).
  double entry_mm = -1.0;
  /// mm of tip travel where the scored steady region ends, inside the scenario's
  /// (travel.steady_start_mm, steady_end_mm]; < 0: the scenario's. For keeping the windows
  /// clear of the jams at the bin's end wall without rerunning anything (docs/diagnosis.md,
  /// the eighth look).
  double steady_end_mm = -1.0;
};

/// How a budget is spent: seeds per condition for the base (and final) runs, fit levels.
struct BudgetPlan {
  int seeds = 2;
  int fit_levels = 3;
  int fit_beds = 1;  ///< beds per fit level (DiagnoseOptions::fit_beds)
  int runs = 0;      ///< the plan's total, if every attempt fits a mechanism
  int minimum = 0;   ///< the smallest budget that can run at all
};
/// The most seeds (bed realisations) a budget buys: 16 since 2026-12-22 (8 before), for the
/// thirteenth look's twelve-bed harness (docs/diagnosis.md).
inline constexpr int kMaxSeeds = 16;
/// C conditions (Cf fitted), M mechanisms, F of them with a far probe (--probe-levels 2),
/// `fit_beds` runs per fit level and fitted condition (1 … the plan's seeds: the beds are the
/// base runs' first ones, so more than the seeds would run beds no base run measured;
/// std::invalid_argument, naming --fit-beds, otherwise). budget 0: seeds 2, levels 3. Otherwise the
/// largest plan within it: a third level, then seeds (max(2, fit_beds) at least, to
/// kMaxSeeds), then levels (to 5);
/// std::invalid_argument below the minimum (max(2, fit_beds) seeds, 2 levels), saying what it
/// is, or for
/// `attempts` (leaders that may be fitted, DiagnoseOptions::attempts: each a fit and its final
/// runs) outside 1 … M. Two seeds
/// at least: one bed cannot tell the diagnosis how much another bed differs, and without that
/// every mismatch looks significant (with one, the blinded null case named a mechanism).
BudgetPlan plan_budget(int budget, int conditions, int fitted, int mechanisms, int far_probes = 0,
                       int attempts = 1, int fit_beds = 1);

/// A signature run that failed: its condition, its bed's seed (bin.seed) and where its log is.
struct FailedRun {
  std::string condition;
  std::uint64_t seed = 0;
  std::string log;
};

/// Whether a mechanism whose probe runs partly failed is still ranked.
struct SignatureCoverage {
  bool ranked = true;
  std::string note;  ///< "" when every run ran; else which failed and what was done
};

/// The beds a condition must keep for a mechanism to be ranked: min(seeds, 3), i.e.
/// kMinBedsToLeaveOut. Its signature averages the beds whose probe ran (average_signatures);
/// with three, every leave-one-out subset keeps the two that measure the beds' scatter.
/// Fewer would drop the condition's features, which the ranking reads as unmoved: a claim no
/// run made.
inline int min_signature_beds(int seeds) { return std::min(seeds, kMinBedsToLeaveOut); }

/// Checks a mechanism's failed signature runs (`failed`, any order) against the `conditions`
/// run on `seeds` beds each: ranked when every condition keeps min_signature_beds(seeds), and
/// the note says which runs failed and what the signature averages, or why it is not ranked.
/// `far_level`: the runs are the far probe's (--probe-levels 2), and `ranked` false means
/// that level is left out (the signature linear through the near probe), as the note says.
SignatureCoverage signature_coverage(const std::string& mechanism,
                                     const std::vector<std::string>& conditions, int seeds,
                                     const std::vector<FailedRun>& failed, bool far_level = false);

struct DiagnosisResult {
  bool supported = false;
  std::string leading;  ///< mechanism id, or "" (none supported)
  std::string verdict;
  std::string summary;  ///< a few lines for the terminal
  std::filesystem::path json_path, report_path;
};

/// The features' settings for a diagnosis of `base` (its resolved scenario) with `opts`: the
/// steady region (mm of tip travel) and entry segment from the scenario, moved by
/// opts.steady_end_mm and opts.entry_mm. invalid_argument, naming the option, its value and
/// the allowed range, for a steady end outside the scenario's steady region.
FeatureSettings feature_settings(const scenarios::FurrowConfig& base, const DiagnoseOptions& opts);

DiagnosisResult run_diagnosis(const DiagnoseOptions& opts, std::ostream& progress);

}  // namespace furrow::diagnosis
