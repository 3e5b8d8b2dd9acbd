// `furrowsim features` (diagnosis/features_document.h): the JSON carries exactly the features
// the diagnosis computes, per recording and per condition (its serialisation, checked against
// the feature code; the feature values themselves are test_features.cpp's).
#include "diagnosis/features_document.h"
#include "support/depth_recording.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace furrow;
using namespace furrow::diagnosis;

TEST_CASE("the features document lists each recording's features and each condition's",
          "[diagnosis]") {
  FeatureSettings s;
  s.steady_start_mm = 280;
  s.steady_end_mm = 440;
  s.entry_mm = 60;
  const std::vector<io::Recording> recs = {
      test::depth_recording("up", 1, [](double x) { return 10.0 + 0.01 * x; }),
      test::depth_recording("up", 2, [](double x) { return 11.0 + std::sin(x / 7.0); }),
      test::depth_recording("down", 1, [](double x) { return x < 360 ? 14.0 : 16.0; })};
  const nlohmann::ordered_json doc = features_document(recs, s);
  CHECK(doc["settings"]["steady_end_mm"] == 440.0);
  CHECK(doc["settings"]["entry_mm"] == 60.0);
  REQUIRE(doc["recordings"].size() == 3);
  for (std::size_t k = 0; k < recs.size(); ++k) {
    const auto& r = doc["recordings"][k];
    CHECK(r["id"] == recs[k].id);
    CHECK(r["condition"] == recs[k].conditions.condition);
    CHECK(r["repeat"] == recs[k].conditions.repeat);
    const FeatureSet f = recording_features(recs[k], s);
    REQUIRE(r["features"].size() == f.size());
    for (std::size_t j = 0; j < f.size(); ++j) {
      INFO(f[j].name);
      CHECK(r["features"][j]["name"] == f[j].name);
      CHECK(r["features"][j]["value"].get<double>() == f[j].value);
      CHECK(r["features"][j]["se"].get<double>() == f[j].se);
      CHECK(r["features"][j]["unit"] == "mm");
    }
  }
  // The down pass: 14 mm before 360 mm, 16 after — its windows w1 and w2 say so.
  bool w1 = false, w2 = false;
  for (const auto& x : doc["recordings"][2]["features"]) {
    if (x["name"] == "down.depth.w1") w1 = x["value"].get<double>() == 14.0;
    if (x["name"] == "down.depth.w2") w2 = x["value"].get<double>() == 16.0;
  }
  CHECK(w1);
  CHECK(w2);
  // Per condition: the mean over its repeats, as combine_recordings.
  const FeatureSet c = combine_recordings(recs, s);
  REQUIRE(doc["conditions"].size() == c.size());
  for (std::size_t j = 0; j < c.size(); ++j) {
    INFO(c[j].name);
    CHECK(doc["conditions"][j]["name"] == c[j].name);
    CHECK(doc["conditions"][j]["value"].get<double>() == c[j].value);
    CHECK(doc["conditions"][j]["repeats"] == c[j].repeats);
    CHECK(doc["conditions"][j]["scored"] == c[j].scored);
  }
  // A steady region beyond the recordings' travel is refused, naming the recording.
  FeatureSettings far = s;
  far.steady_start_mm = 600;
  far.steady_end_mm = 700;
  CHECK_THROWS_AS(features_document(recs, far), io::RecordingError);
  CHECK_THROWS_WITH(features_document(recs, far), Catch::StartsWith("up1: its travel"));
}
