#include "diagnosis/features_document.h"

namespace furrow::diagnosis {

using nlohmann::ordered_json;

namespace {

// name, condition, channel, segment, unit, value and se (in unit), spread (unit), repeats,
// scored.
ordered_json feature_json(const Feature& f) {
  return {{"name", f.name},       {"condition", f.condition}, {"channel", f.channel},
          {"segment", f.segment}, {"unit", f.unit},           {"value", f.value},
          {"se", f.se},           {"spread", f.spread},       {"repeats", f.repeats},
          {"scored", f.scored}};
}

}  // namespace

ordered_json feature_settings_json(const FeatureSettings& s) {
  return {{"steady_start_mm", s.steady_start_mm},
          {"steady_end_mm", s.steady_end_mm},
          {"entry_mm", s.entry_mm},
          {"windows", s.windows},
          {"batches", s.batches},
          {"floor_half_width_mm", s.floor_half_width_mm},
          {"wall_half_width_mm", s.wall_half_width_mm},
          {"ridge_half_width_mm", s.ridge_half_width_mm}};
}

ordered_json features_document(const std::vector<io::Recording>& recs, const FeatureSettings& s) {
  ordered_json doc;
  doc["settings"] = feature_settings_json(s);
  ordered_json per = ordered_json::array();
  for (const io::Recording& r : recs) {
    ordered_json f = ordered_json::array();
    for (const Feature& x : recording_features(r, s)) f.push_back(feature_json(x));
    per.push_back({{"source", r.source},
                   {"id", r.id},
                   {"kind", r.kind},
                   {"condition", r.conditions.condition},
                   {"repeat", r.conditions.repeat},
                   {"features", f}});
  }
  doc["recordings"] = per;
  ordered_json combined = ordered_json::array();
  for (const Feature& x : combine_recordings(recs, s)) combined.push_back(feature_json(x));
  doc["conditions"] = combined;
  return doc;
}

}  // namespace furrow::diagnosis
