// Residual features (diagnosis/features.h) against hand-computed means and batch-means errors.
#include "diagnosis/features.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace furrow;
using Approx = Catch::Detail::Approx;

namespace {

// A furrow recording over travel 200–500 mm every 1 mm with depth = f(x).
template <class F>
io::Recording recording(const std::string& cond, int repeat, F f) {
  io::Recording r;
  r.id = cond + std::to_string(repeat);
  r.source = r.id;
  r.kind = "furrow";
  r.conditions = {cond, 15.0, 5.0, 30.0, "", repeat};
  io::RecordingColumn x{"travel_mm", {}}, d{"depth_mm", {}};
  for (int k = 200; k <= 500; ++k) {
    x.values.push_back(k + 0.5);
    d.values.push_back(f(k + 0.5));
  }
  r.columns = {x, d};
  return r;
}

diagnosis::FeatureSettings settings() {
  diagnosis::FeatureSettings s;
  s.steady_start_mm = 280;
  s.steady_end_mm = 440;  // two windows of 80 mm, four batches of 20 mm each
  s.entry_mm = 60;
  return s;
}

const diagnosis::Feature& get(const diagnosis::FeatureSet& f, const std::string& name) {
  for (const auto& x : f)
    if (x.name == name) return x;
  FAIL("no feature " << name);
  return f.front();
}

}  // namespace

TEST_CASE("window means and the batch-means error of a known signal", "[diagnosis]") {
  // Depth 40 mm plus ±2 mm alternating every 20 mm batch: each window's batches are
  // +2, −2, +2, −2 → window mean 40, batch-mean deviations ±2 → pooled variance
  // 4 × 4 × 2 / (3 × 2) = 16/3, window error √(16/3 / 4) mm.
  auto f = [](double x) {
    return 40.0 + (static_cast<int>(std::floor((x - 280) / 20)) % 2 == 0 ? 2.0 : -2.0);
  };
  const auto feats = diagnosis::recording_features(recording("uphill", 1, f), settings());
  CHECK(get(feats, "uphill.depth.w1").value == Approx(40.0));
  CHECK(get(feats, "uphill.depth.w2").value == Approx(40.0));
  CHECK(get(feats, "uphill.depth.w1").se == Approx(std::sqrt(16.0 / 3.0 / 4.0)));
  CHECK(get(feats, "uphill.depth.steady").se == Approx(std::sqrt(16.0 / 3.0 / 8.0)));
  CHECK_FALSE(get(feats, "uphill.depth.steady").scored);
  // Half the samples at +2, half at −2: the quartiles are ±2, the robust sd 4 / 1.349.
  CHECK(get(feats, "uphill.depth.fluctuation").value == Approx(4.0 / 1.349));
  // The entry (220–280) of this signal: x < 280 gives floor((x−280)/20) = −1, −2, −3 →
  // C++ % keeps the sign: −1 % 2 = −1 (≠ 0, −2 mm), −2 % 2 = 0 (+2), −3 % 2 = −1 (−2): two
  // thirds of the samples at 38 mm, so the median is 38.
  CHECK(get(feats, "uphill.depth.entry").value == Approx(38.0));
}

TEST_CASE("a spike does not move a window's level", "[diagnosis]") {
  // One sample of 1000 mm among 80 at 40: the median stays 40 (a mean would move by 12).
  auto f = [](double x) { return std::abs(x - 300.5) < 0.1 ? 1000.0 : 40.0; };
  const auto feats = diagnosis::recording_features(recording("uphill", 1, f), settings());
  CHECK(get(feats, "uphill.depth.w1").value == Approx(40.0));
}

TEST_CASE("a trend shows in the windows, a recording too short is refused", "[diagnosis]") {
  const auto feats = diagnosis::recording_features(
      recording("up", 1, [](double x) { return 0.1 * x; }), settings());
  CHECK(get(feats, "up.depth.w1").value == Approx(0.1 * 320).margin(0.05));
  CHECK(get(feats, "up.depth.w2").value == Approx(0.1 * 400).margin(0.05));
  diagnosis::FeatureSettings s = settings();
  s.steady_end_mm = 600;
  CHECK_THROWS_WITH(
      diagnosis::recording_features(recording("up", 1, [](double) { return 1.0; }), s),
      Catch::Contains("does not cover the entry and steady region"));
}

TEST_CASE("repeats are averaged and their spread scales the error", "[diagnosis]") {
  // Two repeats offset by ±3 mm with the same ±2 mm batch pattern: the between-repeat
  // variance of every depth window is 18 against a batch-means error² of 4/3, so the
  // pooled scale is 13.5 for the depth channel; the mean error is √(4/3 × 13.5 / 2) = 3.
  auto pat = [](double x) {
    return static_cast<int>(std::floor((x - 280) / 20)) % 2 == 0 ? 2.0 : -2.0;
  };
  const std::vector<io::Recording> recs = {
      recording("up", 1, [&](double x) { return 43 + pat(x); }),
      recording("up", 2, [&](double x) { return 37 + pat(x); })};
  const auto f = diagnosis::combine_recordings(recs, settings());
  CHECK(get(f, "up.depth.w1").value == Approx(40.0));
  CHECK(get(f, "up.depth.w1").repeats == 2);
  CHECK(get(f, "up.depth.w1").se == Approx(3.0));
  // One realisation's spread: the mean's error × √2 (what another single bed may differ by).
  CHECK(get(f, "up.depth.w1").spread == Approx(3.0 * std::sqrt(2.0)));
}
