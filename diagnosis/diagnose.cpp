#include "diagnosis/diagnose.h"

#include "diagnosis/attempts.h"
#include "diagnosis/bed_pairing.h"
#include "diagnosis/features_document.h"
#include "diagnosis/held_out_check.h"
#include "diagnosis/number_text.h"
#include "diagnosis/run_store.h"

#include "furrow_version.h"
#include "io/plot_files.h"
#include "scenarios/calibration_config.h"
#include "scenarios/config_reader.h"
#include "scenarios/furrow_config.h"
#include "scenarios/sweep_run.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <optional>
#include <ostream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace furrow::diagnosis {

namespace fs = std::filesystem;
using nlohmann::ordered_json;

namespace {

// --attempts: 1 (the first leader only) to the candidates.
void check_attempts(int attempts, int M) {
  if (attempts < 1 || attempts > std::max(M, 1))
    throw std::invalid_argument("--attempts " + std::to_string(attempts) +
                                ": allowed 1 (the first leader only) to " +
                                std::to_string(std::max(M, 1)) + " (the candidates)");
}

}  // namespace

BudgetPlan plan_budget(int budget, int C, int Cf, int M, int F, int attempts, int fit_beds) {
  check_attempts(attempts, M);
  if (fit_beds < 1 || fit_beds > kMaxSeeds)
    throw std::invalid_argument("--fit-beds " + std::to_string(fit_beds) + ": allowed 1 to " +
                                std::to_string(kMaxSeeds) + " (and at most the plan's seeds)");
  // Base runs, then per attempt a fit and its final runs, and the signatures.
  auto cost = [&](int seeds, int levels) {
    return (1 + attempts) * seeds * C + (M + F) * C * seeds + attempts * levels * Cf * fit_beds;
  };
  // The fit beds are the base runs' first beds: a budget buys at least as many seeds.
  const int s0 = std::max(2, fit_beds);
  const std::string fit_beds_text =
      fit_beds > 1 ? " × " + std::to_string(fit_beds) + " fit beds" : std::string();
  BudgetPlan p;
  p.fit_beds = fit_beds;
  p.minimum = cost(s0, 2);
  if (budget == 0) {
    p.seeds = 2;
    p.fit_levels = 3;
    if (fit_beds > p.seeds)
      throw std::invalid_argument(
          "--fit-beds " + std::to_string(fit_beds) +
          ": more than the default plan's 2 seeds "
          "(the fit levels run on the base runs' first beds); allowed: 1 or 2, or a --budget of "
          "at least " +
          std::to_string(p.minimum) + " runs");
  } else {
    if (budget < p.minimum)
      throw std::invalid_argument(
          "--budget " + std::to_string(budget) + " is below the minimum " +
          std::to_string(p.minimum) + " runs: " + std::to_string(s0 * C) + " base (" +
          std::to_string(s0) + " seeds) + " + std::to_string(s0 * (M + F) * C) + " signature (" +
          std::to_string(M) + " mechanisms" +
          (F > 0 ? " + " + std::to_string(F) + " far probes" : std::string()) + " × " +
          std::to_string(C) + " conditions × " + std::to_string(s0) + " seeds) + 2 fit (× " +
          std::to_string(Cf) + " fitted conditions" + fit_beds_text + ") + " +
          std::to_string(s0 * C) + " final runs" +
          (attempts > 1 ? ", the fit and final runs × " + std::to_string(attempts) + " attempts"
                        : std::string()) +
          "; allowed: >= the minimum, or fewer mechanisms (--mechanisms)" +
          (fit_beds > 1 ? std::string(" or fit beds (--fit-beds)") : std::string()));
    // A third level first (a quadratic through two points and the base has no misfit to
    // measure), then beds: at the harness' fidelity the passes scatter between beds by as much
    // as a mechanism moves them (docs/diagnosis.md#signal-and-bed-noise), so beds are what
    // buy confidence; then the remaining levels.
    p.seeds = s0;
    p.fit_levels = 2;
    if (cost(p.seeds, 3) <= budget) p.fit_levels = 3;
    while (p.seeds < kMaxSeeds && cost(p.seeds + 1, p.fit_levels) <= budget) ++p.seeds;
    while (p.fit_levels < 5 && cost(p.seeds, p.fit_levels + 1) <= budget) ++p.fit_levels;
  }
  p.runs = cost(p.seeds, p.fit_levels);
  return p;
}

namespace {

// One run of a phase: a condition, a bed, and at most one mechanism away from its base.
struct RunSpec {
  std::string condition;
  int bed = 0;             ///< 0-based, below the plan's seeds
  std::uint64_t seed = 1;  ///< the bed's seed: bed_seed(scenario seed, --beds, rank, bed)
  int mechanism = -1;      ///< index into the registry, -1: the base model
  double theta = 0.0;
  bool far = false;  ///< a signature run at the far probe (--probe-levels 2)
};

struct ConditionInfo {
  std::string name;
  io::RecordingConditions cond;
};

// The sweep of one phase: every run sets the same keys (conditions, seed, every
// mechanism's settings at base or at its θ), so they differ only in values.
scenarios::SweepConfig phase_sweep(const DiagnoseOptions& o, const std::vector<RunSpec>& runs,
                                   const std::vector<Mechanism>& mech,
                                   const std::map<std::string, ConditionInfo>& conds,
                                   std::size_t materials_base) {
  scenarios::SweepConfig s;
  s.source_path = o.scenario.string();
  s.scenarios.push_back({"base", fs::absolute(o.scenario).lexically_normal().string()});
  s.set = o.set;
  // The runs only feed statistics: no particle snapshots, plots or checkpoints.
  for (const char* k : {"output.hdf5=false", "output.vtk=false", "output.plots=false",
                        "checkpoint.interval_s=0", "checkpoint.wall_interval_s=0"})
    s.set.emplace_back(k);
  s.jobs = o.jobs;
  s.threads_per_job = o.threads;
  std::vector<std::vector<std::string>> texts;  // per run, per variable
  std::vector<std::string> keys;
  std::vector<bool> material;
  for (const RunSpec& r : runs) {
    const io::RecordingConditions& c = conds.at(r.condition).cond;
    std::vector<std::pair<std::string, std::string>> kv = {
        {"slope_deg", scenarios::value_text(c.slope_deg)},
        {"towing.speed_kmh", scenarios::value_text(c.speed_kmh)},
        {"planter.spring_precompression_mm", scenarios::value_text(c.spring_precompression_mm)},
        {"seed", std::to_string(r.seed)}};
    std::vector<std::string> scen, mat;
    for (std::size_t m = 0; m < mech.size(); ++m)
      mechanism_settings(mech[m], static_cast<int>(m) == r.mechanism ? r.theta : mech[m].base, scen,
                         mat);
    for (const std::string& e : scen) {
      const auto eq = e.find('=');
      kv.emplace_back(e.substr(0, eq), e.substr(eq + 1));
    }
    std::vector<std::string> row;
    if (keys.empty()) {
      for (const auto& [k, v] : kv) {
        keys.push_back(k);
        material.push_back(false);
      }
      for (std::size_t j = 0; j < mat.size(); ++j) {
        keys.push_back("materials_set[" + std::to_string(materials_base + j) + "]");
        material.push_back(true);
      }
    }
    for (const auto& [k, v] : kv) row.push_back(v);
    for (const std::string& e : mat) row.push_back("'" + e + "'");
    texts.push_back(std::move(row));
  }
  s.variables.resize(keys.size());
  for (std::size_t v = 0; v < keys.size(); ++v) {
    s.variables[v].key = keys[v];
    s.variables[v].name = keys[v];
  }
  for (const auto& row : texts) {
    std::vector<std::size_t> idx(keys.size());
    for (std::size_t v = 0; v < keys.size(); ++v) {
      auto& var = s.variables[v];
      auto it = std::find(var.set_values.begin(), var.set_values.end(), row[v]);
      if (it == var.set_values.end()) {
        var.set_values.push_back(row[v]);
        var.values.push_back(row[v]);
        it = var.set_values.end() - 1;
      }
      idx[v] = static_cast<std::size_t>(it - var.set_values.begin());
    }
    s.rows.push_back(std::move(idx));
  }
  return s;
}

struct PhaseResult {
  std::vector<fs::path> dirs;            ///< per run; empty path when the run failed
  std::vector<fs::path> logs;            ///< per run, its log (kept for a failed run too)
  int ran = 0, skipped = 0, failed = 0;  ///< distinct runs
};

// Each run lives in RUNS/run-<hash>/, the hash of its own identity: the base scenario's path
// and resolved configuration (`base_config`) and the run's whole `--set` list (the
// diagnosis' overrides, its condition, seed and every mechanism's setting). So any phase of
// any diagnosis on the same base reuses a run made before, whatever plan it was part of (a
// bigger budget reruns none of a smaller one's runs), and an edited scenario file, or a
// changed value, gives new runs. Identical runs within a phase run once.
PhaseResult run_phase(const std::string& name, const DiagnoseOptions& o,
                      const std::vector<RunSpec>& runs, const std::vector<Mechanism>& mech,
                      const std::map<std::string, ConditionInfo>& conds, std::size_t mbase,
                      const std::string& base_config, std::ostream& progress) {
  PhaseResult out;
  if (runs.empty()) return out;
  const scenarios::SweepConfig sweep = phase_sweep(o, runs, mech, conds, mbase);
  const std::vector<scenarios::SweepCase> cases = scenarios::enumerate_cases(sweep);
  const fs::path store = o.runs_dir.empty() ? o.out_dir / "runs" : o.runs_dir;
  scenarios::SweepRunOptions so;  // no out_dir: every run has its directory in case_dirs
  so.executable = o.executable;
  so.jobs = o.jobs;
  so.threads = o.threads;
  so.force = o.force;
  so.prefix = "[" + name + "] ";
  // A run's identity is its whole input: one that stopped unstable stops again (bed 25's
  // linkage-friction probe did, 15 s per diagnosis, until 2026-12-25), unless the binary or
  // its thread count changed.
  so.keep_unstable = true;
  std::map<fs::path, std::size_t> first;  // directory -> the first run that has it
  std::vector<std::size_t> which, same(runs.size());
  for (const scenarios::SweepCase& c : cases) {
    so.case_dirs.push_back(store_run_dir(store, sweep.scenarios.front().path, base_config, c.sets));
    const auto [it, fresh] = first.emplace(so.case_dirs.back(), c.index);
    if (fresh) which.push_back(c.index);
    same[c.index] = it->second;
  }
  const scenarios::SweepRunResult r = scenarios::run_sweep_cases(sweep, which, so, progress);
  out.ran = static_cast<int>(r.ran.size());
  out.skipped = static_cast<int>(r.skipped.size());
  out.failed = static_cast<int>(r.failed.size());
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const bool failed = std::find(r.failed.begin(), r.failed.end(), same[k]) != r.failed.end();
    out.dirs.push_back(failed ? fs::path() : so.case_dirs[k]);
    out.logs.push_back(so.case_dirs[k] / "log.txt");
  }
  return out;
}

