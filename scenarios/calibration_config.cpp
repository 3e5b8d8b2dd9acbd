#include "scenarios/calibration_config.h"

#include "scenarios/config_reader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <filesystem>
#include <map>

namespace furrow::scenarios {

namespace fs = std::filesystem;

namespace {

bool response_surface_design(doe::DesignType t) {
  return t == doe::DesignType::FaceCentredComposite || t == doe::DesignType::RotatableComposite ||
         t == doe::DesignType::BoxBehnken;
}

}  // namespace

std::size_t materials_set_entries(const std::string& scenario_path) {
  const ConfigSource src = load_config_file(scenario_path);
  if (!src.root.IsMap() || !src.root["materials_set"]) return 0;
  const YAML::Node ms = src.root["materials_set"];
  return ms.IsSequence() ? ms.size() : 0;
}

std::string value_text(double x) {
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, x);
  return std::string(buf, r.ptr);
}

CalibrationConfig load_calibration_config(const std::string& path, int default_jobs) {
  const ConfigReader reader(load_config_file(path));
  CalibrationConfig cfg;
  cfg.source_path = path;
  const fs::path base = fs::absolute(fs::path(path)).parent_path();
  const ConfigMap root =
      reader.root({"kind", "scenario", "set", "response", "target", "goal", "factors", "design",
                   "model", "verify", "verify_replicates", "parallel"});
  root.choice("kind", {"calibration"});

  {
    const ConfigValue v = root.at("scenario", "a scenario file path, relative to this file");
    const std::string name = v.string();
    fs::path p(name);
    if (p.is_relative()) p = base / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      v.fail("scenario file not found (looked for '" + p.string() + "')",
             "a scenario file path, relative to the calibration file's directory");
    cfg.scenario = {name, p.string()};
  }
  if (const auto sets = root.find("set")) {
    for (const ConfigValue& v : sets->list(0)) {
      const std::string arg = v.string();
      const std::size_t eq = arg.find('=');
      if (eq == std::string::npos || eq == 0)
        v.fail("malformed override", "key.path=value, e.g. particles.particle_scale=3");
      check_override_key(v, arg.substr(0, eq));
      if (arg.rfind("materials_set", 0) == 0)
        v.fail("overrides materials_set, which the material factors append to",
               "material-set changes common to every case in the scenario file's own "
               "materials_set list");
      cfg.set.push_back(arg);
    }
  }
  cfg.response = root.string("response");

  const std::string goal = root.choice("goal", {"target", "minimize", "maximize"}, "target");
  cfg.goal = goal == "target"     ? CalibrationGoal::target
             : goal == "minimize" ? CalibrationGoal::minimize
                                  : CalibrationGoal::maximize;
  if (cfg.goal == CalibrationGoal::target) {
    cfg.target = root.number("target", Range::any());
  } else if (root.has("target")) {
    root.at("target", "").fail("a target with goal " + goal, "no target, or goal: target");
  }

  for (const ConfigValue& item : root.list("factors", 1)) {
    const ConfigMap m = item.map({"name", "key", "material_key", "low", "high"});
    CalibrationFactor f;
    f.name = m.string("name");
    if (m.has("key") == m.has("material_key"))
      item.fail("a factor needs exactly one of key and material_key",
                "key: <scenario key path> or material_key: <material-set key path>");
    if (m.has("key")) {
      f.key = m.string("key");
      check_override_key(m.at("key", ""), f.key);
      for (const std::string& s : cfg.set)
        if (s.substr(0, s.find('=')) == f.key)
          m.at("key", "").fail("key is also in set", "a key not overridden for every case");
    } else {
      f.material_key = m.string("material_key");
      check_override_key(m.at("material_key", ""), f.material_key);
    }
    f.low = m.number("low", Range::any());
    f.high = m.number("high", Range::any());
    if (!(f.high > f.low))
      m.at("high", "").fail("not above low (" + value_text(f.low) + ")", "high > low");
    for (const CalibrationFactor& o : cfg.factors) {
      if (o.name == f.name) m.at("name", "").fail("duplicate factor name", "each name once");
      if ((!f.key.empty() && o.key == f.key) ||
          (!f.material_key.empty() && o.material_key == f.material_key))
        item.fail("duplicate factor key", "each key varied by one factor only");
    }
    cfg.factors.push_back(f);
  }
  if (cfg.factors.size() > 20)
    root.at("factors", "").fail(std::to_string(cfg.factors.size()) + " factors", "1 to 20");

  const ConfigMap d = root.map("design", {"type", "center_points", "runs", "generators",
                                          "randomize", "seed", "seed_per_run"});
  {
    const std::string type = d.choice("type", {"pb", "full", "fractional", "ccf", "ccd", "bbd"},
                                      cfg.factors.size() >= 3 ? "bbd" : "ccf");
    cfg.design.type = doe::parse_design_type(type);
  }
  cfg.design.factors = static_cast<int>(cfg.factors.size());
  cfg.design.centre_points = static_cast<int>(
      d.integer("center_points", 0, 100, response_surface_design(cfg.design.type) ? 3 : 0));
  cfg.design.runs = static_cast<int>(d.integer("runs", 0, 10000, 0));
  if (d.has("generators")) cfg.design.generators = doe::split_generators(d.string("generators"));
  cfg.design.randomise = d.boolean("randomize", true);
  cfg.design.seed = d.uint64("seed", 1);
  if (d.has("seed_per_run")) {
    cfg.seed_key = d.string("seed_per_run");
    check_override_key(d.at("seed_per_run", ""), cfg.seed_key);
    for (const CalibrationFactor& f : cfg.factors)
      if (f.key == cfg.seed_key)
        d.at("seed_per_run", "").fail("also a factor's key", "a key no factor varies");
  }

  const std::string model =
      root.choice("model", {"linear", "interaction", "quadratic"},
                  response_surface_design(cfg.design.type) ? "quadratic" : "linear");
  cfg.model = doe::parse_model_order(model);

  // Build the design now: a design the factors do not allow, or a model it cannot estimate,
  // must stop here and not after hours of cases.
  doe::Design design;
  try {
    design = doe::make_design(cfg.design);
  } catch (const doe::DesignError& e) {
    d.at("type", "").fail(e.what(), "a design these factors allow (docs/doe.md)");
  }
  {
    const std::size_t terms =
        doe::model_terms(cfg.model, std::vector<std::string>(cfg.factors.size(), "x")).size();
    Eigen::VectorXd probe(static_cast<Eigen::Index>(design.runs()));
    for (Eigen::Index i = 0; i < probe.size(); ++i) probe[i] = std::sin(1.0 + 3.7 * double(i));
    try {
      std::vector<std::string> names;
      for (const CalibrationFactor& f : cfg.factors) names.push_back(f.name);
      doe::FitOptions opts;
      opts.model = cfg.model;
      opts.coded = true;
      (void)doe::fit_response_surface(design.coded, probe, names, "probe", opts);
    } catch (const std::exception& e) {
      root.at("model", "")
          .fail(std::string("the design cannot estimate it: ") + e.what(),
                "a model with at most as many terms (" + std::to_string(terms) +
                    " asked) as the design has distinct points, not aliased: "
                    "linear for two-level designs, quadratic for ccf/ccd/bbd");
    }
  }

  cfg.verify = root.boolean("verify", true);
  cfg.verify_replicates = static_cast<int>(root.integer("verify_replicates", 1, 100, 1));
  if (cfg.verify_replicates > 1 && cfg.seed_key.empty())
    root.at("verify_replicates", "")
        .fail("replicates of one seed agree exactly",
              "1, or design.seed_per_run so that each replicate is another sample");
  const ConfigMap par = root.map("parallel", {"jobs", "threads_per_job"});
  cfg.jobs = static_cast<int>(par.integer("jobs", 1, 1024, std::max(1, default_jobs)));
  cfg.threads_per_job = static_cast<int>(par.integer("threads_per_job", 1, 1024, 1));
  cfg.materials_set_base = materials_set_entries(cfg.scenario.path);
  return cfg;
}

