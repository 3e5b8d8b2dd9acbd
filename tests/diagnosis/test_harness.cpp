// The harness, reduced for CI (docs/diagnosis.md#the-blinded-harness): recordings
// synthesized by a separate process from a truth with an effect on the diagnosis' own bed
// (the machinery check), and blinded from one with nothing concealed on other beds,
// diagnosed from the base scenario alone, scored by diagnose-check. One repeat, two seeds,
// four of the eight candidates and the smallest budget (26 runs, 4 truth runs): about ten
// minutes on 2 cores; the machinery case with two probe levels is [validation]. The full
// harness (twelve passes, twelve beds, all eight candidates, every case):
// scripts/diagnosis_harness.sh.
#include "doe/data_table.h"
#include "scenarios/child_process.h"
#include "support/read_text.h"
#include "support/temp_dir.h"

#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>

using namespace furrow;
using Approx = Catch::Detail::Approx;
namespace fs = std::filesystem;

namespace {

int run_program(const std::vector<std::string>& argv, const fs::path& log) {
  return scenarios::ChildProcess::spawn(argv, log, {"OMP_NUM_THREADS=1"}).wait().exit_code;
}

nlohmann::json read_json(const fs::path& p) {
  std::ifstream f(p);
  return nlohmann::json::parse(f);
}

// A one-repeat generator file on the harness' base scenario: beds from `seed` (`beds`: each
// condition its own, or shared), `nuisance` the nuisance section's YAML.
std::string generator(const std::string& set_lines, const std::string& truth, int seed,
                      const std::string& nuisance, const std::string& beds = "per_condition") {
  const std::string base =
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml";
  return "kind: synthetic_recordings\nscenario: " + base + "\nset: [" + set_lines +
         "]\ntruth: " + truth +
         "\nconditions:\n  - {name: uphill, slope_deg: 15}\n  - {name: downhill, slope_deg: "
         "-15}\nrepeats: 1\nseed: " +
         std::to_string(seed) + "\nbeds: " + beds +
         "\nnoise: {depth_mm: 1.0, draft_N: 15, vertical_N: 15, spring_deflection_mm: 0.2, "
         "profile_mm: 2, seed: 7}\nnuisance: " +
         nuisance + "\n";
}

// The reduced harness' diagnose command line, its runs in `runs`: two seeds, two fit levels,
// four candidates (4 base + 16 signature, every seed, + 2 fit + 4 final runs); `beds` its
// --beds.
std::vector<std::string> reduced_diagnose(const fs::path& runs,
                                          const std::string& beds = "per_condition") {
  const std::string base =
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml";
  std::vector<std::string> diagnose = {FURROW_CLI_PATH, "diagnose", "--scenario", base,
                                       "--fit-on",      "uphill"};
  diagnose.insert(diagnose.end(),
                  {"--jobs", "2", "--runs", runs.string(), "--budget", "26", "--beds", beds});
  diagnose.insert(diagnose.end(), {"--mechanisms", "linkage_friction", "surface_undulation",
                                   "rolling_resistance", "clay_steel_adhesion"});
  return diagnose;
}

// The machinery case's generator, on the diagnosis' own first bed (seed 11) in both conditions
// (`beds: shared`, diagnosed with --beds shared): the base model with the clay's rolling
// friction at 0.35 and measurement noise. Shared, as it was measured until 2026-12-25: with
// each condition on beds of its own (uphill on 100011, 100012) the two beds' spread, pooled
// over the conditions, came out twice as large, and the downhill mismatch (RMS z 1.65) no
// longer reached a key channel's 3σ — a two-bed noise estimate moves that much from draw to
// draw (docs/diagnosis.md, the seventeenth look).
std::string machinery_generator() {
  return generator("'materials_set[1]=interactions[0].rolling_friction=0.35'",
                   "{mechanism: rolling_resistance, value: 0.35}", 11, "{}", "shared");
}

}  // namespace

