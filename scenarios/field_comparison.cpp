#include "scenarios/field_comparison.h"

#include "scenarios/config_reader.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <utility>

namespace furrow::scenarios {

namespace {

constexpr double kSlopeMatchDeg = 0.01;
constexpr const char* kNoField = "n/a (the study gives no field value)";

struct StatKeys {
  const char* key;        // file key and JSON key
  const char* error_key;  // key under study_relative_error_pct
  const char* label;      // table row
  std::optional<double> DepthStatValues::*member;
};
constexpr std::array<StatKeys, 3> kStats{{
    {"depth_mean_mm", "depth_mean", "mean depth (mm)", &DepthStatValues::depth_mean_mm},
    {"qualified_rate_pct", "qualified_rate", "qualified rate (%)",
     &DepthStatValues::qualified_rate_pct},
    {"cv_pct", "cv", "CV (%)", &DepthStatValues::cv_pct},
}};

// Field values are denominators of relative errors: > 0. Simulated and error values ≥ 0.
DepthStatValues read_values(const ConfigMap& parent, const char* section, bool field) {
  const ConfigMap m = parent.map(section, {"depth_mean_mm", "qualified_rate_pct", "cv_pct"});
  DepthStatValues v;
  for (const StatKeys& s : kStats) {
    const Range range = std::string_view(s.key) == "qualified_rate_pct"
                            ? (field ? Range::open_closed(0, 100) : Range::closed(0, 100))
                            : (field ? Range::above(0) : Range::at_least(0));
    if (const auto value = m.find(s.key)) v.*s.member = value->number(range);
  }
  return v;
}

DepthStatValues read_errors(const ConfigMap& parent) {
  const ConfigMap m =
      parent.map("study_relative_error_pct", {"depth_mean", "qualified_rate", "cv"});
  DepthStatValues v;
  for (const StatKeys& s : kStats)
    if (const auto value = m.find(s.error_key)) v.*s.member = value->number(Range::at_least(0));
  return v;
}

std::string fixed2(double v) {
  if (!std::isfinite(v)) return "n/a";
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.2f", v);
  return buf;
}

std::string pct(const std::optional<double>& v) { return v ? fixed2(*v) + " %" : "n/a"; }

nlohmann::json opt_json(const std::optional<double>& v) {
  return v && std::isfinite(*v) ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

}  // namespace

coupling::DepthStatsSettings FieldData::depth_settings() const {
  return {target_depth_mm * 1e-3, tolerance_mm * 1e-3};
}

const FieldCondition* FieldData::find(std::string_view name) const {
  for (const FieldCondition& c : conditions)
    if (c.name == name) return &c;
  return nullptr;
}

FieldData load_field_data(const std::string& path) {
  ConfigReader reader(load_config_file(path));  // a missing file: ConfigError naming it
  const ConfigMap root = reader.root({"kind", "study", "target_depth_mm", "tolerance_mm",
                                      "sampling_areas", "points_per_area", "conditions"});
  root.choice("kind", {"field_measurements"}, std::string_view("field_measurements"));
  FieldData d;
  d.file = path;
  d.study = root.string("study", std::string());
  d.target_depth_mm = root.number("target_depth_mm", Range::above(0));
  d.tolerance_mm = root.number("tolerance_mm", Range::at_least(0));
  if (root.has("sampling_areas")) d.sampling_areas = root.integer("sampling_areas", 1, 1000000);
  if (root.has("points_per_area")) d.points_per_area = root.integer("points_per_area", 1, 1000000);
  for (const ConfigValue& item : root.list("conditions", 1)) {
    const ConfigMap c =
        item.map({"name", "slope_deg", "field", "study_simulated", "study_relative_error_pct"});
    FieldCondition fc;
    fc.name = c.string("name");
    if (fc.name.empty()) c.at("name", "").fail("empty condition name", "a name such as uphill");
    if (d.find(fc.name) != nullptr)
      c.at("name", "").fail("duplicate condition name", "each condition named once");
    fc.slope_deg = c.number("slope_deg", Range::open(-90, 90));
    fc.field = read_values(c, "field", true);
    fc.study_simulated = read_values(c, "study_simulated", false);
    fc.study_relative_error_pct = read_errors(c);
    d.conditions.push_back(std::move(fc));
  }
  return d;
}

std::filesystem::path default_field_file() {
  if (const char* env = std::getenv("FURROW_MODELS_DIR"); env != nullptr && *env != '\0')
    return std::filesystem::path(env) / "field" / "clay_study_field.yaml";
  return std::filesystem::path(FURROW_MODELS_DIR) / "field" / "clay_study_field.yaml";
}

SimulatedCondition simulated_condition(std::string name, double slope_deg,
                                       const coupling::DepthStats& stats) {
  SimulatedCondition s;
  s.name = std::move(name);
  s.slope_deg = slope_deg;
  s.depth_mean_mm = stats.mean * 1e3;
  s.qualified_rate_pct = stats.qualified_rate * 100.0;
  s.cv_pct = stats.cv * 100.0;  // NaN stays NaN
  s.samples = stats.samples;
  return s;
}

double relative_error_pct(double simulated, double field) {
  if (!(field > 0.0) || !std::isfinite(field))
    throw std::invalid_argument("relative_error_pct: field value " + format_number(field) +
                                "; expected a finite value > 0");
  return std::abs(simulated - field) / field * 100.0;
}

FieldComparison compare_with_field(const FieldData& field,
                                   std::span<const SimulatedCondition> simulated) {
  FieldComparison out;
  out.field_file = field.file;
  out.study = field.study;
  out.target_depth_mm = field.target_depth_mm;
  out.tolerance_mm = field.tolerance_mm;
  for (const SimulatedCondition& sim : simulated) {
    const FieldCondition* fc = field.find(sim.name);
    if (fc == nullptr) {
      std::string names;
      for (const FieldCondition& c : field.conditions)
        names += (names.empty() ? "" : ", ") + c.name;
      throw std::invalid_argument("compare_with_field: " + field.file + " has no condition '" +
                                  sim.name + "'; expected one of: " + names);
    }
    for (const ConditionComparison& done : out.conditions)
      if (done.name == sim.name)
        throw std::invalid_argument("compare_with_field: simulated condition '" + sim.name +
                                    "' given twice; expected each condition once");
    if (!(std::abs(sim.slope_deg - fc->slope_deg) <= kSlopeMatchDeg))
      throw std::invalid_argument("compare_with_field: simulated '" + sim.name + "' has slope " +
                                  format_number(sim.slope_deg) + "°, " + field.file +
                                  " has conditions." + sim.name +
                                  ".slope_deg = " + format_number(fc->slope_deg) +
                                  "°; expected the same slope (within 0.01°)");
    ConditionComparison cc;
    cc.name = sim.name;
    cc.slope_deg = sim.slope_deg;
    cc.samples = sim.samples;
    const std::array<double, 3> values{sim.depth_mean_mm, sim.qualified_rate_pct, sim.cv_pct};
    for (std::size_t i = 0; i < kStats.size(); ++i) {
      const StatKeys& s = kStats[i];
      ComparisonRow r;
      r.key = s.key;
      r.label = s.label;
      r.simulated = values[i];
      r.field = fc->field.*s.member;
      r.study_simulated = fc->study_simulated.*s.member;
      if (r.field && std::isfinite(r.simulated))
        r.relative_error = relative_error_pct(r.simulated, *r.field);
      if (const auto given = fc->study_relative_error_pct.*s.member) {
        r.study_relative_error = given;
        r.study_relative_error_given = true;
      } else if (r.field && r.study_simulated) {
        r.study_relative_error = relative_error_pct(*r.study_simulated, *r.field);
      }
      cc.rows.push_back(std::move(r));
    }
    out.conditions.push_back(std::move(cc));
  }
  return out;
}

std::string comparison_table(const FieldComparison& c) {
  using Line = std::array<std::string, 6>;
  std::vector<std::pair<std::string, std::vector<Line>>> blocks;
  const Line head{"quantity", "simulated", "field", "rel. error", "study sim.", "study rel. error"};
  std::array<std::size_t, 6> width{};
  for (std::size_t k = 0; k < head.size(); ++k) width[k] = head[k].size();
  for (const ConditionComparison& cc : c.conditions) {
    std::vector<Line> lines;
    for (const ComparisonRow& r : cc.rows) {
      Line l{r.label,
             fixed2(r.simulated),
             r.field ? fixed2(*r.field) : kNoField,
             pct(r.relative_error),
             r.study_simulated ? fixed2(*r.study_simulated) : "n/a",
             pct(r.study_relative_error) + (r.study_relative_error_given ? " (given)" : "")};
      for (std::size_t k = 0; k < l.size(); ++k) width[k] = std::max(width[k], l[k].size());
      lines.push_back(std::move(l));
    }
    blocks.emplace_back(cc.name + ", slope " + format_number(cc.slope_deg) + "° (" +
                            std::to_string(cc.samples) + " sampled depths)",
                        std::move(lines));
  }
  const auto row = [&](const Line& l) {
    std::string s = " ";
    for (std::size_t k = 0; k < l.size(); ++k) {
      s += " " + l[k];
      if (k + 1 < l.size()) s += std::string(width[k] - l[k].size() + 1, ' ');
    }
    return s + "\n";
  };
  std::string out = "Furrow depth: simulated vs field (field data: " + c.field_file + ")\n";
  if (!c.study.empty()) out += "source: " + c.study + "\n";
  out += "qualified: within ±" + format_number(c.tolerance_mm) + " mm of " +
         format_number(c.target_depth_mm) +
         " mm; rel. error = |simulated - field| / field x 100 %\n"
         "study sim.: the study's own co-simulation; its rel. error computed from its values, "
         "or as the study gives it (given)\n";
  for (const auto& [title, lines] : blocks) {
    out += "\n" + title + "\n" + row(head);
    for (const Line& l : lines) out += row(l);
  }
  return out;
}

nlohmann::json comparison_json(const FieldComparison& c) {
  nlohmann::json j;
  j["field_file"] = c.field_file;
  j["study"] = c.study;
  j["target_depth_mm"] = c.target_depth_mm;
  j["tolerance_mm"] = c.tolerance_mm;
  j["relative_error_definition"] = "|simulated - field| / field * 100";
  j["conditions"] = nlohmann::json::array();
  for (const ConditionComparison& cc : c.conditions) {
    nlohmann::json jc;
    jc["name"] = cc.name;
    jc["slope_deg"] = cc.slope_deg;
    jc["samples"] = cc.samples;
    for (const ComparisonRow& r : cc.rows) {
      nlohmann::json m;
      m["simulated"] = opt_json(r.simulated);
      m["field"] = opt_json(r.field);
      m["relative_error_pct"] = opt_json(r.relative_error);
      m["study_simulated"] = opt_json(r.study_simulated);
      m["study_relative_error_pct"] = opt_json(r.study_relative_error);
      m["study_relative_error_source"] =
          r.study_relative_error
              ? nlohmann::json(r.study_relative_error_given ? "study" : "computed")
              : nlohmann::json(nullptr);
      jc["metrics"][r.key] = std::move(m);
    }
    j["conditions"].push_back(std::move(jc));
  }
  return j;
}

}  // namespace furrow::scenarios