std::vector<doe::Factor> design_factors(const CalibrationConfig& cfg) {
  std::vector<doe::Factor> out;
  for (const CalibrationFactor& f : cfg.factors) out.push_back({f.name, f.low, f.high});
  return out;
}

namespace {

// The sweep without variables' values: scenario, common sets, parallelism.
SweepConfig base_sweep(const CalibrationConfig& cfg) {
  SweepConfig s;
  s.source_path = cfg.source_path;
  s.scenarios = {cfg.scenario};
  s.set = cfg.set;
  s.metrics = {cfg.response};
  s.jobs = cfg.jobs;
  s.threads_per_job = cfg.threads_per_job;
  std::size_t material = 0;
  for (const CalibrationFactor& f : cfg.factors) {
    SweepVariable v;
    v.name = f.name;
    v.numeric = true;
    if (!f.key.empty()) {
      v.key = f.key;
    } else {  // appended to the scenario's materials_set list, in factor order
      v.key = "materials_set[" + std::to_string(cfg.materials_set_base + material++) + "]";
    }
    s.variables.push_back(std::move(v));
  }
  return s;
}

void add_value(SweepVariable& v, const CalibrationFactor& f, double x) {
  const std::string text = value_text(x);
  v.values.push_back(text);
  v.numbers.push_back(x);
  // A material key goes in as one quoted list entry: 'interactions[0].static_friction=0.5'.
  v.set_values.push_back(f.key.empty() ? "'" + f.material_key + "=" + text + "'" : text);
}

}  // namespace