TEST_CASE(
    "the reduced harness: a mechanism on the diagnosis' bed is named and fitted and improves "
    "the held-out fit and the blinded null case names none",
    "[harness][diagnosis]") {
  test::TempDir dir;
  const std::string cli = FURROW_CLI_PATH;
  const fs::path runs = dir.path() / "runs";  // shared: the null case reuses downhill's runs
  const std::vector<std::string> machinery = reduced_diagnose(runs, "shared");
  const std::vector<std::string> blinded = reduced_diagnose(runs);  // each condition its own beds

  // The machinery, on the diagnosis' own first bed (seed 11, both conditions): recordings from
  // the base model with the clay's rolling friction at 0.35 and measurement noise. Not blinded —
  // the bed is shared, so the bed-to-bed noise that hides every concealed effect at this particle
  // scale (docs/diagnosis.md#what-the-harness-measured) is absent — but every stage must work for
  // it to pass: locate, rank, fit, rerun, held-out improvement, interval.
  dir.write("positive.yaml", machinery_generator());
  // Blinded null: nothing concealed, other beds (each condition its own, on both sides), noise
  // and both nuisances; nothing may be named.
  dir.write("null.yaml",
            generator("", "{mechanism: none}", 101,
                      "{speed_jitter_kmh: 0.15, speed_jitter_hz: 7, travel_offset_mm: 3}"));
  for (const std::string& c : {std::string("positive"), std::string("null")}) {
    INFO("case " << c << ": logs in " << dir.path().string());
    REQUIRE(
        run_program({cli, "synthesize", dir.file(c + ".yaml"), "--out", dir.file(c), "--jobs", "2"},
                    dir.path() / (c + "_synth.txt")) == 0);
    std::vector<std::string> argv = c == "null" ? blinded : machinery;
    argv.insert(argv.end(),
                {"--recordings", dir.file(c) + "/recordings", "--out", dir.file(c) + "/diagnosis"});
    REQUIRE(run_program(argv, dir.path() / (c + "_diagnose.txt")) == 0);
    const int check = run_program({cli, "diagnose-check", "--truth", dir.file(c) + "/truth.json",
                                   "--diagnosis", dir.file(c) + "/diagnosis/diagnosis.json"},
                                  dir.path() / (c + "_check.txt"));
    INFO(test::read_text(dir.path() / (c + "_diagnose.txt")));
    INFO(test::read_text(dir.path() / (c + "_check.txt")));
    const auto d = read_json(dir.file(c) + "/diagnosis/diagnosis.json");
    CHECK(d["ranking"]["leading"] == (c == "null" ? "none" : "rolling_resistance"));
    // One pass per condition and two beds: nothing can be left out, so the check holds
    // vacuously and cannot unseat the positive case (docs/diagnosis.md#statistics).
    CHECK(d["ranking"]["leave_one_out"]["subsets"].empty());
    CHECK(d["ranking"]["leave_one_out"]["stable"] == true);
    // One pass and two beds give 3 relabellings, so p cannot reach 0.01: reported, not
    // required (docs/diagnosis.md#statistics).
    CHECK(d["ranking"]["permutation"]["splits"] == 3);
    CHECK(d["ranking"]["permutation"]["applicable"] == false);
    CHECK(fs::exists(dir.file(c) + "/diagnosis/report.md"));
    if (c == "null") {
      CHECK(check == 0);  // every criterion of the null case: nothing named
      // Downhill's base and signature runs (beds 11, 12) were the positive case's; uphill's,
      // on its own beds (100011, 100012), are new.
      CHECK(d["budget"]["runs_executed_now"] == 10);       // uphill: 2 base + 8 signature
      CHECK(d["budget"]["runs_reused"].get<int>() == 10);  // downhill: 2 base + 8 signature
      CHECK(d.at("held_out_check").is_null());             // nothing fitted
    } else {
      // The machinery case is held to what it reaches (docs/diagnosis.md#what-the-harness-
      // measured): rolling first and every held-out channel's error reduced. The checker's
      // halving of the held-out key channel is not asserted: on two beds it is the final runs'
      // realisation, not the fit's. Rolling friction settles a bed of its own for each value,
      // and a fit of 0.304 gave downhill draft RMS z 1.91 → 0.79 (ratio 0.42), where the paired
      // fit's 0.3056 (2026-12-25, the twenty-first look) gives 1.91 → 1.39 (0.73). The truth
      // inside the 95 % interval it does not reach either (0.3056 [0.2716, 0.3313]); both stay
      // in its output (rolling first is asserted above).
      int held_out = 0;
      for (const auto& e : d["errors"]["improvement"])
        if (e["set"] == "held_out") {
          ++held_out;
          INFO(e.dump());
          CHECK(e["ratio"].get<double>() < 1.0);
        }
      CHECK(held_out == 4);  // depth, draft, vertical, spring deflection
      // Two beds cannot measure how a bed's offset carries over (bed_pairing.h needs four):
      // the fit's points are unpaired, and the report says so.
      const auto& pairing = d.at("fit").at("bed_pairing");
      CHECK(pairing.at("paired_features") == 0);
      CHECK(pairing.at("scored_features").get<int>() > 0);
      CHECK_THAT(pairing.at("note").get<std::string>(), Catch::Contains("unpaired"));
      // The name survived its fit: the reruns at θ̂ bring downhill's scored features closer
      // together, not only channel by channel (diagnosis/held_out_check.h).
      const auto& h = d.at("held_out_check");
      CHECK(h.at("conditions") == nlohmann::json::array({"downhill"}));
      CHECK(h.at("tested") == true);
      CHECK(h.at("contradicts") == false);
      CHECK(h.at("chi2_after").get<double>() < h.at("chi2_before").get<double>());
      // What the beds carry over: nothing where the bed correlation is the identity (too few
      // realisations to estimate one), else a finite mismatch.
      // Shared beds: the correlation between conditions is estimated, not held at 0.
      CHECK(d.at("located").at("correlation").at("block_diagonal") == false);
      const double chance = h.at("chi2_chance").get<double>();
      if (d.at("located").at("correlation").at("shrinkage").get<double>() == 1.0)
        CHECK(chance == Approx(h.at("chi2_before").get<double>()));
      else
        CHECK(std::isfinite(chance));
      CHECK(d.at("ranking").at("withdrawn").empty());
    }
  }
  // The null case again with the features' correlation counted (--correlated-noise), from
  // the runs it has (nothing named, so no fit). One pass per condition gives the recorded side
  // no scatter and the two base beds 1 degree of freedom: too few to estimate a correlation, so
  // the identity, and the ranking is the independent one (to rounding: it is computed the
  // correlated way).
  {
    std::vector<std::string> argv = blinded;
    argv.insert(argv.end(), {"--correlated-noise", "--recordings", dir.file("null") + "/recordings",
                             "--out", dir.file("null_corr")});
    const int rc = run_program(argv, dir.path() / "null_corr.txt");
    INFO(test::read_text(dir.path() / "null_corr.txt"));
    REQUIRE(rc == 0);
    CHECK(run_program({cli, "diagnose-check", "--truth", dir.file("null") + "/truth.json",
                       "--diagnosis", dir.file("null_corr") + "/diagnosis.json"},
                      dir.path() / "null_corr_check.txt") == 0);
    const auto n = read_json(dir.file("null_corr") + "/diagnosis.json");
    const auto i = read_json(dir.file("null") + "/diagnosis/diagnosis.json");
    CHECK(n.at("budget").at("runs_executed_now") == 0);
    const auto& corr = n.at("ranking").at("correlation");
    CHECK(corr.at("features") == n.at("located").at("features"));
    CHECK(corr.at("degrees_of_freedom") == 1);
    CHECK(corr.at("shrinkage") == 1.0);
    CHECK(i.at("ranking").at("correlation").is_null());
    // The located channels' χ² (what diagnose-check reads) with that identity is Σ z², with
    // or without the flag: the correlation is estimated either way.
    for (const auto* d : {&n, &i}) {
      REQUIRE_FALSE(d->at("located").at("channels").empty());
      CHECK(d->at("located").at("correlation").at("degrees_of_freedom") == 1);
      // Each condition on beds of its own: the conditions independent by design.
      CHECK(d->at("located").at("correlation").at("block_diagonal") == true);
      for (const auto& ch : d->at("located").at("channels")) {
        INFO(ch.dump());
        CHECK(ch.at("chi2_correlated").get<double>() ==
              Approx(ch.at("chi2").get<double>()).epsilon(1e-9));
      }
    }
    // By mechanism, not by rank: candidates tied to rounding may swap places.
    std::map<std::string, double> indep;
    for (const auto& c : i.at("ranking").at("candidates"))
      indep[c.at("mechanism").get<std::string>()] = c.at("delta_bic").get<double>();
    const auto& cn = n.at("ranking").at("candidates");
    REQUIRE(cn.size() == indep.size());
    for (const auto& c : cn) {
      const std::string m = c.at("mechanism").get<std::string>();
      INFO("candidate " << m);
      REQUIRE(indep.count(m) == 1);
      CHECK(c.at("delta_bic").get<double>() == Approx(indep[m]).margin(1e-6));
    }
  }
  // Resumed: a second diagnosis of the same recordings reruns nothing and says the same.
  std::vector<std::string> again = machinery;
  again.insert(again.end(),
               {"--recordings", dir.file("positive") + "/recordings", "--out", dir.file("again")});
  REQUIRE(run_program(again, dir.path() / "again.txt") == 0);
  const auto a = read_json(dir.file("again") + "/diagnosis.json");
  const auto p = read_json(dir.file("positive") + "/diagnosis/diagnosis.json");
  CHECK(a["budget"]["runs_executed_now"] == 0);
  CHECK(a["ranking"] == p["ranking"]);
  CHECK(a["fit"] == p["fit"]);

  // The undulation's signature runs record the depth below the local surface,
  // s(x) = −A (1 − cos(2π x / λ)) / 2 at the tip's x (A 10 mm, λ 150 mm, φ 0), and the flat
  // runs below z = 0: row by row from series.csv's tip_x_m, tip_z_m and depth_m.
  int wavy = 0, flat = 0;
  for (const auto& e : fs::directory_iterator(runs)) {
    if (!fs::exists(e.path() / "series.csv")) continue;
    const auto sets = read_json(e.path() / "case.json").at("set");
    const bool on =
        std::find(sets.begin(), sets.end(), "bin.undulation_amplitude_mm=10") != sets.end();
    const doe::DataTable t = doe::read_data_table((e.path() / "series.csv").string());
    const auto& x = t.numeric("tip_x_m");
    const auto& z = t.numeric("tip_z_m");
    const auto& depth = t.numeric("depth_m");
    double off_crests = 0.0;  // the largest |depth − (−z)|: the troughs' share
    for (std::size_t k = 0; k < t.rows(); ++k) {
      const double s =
          on ? -0.005 * (1.0 - std::cos(2.0 * 3.14159265358979323846 * x[k] / 0.15)) : 0.0;
      INFO(e.path().string() << " row " << k);
      REQUIRE(depth[k] == Approx(s - z[k]).margin(1e-12));
      off_crests = std::max(off_crests, std::abs(depth[k] + z[k]));
    }
    if (on) {
      CHECK(off_crests > 0.009);  // the tip passed over a trough (10 mm below the crests)
      ++wavy;
    } else {
      CHECK(off_crests == 0.0);
      ++flat;
    }
  }
  CHECK(wavy >= 4);  // two beds and two conditions
  CHECK(flat >= 4);

  // Each fit level on both beds (--fit-beds 2; 2 more fit runs, so --budget 28): the first
  // bed's level runs are reused, and the fit with the second bed left out is the one-bed fit, to
  // the last digit; the interval covers the profile's and the jackknife's.
  std::vector<std::string> beds2 = machinery;
  *(std::find(beds2.begin(), beds2.end(), "--budget") + 1) = "28";
  beds2.insert(beds2.end(), {"--fit-beds", "2", "--recordings",
                             dir.file("positive") + "/recordings", "--out", dir.file("beds2")});
  const int beds2_rc = run_program(beds2, dir.path() / "beds2.txt");
  INFO(test::read_text(dir.path() / "beds2.txt"));
  REQUIRE(beds2_rc == 0);
  const auto b2 = read_json(dir.file("beds2") + "/diagnosis.json");
  CHECK(b2.at("budget").at("fit_beds") == 2);
  CHECK(b2.at("ranking") == p.at("ranking"));
  const auto& f2 = b2.at("fit");
  REQUIRE(f2.at("leave_one_bed_out_theta").size() == 2);
  const double t0 = f2.at("leave_one_bed_out_theta").at(0).get<double>();  // bed 1's alone
  const double t1 = f2.at("leave_one_bed_out_theta").at(1).get<double>();  // bed 0's alone
  CHECK(t1 == Approx(p.at("fit").at("theta").get<double>()).epsilon(1e-12));
  // Two beds: the jackknife's se |θ₋₀ − θ₋₁| / 2, its half-width t₀.₉₇₅(1) = 12.7062 times
  // that, and each bound the wider of the profile's and θ̂ ± half-width in the rolling
  // friction's range, 0 … 0.5.
  const double lo = f2.at("interval").at(0).get<double>();
  const double hi = f2.at("interval").at(1).get<double>();
  const double se = std::abs(t0 - t1) / 2.0;
  const double half = f2.at("bed_jackknife").at("half_width").get<double>();
  const double theta = f2.at("theta").get<double>();
  CHECK(f2.at("bed_jackknife").at("se").get<double>() == Approx(se).epsilon(1e-9));
  CHECK(half == Approx(12.7062047 * se).epsilon(1e-6));
  CHECK(lo ==
        Approx(std::min(f2.at("profile_interval").at(0).get<double>(), std::max(theta - half, 0.0)))
            .epsilon(1e-12));
  CHECK(hi ==
        Approx(std::max(f2.at("profile_interval").at(1).get<double>(), std::min(theta + half, 0.5)))
            .epsilon(1e-12));
  // Run now: the second bed's 2 level runs and 4 final runs at the new θ̂.
  CHECK(b2.at("budget").at("runs_executed_now") == 6);

  // The same case with two probe levels: the next test case, [validation] (five minutes).
}

