// The study's depth statistics (mean, qualified rate, CV: its eqs. 20–22), the regular
// sampling along travel and the force-series statistics, against values computed by hand.
#include <catch2/catch.hpp>

#include "coupling/depth_statistics.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <vector>

using namespace furrow::coupling;

namespace {

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  FAIL("expected std::invalid_argument");
  return {};
}

}  // namespace

TEST_CASE("depth statistics follow the study's formulas on a hand-computed set",
          "[coupling][depth]") {
  // 48, 50, 52, 56, 44 mm: mean 50; deviations −2, 0, 2, 6, −6 → Σ² = 80, /5 = 16,
  // std 4 mm, CV 8 %; within ±5 mm of 50: 48, 50, 52 → 3 of 5 = 60 %.
  const std::vector<double> d{0.048, 0.050, 0.052, 0.056, 0.044};
  const DepthStats s = depth_statistics(d);
  CHECK(s.samples == 5);
  CHECK(s.mean == Approx(0.050).epsilon(1e-12));
  CHECK(s.std == Approx(0.004).epsilon(1e-12));
  CHECK(s.cv == Approx(0.08).epsilon(1e-12));
  CHECK(s.qualified == 3);
  CHECK(s.qualified_rate == Approx(0.6));
  CHECK(s.min == 0.044);
  CHECK(s.max == 0.056);
}

TEST_CASE("depths exactly on the ±tolerance boundary are qualified", "[coupling][depth]") {
  // 45, 55, 50, 60 mm: |d − 50| = 5, 5, 0, 10 → 3 of 4 qualified (in metres, 0.055 − 0.05
  // rounds to slightly more than 0.005: the boundary must still count).
  // mean 52.5; deviations −7.5, 2.5, −2.5, 7.5 → Σ² = 125, /4 = 31.25 → std √31.25 mm.
  const std::vector<double> d{0.045, 0.055, 0.050, 0.060};
  const DepthStats s = depth_statistics(d);
  CHECK(s.qualified == 3);
  CHECK(s.qualified_rate == Approx(0.75));
  CHECK(s.std == Approx(std::sqrt(31.25) * 1e-3).epsilon(1e-12));
  CHECK(s.cv == Approx(std::sqrt(31.25) / 52.5).epsilon(1e-12));

  // A configurable band: target 60 mm ± 0 → only the exact 60 counts.
  const DepthStats t = depth_statistics(d, {0.060, 0.0});
  CHECK(t.qualified == 1);
  // Just outside the boundary (by 1 µm, far above round-off) is not qualified.
  CHECK(depth_statistics(std::vector<double>{0.055001}).qualified == 0);
}

TEST_CASE("depth statistics edge cases", "[coupling][depth]") {
  const std::vector<double> one{0.05};
  const DepthStats s = depth_statistics(one);
  CHECK(s.std == 0.0);
  CHECK(s.cv == 0.0);
  CHECK(s.qualified_rate == 1.0);

  // Mean ≤ 0 (the opener stayed above the surface): CV undefined → NaN, the rest defined.
  const DepthStats z = depth_statistics(std::vector<double>{-0.001, 0.001});
  CHECK(z.mean == Approx(0.0).margin(1e-18));
  CHECK(std::isnan(z.cv));
  CHECK(z.qualified == 0);

  CHECK(message_of([] { depth_statistics(std::vector<double>{}); }).find("empty") !=
        std::string::npos);
  const std::string nan_msg = message_of([] {
    depth_statistics(std::vector<double>{0.05, std::nan("")});
  });
  CHECK(nan_msg.find("depths[1]") != std::string::npos);
  CHECK(message_of([] {
          depth_statistics(std::vector<double>{0.05}, {0.05, -0.001});
        }).find("tolerance") != std::string::npos);
}

