// The attempts at a name (diagnosis/attempts.h): the order of fit, held-out check, withdrawal
// and ranking again, on constructed rankings and checks; and the gated ranking of the
// candidates left (rank_gated) on constructed realisations.
#include "diagnosis/attempts.h"
#include "support/two_probe_realisations.h"

#include <catch2/catch.hpp>

#include <cmath>
#include <map>
#include <sstream>
#include <stdexcept>

using namespace furrow::diagnosis;
using furrow::test::realisations;
using furrow::test::settings;

namespace {

// A gated ranking led by `id` at ΔBIC `delta_bic`, naming it if `supported`, among `id`, one
// other ("Z", or "Y" for Z) and the null.
GatedRanking names(const std::string& id, double delta_bic, bool supported = true) {
  GatedRanking g;
  Candidate top, z, null;
  top.mechanism = id;
  top.delta_bic = delta_bic;
  z.mechanism = id == "Z" ? "Y" : "Z";
  g.ranking.candidates = {top, z, null};
  g.ranking.supported = supported;
  g.ranking.verdict = supported ? id + " explains the mismatch" : "no missing physics is named";
  g.evidence.ranking = g.ranking;
  return g;
}

// A held-out check over 10 features: the base model's mismatch `before`, the fit's `after`.
HeldOutCheck check(double before, double after, int features = 10) {
  HeldOutCheck c;
  c.conditions = {"downhill"};
  c.features = features;
  c.chi2_before = before;
  c.chi2_after = after;
  return c;
}

// The attempts scripted: held-out checks per mechanism fitted, rankings again per list of
// withdrawn (joined by ","); what was fitted and asked, in order, and the progress written.
struct Script {
  std::map<std::string, HeldOutCheck> checks;
  std::map<std::string, GatedRanking> again;
  std::vector<std::string> fitted, asked;
  RankWithout rank;  ///< if set, ranks again instead of the table (its asks recorded too)
  std::ostringstream progress;
  Attempts run(const Ranking& first, int attempts, bool required = true) {
    return attempt_names(
        first, {attempts, required},
        [this](const Candidate& c) {
          fitted.push_back(c.mechanism);
          return LeaderFit{checks.at(c.mechanism), "θ 1 [0.5, 1.5]"};
        },
        [this](const std::vector<std::string>& w) {
          std::string key;
          for (const std::string& id : w) {
            if (!key.empty()) key += ",";
            key += id;
          }
          asked.push_back(key);
          return rank ? rank(w) : again.at(key);
        },
        progress);
  }
};

}  // namespace

TEST_CASE("a ranking that names nothing fits nothing", "[diagnosis]") {
  Script t;
  const GatedRanking first = names("A", 4.0, false);
  const Attempts a = t.run(first.ranking, 3);
  CHECK(a.fitted == 0);
  CHECK(t.fitted.empty());
  CHECK(t.asked.empty());
  CHECK_FALSE(a.ranking.supported);
  CHECK(a.verdict == first.ranking.verdict);
  CHECK(a.withdrawals.empty());
}

TEST_CASE("a leader is kept if its fit brings the held-out conditions closer or is untested",
          "[diagnosis]") {
  Script t;
  const GatedRanking first = names("A", 30.0);
  bool required = true;
  SECTION("closer by more than positive evidence") { t.checks["A"] = check(60.0, 20.0); }
  SECTION("nothing compared") { t.checks["A"] = check(0.0, 0.0, 0); }
  SECTION("a mismatch not finite") { t.checks["A"] = check(60.0, INFINITY); }
  SECTION("the check only reported") {
    t.checks["A"] = check(60.0, 70.0);
    required = false;
  }
  const Attempts a = t.run(first.ranking, 3, required);
  CHECK(a.fitted == 1);
  CHECK(t.fitted == std::vector<std::string>{"A"});
  CHECK(t.asked.empty());
  REQUIRE(a.ranking.supported);
  CHECK(a.ranking.candidates.front().mechanism == "A");
  CHECK(a.verdict == "A explains the mismatch");
  CHECK(a.withdrawals.empty());
  CHECK(t.progress.str().empty());
}

TEST_CASE("with one attempt a withdrawn leader leaves nothing named", "[diagnosis]") {
  Script t;
  t.checks["A"] = check(56.7, 59.9);
  const GatedRanking first = names("A", 30.1);
  const Attempts a = t.run(first.ranking, 1);
  CHECK(a.fitted == 1);
  CHECK(t.asked.empty());  // not ranked again
  CHECK_FALSE(a.ranking.supported);
  CHECK_THAT(a.verdict, Catch::StartsWith("no missing physics is named: A leads on all the data"));
  CHECK_THAT(a.verdict, Catch::Contains("56.7 with the base model and 59.9 with the fit"));
  REQUIRE(a.withdrawals.size() == 1);
  const Withdrawal& w = a.withdrawals.front();
  CHECK(w.leader.mechanism == "A");
  CHECK(w.check.chi2_after == 59.9);
  CHECK(w.verdict == a.verdict);
  CHECK_FALSE(w.ranked_again);
  CHECK(w.stopped == "attempts used (--attempts)");
  CHECK_THAT(t.progress.str(), Catch::Contains("does not bring the held-out ones closer"));
}

