#include "scenarios/lab_measurement.h"

#include <cmath>
#include <cstdio>

namespace furrow::scenarios {

std::optional<Measurement> read_measurement(const ConfigMap& root, std::string quantity,
                                            std::string unit) {
  if (!root.has("measured")) return std::nullopt;
  const std::string value_key = "value_" + unit, sd_key = "sd_" + unit;
  const ConfigMap m = root.map("measured", {value_key, sd_key, "source"});
  Measurement out;
  out.quantity = std::move(quantity);
  out.value = m.number(value_key, Range::any());
  if (m.has(sd_key)) out.sd = m.number(sd_key, Range::closed(0.0, 1e300));
  out.source = m.has("source") ? m.string("source") : std::string();
  out.unit = std::move(unit);
  return out;
}

void add_measurement(nlohmann::json& summary, const std::optional<Measurement>& m,
                     double simulated) {
  if (!m) return;
  nlohmann::json j = {{"value", m->value}, {"unit", m->unit}, {"source", m->source}};
  j["sd"] = m->sd ? nlohmann::json(*m->sd) : nlohmann::json(nullptr);
  summary["measured"] = j;
  summary["relative_error"] =
      m->value != 0.0 ? nlohmann::json((simulated - m->value) / m->value) : nlohmann::json(nullptr);
  if (m->sd && *m->sd > 0.0) summary["error_in_sd"] = (simulated - m->value) / *m->sd;
}

std::string measurement_line(const std::optional<Measurement>& m, std::string_view quantity,
                             std::string_view unit, double simulated) {
  char buf[256];
  std::snprintf(buf, sizeof buf, "%.*s %.4g %.*s", static_cast<int>(quantity.size()),
                quantity.data(), simulated, static_cast<int>(unit.size()), unit.data());
  std::string s = buf;
  if (m) {
    std::snprintf(buf, sizeof buf, " vs measured %.4g %s", m->value, m->unit.c_str());
    s += buf;
    if (m->value != 0.0) {
      std::snprintf(buf, sizeof buf, " (%+.1f %%)", 100.0 * (simulated - m->value) / m->value);
      s += buf;
    }
  }
  return s;
}

}  // namespace furrow::scenarios