TEST_CASE("sampling at regular travel distances interpolates linearly", "[coupling][depth]") {
  // depth = 0.04 + 0.01 x along travel (exactly linear: interpolation must be exact).
  std::vector<double> x, d;
  for (int i = 0; i <= 20; ++i) {
    x.push_back(0.13 * i);  // 0 … 2.6 m, spacing unrelated to the sampling one
    d.push_back(0.04 + 0.01 * x.back());
  }
  const auto s = sample_at_travel(x, d, 0.5, 2.0, 0.25);
  REQUIRE(s.size() == 7);  // 0.5, 0.75, …, 2.0: end included
  for (std::size_t k = 0; k < s.size(); ++k)
    CHECK(s[k] == Approx(0.04 + 0.01 * (0.5 + 0.25 * static_cast<double>(k))).epsilon(1e-12));
  CHECK(sample_at_travel(x, d, 0.5, 1.9, 0.25).size() == 6);  // 1.75 is the last ≤ 1.9
  // The whole data range, ends included.
  const auto all = sample_at_travel(x, d, 0.0, 2.6, 1.3);
  REQUIRE(all.size() == 3);
  CHECK(all[2] == Approx(0.04 + 0.026));

  // A hand-computed midpoint: between (1, 10) and (3, 30) at 2.5 → 25.
  const std::vector<double> tx{1.0, 3.0}, tv{10.0, 30.0};
  CHECK(sample_at_travel(tx, tv, 2.5, 2.5, 1.0) == std::vector<double>{25.0});
}

TEST_CASE("where the travel stands still, the first value there is taken", "[coupling][depth]") {
  const std::vector<double> x{0.0, 1.0, 1.0, 2.0}, v{0.0, 10.0, 20.0, 30.0};
  const auto s = sample_at_travel(x, v, 0.5, 2.0, 0.5);
  REQUIRE(s.size() == 4);
  CHECK(s[0] == Approx(5.0));
  CHECK(s[1] == 10.0);  // first arrival at x = 1
  CHECK(s[2] == Approx(25.0));
  CHECK(s[3] == 30.0);
}

TEST_CASE("sampling refuses bad input with clear messages", "[coupling][depth]") {
  const std::vector<double> x{0.0, 1.0, 2.0}, v{1.0, 2.0, 3.0};
  CHECK(message_of([&] { sample_at_travel(x, v, 0.0, 2.5, 0.5); }).find("outside") !=
        std::string::npos);
  CHECK(message_of([&] { sample_at_travel(x, v, -0.1, 1.0, 0.5); }).find("outside") !=
        std::string::npos);
  CHECK(message_of([&] { sample_at_travel(x, v, 0.0, 1.0, 0.0); }).find("spacing") !=
        std::string::npos);
  CHECK(message_of([&] { sample_at_travel(x, v, 1.0, 0.5, 0.5); }).find("start <= end") !=
        std::string::npos);
  const std::vector<double> back{0.0, 1.0, 0.9};
  const std::string m = message_of([&] { sample_at_travel(back, v, 0.0, 0.5, 0.5); });
  CHECK(m.find("decreases at index 2") != std::string::npos);
  const std::vector<double> short_v{1.0, 2.0};
  CHECK(message_of([&] { sample_at_travel(x, short_v, 0.0, 1.0, 0.5); }).find("same length") !=
        std::string::npos);
}

TEST_CASE("series statistics: mean and fluctuation of a force", "[coupling][depth]") {
  // 100 + 10 sin: over whole periods mean 100, population std 10/√2.
  std::vector<double> x, f;
  for (int i = 0; i < 400; ++i) {
    x.push_back(i / 200.0);  // exact at the window ends
    f.push_back(100.0 + 10.0 * std::sin(2.0 * std::numbers::pi * i / 100.0));
  }
  const SeriesStats s = series_statistics(f);
  CHECK(s.samples == 400);
  CHECK(s.mean == Approx(100.0).epsilon(1e-12));
  CHECK(s.std == Approx(10.0 / std::sqrt(2.0)).epsilon(1e-12));
  CHECK(s.max == Approx(110.0));
  CHECK(s.min == Approx(90.0));

  // Window by travel: x in [0.5, 1.0] holds i = 100 … 200 (101 samples).
  const SeriesStats w = series_statistics(x, f, 0.5, 1.0);
  CHECK(w.samples == 101);
  CHECK(message_of([&] { series_statistics(x, f, 5.0, 6.0); }).find("spans [0, 1.995]") !=
        std::string::npos);
  CHECK_THROWS_AS(series_statistics(std::vector<double>{}), std::invalid_argument);
}