TEST_CASE("a second attempt names the next leader that survives its own fit", "[diagnosis]") {
  Script t;
  t.checks["A"] = check(56.7, 59.9);
  t.checks["B"] = check(56.7, 24.0);
  t.again["A"] = names("B", 21.4);
  const GatedRanking first = names("A", 30.1);
  const Attempts a = t.run(first.ranking, 2);
  CHECK(t.fitted == std::vector<std::string>{"A", "B"});
  CHECK(t.asked == std::vector<std::string>{"A"});
  REQUIRE(a.ranking.supported);
  CHECK(a.ranking.candidates.front().mechanism == "B");
  CHECK(a.verdict ==
        "B explains the mismatch; A led before it and was withdrawn (ΔBIC 30.1; its "
        "fit took the held-out mismatch from 56.7 to 59.9)");
  REQUIRE(a.withdrawals.size() == 1);
  CHECK(a.withdrawals.front().ranked_again);
  CHECK(a.withdrawals.front().stopped.empty());
  CHECK(a.withdrawals.front().then.ranking.candidates.front().mechanism == "B");
  CHECK_THAT(t.progress.str(), Catch::Contains("ranked again without A: B explains the mismatch"));
}

TEST_CASE("a ranking again that names nothing keeps the withdrawal's verdict", "[diagnosis]") {
  Script t;
  t.checks["A"] = check(56.7, 59.9);
  t.again["A"] = names("B", 21.4, false);
  const GatedRanking first = names("A", 30.1);
  const Attempts a = t.run(first.ranking, 3);
  CHECK(t.fitted == std::vector<std::string>{"A"});  // B is not fitted
  CHECK_FALSE(a.ranking.supported);
  CHECK_THAT(a.verdict, Catch::StartsWith("no missing physics is named: A leads"));
  CHECK_THAT(a.verdict, Catch::EndsWith("; ranked again without A: no missing physics is named"));
  REQUIRE(a.withdrawals.size() == 1);
  CHECK(a.withdrawals.front().ranked_again);
  CHECK_FALSE(a.withdrawals.front().then.ranking.supported);
}

TEST_CASE("the attempts stop when no candidate is left", "[diagnosis]") {
  Script t;
  t.checks["A"] = check(56.7, 59.9);
  t.checks["Z"] = check(56.7, 57.0);
  t.again["A"] = names("Z", 12.0);
  GatedRanking first = names("A", 30.1);
  // The first ranking's candidates are A, Z and the null: after both, nothing is left.
  const Attempts a = t.run(first.ranking, 5);
  CHECK(t.fitted == std::vector<std::string>{"A", "Z"});
  CHECK(t.asked == std::vector<std::string>{"A"});
  CHECK_FALSE(a.ranking.supported);
  REQUIRE(a.withdrawals.size() == 2);
  CHECK(a.withdrawals[0].ranked_again);
  CHECK(a.withdrawals[1].leader.mechanism == "Z");
  CHECK_FALSE(a.withdrawals[1].ranked_again);
  CHECK(a.withdrawals[1].stopped == "no candidate left");
  // The last withdrawal's verdict, then the first's history.
  CHECK_THAT(a.verdict, Catch::StartsWith("no missing physics is named: Z leads"));
  CHECK_THAT(a.verdict, Catch::EndsWith("; A led before it and was withdrawn (ΔBIC 30.1; its fit "
                                        "took the held-out mismatch from 56.7 to 59.9)"));
}

TEST_CASE("attempts are at least one", "[diagnosis]") {
  Script t;
  CHECK_THROWS_AS(t.run(names("A", 30.0).ranking, 0), std::invalid_argument);
  CHECK(t.fitted.empty());
}

