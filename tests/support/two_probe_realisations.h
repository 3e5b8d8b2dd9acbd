// Constructed realisations for the diagnosis' tests whose answer is known: recorded passes
// and simulated beds of furrow depth in two conditions, and two probes of distinct shapes
// (tests/diagnosis/test_evidence.cpp, test_attempts.cpp).
#pragma once

#include "diagnosis/evidence.h"
#include "support/depth_recording.h"

#include <random>
#include <string>
#include <vector>

namespace furrow::test {

// A furrow depth record: level + shift(x) + white noise of sd 0.3 mm.
template <class F>
io::Recording pass(const std::string& cond, int repeat, double level, F shift, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.3);
  return depth_recording(cond, repeat, [&](double x) { return level + shift(x) + noise(rng); });
}

inline diagnosis::FeatureSettings settings() {
  diagnosis::FeatureSettings s;
  s.steady_start_mm = 280;
  s.steady_end_mm = 440;  // two windows of 80 mm; the entry 220–280 mm
  s.entry_mm = 60;
  return s;
}

// Condition "c": 4 recorded passes; condition "d": 2. Three simulated beds, each with a
// bed offset, and two probes on each: A shifts every sample by 2 (per unit θ), B by −2
// before x = 360 mm and +2 after. The recordings carry `a_shift` of A's kind. With
// `a_far_shift` ≠ 0, A has a far level at Δθ = 3 that shifts every sample by it.
inline diagnosis::Realisations realisations(double a_shift, double a_far_shift = 0.0) {
  std::mt19937 rng(11);
  std::normal_distribution<double> bed(0.0, 0.3);
  const auto none = [](double) { return 0.0; };
  const auto a = [](double) { return 2.0; };
  const auto b = [](double x) { return x < 360.0 ? -2.0 : 2.0; };
  const auto rec = [&](double) { return a_shift; };
  diagnosis::Realisations r;
  for (int p = 1; p <= 4; ++p) r.recorded.push_back(pass("c", p, 10.0 + bed(rng), rec, rng));
  for (int p = 1; p <= 2; ++p) r.recorded.push_back(pass("d", p, 12.0 + bed(rng), rec, rng));
  r.probes = {{"A", 1.0, {-5.0, 5.0}, {}}, {"B", 1.0, {-5.0, 5.0}, {}}};
  for (int s = 0; s < 3; ++s) {
    const double c = 10.0 + bed(rng), d = 12.0 + bed(rng);
    // Each seed's runs of one bed: the same bed level and the same noise draw (common
    // random numbers), as runs of one seed share their bed.
    auto runs = [&](auto shift) {
      std::mt19937 own(100 + static_cast<unsigned>(s));
      return std::vector<io::Recording>{pass("c", 1, c, shift, own), pass("d", 1, d, shift, own)};
    };
    r.base.push_back(runs(none));
    r.probes[0].per_seed.push_back(runs(a));
    r.probes[1].per_seed.push_back(runs(b));
    if (a_far_shift != 0.0) {
      r.probes[0].far_step = 3.0;
      r.probes[0].far_per_seed.push_back(runs([&](double) { return a_far_shift; }));
    }
  }
  return r;
}

}  // namespace furrow::test