SweepConfig design_sweep(const CalibrationConfig& cfg, const doe::Design& design) {
  SweepConfig s = base_sweep(cfg);
  const Eigen::MatrixXd natural = doe::decode(design.coded, design_factors(cfg));
  std::vector<std::map<double, std::size_t>> levels(cfg.factors.size());
  for (std::size_t j = 0; j < cfg.factors.size(); ++j) {
    for (Eigen::Index i = 0; i < natural.rows(); ++i)
      levels[j].emplace(natural(i, static_cast<Eigen::Index>(j)), 0);
    std::size_t k = 0;
    for (auto& [x, index] : levels[j]) {
      index = k++;
      add_value(s.variables[j], cfg.factors[j], x);
    }
  }
  if (!cfg.seed_key.empty()) {  // run r: seed r + 1
    SweepVariable seed;
    seed.key = cfg.seed_key;
    seed.name = "seed";
    seed.numeric = true;
    for (std::size_t r = 0; r < design.runs(); ++r) {
      seed.values.push_back(std::to_string(r + 1));
      seed.set_values.push_back(std::to_string(r + 1));
      seed.numbers.push_back(static_cast<double>(r + 1));
    }
    s.variables.push_back(std::move(seed));
  }
  for (std::size_t run = 0; run < design.runs(); ++run) {
    const auto r = static_cast<Eigen::Index>(design.run_order[run]);
    std::vector<std::size_t> row;
    for (std::size_t j = 0; j < cfg.factors.size(); ++j)
      row.push_back(levels[j].at(natural(r, static_cast<Eigen::Index>(j))));
    if (!cfg.seed_key.empty()) row.push_back(run);
    s.rows.push_back(std::move(row));
  }
  return s;
}

SweepConfig point_sweep(const CalibrationConfig& cfg, const std::vector<double>& natural,
                        std::size_t design_runs) {
  SweepConfig s = base_sweep(cfg);
  for (std::size_t j = 0; j < cfg.factors.size(); ++j)
    add_value(s.variables[j], cfg.factors[j], natural.at(j));
  const auto n = static_cast<std::size_t>(cfg.verify_replicates);
  if (!cfg.seed_key.empty()) {
    SweepVariable seed;
    seed.key = cfg.seed_key;
    seed.name = "seed";
    seed.numeric = true;
    for (std::size_t i = 0; i < n; ++i) {
      const std::string text = std::to_string(design_runs + 1 + i);
      seed.values.push_back(text);
      seed.set_values.push_back(text);
      seed.numbers.push_back(static_cast<double>(design_runs + 1 + i));
    }
    s.variables.push_back(std::move(seed));
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::size_t> row(cfg.factors.size(), 0);
    if (!cfg.seed_key.empty()) row.push_back(i);
    s.rows.push_back(std::move(row));
  }
  return s;
}

}  // namespace furrow::scenarios
