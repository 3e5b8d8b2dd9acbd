#include "scenarios/sweep_config.h"

#include "scenarios/config_reader.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <filesystem>
#include <regex>

namespace furrow::scenarios {

namespace fs = std::filesystem;

namespace {

// A plain (unquoted) YAML scalar that reads fully as a finite decimal number.
bool plain_number(const YAML::Node& n, double& out) {
  if (!n.IsScalar() || n.Tag() == "!") return false;
  const std::string& s = n.Scalar();
  const char* end = s.data() + s.size();
  const auto [ptr, ec] = std::from_chars(s.data(), end, out);
  return ec == std::errc() && ptr == end && std::isfinite(out);
}

// The value as `--set` text: apply_overrides parses it back as YAML to the same node.
std::string override_text(const YAML::Node& n) {
  if (n.IsScalar() && n.Tag() != "!") return n.Scalar();
  YAML::Emitter out;
  out.SetMapFormat(YAML::Flow);
  out.SetSeqFormat(YAML::Flow);
  if (n.IsScalar()) out << YAML::DoubleQuoted;
  out << n;
  return out.c_str();
}

}  // namespace

void check_override_key(const ConfigValue& key_value, const std::string& key) {
  static const std::regex kPath(R"([^.\[\]=\s]+(\[[0-9]+\])*(\.[^.\[\]=\s]+(\[[0-9]+\])*)*)");
  if (!std::regex_match(key, kPath))
    key_value.fail("malformed key",
                   "a dotted scenario key path, e.g. towing.speed_kmh or "
                   "particles.size_classes[0].radius_mm");
}

SweepConfig load_sweep_config(const std::string& path, int default_jobs) {
  const ConfigReader reader(load_config_file(path));
  SweepConfig cfg;
  cfg.source_path = path;
  const fs::path base = fs::absolute(fs::path(path)).parent_path();

  const ConfigMap root =
      reader.root({"kind", "scenarios", "variables", "set", "metrics", "parallel"});
  root.choice("kind", {"sweep"});

  for (const ConfigValue& v : root.list("scenarios", 1)) {
    constexpr const char* kExpected =
        "a scenario file path, relative to the sweep file's directory (e.g. planter.yaml)";
    if (!v.is_scalar() || v.node().Scalar().empty()) v.fail("wrong type", kExpected);
    const std::string name = v.string();
    for (const SweepScenario& s : cfg.scenarios)
      if (s.name == name) v.fail("duplicate scenario", "each scenario file listed once");
    fs::path p(name);
    if (p.is_relative()) p = base / p;
    p = p.lexically_normal();
    std::error_code ec;
    if (!fs::is_regular_file(p, ec))
      v.fail("scenario file not found (looked for '" + p.string() + "')", kExpected);
    cfg.scenarios.push_back({name, p.string()});
  }

  if (const auto vars = root.find("variables")) {
    for (const ConfigValue& item : vars->list(0)) {
      const ConfigMap m = item.map({"key", "values", "name", "template"});
      const ConfigValue key_value = m.at("key", "a dotted scenario key path");
      const std::string key = m.string("key");
      check_override_key(key_value, key);
      for (const SweepVariable& other : cfg.variables)
        if (other.key == key)
          key_value.fail("duplicate variable key", "each key swept by one variable only");
      SweepVariable var;
      var.key = key;
      var.name = m.string("name", key);
      for (const SweepVariable& other : cfg.variables)
        if (other.name == var.name)
          m.at("name", "").fail("duplicate variable name", "each column name once");
      const std::string tmpl = m.string("template", "{}");
      const std::size_t hole = tmpl.find("{}");
      if (hole == std::string::npos || tmpl.find("{}", hole + 2) != std::string::npos)
        m.at("template", "")
            .fail(
                "malformed template",
                "text with exactly one {} where the value goes, e.g. spring.precompression_mm={}");
      var.numeric = true;
      for (const ConfigValue& v : m.list("values", 1)) {
        if (v.node().IsNull()) v.fail("empty value", "a YAML value (number, string or list)");
        const std::string text = override_text(v.node());
        if (std::find(var.values.begin(), var.values.end(), text) != var.values.end())
          v.fail("duplicate value", "each value once (a repeat would run the same case twice)");
        var.values.push_back(text);
        var.set_values.push_back(tmpl.substr(0, hole) + text + tmpl.substr(hole + 2));
        double x = 0;
        if (plain_number(v.node(), x)) {
          var.numbers.push_back(x);
        } else {
          var.numeric = false;
        }
        v.record(v.node());
      }
      if (!var.numeric) var.numbers.clear();
      cfg.variables.push_back(std::move(var));
    }
  }

  if (const auto sets = root.find("set")) {
    for (const ConfigValue& v : sets->list(0)) {
      const std::string arg = v.string();
      const std::size_t eq = arg.find('=');
      if (eq == std::string::npos || eq == 0)
        v.fail("malformed override", "key.path=value, e.g. time.duration_s=1.0");
      check_override_key(v, arg.substr(0, eq));
      for (const SweepVariable& var : cfg.variables)
        if (var.key == arg.substr(0, eq))
          v.fail("key is also a swept variable",
                 "a key not in variables (a variable sets its own value per case)");
      cfg.set.push_back(arg);
    }
  }

  if (const auto metrics = root.find("metrics")) {
    for (const ConfigValue& v : metrics->list(1)) {
      const std::string name = v.string();
      if (std::find(cfg.metrics.begin(), cfg.metrics.end(), name) != cfg.metrics.end())
        v.fail("duplicate metric", "each summary.json key once");
      cfg.metrics.push_back(name);
    }
  }

  const ConfigMap par = root.map("parallel", {"jobs", "threads_per_job"});
  cfg.jobs = static_cast<int>(par.integer("jobs", 1, 1024, std::max(1, default_jobs)));
  cfg.threads_per_job = static_cast<int>(par.integer("threads_per_job", 1, 1024, 1));
  return cfg;
}

}  // namespace furrow::scenarios