// Each run's recordings, read from its directory once: the base and probe runs are combined
// both over every seed and per seed.
class RunReader {
 public:
  const RunRecordings& read(const fs::path& dir, const std::string& condition) {
    auto it = cache_.find({dir, condition});
    if (it == cache_.end())
      it = cache_.emplace(std::pair{dir, condition}, run_recordings(dir, condition)).first;
    return it->second;
  }

 private:
  std::map<std::pair<fs::path, std::string>, RunRecordings> cache_;
};

// Features of the runs at `idx` (one condition each), repeats of a condition combined.
FeatureSet run_features(RunReader& reader, const std::vector<fs::path>& dirs,
                        const std::vector<RunSpec>& runs, const std::vector<std::size_t>& idx,
                        const FeatureSettings& fs_) {
  std::vector<io::Recording> recs;
  for (std::size_t k : idx) {
    if (dirs.at(k).empty()) continue;
    const RunRecordings& rr = reader.read(dirs[k], runs[k].condition);
    recs.push_back(rr.furrow);
    recs.back().conditions.repeat = static_cast<int>(recs.size());
    for (const io::Recording& p : rr.profile) recs.push_back(p);
  }
  if (recs.empty()) return {};
  return combine_recordings(recs, fs_);
}

ordered_json residuals_json(const std::vector<Residual>& res) {
  ordered_json a = ordered_json::array();
  for (const Residual& r : res)
    a.push_back({{"feature", r.name},
                 {"condition", r.condition},
                 {"channel", r.channel},
                 {"segment", r.segment},
                 {"unit", r.unit},
                 {"recorded", r.recorded},
                 {"recorded_se", r.se_recorded},
                 {"simulated", r.simulated},
                 {"simulated_se", r.se_simulated},
                 {"z", r.z()},
                 {"scored", r.scored}});
  return a;
}

// The correlation's summary (its matrix is not written: some forty features squared).
ordered_json correlation_json(const FeatureCorrelation& c) {
  return {{"features", c.names.size()},
          {"realisations", c.realisations},
          {"degrees_of_freedom", c.degrees_of_freedom},
          {"shrinkage", c.shrinkage},
          {"first_mode_share", c.first_mode_share},
          // true: conditions independent by design (--beds per_condition), not estimated
          {"block_diagonal", c.block_diagonal}};
}

ordered_json errors_json(const std::vector<ChannelError>& e) {
  ordered_json a = ordered_json::array();
  for (const ChannelError& x : e)
    a.push_back({{"condition", x.condition},
                 {"channel", x.channel},
                 {"unit", x.unit},
                 {"rms_z", x.rms_z},
                 {"steady_mean_error", std::isfinite(x.steady_error) ? ordered_json(x.steady_error)
                                                                     : ordered_json(nullptr)},
                 {"features", x.n}});
  return a;
}

// Depth along travel of the recorded (first repeat), base and fitted runs, per condition.
void depth_plot(RunReader& reader, const std::string& cond, const std::vector<io::Recording>& recs,
                const fs::path& base_run, const fs::path& fitted_run, const fs::path& stem) {
  io::SvgPlot plot;
  plot.title = "Depth along travel, " + cond;
  plot.x_label = "tip travel (mm)";
  io::SvgPanel depth{"depth (mm)", {}}, draft{"draft (N)", {}};
  for (const io::Recording& r : recs)
    if (r.kind == "furrow" && r.conditions.condition == cond && r.find("travel_mm")) {
      io::SvgSeries s{"recorded (" + r.id + ")", r.column("depth_mm"), "#000000",
                      r.column("travel_mm")};
      depth.series.push_back(s);
      if (r.find("draft_N"))
        draft.series.push_back({"recorded", r.column("draft_N"), "#000000", r.column("travel_mm")});
      break;
    }
  auto add = [&](const fs::path& dir, const std::string& label, const std::string& color) {
    if (dir.empty()) return;
    const RunRecordings& rr = reader.read(dir, cond);
    depth.series.push_back(
        {label, rr.furrow.column("depth_mm"), color, rr.furrow.column("travel_mm")});
    draft.series.push_back(
        {label, rr.furrow.column("draft_N"), color, rr.furrow.column("travel_mm")});
  };
  add(base_run, "base model", "#1f77b4");
  add(fitted_run, "fitted model", "#d62728");
  if (depth.series.empty()) return;
  plot.panels = {depth, draft};
  io::write_plot(plot, stem);
}

}  // namespace

FeatureSettings feature_settings(const scenarios::FurrowConfig& base, const DiagnoseOptions& o) {
  FeatureSettings f;
  f.steady_start_mm = base.steady_start * 1e3;
  f.steady_end_mm = base.steady_end * 1e3;
  if (!(o.steady_end_mm < 0.0)) {  // NaN too: refused below, not silently ignored
    if (!(o.steady_end_mm > f.steady_start_mm && o.steady_end_mm <= f.steady_end_mm))
      throw std::invalid_argument(
          "--steady-end-mm " + scenarios::value_text(o.steady_end_mm) + ": must lie in (" +
          scenarios::value_text(f.steady_start_mm) + ", " + scenarios::value_text(f.steady_end_mm) +
          "] mm, inside the base scenario's travel.steady_start_mm and steady_end_mm (" +
          o.scenario.string() + " with any --set): the runs go no further");
    f.steady_end_mm = o.steady_end_mm;
  }
  f.entry_mm = o.entry_mm >= 0.0 ? o.entry_mm
                                 : std::min(60.0, 0.5 * (base.steady_start - base.start_x) * 1e3);
  return f;
}

SignatureCoverage signature_coverage(const std::string& mechanism,
                                     const std::vector<std::string>& conditions, int seeds,
                                     const std::vector<FailedRun>& failed, bool far_level) {
  SignatureCoverage c;
  if (failed.empty()) return c;
  std::map<std::string, std::set<std::uint64_t>> lost;  // condition: seeds whose probe failed
  for (const FailedRun& f : failed) lost[f.condition].insert(f.seed);
  std::ostringstream n;
  const std::size_t total = conditions.size() * static_cast<std::size_t>(seeds);
  n << mechanism << ": " << failed.size() << " of its " << total
    << (far_level ? " far-probe" : " signature") << " runs failed (";
  for (std::size_t k = 0; k < failed.size() && k < 3; ++k)
    n << (k > 0 ? "; " : "") << failed[k].condition << " seed " << failed[k].seed << ", see "
      << failed[k].log;
  if (failed.size() > 3) n << "; " << failed.size() - 3 << " more";
  n << ")";
  const int need = min_signature_beds(seeds);
  std::string short_of;
  std::ostringstream kept;
  for (const std::string& cond : conditions) {
    const auto it = lost.find(cond);
    if (it == lost.end()) continue;
    const int left = seeds - static_cast<int>(it->second.size());
    kept << (kept.tellp() > 0 ? ", " : "") << left << " of " << seeds << " in " << cond;
    if (left < need && short_of.empty()) short_of = cond;
  }
  if (!short_of.empty()) {
    c.ranked = false;
    n << (far_level ? ", so its far level is left out (its signature is linear through the "
                      "near probe): "
                    : ", so it is not ranked: ")
      << short_of << " keeps fewer than the " << need << " beds a signature needs (" << kept.str()
      << ")";
  } else {
    n << "; its " << (far_level ? "far level" : "signature") << " averages the beds that ran ("
      << kept.str() << ")";
  }
  c.note = n.str();
  return c;
}