TEST_CASE("the gated ranking is assess with its two tests applied", "[diagnosis]") {
  const Realisations r = realisations(1.0);  // A's shift: A is named
  const NamingGates gates{3.0, {}, true, 0.01};
  const GatedRanking g = rank_gated(r, settings(), gates);
  const Evidence e = assess(r, settings(), 3.0, {});
  REQUIRE(g.ranking.supported);
  CHECK(g.ranking.candidates.front().mechanism == "A");
  CHECK(g.ranking.candidates.front().delta_bic == Approx(e.ranking.candidates.front().delta_bic));
  CHECK(g.ranking.scope == "on all the data");
  const Stability st = leave_one_out(r, settings(), 3.0, {}, "A");
  CHECK(g.stability.stable == st.stable);
  CHECK(g.stability.subsets.size() == st.subsets.size());
  const Permutation p = permutation_null(r, e, settings(), {});
  CHECK(g.permutation.splits == p.splits);
  CHECK(g.permutation.p == Approx(p.p));
  // Without the correlation counted, the ranked correlation is the independent one; with it,
  // the estimated one.
  CHECK(g.evidence.ranked_correlation().names.empty());
  CHECK_FALSE(g.evidence.correlation.names.empty());
  RankSettings correlated;
  correlated.correlated = true;
  const Evidence c = assess(r, settings(), 3.0, correlated);
  CHECK(&c.ranked_correlation() == &c.correlation);
}

TEST_CASE("the gated ranking's gates withdraw a weak name, and switched off report only",
          "[diagnosis]") {
  SECTION("one realisation left out unseats it") {
    // A shift of 0.1: ΔBIC 1.1, named only with the margin lowered to 1, and not first with
    // every realisation left out.
    const Realisations r = realisations(0.1);
    RankSettings low;
    low.min_delta_bic = 1.0;
    const GatedRanking on = rank_gated(r, settings(), {3.0, low, true, 1.0});
    const GatedRanking off = rank_gated(r, settings(), {3.0, low, false, 1.0});
    REQUIRE(on.evidence.ranking.supported);
    CHECK_FALSE(on.stability.stable);
    CHECK_FALSE(on.ranking.supported);
    CHECK_THAT(on.ranking.verdict, Catch::Contains("not with every realisation in turn left out"));
    CHECK_FALSE(off.stability.stable);  // measured, not required
    CHECK(off.ranking.supported);
    CHECK(off.ranking.verdict == off.evidence.ranking.verdict);
  }
  SECTION("the relabellings match it too often") {
    // A shift of 0.3: ΔBIC 13, stable, but reached in 5 of the 35 relabellings (p 0.14).
    const Realisations r = realisations(0.3);
    const GatedRanking strict = rank_gated(r, settings(), {3.0, {}, true, 0.05});
    const GatedRanking off = rank_gated(r, settings(), {3.0, {}, true, 1.0});
    REQUIRE(strict.evidence.ranking.supported);
    CHECK(strict.stability.stable);
    CHECK(strict.permutation.p > 0.05);
    CHECK_FALSE(strict.ranking.supported);
    CHECK_THAT(strict.ranking.verdict, Catch::Contains("relabelled"));
    CHECK(off.permutation.p == Approx(strict.permutation.p));
    CHECK(off.ranking.supported);
  }
}

TEST_CASE("ranked again without the withdrawn, a ranking is of the candidates left",
          "[diagnosis]") {
  const Realisations r = realisations(1.0);
  const NamingGates gates{3.0, {}, true, 0.01};
  const GatedRanking g = rank_gated(r, settings(), gates, {"A"});
  for (const Candidate& c : g.ranking.candidates) CHECK(c.mechanism != "A");
  CHECK(g.ranking.candidates.size() == 2);  // B and the null
  CHECK(g.ranking.scope == "on all the data without A");
  // B's step does not explain a shift: nothing is named without A.
  CHECK_FALSE(g.ranking.supported);
  // A withdrawal's verdict says which candidates the ranking was of.
  Ranking named = g.ranking;
  named.supported = true;
  require_held_out(named, check(10.0, 12.0), "θ 1");
  CHECK_THAT(named.verdict, Catch::Contains("leads on all the data without A (ΔBIC"));
}

TEST_CASE("the attempts run on constructed realisations end to end", "[diagnosis]") {
  const Realisations r = realisations(1.0);
  const NamingGates gates{3.0, {}, true, 0.01};
  const GatedRanking first = rank_gated(r, settings(), gates);
  REQUIRE(first.ranking.supported);
  Script t;
  t.checks["A"] = check(40.0, 45.0);  // A's fit, told: the held-out conditions got worse
  t.rank = [&](const std::vector<std::string>& w) { return rank_gated(r, settings(), gates, w); };
  const Attempts a = t.run(first.ranking, 2);
  CHECK(t.fitted == std::vector<std::string>{"A"});
  CHECK(t.asked == std::vector<std::string>{"A"});
  CHECK_FALSE(a.ranking.supported);
  REQUIRE(a.withdrawals.size() == 1);
  REQUIRE(a.withdrawals.front().ranked_again);
  CHECK(a.withdrawals.front().then.ranking.scope == "on all the data without A");
  CHECK_THAT(a.verdict, Catch::Contains("; ranked again without A: "));
}