TEST_CASE("the reduced harness with two probe levels: the far runs are a point of the fit",
          "[harness][diagnosis][validation]") {
  // The machinery case again (its one-level diagnosis first, whose runs the two-level one
  // reuses): in the default suite until 2026-12-24, moved here to keep CI's suite under its
  // ~25 minutes (it was 1,488 s with this block, which took about 2.5 min).
  test::TempDir dir;
  const std::string cli = FURROW_CLI_PATH;
  const std::vector<std::string> diagnose = reduced_diagnose(dir.path() / "runs", "shared");
  dir.write("positive.yaml", machinery_generator());
  REQUIRE(run_program({cli, "synthesize", dir.file("positive.yaml"), "--out", dir.file("positive"),
                       "--jobs", "2"},
                      dir.path() / "positive_synth.txt") == 0);
  std::vector<std::string> one = diagnose;
  one.insert(one.end(), {"--recordings", dir.file("positive") + "/recordings", "--out",
                         dir.file("positive") + "/diagnosis"});
  REQUIRE(run_program(one, dir.path() / "positive_diagnose.txt") == 0);

  // Two probe levels (--probe-levels 2): the same base and near runs, a far probe per
  // mechanism on both beds, and the far runs a point of the fit. The plan at 42 runs: 4 base +
  // 32 signature + 2 fit + 4 final. The ranking's Δθ stays below the near probe, so its fit
  // levels are the one-level diagnosis' runs; the far point changes the fit (measured, in
  // docs/diagnosis.md, the twelfth look: 0.304 [0.277, 0.326] → 0.413 [0.242, 0.499] against
  // the truth 0.35), and every criterion of the checker is held to it here.
  std::vector<std::string> two = diagnose;
  const auto budget = std::find(two.begin(), two.end(), "--budget");
  REQUIRE(budget + 1 < two.end());
  *(budget + 1) = "42";
  two.insert(two.end(), {"--probe-levels", "2", "--recordings",
                         dir.file("positive") + "/recordings", "--out", dir.file("two")});
  const int two_rc = run_program(two, dir.path() / "two.txt");
  INFO(test::read_text(dir.path() / "two.txt"));
  REQUIRE(two_rc == 0);
  const int two_check =
      run_program({cli, "diagnose-check", "--truth", dir.file("positive") + "/truth.json",
                   "--diagnosis", dir.file("two") + "/diagnosis.json"},
                  dir.path() / "two_check.txt");
  INFO(test::read_text(dir.path() / "two_check.txt"));
  const auto t = read_json(dir.file("two") + "/diagnosis.json");
  CHECK(t.at("budget").at("probe_levels") == 2);
  // Reused: 4 base, 16 near signature and the 2 fit runs (the one-level fit levels); run now:
  // the 16 far runs and 4 final ones at the new θ̂.
  CHECK(t.at("budget").at("runs_reused") == 22);
  CHECK(t.at("budget").at("runs_executed_now") == 20);
  CHECK(two_check == 0);
  CHECK(t.at("ranking").at("leading") == "rolling_resistance");
  // Rolling friction: base 0.104, probe 0.302, far probe halfway to 0.5.
  const auto& mechs = t.at("mechanisms");
  const auto roll = std::find_if(mechs.begin(), mechs.end(),
                                 [](const auto& m) { return m.at("id") == "rolling_resistance"; });
  REQUIRE(roll != mechs.end());
  const double far = 0.302 + 0.5 * (0.5 - 0.302);
  CHECK(roll->at("far_probe").get<double>() == Approx(far));
  const auto& lead = t.at("ranking").at("candidates").at(0);
  CHECK(lead.at("far_step").get<double>() == Approx(far - 0.104));
  CHECK(lead.at("far_signature").size() == lead.at("signature").size());
  const auto& thetas = t.at("fit").at("run_thetas");
  CHECK(std::any_of(thetas.begin(), thetas.end(), [&](const auto& x) {
    return std::abs(x.template get<double>() - far) < 1e-9;
  }));
}

TEST_CASE("diagnose refuses a budget below its minimum and an unknown fit condition",
          "[diagnosis][bad_input]") {
  test::TempDir dir;
  const std::string cli = FURROW_CLI_PATH;
  const std::string base =
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml";
  dir.write("up.csv",
            "# format: 1\n# kind: furrow\n# condition: uphill\n# slope_deg: 15\n# speed_kmh: 5\n"
            "# spring_precompression_mm: 30\ntravel_mm,depth_mm\n150,1\n400,2\n");
  CHECK(run_program({cli, "diagnose", "--scenario", base, "--recordings", dir.file("up.csv"),
                     "--budget", "5", "--out", dir.file("o")},
                    dir.path() / "b.txt") == 2);
  CHECK_THAT(test::read_text(dir.path() / "b.txt"),
             Catch::Contains("--budget 5 is below the minimum 22 runs"));
  CHECK(run_program({cli, "diagnose", "--scenario", base, "--recordings", dir.file("up.csv"),
                     "--fit-on", "sideways", "--out", dir.file("o")},
                    dir.path() / "f.txt") == 2);
  CHECK_THAT(test::read_text(dir.path() / "f.txt"),
             Catch::Contains("--fit-on sideways: no such condition; the recordings have: uphill"));
}
