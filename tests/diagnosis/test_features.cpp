// Residual features (diagnosis/features.h) against hand-computed means and batch-means errors.
#include "diagnosis/features.h"
#include "support/depth_recording.h"

#include <catch2/catch.hpp>

#include <cmath>

using namespace furrow;
using Approx = Catch::Detail::Approx;

namespace {

template <class F>
io::Recording recording(const std::string& cond, int repeat, F f) {
  return test::depth_recording(cond, repeat, f);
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

TEST_CASE("an entry segment of 0 mm is left out, the rest unchanged", "[diagnosis]") {
  auto f = [](double x) { return 0.1 * x; };
  diagnosis::FeatureSettings s = settings();
  const auto with = diagnosis::recording_features(recording("up", 1, f), s);
  s.entry_mm = 0;
  const auto without = diagnosis::recording_features(recording("up", 1, f), s);
  std::size_t entries = 0;
  for (const auto& x : with) {
    if (x.segment == "entry") {
      ++entries;
      continue;
    }
    CHECK(get(without, x.name).value == x.value);
  }
  CHECK(entries >= 1);
  CHECK(without.size() == with.size() - entries);
  for (const auto& x : without) CHECK(x.segment != "entry");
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

TEST_CASE("the repeat spread is pooled per kind of feature, not over the whole channel",
          "[diagnosis]") {
  // Two repeats with the same level (40 mm, the ±2 mm batch pattern) but one with a fast
  // ±6 mm ripple: the windows' medians hardly move, the fluctuation differs a lot. The
  // fluctuation's scatter widens the fluctuation's error, not the windows'.
  auto pat = [](double x) {
    return static_cast<int>(std::floor((x - 280) / 20)) % 2 == 0 ? 2.0 : -2.0;
  };
  const std::vector<io::Recording> recs = {
      recording("up", 1, [&](double x) { return 40 + pat(x); }), recording("up", 2, [&](double x) {
        return 40 + pat(x) + (static_cast<int>(std::floor(x)) % 2 == 0 ? 6.0 : -6.0);
      })};
  const auto one = diagnosis::recording_features(recs[0], settings());
  const auto f = diagnosis::combine_recordings(recs, settings());
  const auto& w1 = get(f, "up.depth.w1");
  const auto& fl = get(f, "up.depth.fluctuation");
  // the windows: their medians agree exactly, so their error is the runs' batch-means one
  // (scale 1; pooled over the whole channel the fluctuation's ratio would raise it)
  const auto two = diagnosis::recording_features(recs[1], settings());
  CHECK(get(two, "up.depth.w1").value == get(one, "up.depth.w1").value);
  const double se1 = get(one, "up.depth.w1").se, se2 = get(two, "up.depth.w1").se;
  CHECK(w1.se == Approx(std::sqrt((se1 * se1 + se2 * se2) / 2.0 / 2.0)));
  // the fluctuation: the repeats differ by several of its errors, and its error says so
  const double d = std::abs(
      get(diagnosis::recording_features(recs[1], settings()), "up.depth.fluctuation").value -
      get(one, "up.depth.fluctuation").value);
  CHECK(d > 5.0 * get(one, "up.depth.fluctuation").se);
  CHECK(fl.se == Approx(d / 2.0).epsilon(0.2));  // two repeats: the sd of their mean is |d|/2
}

TEST_CASE("one jammed pass does not set every pass's error", "[diagnosis]") {
  // Six passes 1 mm apart with the ±2 mm batch pattern; in the last one a jam holds the
  // channel at 1e5 over w2's third 20 mm batch, one of its +2 batches, so that the window's
  // median stays where it was (the hard-pan case's uphill draft went to 229 kN so). That pass's
  // own batch error is ~1.8e4, the others' 1.15: the combined errors must stay the clean set's
  // (the mean of the errors² made them ~2.9e3 — every window and the entry, since the batches
  // are pooled over the windows).
  auto pat = [](double x) {
    return static_cast<int>(std::floor((x - 280) / 20)) % 2 == 0 ? 2.0 : -2.0;
  };
  std::vector<io::Recording> clean, jammed;
  for (int k = 0; k < 6; ++k) {
    const double level = 37.5 + k;
    clean.push_back(recording("up", k + 1, [&](double x) { return level + pat(x); }));
    jammed.push_back(recording("up", k + 1, [&](double x) {
      return k == 5 && x >= 400.0 && x < 420.0 ? 1e5 : level + pat(x);
    }));
  }
  CHECK(get(diagnosis::recording_features(jammed[5], settings()), "up.depth.w1").se > 1e3);
  const auto a = diagnosis::combine_recordings(clean, settings());
  const auto b = diagnosis::combine_recordings(jammed, settings());
  for (const char* name : {"up.depth.entry", "up.depth.w1", "up.depth.w2"}) {
    CHECK(get(b, name).value == Approx(get(a, name).value));
    CHECK(get(b, name).se == Approx(get(a, name).se).epsilon(1e-6));
  }
  // and the clean set's is its between-pass spread: levels 37.5…42.5, variance 3.5, over √6
  CHECK(get(a, "up.depth.w1").se == Approx(std::sqrt(3.5 / 6.0)));
}

TEST_CASE("recorded and simulated bed noise are pooled like a two-sample test", "[diagnosis]") {
  auto feat = [](const std::string& name, double se, double spread, int repeats) {
    diagnosis::Feature f{name, "up", "depth", "w1", "mm", 10.0, se, repeats, true};
    f.spread = spread;
    return f;
  };
  // Three passes (spread 2) and two beds (spread 4): v = (2·4 + 1·16) / 3 = 8.
  diagnosis::FeatureSet rec = {feat("a", 2.0 / std::sqrt(3.0), 2.0, 3), feat("only", 1.0, 1.0, 3),
                               feat("one", 0.5, 0.5, 1)};
  diagnosis::FeatureSet sim = {feat("a", 4.0 / std::sqrt(2.0), 4.0, 2), feat("one", 2.0, 3.0, 2),
                               feat("bed", 1.0, 1.0, 1)};
  diagnosis::pool_bed_noise(rec, sim);
  CHECK(rec[0].se == Approx(std::sqrt(8.0 / 3.0)));
  CHECK(sim[0].se == Approx(2.0));
  CHECK(rec[0].spread == Approx(std::sqrt(8.0)));
  CHECK(sim[0].spread == Approx(std::sqrt(8.0)));
  CHECK(rec[1].se == 1.0);  // no simulated partner: left alone
  // One pass cannot show its bed noise: at least the simulation's spread; the simulation
  // keeps its own error.
  CHECK(rec[2].se == 3.0);
  CHECK(rec[2].spread == 3.0);
  CHECK(sim[1].se == 2.0);
  CHECK(sim[2].se == 1.0);
  // One simulated bed: the recording keeps its own error.
  diagnosis::FeatureSet rec2 = {feat("bed", 0.4, 0.7, 3)};
  diagnosis::pool_bed_noise(rec2, sim);
  CHECK(rec2[0].se == 0.4);
  CHECK(sim[2].se == 1.0);
}