DiagnosisResult run_diagnosis(const DiagnoseOptions& o, std::ostream& progress) {
  const auto t0 = std::chrono::steady_clock::now();
  DiagnosisResult result;
  fs::create_directories(o.out_dir);

  // --- inputs: the recordings, grouped by condition; the base scenario and its registry
  const std::vector<io::Recording> recs = io::load_recordings(o.recordings);
  std::vector<std::string> order;
  std::map<std::string, ConditionInfo> conds;
  for (const io::Recording& r : recs) {
    const std::string& c = r.conditions.condition;
    if (r.kind != "furrow") continue;
    auto it = conds.find(c);
    if (it == conds.end()) {
      conds[c] = {c, r.conditions};
      order.push_back(c);
    } else {
      const auto& a = it->second.cond;
      if (a.slope_deg != r.conditions.slope_deg || a.speed_kmh != r.conditions.speed_kmh ||
          a.spring_precompression_mm != r.conditions.spring_precompression_mm)
        throw io::RecordingError(r.source + ": condition '" + c +
                                 "' has other slope, speed or pre-compression than an earlier "
                                 "recording of it; give different conditions different names");
    }
  }
  if (conds.empty())
    throw io::RecordingError(
        "no furrow recording among the recordings: the furrow diagnosis "
        "compares furrow runs (lab recordings are read but not used)");
  std::vector<std::string> fitted = o.fit_conditions;
  if (fitted.empty()) fitted.push_back(order.front());
  for (const std::string& f : fitted)
    if (!conds.count(f)) {
      throw std::invalid_argument("--fit-on " + f + ": no such condition; the recordings have: " +
                                  scenarios::join(order, ", "));
    }
  std::vector<std::string> held;
  for (const std::string& c : order)
    if (std::find(fitted.begin(), fitted.end(), c) == fitted.end()) held.push_back(c);

  const scenarios::FurrowConfig base = scenarios::load_furrow_config(o.scenario.string(), o.set);
  std::vector<Mechanism> mech = standard_mechanisms(base);
  set_probes(mech, o.probes, o.mechanisms);
  if (!o.mechanisms.empty()) {
    std::vector<Mechanism> keep;
    for (const std::string& id : o.mechanisms)
      keep.push_back(find_mechanism(mech, id, "--mechanisms"));
    mech = keep;
  }
  const std::size_t mbase = scenarios::materials_set_entries(o.scenario.string());
  const FeatureSettings fset = feature_settings(base, o);

  const int C = static_cast<int>(order.size());
  const int M = static_cast<int>(mech.size());
  if (o.probe_levels < 1 || o.probe_levels > 2)
    throw std::invalid_argument("--probe-levels " + std::to_string(o.probe_levels) +
                                ": allowed 1 (one probe per mechanism) or 2 (and a far one)");
  // The far probes (--probe-levels 2); NaN for a mechanism without one (its probe is at the
  // range's end, so nothing lies beyond it).
  std::vector<double> far(static_cast<std::size_t>(M), std::nan(""));
  if (o.probe_levels == 2)
    for (int m = 0; m < M; ++m)
      if (const double f = far_probe(mech[m]);
          std::abs(f - mech[m].probe) >= 1e-3 * (mech[m].hi - mech[m].lo))
        far[static_cast<std::size_t>(m)] = f;
  const int F = static_cast<int>(
      std::count_if(far.begin(), far.end(), [](double f) { return !std::isnan(f); }));
  // Attempts past the first are paid for only where the check can withdraw a name.
  check_attempts(o.attempts, M);
  const int attempts = o.held_out_check && !held.empty() ? o.attempts : 1;
  const BudgetPlan plan =
      plan_budget(o.budget, C, static_cast<int>(fitted.size()), M, F, attempts, o.fit_beds);
  // Where each mechanism is probed, in words (progress and report).
  auto unit_of = [&](int m) { return mech[m].unit == "1" ? std::string() : " " + mech[m].unit; };
  auto probed_at = [&](int m) {
    return num(mech[m].probe, 4) + unit_of(m) +
           (std::isnan(far[m]) ? std::string(" only (its probe is at the range's end)")
                               : " and " + num(far[m], 4) + unit_of(m));
  };
  // A recording the features cannot read (too short, too sparse for the batches) is refused
  // now, not after the base runs.
  for (const io::Recording& r : recs) (void)recording_features(r, fset);
  RunReader reader;
  progress << "diagnose: " << recs.size() << " recordings, " << C << " conditions (fit on";
  for (const std::string& f : fitted) progress << " " << f;
  progress << "), " << M << " candidate mechanisms; plan: " << plan.seeds << " seed(s)"
           << " (" << bed_sharing_name(o.beds) << "), " << plan.fit_levels << " fit levels"
           << (plan.fit_beds > 1 ? " on " + std::to_string(plan.fit_beds) + " beds each"
                                 : std::string())
           << ", " << o.probe_levels << " probe level(s), up to " << plan.runs << " runs\n";
  if (o.probe_levels == 2)
    for (int m = 0; m < M; ++m)
      progress << "diagnose: " << mech[m].id << " probed at " << probed_at(m) << "\n";
  for (const Mechanism& m : mech)
    if (!m.caveat.empty()) progress << "diagnose: caveat, " << m.id << ": " << m.caveat << "\n";
  for (const std::string& p : o.probes) progress << "diagnose: probe moved: " << p << "\n";

  Realisations real;
  real.recorded = recs;
  real.beds = o.beds;  // per_condition: the correlation estimated within each condition only
  // Bed s of condition c: its own seed per condition (--beds per_condition), or one seed in
  // every condition (shared); diagnosis/bed_seeds.h.
  std::map<std::string, std::size_t> rank_of;  // condition: its rank among the names sorted
  try {
    for (const std::string& c : order) {
      rank_of[c] = condition_rank(order, c);
      (void)bed_seed(base.bin.seed, o.beds, rank_of[c], plan.seeds - 1);  // the last bed fits
    }
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument(o.scenario.string() +
                                ": key 'seed' = " + std::to_string(base.bin.seed) +
                                ": with --beds " + bed_sharing_name(o.beds) + " and " +
                                std::to_string(C) + " conditions the last bed is past 2^64 - 1 (" +
                                e.what() + "); allowed: a smaller seed, or --beds shared");
  }
  auto spec = [&](const std::string& c, int s, int m, double theta, bool at_far) {
    return RunSpec{c, s, bed_seed(base.bin.seed, o.beds, rank_of.at(c), s), m, theta, at_far};
  };

  // --- base runs: each condition at `seeds` bed realisations (the simulation's own noise)
  std::vector<RunSpec> base_runs;
  for (const std::string& c : order)
    for (int s = 0; s < plan.seeds; ++s) base_runs.push_back(spec(c, s, -1, 0.0, false));
  const PhaseResult pb =
      run_phase("base", o, base_runs, mech, conds, mbase, base.resolved_yaml, progress);
  for (std::size_t k = 0; k < base_runs.size(); ++k)
    if (pb.dirs[k].empty())
      throw std::runtime_error(
          "the base run of " + base_runs[k].condition + " failed: see " + pb.logs[k].string() +
          " (a run that stopped unstable is kept, not rerun, while the binary and threads are "
          "the same: delete its directory to retry it)");
  // [bed]: the recordings of the runs `runs[k]` on bed s, every condition.
  auto per_seed = [&](const PhaseResult& ph, const std::vector<RunSpec>& runs, int m,
                      bool far_level = false) {
    std::vector<std::vector<io::Recording>> out(static_cast<std::size_t>(plan.seeds));
    for (std::size_t k = 0; k < runs.size(); ++k) {
      // A failed run (signatures only: a failed base run stops the diagnosis) leaves its
      // bed without that condition; signature_coverage decided that enough beds ran.
      if (runs[k].mechanism != m || runs[k].far != far_level || ph.dirs[k].empty()) continue;
      const RunRecordings& rr = reader.read(ph.dirs[k], runs[k].condition);
      auto& v = out.at(static_cast<std::size_t>(runs[k].bed));
      v.push_back(rr.furrow);
      for (const io::Recording& p : rr.profile) v.push_back(p);
    }
    return out;
  };
  real.base = per_seed(pb, base_runs, -1);
  {
    // Where the base model differs, said before the signature runs (the bulk of the cost).
    const Located pre = assess(real, fset, o.naming.threshold_sigma, o.naming.rank).located;
    progress << "diagnose: located (χ² " << fixed(pre.chi2, 1) << " on " << pre.n
             << " features, p = " << num(pre.p) << "):\n";
    for (const std::string& s : pre.statements) progress << "  " << s << "\n";
  }

  // --- signatures: each mechanism at its probe value (and its far probe), every condition,
  // every seed; each bed's probe is paired with that bed's base run and the pairs averaged
  // (one bed's signature carries that bed's chaotic response in full; S beds cut it by about
  // √S). A bed whose probe run failed is left out of that condition's mean
  // (signature_coverage).
  std::vector<RunSpec> sig_runs;
  for (int m = 0; m < M; ++m)
    for (const bool at_far : {false, true}) {
      if (at_far && std::isnan(far[m])) continue;
      for (const std::string& c : order)
        for (int s = 0; s < plan.seeds; ++s)
          sig_runs.push_back(spec(c, s, m, at_far ? far[m] : mech[m].probe, at_far));
    }
  const PhaseResult ps =
      run_phase("signatures", o, sig_runs, mech, conds, mbase, base.resolved_yaml, progress);
  std::vector<std::string> notes;
  std::vector<int> probe_of(static_cast<std::size_t>(M), -1);  // mechanism → its probe, or -1
  std::vector<char> far_used(static_cast<std::size_t>(M), 0);  // mechanism: its far level ranked
  for (int m = 0; m < M; ++m) {
    auto coverage = [&](bool at_far) {
      std::vector<FailedRun> failed;
      for (std::size_t k = 0; k < sig_runs.size(); ++k)
        if (sig_runs[k].mechanism == m && sig_runs[k].far == at_far && ps.dirs[k].empty())
          failed.push_back({sig_runs[k].condition, sig_runs[k].seed, ps.logs[k].string()});
      const SignatureCoverage cover =
          signature_coverage(mech[m].id, order, plan.seeds, failed, at_far);
      if (!cover.note.empty()) {
        progress << "diagnose: " << cover.note << "\n";
        notes.push_back(cover.note);
      }
      return cover.ranked;
    };
    if (!coverage(false)) continue;
    probe_of[static_cast<std::size_t>(m)] = static_cast<int>(real.probes.size());
    real.probes.push_back({mech[m].id,
                           mech[m].probe - mech[m].base,
                           {mech[m].lo - mech[m].base, mech[m].hi - mech[m].base},
                           per_seed(ps, sig_runs, m)});
    if (!std::isnan(far[m]) && coverage(true)) {
      real.probes.back().far_step = far[m] - mech[m].base;
      real.probes.back().far_per_seed = per_seed(ps, sig_runs, m, true);
      far_used[static_cast<std::size_t>(m)] = 1;
    }
  }
  const NamingGates& gates = o.naming;
  const GatedRanking gated = rank_gated(real, fset, gates);
  const Evidence& ev = gated.evidence;
  if (o.naming.rank.correlated)
    progress << "diagnose: correlated noise: " << ev.correlation.names.size() << " features, "
             << ev.correlation.degrees_of_freedom << " degrees of freedom, shrinkage "
             << fixed(ev.correlation.shrinkage, 2)
             << (ev.correlation.block_diagonal ? " (within each condition)" : "") << ", first mode "
             << fixed(100 * ev.correlation.first_mode_share, 0) << " % of the scatter\n";
  const Located& located = ev.located;
  const FeatureSet& recorded = ev.recorded;
  const FeatureSet& recorded_own = ev.recorded_own;
  const FeatureSet& sim_base = ev.simulated;
  const auto sim_by_name = by_name(sim_base);
  const Ranking& ranking = gated.ranking;  // the first ranking, its gates applied
  const Stability& stability = gated.stability;
  {
    const std::string& top = ev.ranking.candidates.front().mechanism;
    progress << "diagnose: leave one out: " << (top.empty() ? "none" : top) << " first in "
             << std::count_if(stability.subsets.begin(), stability.subsets.end(),
                              [&](const LeaveOneOut& l) { return l.leading == top; })
             << " of " << stability.subsets.size() << " subsets\n";
  }
  const Permutation& perm = gated.permutation;
  progress << "diagnose: relabelled: ΔBIC " << fixed(perm.observed, 1)
           << " reached in p = " << num(perm.p) << " of " << perm.splits
           << " splits (99th percentile " << fixed(perm.quantile(0.99), 1) << ")\n";
  progress << "diagnose: " << ranking.verdict << "\n";
  const FeatureCorrelation& ranked_correlation = ev.ranked_correlation();

  // --- fit a leading mechanism on the fitted conditions, then rerun everything there
  ordered_json fit_json = nullptr;
  HeldOutCheck held_check;
  std::vector<ChannelError> before = channel_errors(located.residuals), after;
  std::vector<Residual> after_res;
  std::vector<RunSpec> final_runs;
  PhaseResult pf, pfinal;
  int lead = -1;
  ParameterFit pfit;
  BedJackknife jackknife;  // leaving one fit bed out at a time (--fit-beds ≥ 2)
  // Fits `top` (a ranking's first candidate) and reruns every condition at θ̂: sets lead, pf,
  // pfit, final_runs, pfinal, after_res, after, held_check and fit_json.
  int earlier_ran = 0, earlier_skipped = 0, earlier_failed = 0;  // withdrawn leaders' runs
  auto fit_leader = [&](const Candidate& top) {
    if (lead >= 0) {  // a withdrawn leader's fit and final runs, counted before they are reset
      earlier_ran += pf.ran + pfinal.ran;
      earlier_skipped += pf.skipped + pfinal.skipped;
      earlier_failed += pf.failed + pfinal.failed;
    }
    const std::string& id = top.mechanism;
    lead = -1;
    final_runs.clear();
    for (int m = 0; m < M; ++m)
      if (mech[m].id == id) lead = m;
    const Mechanism& L = mech[lead];
    const double est = L.base + top.delta_theta;
    std::vector<double> levels;
    const double spread = std::max(std::abs(est - L.base), 0.1 * (L.hi - L.lo));
    for (int k = 0; k < plan.fit_levels; ++k) {
      const double f =
          plan.fit_levels == 1 ? 0.0 : -0.5 + static_cast<double>(k) / (plan.fit_levels - 1);
      double t = std::clamp(est + f * spread, L.lo, L.hi);
      auto near = [&](double a) { return std::abs(a - t) < 1e-6 * (L.hi - L.lo); };
      if (near(L.base) || near(L.probe) || near(far[lead]) ||
          std::any_of(levels.begin(), levels.end(), [&](double a) { return near(a); }))
        t = std::clamp(t + 0.05 * (L.hi - L.lo), L.lo, L.hi);
      // Still on another level, the base or a probe (clamped to the range's end): no runs
      // there, rather than the same runs pooled twice as if they were independent.
      if (!near(L.base) && !near(L.probe) && !near(far[lead]) &&
          std::none_of(levels.begin(), levels.end(), [&](double a) { return near(a); }))
        levels.push_back(t);
    }
    // Each level on the first fit_beds beds of every fitted condition (the base runs' beds).
    std::vector<RunSpec> fit_runs;
    for (double t : levels)
      for (const std::string& c : fitted)
        for (int b = 0; b < plan.fit_beds; ++b) fit_runs.push_back(spec(c, b, lead, t, false));
    pf = run_phase("fit", o, fit_runs, mech, conds, mbase, base.resolved_yaml, progress);
    auto restrict = [&](const FeatureSet& f) {
      FeatureSet out;
      for (const Feature& x : f)
        if (std::find(fitted.begin(), fitted.end(), x.condition) != fitted.end()) out.push_back(x);
      return out;
    };
    // Every point as its difference from the base runs on its own beds (bed_pairing.h): a fit
    // level runs on the first fit_beds beds only, and pooled against every bed's base mean a fit
    // bed's own offset read as response (the twenty-first look). How much of a bed's offset
    // carries over to the mechanism's run on it (β) is measured on the probe's beds, where every
    // bed ran both; with a far level, one β for both probes (combine_pairings).
    const Realisations::Probe& probe = real.probes.at(static_cast<std::size_t>(probe_of[lead]));
    const bool with_far = far_used[static_cast<std::size_t>(lead)] != 0;
    auto bed_features = [&](const std::vector<std::vector<io::Recording>>& per_bed) {
      std::vector<FeatureSet> out;
      for (const std::vector<io::Recording>& bed_runs : per_bed)
        out.push_back(bed_runs.empty() ? FeatureSet{}
                                       : restrict(combine_recordings(bed_runs, fset)));
      return out;
    };
    const std::vector<FeatureSet> base_bed = bed_features(real.base);
    const std::vector<FeatureSet> probe_bed = bed_features(probe.per_seed);
    const std::vector<FeatureSet> far_bed =
        with_far ? bed_features(probe.far_per_seed) : std::vector<FeatureSet>{};
    BedPairing pairing = measure_bed_pairing(base_bed, probe_bed);
    if (with_far) pairing = combine_pairings(pairing, measure_bed_pairing(base_bed, far_bed));
    // The base over every bed: its se is already the beds' spread / √seeds (combine_features).
    PairedFitPoints pts{L.base, restrict(sim_base), {}};
    pts.differences.push_back({L.probe, paired_difference(probe_bed, base_bed, pts.base, pairing)});
    if (with_far)
      pts.differences.push_back(
          {far[lead], paired_difference(far_bed, base_bed, pts.base, pairing)});
    const std::size_t shared_points = pts.differences.size();  // every bed's fit has them
    // A level's point: the runs at θ = t (of every bed but `left_out`; < 0: of every bed) that
    // ran, each less its own bed's base run, if each fitted condition has one.
    auto level_point = [&](double t, int left_out) -> std::optional<FitPoint> {
      std::vector<FeatureSet> level_of, base_of;
      std::set<std::string> have;
      for (int b = 0; b < plan.fit_beds; ++b) {
        if (b == left_out) continue;
        std::vector<std::size_t> idx;
        for (std::size_t k = 0; k < fit_runs.size(); ++k)
          if (fit_runs[k].theta == t && fit_runs[k].bed == b && !pf.dirs[k].empty()) {
            idx.push_back(k);
            have.insert(fit_runs[k].condition);
          }
        if (idx.empty()) continue;
        level_of.push_back(run_features(reader, pf.dirs, fit_runs, idx, fset));
        base_of.push_back(base_bed.at(static_cast<std::size_t>(b)));
      }
      if (have.size() != fitted.size()) return std::nullopt;
      return FitPoint{t, paired_difference(level_of, base_of, pts.base, pairing), true};
    };
    for (double t : levels)
      if (std::optional<FitPoint> p = level_point(t, -1)) pts.differences.push_back(std::move(*p));
    pfit = fit_parameter(recorded, pts, fitted, L.lo, L.hi);
    const BetaQuartiles bq = beta_quartiles(pairing, pts.base);
    const std::string pairing_text =
        bq.paired == 0
            ? "the fit points unpaired: fewer than " + std::to_string(kMinBedsForPairing) +
                  " beds measure how a bed's offset carries over, so each level is its beds' "
                  "runs against every bed's base mean"
            : "the fit points paired with their beds' base runs on " + std::to_string(bq.paired) +
                  " of " + std::to_string(bq.scored) + " scored features (the rest unpaired): β " +
                  num(bq.median, 2) + " [" + num(bq.q1, 2) + ", " + num(bq.q3, 2) +
                  "] (median and quartiles, from the " + (with_far ? "probes'" : "probe's") +
                  " beds)";
    progress << "diagnose: " << pairing_text << "\n";
    // With two or more fit beds, the fit again with each bed's level runs left out (the same
    // fit of fewer runs): every bed that ran at least one fit run shapes θ̂, so each is a unit
    // of the jackknife; one that ran none is not.
    std::vector<double> leave_one_out;
    std::vector<int> ran(static_cast<std::size_t>(plan.fit_beds), 0);  // each bed's fit runs
    for (std::size_t k = 0; k < fit_runs.size(); ++k)
      if (!pf.dirs[k].empty()) ++ran[static_cast<std::size_t>(fit_runs[k].bed)];
    for (int b = 0; plan.fit_beds >= 2 && b < plan.fit_beds; ++b) {
      if (ran[static_cast<std::size_t>(b)] == 0) continue;
      PairedFitPoints own{pts.base_theta, pts.base,
                          std::vector<FitPoint>(pts.differences.begin(),
                                                pts.differences.begin() +
                                                    static_cast<std::ptrdiff_t>(shared_points))};
      for (double t : levels)
        if (std::optional<FitPoint> p = level_point(t, b)) own.differences.push_back(std::move(*p));
      if (own.differences.size() != pts.differences.size()) continue;
      leave_one_out.push_back(fit_parameter(recorded, own, fitted, L.lo, L.hi).theta);
    }
    const ParameterFit profile_fit = pfit;
    jackknife = widen_by_bed_jackknife(pfit, leave_one_out, L.lo, L.hi);
    progress << "diagnose: " << L.id << " fitted on";
    for (const std::string& f : fitted) progress << " " << f;
    progress << ": " << L.parameter << " = " << num(pfit.theta, 4) << " [" << num(pfit.lo, 4)
             << ", " << num(pfit.hi, 4) << "]" << (L.unit == "1" ? "" : " " + L.unit) << "\n";
    // A second stretch of θ within the interval's Δχ²: where its minimum is, if inside the range.
    const std::string other_text =
        std::isnan(profile_fit.other_minimum)
            ? std::string("another stretch of the range within the interval's Δχ²")
            : "another minimum about as deep, at " + num(profile_fit.other_minimum, 4) +
                  (L.unit == "1" ? "" : " " + L.unit);
    if (profile_fit.disjoint)
      progress << "diagnose: the χ² profile has " << other_text
               << ": the fitted conditions cannot tell it from the best fit, and the interval "
                  "holds both\n";
    if (plan.fit_beds >= 2 && leave_one_out.size() < 2)
      progress << "diagnose: fewer than two of the " << plan.fit_beds
               << " fit beds ran: the jackknife is not measured, the interval is the "
                  "profile's\n";
    if (leave_one_out.size() >= 2) {
      progress << "diagnose: each fit bed left out:";
      for (double t : leave_one_out) progress << " " << num(t, 4);
      progress << " (jackknife se " << num(jackknife.se, 3) << ", ±" << num(jackknife.half_width, 3)
               << "; the profile's interval [" << num(profile_fit.lo, 4) << ", "
               << num(profile_fit.hi, 4) << "]"
               << (jackknife.widened ? ", widened to cover it)" : ", covers it)") << "\n";
    }
    for (const std::string& c : order)
      for (int s = 0; s < plan.seeds; ++s)
        final_runs.push_back(spec(c, s, lead, pfit.theta, false));
    pfinal = run_phase("final", o, final_runs, mech, conds, mbase, base.resolved_yaml, progress);
    std::vector<std::size_t> idx;
    for (std::size_t k = 0; k < final_runs.size(); ++k)
      if (!pfinal.dirs[k].empty()) idx.push_back(k);
    // Pooled with the final runs as the base runs were with the recordings, so that before
    // and after measure the error alike.
    FeatureSet sim_after = run_features(reader, pfinal.dirs, final_runs, idx, fset);
    FeatureSet recorded_after = recorded_own;
    pool_bed_noise(recorded_after, sim_after);
    after_res = residuals(recorded_after, sim_after);
    after = channel_errors(after_res);
    // The name must survive its fit: the held-out conditions, predicted at θ̂, measured with
    // the likelihood that named it.
    held_check =
        check_held_out(located.residuals, after_res, held, ranked_correlation, ev.correlation);
    ordered_json prof = ordered_json::array();
    for (std::size_t k = 0; k < pfit.grid_theta.size(); k += 8)
      prof.push_back({pfit.grid_theta[k], pfit.grid_chi2[k]});
    ordered_json pts_json = ordered_json::array({pts.base_theta});
    for (const FitPoint& p : pts.differences) pts_json.push_back(p.theta);
    fit_json = {
        {"mechanism", L.id},
        {"parameter", L.parameter},
        {"unit", L.unit},
        {"base", L.base},
        {"theta", pfit.theta},
        {"interval", {pfit.lo, pfit.hi}},
        {"interval_note",
         "Δχ² ≤ " + num(pfit.scale, 3) + " about the minimum (95 %: 3.84 × max(1, χ²/dof))" +
             (leave_one_out.size() >= 2
                  ? std::string(", and θ̂ ± t(0.975, B − 1) × the jackknife's se, leaving out "
                                "each of the B fit beds that ran")
              : plan.fit_beds == 1
                  ? std::string("; one run per level: the features counted as independent, "
                                "so it may be too narrow")
                  : std::string("; fewer than two fit beds ran, so the jackknife is not "
                                "measured"))},
        {"profile_interval", {profile_fit.lo, profile_fit.hi}},
        {"bed_pairing",
         {{"note", pairing_text},
          {"paired_features", bq.paired},
          {"scored_features", bq.scored},
          {"beta_quartiles", {bq.q1, bq.median, bq.q3}}}},
        {"fit_beds", plan.fit_beds},
        {"leave_one_bed_out_theta", leave_one_out},
        {"bed_jackknife",
         {{"se", jackknife.se},
          {"half_width", jackknife.half_width},
          {"widened", jackknife.widened}}},
        {"at_range_bound", pfit.at_bound},
        {"profile_disjoint", profile_fit.disjoint},
        {"profile_note", profile_fit.disjoint ? "The χ² profile has " + other_text +
                                                    ": the fitted conditions cannot tell it "
                                                    "from the best fit, and the interval holds both"
                                              : std::string()},
        {"other_minimum", std::isnan(profile_fit.other_minimum)
                              ? ordered_json(nullptr)
                              : ordered_json(profile_fit.other_minimum)},
        {"chi2", pfit.chi2},
        {"features", pfit.n},
        {"fitted_on", fitted},
        {"run_thetas", pts_json},
        {"chi2_profile", prof}};
    io::SvgPlot plot;
    plot.title = "Fit of " + L.parameter + " (" + L.id + ")";
    plot.x_label = L.parameter + " (" + L.unit + ")";
    plot.x = pfit.grid_theta;
    io::SvgPanel panel{"chi-squared, fitted conditions", {{"χ²(θ)", pfit.grid_chi2, "#1f77b4"}}};
    panel.reference_lines = {pfit.chi2 + pfit.scale};
    plot.panels.push_back(panel);
    io::write_plot(plot, o.out_dir / "plots" / "fit_profile");
    // Each attempt's under its own name too: a later attempt's replaces fit_profile.
    io::write_plot(plot, o.out_dir / "plots" / ("fit_profile_" + L.id));
  };
  auto held_json = [&](const HeldOutCheck& h) -> ordered_json {
    return {{"required", o.held_out_check},  {"conditions", h.conditions},
            {"features", h.features},        {"correlated", h.correlated},
            {"chi2_before", h.chi2_before},  {"chi2_after", h.chi2_after},
            {"chi2_chance", h.chi2_chance},  {"tested", h.tested()},
            {"contradicts", h.contradicts()}};
  };

  // The first ranking's leader is fitted; a leader whose fit brings the held-out conditions
  // no closer (by kHeldOutMinDrop) is withdrawn, and with --attempts the candidates left are ranked
  // again (attempts.h).
  std::vector<ordered_json> fit_jsons;  // each fitted leader's fit_json, in order
  const Attempts tried = attempt_names(
      ranking, {attempts, o.held_out_check},
      [&](const Candidate& top) {
        fit_leader(top);
        fit_jsons.push_back(fit_json);
        const Mechanism& L = mech[lead];
        if (held_check.tested())
          progress << "diagnose: held out (" << held_check.features << " features): mismatch "
                   << fixed(held_check.chi2_before, 1) << " with the base model, "
                   << fixed(held_check.chi2_after, 1) << " with " << L.id
                   << " fitted"
                   // Conditions independent by design carry nothing over: chi2_chance is
                   // chi2_before.
                   << (!ev.correlation.block_diagonal ? ", " + fixed(held_check.chi2_chance, 1) +
                                                            " with what the beds carry over"
                                                      : std::string())
                   << (held_check.contradicts()
                           ? (o.held_out_check ? ": the name is withdrawn" : ": reported only")
                           : "")
                   << "\n";
        else
          progress << "diagnose: held out: not tested, " << held_check.untested_reason() << "\n";
        return LeaderFit{held_check, L.parameter + " " + num(pfit.theta, 4) + " [" +
                                         num(pfit.lo, 4) + ", " + num(pfit.hi, 4) + "]" +
                                         (L.unit == "1" ? "" : " " + L.unit)};
      },
      [&](const std::vector<std::string>& withdrawn) {
        return rank_gated(real, fset, gates, withdrawn);
      },
      progress);
  const Ranking& current = tried.ranking;
  const std::string& verdict = tried.verdict;
  ordered_json withdrawals = ordered_json::array();
  for (std::size_t k = 0; k < tried.withdrawals.size(); ++k) {
    const Withdrawal& wd = tried.withdrawals[k];
    ordered_json w = {
        {"mechanism", wd.leader.mechanism},
        {"delta_bic", wd.leader.delta_bic},
        {"fit", fit_jsons.at(k)},
        {"held_out_check", held_json(wd.check)},
        {"verdict", wd.verdict},
        {"then", nullptr},
        {"stopped", wd.ranked_again ? ordered_json(nullptr) : ordered_json(wd.stopped)}};
    if (wd.ranked_again) {
      const std::string& first = wd.then.evidence.ranking.candidates.front().mechanism;
      w["then"] = {{"first", first.empty() ? "none" : first},
                   {"delta_bic", wd.then.evidence.ranking.candidates.front().delta_bic},
                   {"supported", wd.then.ranking.supported},
                   {"verdict", wd.then.ranking.verdict},
                   {"leave_one_out_stable", wd.then.stability.stable},
                   {"permutation_p", wd.then.permutation.p}};
    }
    withdrawals.push_back(w);
  }

  // --- improvement per channel, fitted and held out
  ordered_json improvement = ordered_json::array();
  for (const ChannelError& b : before) {
    for (const ChannelError& a : after)
      if (a.condition == b.condition && a.channel == b.channel) {
        const bool is_fit = std::find(fitted.begin(), fitted.end(), b.condition) != fitted.end();
        improvement.push_back(
            {{"condition", b.condition},
             {"channel", b.channel},
             {"set", is_fit ? "fitted" : "held_out"},
             {"rms_z_before", b.rms_z},
             {"rms_z_after", a.rms_z},
             {"ratio", b.rms_z > 0 ? a.rms_z / b.rms_z : 1.0},
             {"steady_error_before",
              std::isfinite(b.steady_error) ? ordered_json(b.steady_error) : ordered_json(nullptr)},
             {"steady_error_after",
              std::isfinite(a.steady_error) ? ordered_json(a.steady_error) : ordered_json(nullptr)},
             {"unit", b.unit}});
      }
  }

  // --- plots of depth and draft along travel
  for (const std::string& c : order) {
    fs::path b, f;
    for (std::size_t k = 0; k < base_runs.size(); ++k)
      if (base_runs[k].condition == c && base_runs[k].bed == 0) b = pb.dirs[k];
    for (std::size_t k = 0; k < final_runs.size(); ++k)
      if (final_runs[k].condition == c && final_runs[k].bed == 0) f = pfinal.dirs[k];
    depth_plot(reader, c, recs, b, f, o.out_dir / "plots" / ("travel_" + c));
  }
  {
    io::SvgPlot plot;
    plot.title = "Residuals of the base model, z = (simulated − recorded) / σ";
    plot.x_label = "feature index (diagnosis.json located.residuals order)";
    std::vector<double> x, z, za;
    // By name: a failed final run leaves its features out of after_res.
    std::map<std::string, double> z_after;
    for (const Residual& r : after_res) z_after[r.name] = r.z();
    for (std::size_t k = 0; k < located.residuals.size(); ++k) {
      x.push_back(static_cast<double>(k));
      z.push_back(located.residuals[k].z());
      const auto it = z_after.find(located.residuals[k].name);
      za.push_back(it == z_after.end() ? std::nan("") : it->second);
    }
    plot.x = x;
    io::SvgSeries sb{"base model", z, "#1f77b4"};
    sb.line = false;
    sb.markers = true;
    io::SvgPanel panel{"z", {sb}};
    if (!after_res.empty()) {
      io::SvgSeries sa{"fitted model", za, "#d62728"};
      sa.line = false;
      sa.markers = true;
      panel.series.push_back(sa);
    }
    panel.bands = {
        {-o.naming.threshold_sigma, o.naming.threshold_sigma, "#2ca02c", "within noise"}};
    plot.panels.push_back(panel);
    if (!x.empty()) io::write_plot(plot, o.out_dir / "plots" / "residuals");
  }

  // --- diagnosis.json
  const int runs_ran = pb.ran + ps.ran + pf.ran + pfinal.ran + earlier_ran;
  const int runs_reused = pb.skipped + ps.skipped + pf.skipped + pfinal.skipped + earlier_skipped;
  const int runs_failed = pb.failed + ps.failed + pf.failed + pfinal.failed + earlier_failed;
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ordered_json j;
  j["furrowsim_version"] = std::string(kVersionText);
  j["scenario"] = fs::absolute(o.scenario).lexically_normal().string();
  j["set"] = o.set;
  j["probes_set"] = o.probes;
  {
    ordered_json a = ordered_json::array();
    for (const io::Recording& r : recs)
      a.push_back({{"id", r.id},
                   {"source", r.source},
                   {"kind", r.kind},
                   {"condition", r.conditions.condition},
                   {"slope_deg", r.conditions.slope_deg},
                   {"speed_kmh", r.conditions.speed_kmh},
                   {"spring_precompression_mm", r.conditions.spring_precompression_mm},
                   {"repeat", r.conditions.repeat},
                   {"rows", r.rows()}});
    j["recordings"] = a;
  }
  j["conditions"] = order;
  j["fitted_conditions"] = fitted;
  j["held_out_conditions"] = held;
  j["budget"] = {{"requested", o.budget},
                 {"minimum", plan.minimum},
                 {"plan_runs", plan.runs},
                 {"seeds", plan.seeds},
                 {"beds", bed_sharing_name(o.beds)},
                 {"fit_levels", plan.fit_levels},
                 {"fit_beds", plan.fit_beds},
                 {"probe_levels", o.probe_levels},
                 {"attempts", attempts},
                 {"runs_executed_now", runs_ran},
                 {"runs_reused", runs_reused},
                 {"runs_failed", runs_failed},
                 {"wall_seconds", wall}};
  j["features"] = feature_settings_json(fset);
  j["located"] = {{"statements", located.statements},
                  {"chi2", located.chi2},
                  {"features", located.n},
                  {"p", located.p},
                  {"significant", located.significant},
                  {"threshold_sigma", o.naming.threshold_sigma},
                  {"residuals", residuals_json(located.residuals)}};
  {
    // Per condition and channel, its features' mismatch together, independent and with the
    // features' bed-to-bed correlation (estimated whether or not the ranking counts it): what
    // diagnose-check reads to find the key channels.
    ordered_json a = ordered_json::array();
    for (const ChannelMismatch& c : channel_mismatches(located.residuals, ev.correlation))
      a.push_back({{"condition", c.condition},
                   {"channel", c.channel},
                   {"features", c.features},
                   {"chi2", c.chi2},
                   {"p", c.p},
                   {"chi2_correlated", c.chi2_correlated},
                   {"p_correlated", c.p_correlated}});
    j["located"]["channels"] = a;
    j["located"]["correlation"] = correlation_json(ev.correlation);
  }
  {
    ordered_json a = ordered_json::array();
    for (std::size_t k = 0; k < mech.size(); ++k) {
      const Mechanism& m = mech[k];
      a.push_back({{"id", m.id},
                   {"title", m.title},
                   {"parameter", m.parameter},
                   {"unit", m.unit},
                   {"base", m.base},
                   {"range", {m.lo, m.hi}},
                   {"probe", m.probe},
                   // null: one probe level, none beyond the probe, or too few beds ran (the
                   // far level's or the mechanism's, see ranking.notes)
                   {"far_probe", far_used[k] ? ordered_json(far[k]) : ordered_json(nullptr)},
                   {"expected_signature", m.expected},
                   {"caveat", m.caveat}});
    }
    j["mechanisms"] = a;
  }
  auto signature_of = [&](const std::string& id) -> const Signature* {
    for (const Signature& sg : ev.signatures)
      if (sg.mechanism == id) return &sg;
    return nullptr;
  };
  // Per mechanism, the values past which these data would name it (docs/diagnosis.md#
  // statistics, detection limits): the evidence the rule asks for is the larger of
  // --min-delta-bic and, where the relabelling can reach its p, the ΔBIC that beats all but
  // that share of the relabelled values.
  const double named_threshold = std::max(
      o.naming.rank.min_delta_bic,
      perm.can_reach(o.naming.max_permutation_p) ? perm.needed(o.naming.max_permutation_p) : 0.0);
  std::map<std::string, std::pair<double, double>> limits;  // id → (below, above); NaN: none
  for (const Mechanism& m : mech)
    if (const Signature* sg = signature_of(m.id)) {
      const std::pair<double, double> span{m.lo - m.base, m.hi - m.base};
      limits[m.id] = {m.base + detection_limit(located.residuals, *sg, span, named_threshold, -1,
                                               ranked_correlation),
                      m.base + detection_limit(located.residuals, *sg, span, named_threshold, +1,
                                               ranked_correlation)};
    }
  auto named_from = [&](const std::string& id) -> ordered_json {
    const auto it = limits.find(id);
    if (it == limits.end()) return nullptr;
    auto v = [](double x) { return std::isnan(x) ? ordered_json(nullptr) : ordered_json(x); };
    return {{"below", v(it->second.first)}, {"above", v(it->second.second)}};
  };
  // The first candidate's signature and the one most like it: residuals that the two explain
  // alike cannot tell them apart (docs/diagnosis.md#statistics).
  const Signature* lead_sig = signature_of(ranking.candidates.front().mechanism);
  std::string twin;
  double twin_cos = 0.0;
  if (lead_sig)
    for (const Signature& sg : ev.signatures)
      if (&sg != lead_sig) {
        const double c = signature_similarity(sg, *lead_sig, located.residuals);
        if (std::abs(c) > std::abs(twin_cos)) {
          twin_cos = c;
          twin = sg.mechanism;
        }
      }
  {
    ordered_json a = ordered_json::array();
    int rank = 1;
    for (const Candidate& c : ranking.candidates) {
      double base_theta = 0.0;
      for (const Mechanism& m : mech)
        if (m.id == c.mechanism) base_theta = m.base;
      a.push_back({{"rank", rank++},
                   {"mechanism", c.mechanism.empty() ? "none" : c.mechanism},
                   {"theta", c.mechanism.empty() ? ordered_json(nullptr)
                                                 : ordered_json(base_theta + c.delta_theta)},
                   {"chi2", c.chi2},
                   {"bic", c.bic},
                   {"delta_bic", c.delta_bic},
                   {"log10_bayes_factor", c.delta_bic / 2 / std::log(10.0)},
                   {"delta_bic_vs_none", c.delta_bic_null},
                   {"delta_bic_vs_noise_only", c.bic_noise_only - c.bic},
                   {"explained_fraction", c.explained},
                   {"at_range_bound", c.at_bound},
                   {"named_from", named_from(c.mechanism)}});
      if (const Signature* sg = signature_of(c.mechanism)) {
        if (lead_sig && sg != lead_sig)
          a.back()["signature_similarity_to_first"] =
              signature_similarity(*sg, *lead_sig, located.residuals);
        auto slopes = [](const auto& level) {
          ordered_json sl = ordered_json::array();
          for (const auto& [name, v] : level)
            sl.push_back({{"feature", name}, {"per_unit", v.first}, {"se", v.second}});
          return sl;
        };
        a.back()["signature"] = slopes(sg->slope);
        if (sg->has_far()) {  // the far probe's level (--probe-levels 2), per unit θ as above
          a.back()["far_step"] = sg->far_step;
          a.back()["far_signature"] = slopes(sg->far_slope);
        }
      }
    }
    // What is named in the end (a withdrawn leader's successor, or none); the candidates
    // and the checks below are the first ranking's, on every candidate.
    j["ranking"] = {{"supported", current.supported},
                    {"leading", current.supported ? current.candidates.front().mechanism : "none"},
                    {"verdict", verdict},
                    {"min_delta_bic", o.naming.rank.min_delta_bic},
                    {"named_threshold", named_threshold},
                    {"max_null_p", o.naming.rank.max_null_p},
                    {"candidates", a},
                    {"notes", notes}};
    // Leaders withdrawn by the held-out check, each with its fit, and what the ranking
    // without it said ("then": null when no ranking followed, "stopped" saying why).
    j["ranking"]["withdrawn"] = withdrawals;
    if (!twin.empty())
      j["ranking"]["most_similar_to_first"] = {{"mechanism", twin}, {"cosine", twin_cos}};
    // --correlated-noise: how the features were taken to go together (null: independent).
    j["ranking"]["correlation"] =
        !o.naming.rank.correlated ? ordered_json(nullptr) : correlation_json(ev.correlation);
    ordered_json subsets = ordered_json::array();
    for (const LeaveOneOut& l : stability.subsets)
      subsets.push_back({{"left_out", l.left_out},
                         {"leading", l.leading.empty() ? "none" : l.leading},
                         {"delta_bic", l.delta_bic}});
    j["ranking"]["leave_one_out"] = {
        {"required", o.naming.leave_one_out},
        {"stable", stability.stable},
        {"full_data_leading", ev.ranking.candidates.front().mechanism.empty()
                                  ? "none"
                                  : ev.ranking.candidates.front().mechanism},
        {"subsets", subsets}};
    j["ranking"]["permutation"] = {{"max_p", o.naming.max_permutation_p},
                                   {"applicable", perm.can_reach(o.naming.max_permutation_p)},
                                   {"recorded_passes", perm.recorded},
                                   {"simulated_beds", perm.simulated},
                                   {"splits", perm.splits},
                                   {"exhaustive", perm.exhaustive},
                                   {"observed_delta_bic", perm.observed},
                                   {"p", perm.p},
                                   {"min_p", perm.min_p},
                                   {"quantile_95", perm.quantile(0.95)},
                                   {"quantile_99", perm.quantile(0.99)},
                                   {"max", perm.quantile(1.0)}};
    ordered_json kept = ordered_json::array();
    for (const Permutation::Kept& g : perm.by_kept)
      kept.push_back(
          {{"recorded_kept", g.kept}, {"splits", g.splits}, {"max", g.max}, {"mean", g.mean}});
    j["ranking"]["permutation"]["by_recorded_kept"] = kept;
  }
  j["fit"] = fit_json;
  // Whether the name survived its fit (null: nothing was fitted).
  j["held_out_check"] = lead < 0 ? ordered_json(nullptr) : held_json(held_check);
  j["errors"] = {{"before", errors_json(before)},
                 {"after", after.empty() ? ordered_json(nullptr) : errors_json(after)},
                 {"improvement", improvement}};
  if (!after_res.empty()) j["after_residuals"] = residuals_json(after_res);
  result.json_path = o.out_dir / "diagnosis.json";
  scenarios::write_text_atomic(result.json_path, j.dump(2) + "\n");

  // --- report.md
  std::ostringstream md;
  md << "# Diagnosis\n\n"
     << "Base scenario `" << o.scenario.string() << "`";
  if (!o.set.empty()) {
    md << " with";
    for (const std::string& s : o.set) md << " `" << s << "`";
  }
  md << "; " << recs.size() << " recordings; furrowsim " << kVersionText << ".\n\n**Verdict:** "
     << verdict << ".\n\n";
  // After a withdrawal with nothing named, the fit shown is the withdrawn leader's.
  const bool fit_withdrawn = lead >= 0 && !current.supported;
  if (lead >= 0)
    md << (fit_withdrawn ? "**Fitted, and withdrawn by the held-out check:** " : "**Fitted:** ")
       << mech[lead].title << ": " << mech[lead].parameter << " = " << num(pfit.theta, 4) << " "
       << mech[lead].unit << " (interval " << num(pfit.lo, 4) << " – " << num(pfit.hi, 4)
       << ", base model " << num(mech[lead].base, 4) << "), fitted on " << fitted.front()
       << (fitted.size() > 1 ? " and others" : "") << ".\n\n";
  md << "## Recordings\n\n| id | kind | condition | slope (°) | speed (km/h) | pre-compression "
        "(mm) "
        "| repeat | rows |\n|---|---|---|---|---|---|---|---|\n";
  for (const io::Recording& r : recs)
    md << "| " << r.id << " | " << r.kind << " | " << r.conditions.condition << " | "
       << r.conditions.slope_deg << " | " << r.conditions.speed_kmh << " | "
       << r.conditions.spring_precompression_mm << " | " << r.conditions.repeat << " | " << r.rows()
       << " |\n";
  md << "\n## Where the base model and the recordings differ\n\n";
  for (const std::string& s : located.statements) md << "- " << s << "\n";
  md << "\nχ² = " << fixed(located.chi2, 1) << " on " << located.n
     << " scored features (p = " << num(located.p)
     << "); σ combines the recordings' noise (repeats or batch means) and the "
     << "simulation's (" << plan.seeds << " bed realisation(s)"
     << (o.beds == BedSharing::shared ? ", one seed each in every condition"
                                      : " per condition, each condition its own")
     << "). Features over " << fixed(fset.steady_start_mm, 0) << "–" << fixed(fset.steady_end_mm, 0)
     << " mm of tip travel (" << fset.windows << " windows), "
     << (fset.entry_mm > 0.0 ? "entry " + fixed(fset.entry_mm, 0) + " mm before it"
                             : std::string("no entry segment"))
     << ".\n\n"
     << "| feature | recorded | simulated | unit | z |\n|---|---|---|---|---|\n";
  for (const Residual& r : located.residuals)
    md << "| " << r.name << (r.scored ? "" : " (summary)") << " | " << fixed(r.recorded, 2) << " ± "
       << fixed(r.se_recorded, 2) << " | " << fixed(r.simulated, 2) << " ± "
       << fixed(r.se_simulated, 2) << " | " << r.unit << " | " << fixed(r.z(), 1) << " |\n";
  md << "\n![residuals](plots/residuals.png)\n\n## Candidate mechanisms, ranked\n\n"
     << "Each candidate's signature is simulated (its probe value against the base, the same "
        "bed); the residual is fitted by θ × signature (with --probe-levels 2, along the "
        "piecewise response through the probe and the far probe), and candidates are ranked by "
        "ΔBIC "
        "against the better of two explanations without them: the null (nothing missing) and "
        "the mechanism's noise-only twin (its signature's error loosening the noise, its "
        "slope set to 0). ΔBIC > "
     << num(o.naming.rank.min_delta_bic) << " is required to name one.\n\n"
     << "| rank | mechanism | θ (fit to residual) | ΔBIC | vs none | vs noise only | explained "
        "| expected signature |\n|---|---|---|---|---|---|---|---|\n";
  {
    int rank = 1;
    for (const Candidate& c : ranking.candidates) {
      const Mechanism* m = nullptr;
      for (const Mechanism& x : mech)
        if (x.id == c.mechanism) m = &x;
      md << "| " << rank++ << " | " << (m ? m->title : std::string("none (no missing physics)"))
         << " | "
         << (m ? num(m->base + c.delta_theta, 3) + " " + m->unit + (c.at_bound ? " (bound)" : "")
               : std::string("—"))
         << " | " << fixed(c.delta_bic, 1) << " | " << fixed(c.delta_bic_null, 1) << " | "
         << (m ? fixed(c.bic_noise_only - c.bic, 1) : std::string("—")) << " | "
         << fixed(100 * c.explained, 0) << " % | " << (m ? m->expected : std::string("—"))
         << " |\n";
    }
  }
  for (const Mechanism& m : mech)
    if (!m.caveat.empty()) md << "\n**Caveat, " << m.title << ":** " << m.caveat << ".\n";
  if (!o.probes.empty()) {
    md << "\nProbes moved with `--probe` (signatures measured there"
       << (o.probe_levels == 2 ? ", the far probes halfway from there to the range's end"
                               : ", extrapolated linearly")
       << "):";
    for (const std::string& p : o.probes) md << " `" << p << "`";
    md << ".\n";
  }
  if (o.probe_levels == 2) {
    md << "\nTwo probe levels (`--probe-levels 2`): each signature is piecewise linear through "
          "the base, the probe and a far probe halfway from it to the range's end:";
    for (int m = 0; m < M; ++m)
      md << (m > 0 ? ";" : "") << " " << mech[m].id << " at " << probed_at(m)
         << (probe_of[m] < 0 ? " (not ranked: too few beds ran)"
             : !std::isnan(far[m]) && !far_used[m]
                 ? " (its far level left out: too few beds ran there)"
                 : "");
    md << ".\n";
  }
  if (o.naming.rank.correlated)
    md << "\nCorrelated noise (`--correlated-noise`): the likelihood counts how the "
       << ev.correlation.names.size()
       << " scored features go together from one bed to the next, estimated from the scatter "
          "of the recorded passes and of the base beds, each about its own median"
       << (ev.correlation.block_diagonal
               ? ", within each condition (each condition's beds its own, so two conditions' "
                 "features are independent by design)"
               : "")
       << " (" << ev.correlation.degrees_of_freedom
       << " degrees of freedom), pulled toward "
          "independence by "
       << fixed(100 * ev.correlation.shrinkage, 0) << " %; its first mode carries "
       << fixed(100 * ev.correlation.first_mode_share, 0) << " % of the standardised scatter.\n";
  md << "\n### Detection limits\n\nHow far each parameter must be from the base before "
        "these data would name it: residuals that are exactly its response to Δθ (no noise, "
        "every σ as estimated here), ranked as above, reach ΔBIC "
     << fixed(named_threshold, 1)
     << " (the larger of --min-delta-bic and the relabelled ΔBIC the asked p corresponds to) "
        "past these values; — where the plausible range does not reach it. Each mechanism "
        "alone: being confused with another is not counted.\n\n| mechanism | base | range | "
        "named below | named above |\n|---|---|---|---|---|\n";
  for (const Mechanism& m : mech)
    if (const auto it = limits.find(m.id); it != limits.end()) {
      auto v = [&](double x) {
        return std::isnan(x) ? std::string("—") : num(x, 3) + " " + m.unit;
      };
      md << "| " << m.title << " | " << num(m.base, 3) << " " << m.unit << " | " << num(m.lo, 3)
         << "–" << num(m.hi, 3) << " | " << v(it->second.first) << " | " << v(it->second.second)
         << " |\n";
    }
  if (!twin.empty())
    md << "\nThe signature most like the first candidate's (" << lead_sig->mechanism << ") is "
       << twin << "'s: cosine " << fixed(twin_cos, 2) << " with each feature weighted by 1/σ²"
       << (std::abs(twin_cos) >= 0.8 ? "; the residuals tell the two apart poorly" : "") << ".\n";
  for (const std::string& n : notes) md << "\nNote: " << n << "\n";
  if (!stability.subsets.empty()) {
    md << "\n### Leave one out\n\nThe ranking again with each recorded pass, then each "
          "simulated bed, left out: a mechanism is named only if it is first in every subset"
       << (o.naming.leave_one_out ? "" : " (not required: `--no-leave-one-out`)")
       << ".\n\n| left out | first | ΔBIC |\n|---|---|---|\n";
    for (const LeaveOneOut& l : stability.subsets)
      md << "| " << l.left_out << " | " << (l.leading.empty() ? "none" : l.leading) << " | "
         << fixed(l.delta_bic, 1) << " |\n";
  }
  md << "\n### Relabelled realisations\n\nUnder \"nothing is missing\" the " << perm.recorded
     << " recorded pass(es) and the " << perm.simulated
     << " simulated bed(s) are one population, so any " << perm.recorded
     << " of them may be called the recorded ones: " << perm.splits
     << (perm.exhaustive ? " relabellings (all of them)" : " relabellings (a seeded sample)")
     << ", each ranked with the same signatures. The full data's best ΔBIC, "
     << fixed(perm.observed, 1) << ", is reached in p = " << num(perm.p)
     << " of them (95th percentile " << fixed(perm.quantile(0.95), 1) << ", 99th "
     << fixed(perm.quantile(0.99), 1) << ", largest " << fixed(perm.quantile(1.0), 1) << "). ";
  if (!perm.can_reach(o.naming.max_permutation_p))
    md << "So few realisations cannot reach p ≤ " << num(o.naming.max_permutation_p)
       << " (the smallest is " << num(perm.min_p)
       << "), so the test is reported, not required: the name rests on the ΔBIC alone, which "
          "counts correlated features as independent (docs/diagnosis.md#statistics). More "
          "recorded passes or seeds (`--budget`) make it testable.\n";
  else
    md << "A mechanism is named only if p ≤ " << num(o.naming.max_permutation_p) << ".\n";
  if (!withdrawals.empty()) {
    // The first ranking's tables above; what each withdrawal and the ranking after it said.
    md << "\n### Withdrawn by the held-out check\n\n| withdrawn | ΔBIC | fitted | held-out "
          "mismatch, base → fit | then ranked first | ΔBIC | leave one out | relabelled p | "
          "named |\n|---|---|---|---|---|---|---|---|---|\n";
    for (const auto& w : withdrawals) {
      const auto& f = w.at("fit");
      const auto& h = w.at("held_out_check");
      md << "| " << w.at("mechanism").get<std::string>() << " | "
         << fixed(w.at("delta_bic").get<double>(), 1) << " | "
         << num(f.at("theta").get<double>(), 4) << " [" << num(f.at("interval")[0].get<double>(), 4)
         << ", " << num(f.at("interval")[1].get<double>(), 4) << "] | "
         << fixed(h.at("chi2_before").get<double>(), 1) << " → "
         << fixed(h.at("chi2_after").get<double>(), 1) << " | ";
      if (const auto& t = w.at("then"); t.is_null())
        md << "— (no further ranking: " << w.at("stopped").get<std::string>() << ") | | | | |\n";
      else
        md << t.at("first").get<std::string>() << " | " << fixed(t.at("delta_bic").get<double>(), 1)
           << " | " << (t.at("leave_one_out_stable").get<bool>() ? "stable" : "not stable") << " | "
           << num(t.at("permutation_p").get<double>()) << " | "
           << (t.at("supported").get<bool>() ? "yes" : "no") << " |\n";
    }
    md << "\nThe candidates, leave-one-out and relabelling tables above are the first "
          "ranking's; each ranking after a withdrawal is of the candidates left.\n";
  }
  if (lead >= 0) {
    md << "\n## Fit\n\n" << mech[lead].parameter << " from runs at θ =";
    for (const auto& t : fit_json["run_thetas"]) md << " " << num(t.get<double>(), 4);
    md << " " << mech[lead].unit << " on the fitted conditions; χ²_min = " << fixed(pfit.chi2, 1)
       << " on " << pfit.n << " features; interval where Δχ² ≤ " << num(pfit.scale)
       << (pfit.at_bound ? " (the best fit is at the range's bound)" : "") << ".";
    if (fit_json.at("profile_disjoint").get<bool>())
      md << " " << fit_json.at("profile_note").get<std::string>() << ".";
    md << " Each point is its difference from the base runs on its own beds, so that a fit "
          "bed's own offset does not read as response (docs/diagnosis.md, the twenty-first "
          "look): "
       << fit_json.at("bed_pairing").at("note").get<std::string>() << ".";
    if (plan.fit_beds > 1)
      md << " Each fit level ran on " << plan.fit_beds << " beds.";
    else
      md << " Each fit level is one run on the first bed, and the profile counts the features' "
            "noise as independent where one run moves many of them together, so the interval "
            "may be too narrow (docs/diagnosis.md, the nineteenth look); `--fit-beds 2` or more "
            "also measures what leaving each bed out moves the fit by.";
    if (plan.fit_beds > 1 && jackknife.leave_one_out.size() < 2)
      md << " Fewer than two of them ran, so the jackknife is not measured and the "
            "interval is the profile's alone.";
    if (jackknife.leave_one_out.size() >= 2) {
      md << " Fitted again with each bed's level runs left out:";
      for (double t : jackknife.leave_one_out) md << " " << num(t, 4);
      md << " " << mech[lead].unit << "; the jackknife's standard error is " << num(jackknife.se, 3)
         << ", and θ̂ ± t₀.₉₇₅ × it (" << num(jackknife.half_width, 3) << ") "
         << (jackknife.widened
                 ? "widens the profile's interval to the one above (the profile counts each "
                   "feature's noise as independent; one run moves many features together)"
                 : "lies inside the profile's interval")
         << ".";
    }
    md << "\n\n![fit](plots/fit_profile.png)\n\n";
    if (held_check.tested()) {
      md << "**Held out** (";
      for (std::size_t k = 0; k < held_check.conditions.size(); ++k)
        md << (k > 0 ? ", " : "") << held_check.conditions[k];
      md << "): the mismatch over " << held_check.features << " features ("
         << (held_check.correlated ? "zᵀC⁻¹z, the features' correlation counted" : "Σ z²")
         << ") is " << fixed(held_check.chi2_before, 1) << " with the base model and "
         << fixed(held_check.chi2_after, 1) << " at the fitted value";
      if (held_check.contradicts())
        md << (o.held_out_check
                   ? ": the fit does not bring them closer by at least " + num(kHeldOutMinDrop) +
                         ", so the mechanism is not named"
                   : ": the fit does not bring them closer by at least " + num(kHeldOutMinDrop) +
                         " (`--no-held-out-check`: reported only)");
      if (!ev.correlation.block_diagonal)
        md << ". Chance alone, carried from the fitted conditions to the held-out ones by the "
              "beds' correlation between conditions (the passes paired by number, each "
              "simulated seed one bed in every condition), would leave "
           << fixed(held_check.chi2_chance, 1)
           << " (reported, not a rule: docs/diagnosis.md, the sixteenth look).\n\n";
      else
        md << ". Each condition's beds are its own, so no chance offset of the fitted "
              "conditions' beds carries over to the held-out ones (their correlation is 0 by "
              "design, and what it would leave is the base model's "
           << fixed(held_check.chi2_chance, 1) << ").\n\n";
    } else {
      md << "**Held out:** not tested: " << held_check.untested_reason() << ".\n\n";
    }
    md << "## Before and after\n\n"
       << "| condition | set | channel | RMS z before | after | ratio | steady-mean error before "
          "| after |\n|---|---|---|---|---|---|---|---|\n";
    for (const auto& e : improvement)
      md << "| " << e["condition"].get<std::string>() << " | " << e["set"].get<std::string>()
         << " | " << e["channel"].get<std::string>() << " | "
         << fixed(e["rms_z_before"].get<double>(), 2) << " | "
         << fixed(e["rms_z_after"].get<double>(), 2) << " | " << fixed(e["ratio"].get<double>(), 2)
         << " | "
         << (e["steady_error_before"].is_null() ? "—"
                                                : fixed(e["steady_error_before"].get<double>(), 2))
         << " | "
         << (e["steady_error_after"].is_null() ? "—"
                                               : fixed(e["steady_error_after"].get<double>(), 2))
         << " " << e["unit"].get<std::string>() << " |\n";
  }
  md << "\n## Along travel\n\n";
  for (const std::string& c : order) md << "![" << c << "](plots/travel_" << c << ".png)\n";
  md << "\n## Cost\n\n"
     << runs_ran << " runs now, " << runs_reused << " reused from the store (earlier diagnoses), "
     << runs_failed << " failed; " << fixed(wall / 60, 1) << " min wall with " << o.jobs
     << " at once. Plan: " << plan.seeds << " seed(s) per condition, " << plan.fit_levels
     << " fit levels"
     << (plan.fit_beds > 1 ? " on " + std::to_string(plan.fit_beds) + " beds each" : std::string())
     << " (" << plan.runs << " runs; minimum " << plan.minimum << ").\n";
  result.report_path = o.out_dir / "report.md";
  scenarios::write_text_atomic(result.report_path, md.str());

  result.supported = current.supported;
  result.leading = current.supported ? current.candidates.front().mechanism : "";
  result.verdict = verdict;
  std::ostringstream sum;
  sum << "diagnosis: " << verdict << "\n";
  if (lead >= 0) {
    sum << "  fitted" << (fit_withdrawn ? " (withdrawn) " : " ") << mech[lead].parameter << " = "
        << num(pfit.theta, 4) << " [" << num(pfit.lo, 4) << ", " << num(pfit.hi, 4) << "]"
        << (mech[lead].unit == "1" ? "" : " " + mech[lead].unit) << "\n";
    for (const auto& e : improvement)
      sum << "  " << e["condition"].get<std::string>() << " (" << e["set"].get<std::string>()
          << ") " << e["channel"].get<std::string>() << ": RMS z "
          << fixed(e["rms_z_before"].get<double>(), 2) << " -> "
          << fixed(e["rms_z_after"].get<double>(), 2) << "\n";
  }
  result.summary = sum.str();
  return result;
}

}  // namespace furrow::diagnosis
