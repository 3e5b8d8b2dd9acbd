#include "diagnosis/synthetic.h"

#include "diagnosis/features.h"
#include "diagnosis/run_store.h"
#include "io/recording.h"
#include "scenarios/calibration_config.h"
#include "scenarios/config_reader.h"
#include "scenarios/furrow_config.h"
#include "scenarios/sweep_run.h"

#include <boost/math/distributions/chi_squared.hpp>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <ostream>
#include <random>
#include <sstream>

namespace furrow::diagnosis {

namespace fs = std::filesystem;
using scenarios::ConfigMap;
using scenarios::ConfigValue;
using scenarios::Range;

SyntheticConfig load_synthetic_config(const std::string& path, int default_jobs) {
  const scenarios::ConfigReader reader(scenarios::load_config_file(path));
  SyntheticConfig c;
  c.source_path = path;
  const ConfigMap root =
      reader.root({"kind", "scenario", "set", "truth", "conditions", "repeats", "seed", "beds",
                   "noise", "nuisance", "format", "spacing_mm", "parallel"});
  root.choice("kind", {"synthetic_recordings"});
  {
    const ConfigValue v = root.at("scenario", "the truth's furrow scenario file");
    fs::path p(v.string());
    if (p.is_relative()) p = fs::absolute(fs::path(path)).parent_path() / p;
    p = p.lexically_normal();
    if (!fs::is_regular_file(p))
      v.fail("scenario file not found (looked for '" + p.string() + "')",
             "a furrow scenario file, relative to this file's directory");
    c.scenario = p.string();
  }
  if (const auto s = root.find("set"))
    for (const ConfigValue& v : s->list(0)) {
      const std::string a = v.string();
      if (a.find('=') == std::string::npos || a.front() == '=')
        v.fail("malformed override", "key.path=value");
      c.set.push_back(a);
    }
  {
    const ConfigMap t = root.map("truth", {"mechanism", "value"});
    c.truth_mechanism = t.string("mechanism");
    c.truth_value = t.number("value", Range::any(), 0.0);
  }
  for (const ConfigValue& item : root.list("conditions", 1)) {
    const ConfigMap m = item.map({"name", "slope_deg", "speed_kmh", "spring_precompression_mm"});
    SyntheticCondition sc;
    sc.name = m.string("name");
    for (const SyntheticCondition& o : c.conditions)
      if (o.name == sc.name) m.at("name", "").fail("duplicate condition", "each name once");
    sc.slope_deg = m.number("slope_deg", Range::open(-45.0, 45.0));
    sc.speed_kmh = m.number("speed_kmh", Range::open_closed(0.0, 30.0), 5.0);
    sc.spring_precompression_mm =
        m.number("spring_precompression_mm", Range::closed(0.0, 500.0), 30.0);
    c.conditions.push_back(sc);
  }
  c.repeats = static_cast<int>(root.integer("repeats", 1, 20, 2));
  c.seed = root.uint64("seed", 101);
  c.beds = root.choice("beds", {"per_condition", "shared"}, "per_condition") == "shared"
               ? BedSharing::shared
               : BedSharing::per_condition;
  try {
    (void)bed_seed(c.seed, c.beds, c.conditions.size() - 1, c.repeats - 1);
  } catch (const std::invalid_argument&) {
    // The largest seed whose last bed fits: 2⁶⁴ − 1 − (repeats − 1), less the last
    // condition's offset when each condition has beds of its own.
    const std::uint64_t offset =
        (c.beds == BedSharing::shared ? 0 : (c.conditions.size() - 1) * kConditionBedStride) +
        static_cast<std::uint64_t>(c.repeats - 1);
    root.at("seed", "")
        .fail("the last condition's last bed is past 2^64 - 1",
              "at most " + std::to_string(std::numeric_limits<std::uint64_t>::max() - offset) +
                  " with these conditions, repeats and beds");
  }
  {
    const ConfigMap n = root.map("noise", {"depth_mm", "draft_N", "vertical_N",
                                           "spring_deflection_mm", "profile_mm", "seed"});
    c.noise_depth_mm = n.number("depth_mm", Range::at_least(0.0), 1.0);
    c.noise_draft_N = n.number("draft_N", Range::at_least(0.0), 10.0);
    c.noise_vertical_N = n.number("vertical_N", Range::at_least(0.0), 10.0);
    c.noise_spring_mm = n.number("spring_deflection_mm", Range::at_least(0.0), 0.2);
    c.noise_profile_mm = n.number("profile_mm", Range::at_least(0.0), 2.0);
    c.noise_seed = n.uint64("seed", 7);
  }
  {
    const ConfigMap n =
        root.map("nuisance", {"speed_jitter_kmh", "speed_jitter_hz", "travel_offset_mm"});
    c.speed_jitter_kmh = n.number("speed_jitter_kmh", Range::closed(0.0, 5.0), 0.0);
    c.speed_jitter_hz = n.number("speed_jitter_hz", Range::closed(0.0, 100.0), 7.0);
    c.travel_offset_mm = n.number("travel_offset_mm", Range::closed(0.0, 50.0), 0.0);
  }
  c.format = root.choice("format", {"csv", "hdf5"}, "csv");
  c.spacing_mm = root.number("spacing_mm", Range::open_closed(0.0, 100.0), 5.0);
  c.jobs = static_cast<int>(root.map("parallel", {"jobs"}).integer("jobs", 1, 1024, default_jobs));
  return c;
}

namespace {

std::vector<std::string> condition_names(const SyntheticConfig& cfg) {
  std::vector<std::string> n;
  for (const SyntheticCondition& c : cfg.conditions) n.push_back(c.name);
  return n;
}

// The bed of repeat r (1-based) of condition c (generator order).
std::uint64_t truth_bed(const SyntheticConfig& cfg, std::size_t c, int r) {
  return bed_seed(cfg.seed, cfg.beds, condition_rank(condition_names(cfg), cfg.conditions[c].name),
                  r - 1);
}

// One truth run: a condition of the generator and a repeat (its bed: truth_bed).
struct TruthRun {
  std::size_t condition;
  int repeat;
};

// The truth's runs as one sweep over (condition, repeat), the nuisance ripple on each.
scenarios::SweepConfig truth_sweep(const SyntheticConfig& cfg, std::vector<TruthRun>& runs) {
  scenarios::SweepConfig s;
  s.source_path = cfg.source_path;
  s.scenarios.push_back({"truth", cfg.scenario});
  s.set = cfg.set;
  for (const char* k : {"output.hdf5=false", "output.vtk=false", "output.plots=false",
                        "checkpoint.interval_s=0", "checkpoint.wall_interval_s=0"})
    s.set.emplace_back(k);
  if (cfg.speed_jitter_kmh > 0) {
    s.set.push_back("towing.fluctuation_kmh=" + scenarios::value_text(cfg.speed_jitter_kmh));
    s.set.push_back("towing.fluctuation_hz=" + scenarios::value_text(cfg.speed_jitter_hz));
  }
  s.jobs = cfg.jobs;
  const char* keys[] = {"slope_deg", "towing.speed_kmh", "planter.spring_precompression_mm",
                        "seed"};
  for (const char* k : keys) {
    scenarios::SweepVariable v;
    v.key = v.name = k;
    s.variables.push_back(v);
  }
  auto index_of = [](scenarios::SweepVariable& v, const std::string& text) {
    for (std::size_t k = 0; k < v.values.size(); ++k)
      if (v.values[k] == text) return k;
    v.values.push_back(text);
    v.set_values.push_back(text);
    return v.values.size() - 1;
  };
  runs.clear();
  for (std::size_t c = 0; c < cfg.conditions.size(); ++c)
    for (int r = 1; r <= cfg.repeats; ++r) {
      const SyntheticCondition& sc = cfg.conditions[c];
      s.rows.push_back(
          {index_of(s.variables[0], scenarios::value_text(sc.slope_deg)),
           index_of(s.variables[1], scenarios::value_text(sc.speed_kmh)),
           index_of(s.variables[2], scenarios::value_text(sc.spring_precompression_mm)),
           index_of(s.variables[3], std::to_string(truth_bed(cfg, c, r)))});
      runs.push_back({c, r});
    }
  return s;
}

std::vector<fs::path> truth_dirs(const SyntheticConfig& cfg, const scenarios::SweepConfig& s,
                                 const fs::path& out_dir) {
  // The resolved configuration, as the diagnosis keys its runs: a changed value must not meet
  // its old runs, while an edited comment or a reordered key reuses them.
  const std::string resolved = scenarios::load_furrow_config(cfg.scenario, cfg.set).resolved_yaml;
  std::vector<fs::path> out;
  for (const scenarios::SweepCase& c : scenarios::enumerate_cases(s))
    out.push_back(store_run_dir(out_dir / "truth_runs", cfg.scenario, resolved, c.sets));
  return out;
}

}  // namespace

std::vector<fs::path> truth_run_dirs(const SyntheticConfig& cfg, const fs::path& out_dir) {
  std::vector<TruthRun> runs;
  return truth_dirs(cfg, truth_sweep(cfg, runs), out_dir);
}

void generate_recordings(const SyntheticConfig& cfg, const fs::path& out_dir,
                         const std::string& executable, std::ostream& progress) {
  std::vector<TruthRun> runs;
  const scenarios::SweepConfig s = truth_sweep(cfg, runs);
  scenarios::SweepRunOptions so;
  so.case_dirs = truth_dirs(cfg, s, out_dir);
  so.executable = executable;
  so.jobs = cfg.jobs;
  so.threads = 1;
  so.prefix = "[truth] ";
  so.keep_unstable = true;  // a lost pass stays lost for this binary (SweepRunOptions)
  std::vector<std::size_t> all(runs.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  const auto res = scenarios::run_sweep_cases(s, all, so, progress);
  // A failed run is a lost pass, as a field trial loses one (a stone, a blocked opener): the
  // recordings go on without it, and truth.json says which. A condition left without a pass
  // cannot be recorded at all.
  std::vector<bool> lost(runs.size(), false);
  for (std::size_t k : res.failed) lost.at(k) = true;
  nlohmann::ordered_json lost_json = nlohmann::ordered_json::array();
  for (std::size_t c = 0; c < cfg.conditions.size(); ++c) {
    int kept = 0;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      if (runs[k].condition != c) continue;
      if (!lost[k]) {
        ++kept;
        continue;
      }
      const fs::path log = so.case_dirs[k] / "log.txt";
      progress << "synthesize: the truth run of " << cfg.conditions[c].name << " pass "
               << runs[k].repeat << " failed (see " << log.string()
               << "): that pass is lost, the recordings go on without it\n";
      lost_json.push_back({{"condition", cfg.conditions[c].name},
                           {"repeat", runs[k].repeat},
                           {"log", log.string()}});
    }
    if (kept == 0)
      throw std::runtime_error("every truth run of condition '" + cfg.conditions[c].name +
                               "' failed: see " + so.case_dirs.front().parent_path().string() +
                               "/run-*/log.txt");
  }

  // Recordings: resampled at the recorder's spacing, noise and registration error added.
  std::mt19937_64 rng(cfg.noise_seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::vector<io::Recording> recs;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    if (lost[k]) continue;
    const SyntheticCondition& sc = cfg.conditions[runs[k].condition];
    RunRecordings rr = run_recordings(so.case_dirs[k], sc.name, cfg.spacing_mm);
    io::Recording& r = rr.furrow;
    r.id = sc.name + "_" + std::to_string(runs[k].repeat);
    r.source = "";
    r.conditions.repeat = runs[k].repeat;
    r.conditions.soil_set = "field";
    // As the field sheet gives them, not as resolved (7 km/h is 7.0000000000000009 after a
    // round trip through m/s).
    r.conditions.slope_deg = sc.slope_deg;
    r.conditions.speed_kmh = sc.speed_kmh;
    r.conditions.spring_precompression_mm = sc.spring_precompression_mm;
    r.metadata["note"] = "synthetic (furrowsim synthesize)";
    const double offset = cfg.travel_offset_mm * uni(rng);
    for (io::RecordingColumn& col : r.columns) {
      double sd = 0.0;
      if (col.name == "depth_mm") sd = cfg.noise_depth_mm;
      if (col.name == "draft_N") sd = cfg.noise_draft_N;
      if (col.name == "vertical_N") sd = cfg.noise_vertical_N;
      if (col.name == "spring_deflection_mm") sd = cfg.noise_spring_mm;
      for (double& v : col.values) {
        if (col.name == "travel_mm")
          v += offset;
        else if (sd > 0)
          v += sd * gauss(rng);
      }
    }
    recs.push_back(r);
    for (io::Recording& p : rr.profile) {
      p.id = r.id + "_profile";
      p.conditions = r.conditions;
      for (double& v : p.columns[1].values) v += cfg.noise_profile_mm * gauss(rng);
      recs.push_back(p);
    }
  }
  const fs::path rec_dir = out_dir / "recordings";
  fs::remove_all(rec_dir);
  fs::create_directories(rec_dir);
  if (cfg.format == "hdf5") {
    io::write_recordings_hdf5(recs, rec_dir / "recordings.h5");
  } else {
    for (const io::Recording& r : recs) io::write_recording_csv(r, rec_dir / (r.id + ".csv"));
  }
  nlohmann::ordered_json t;
  t["mechanism"] = cfg.truth_mechanism;
  t["value"] = cfg.truth_value;
  t["scenario"] = cfg.scenario;
  t["set"] = cfg.set;
  t["beds"] = bed_sharing_name(cfg.beds);
  {
    nlohmann::ordered_json seeds;  // condition: its first and last bed
    for (std::size_t c = 0; c < cfg.conditions.size(); ++c)
      seeds[cfg.conditions[c].name] = {truth_bed(cfg, c, 1), truth_bed(cfg, c, cfg.repeats)};
    t["seeds"] = seeds;
  }
  t["lost_passes"] = lost_json;
  t["noise"] = {{"depth_mm", cfg.noise_depth_mm},
                {"draft_N", cfg.noise_draft_N},
                {"vertical_N", cfg.noise_vertical_N},
                {"spring_deflection_mm", cfg.noise_spring_mm},
                {"profile_mm", cfg.noise_profile_mm}};
  t["nuisance"] = {{"speed_jitter_kmh", cfg.speed_jitter_kmh},
                   {"speed_jitter_hz", cfg.speed_jitter_hz},
                   {"travel_offset_mm", cfg.travel_offset_mm}};
  scenarios::write_text_atomic(out_dir / "truth.json", t.dump(2) + "\n");
  progress << "synthesize: " << recs.size() << " recordings in " << rec_dir.string()
           << "; truth in " << (out_dir / "truth.json").string() << "\n";
}

CheckOutcome check_diagnosis(const fs::path& truth_json, const fs::path& diagnosis_json) {
  auto read = [](const fs::path& p) {
    std::ifstream f(p);
    if (!f) throw std::runtime_error(p.string() + ": cannot be read");
    return nlohmann::json::parse(f);
  };
  const nlohmann::json t = read(truth_json), d = read(diagnosis_json);
  const std::string truth = t.at("mechanism").get<std::string>();
  const double value = t.at("value").get<double>();
  const auto& ranking = d.at("ranking");
  const std::string leading = ranking.at("leading").get<std::string>();
  std::ostringstream text;
  nlohmann::ordered_json j;
  j["truth"] = {{"mechanism", truth}, {"value", value}};
  j["leading"] = leading;
  bool pass = true;
  auto criterion = [&](const std::string& name, bool ok, const std::string& detail) {
    text << (ok ? "PASS " : "FAIL ") << name << ": " << detail << "\n";
    j["criteria"].push_back({{"name", name}, {"passed", ok}, {"detail", detail}});
    pass = pass && ok;
  };
  if (truth == "none") {
    criterion("null case", !ranking.at("supported").get<bool>(),
              "verdict: " + ranking.at("verdict").get<std::string>());
  } else {
    criterion("ranked first", leading == truth,
              "leading '" + leading + "', concealed '" + truth + "'");
    // Key channels: per held-out condition, those where the base model's mismatch there is
    // significant (a channel already within noise cannot halve its error): one scored feature
    // at |z| ≥ the threshold, or its scored features together as improbable under noise as
    // that (P(χ²_n ≥ zᵀC⁻¹z) ≤ P(|N(0,1)| ≥ threshold), 0.0027 at 3σ; for one feature the same
    // rule). C is the features' bed-to-bed correlation the diagnosis estimated
    // (located.channels' chi2_correlated): a bed that runs deep moves every depth window, and
    // Σ z² would count that one offset once per window. The second half since 2026-12-22
    // (with Σ z², the features independent; the correlation since 2026-12-24): with one
    // feature's rule alone, a mismatch spread over four windows at 2.2σ each was not key, and
    // whether a channel was key depended on how many windows it was cut into
    // (docs/diagnosis.md, the thirteenth and fourteenth looks). A diagnosis.json without
    // located.channels (before 2026-12-24) is read with Σ z².
    const double thr = d.at("located").at("threshold_sigma").get<double>();
    std::vector<std::string> key;                                // "condition/channel"
    std::map<std::string, std::pair<double, int>> channel_chi2;  // Σ z², features
    for (const auto& r : d.at("located").at("residuals")) {
      if (!r.at("scored").get<bool>()) continue;
      const std::string k =
          r.at("condition").get<std::string>() + "/" + r.at("channel").get<std::string>();
      const double z = r.at("z").get<double>();
      auto& c = channel_chi2[k];
      c.first += z * z;
      ++c.second;
      if (std::abs(z) >= thr && std::find(key.begin(), key.end(), k) == key.end()) key.push_back(k);
    }
    const double tail = std::erfc(thr / std::sqrt(2.0));
    std::map<std::string, double> channel_p;  // "condition/channel" → its χ²'s tail
    if (d.at("located").contains("channels")) {
      for (const auto& c : d.at("located").at("channels"))
        channel_p[c.at("condition").get<std::string>() + "/" + c.at("channel").get<std::string>()] =
            c.at("p_correlated").get<double>();
    } else {
      for (const auto& [k, c] : channel_chi2)
        channel_p[k] =
            boost::math::cdf(boost::math::complement(boost::math::chi_squared(c.second), c.first));
    }
    for (const auto& [k, p] : channel_p)
      if (std::find(key.begin(), key.end(), k) == key.end() && p <= tail) key.push_back(k);
    // The fit and its errors count only for the named mechanism: a leader withdrawn by the
    // held-out check (ranking.leading "none", diagnosis/held_out_check.h) leaves its fit in
    // diagnosis.json, which says why, but nothing named was fitted.
    const bool fitted = !d.at("fit").is_null();
    const std::string fit_of = fitted ? d.at("fit").at("mechanism").get<std::string>() : "";
    const bool named_fit = fitted && fit_of == leading;
    const auto& imp = d.at("errors").at("improvement");
    int evaluated = 0;
    int held_out = 0;
    bool halved = true;
    std::ostringstream det;
    std::ostringstream all;  // every held-out channel, said when none is a key channel
    for (const auto& e : imp) {
      if (e.at("set").get<std::string>() != "held_out") continue;
      // Each entry read once; the same "condition channel" and "before -> after" in both texts.
      const std::string ch = e.at("channel").get<std::string>();
      const std::string cond = e.at("condition").get<std::string>();
      std::ostringstream change;
      change.precision(3);  // RMS z to 3 digits: the noise makes the 4th meaningless
      change << e.at("rms_z_before").get<double>() << " -> " << e.at("rms_z_after").get<double>();
      all << (held_out++ > 0 ? "; " : "") << cond << " " << ch << " " << change.str();
      if (std::find(key.begin(), key.end(), cond + "/" + ch) == key.end()) continue;
      ++evaluated;
      const double ratio = e.at("ratio").get<double>();
      det << (evaluated > 1 ? "; " : "") << cond << " " << ch << " RMS z " << change.str()
          << " (ratio " << ratio << ")";
      if (ratio > 0.5) halved = false;
    }
    // With a fit but no key channel the criterion cannot be tested on this case: still not a
    // pass (nothing was shown to halve), but said apart from "no fit", with the numbers.
    std::string halved_detail = det.str();
    if (fitted && !named_fit)
      halved_detail = "the fitted " + fit_of + " is not named (withdrawn: diagnosis.json " +
                      "ranking.withdrawn), so no held-out errors of a named mechanism";
    else if (evaluated == 0)
      halved_detail = held_out == 0
                          ? std::string("no fit, so no held-out errors")
                          : "not testable: no held-out channel's base-model mismatch "
                            "reaches " +
                                scenarios::format_number(thr) +
                                "σ, in one feature or over its features (held-out RMS z " +
                                all.str() + ")";
    criterion("held-out error halved", named_fit && evaluated > 0 && halved, halved_detail);
    bool within = false;
    std::string fit_detail =
        fitted && !named_fit ? "the fitted " + fit_of + " is not named" : std::string("no fit");
    if (named_fit && fit_of == truth) {
      const double lo = d.at("fit").at("interval")[0].get<double>();
      const double hi = d.at("fit").at("interval")[1].get<double>();
      within = lo <= value && value <= hi;
      std::ostringstream os;
      os << "fitted " << d.at("fit").at("theta").get<double>() << " [" << lo << ", " << hi
         << "], truth " << value;
      fit_detail = os.str();
    }
    criterion("truth within interval", within, fit_detail);
  }
  j["passed"] = pass;
  return {pass, text.str(), j.dump(2)};
}

}  // namespace furrow::diagnosis
