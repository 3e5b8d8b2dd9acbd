// `furrowsim doe …` run as a program: the JSON shape of the issue, the study's numbers through
// the command line, a design → response → fit round trip, and the bad-input errors.
#include <catch2/catch.hpp>

#include "doe/data_table.h"
#include "scenarios/child_process.h"
#include "support/read_text.h"
#include "support/temp_dir.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace fs = std::filesystem;
using furrow::scenarios::ChildProcess;
using furrow::test::read_text;
using furrow::test::TempDir;
using nlohmann::json;

namespace {

const std::string kData = std::string(FURROW_SOURCE_DIR) + "/tests/doe/data/";
const std::string kCli = FURROW_CLI_PATH;

// Runs furrowsim with args; its stdout and stderr go to `log`. Returns the exit code.
int furrowsim(std::vector<std::string> args, const std::string& log) {
  args.insert(args.begin(), kCli);
  return ChildProcess::spawn(args, log).wait().exit_code;
}

const json& term(const json& array, const std::string& name) {
  for (const json& e : array)
    if (e["term"] == name) return e;
  FAIL("no term " << name);
  return array[0];
}

}  // namespace

TEST_CASE("doe fit --json on the study's rolling runs: the issue's shape and Table 9", "[doe]") {
  TempDir dir;
  const std::string out = dir.file("fit.json");
  REQUIRE(furrowsim({"doe", "fit", kData + "rolling_bbd_runs.tsv", "--response",
                     "rolling_distance_mm", "--json", "--out", out},
                    dir.file("log.txt")) == 0);
  const json j = json::parse(read_text(out));
  for (const char* key : {"coefficients", "r2", "r2_adj", "r2_pred", "anova", "lack_of_fit",
                          "pure_error", "residual"})
    CHECK(j.contains(key));
  CHECK(j["coefficients"].size() == 15);
  CHECK(j["coefficients"][0]["term"] == "intercept");
  CHECK(std::abs(term(j["coefficients"], "mu_r")["coded"].get<double>() + 143.27) < 0.005);
  CHECK(std::abs(term(j["coefficients"], "mu_r^2")["coded"].get<double>() - 37.89) < 0.005);
  CHECK(std::abs(term(j["coefficients"], "mu_s*restitution")["coded"].get<double>() + 4.62) <
        0.005);
  CHECK(std::abs(j["r2"].get<double>() - 0.9947) < 0.00005);
  CHECK(std::abs(term(j["anova"], "mu_r")["f"].get<double>() - 2521.80) < 0.005);
  CHECK(term(j["anova"], "mu_r")["df"] == 1);
  CHECK(std::abs(j["residual"]["ss"].get<double>() - 1367.43) < 0.005);
  CHECK(j["residual"]["df"] == 14);
  CHECK(std::abs(j["lack_of_fit"]["ss"].get<double>() - 1219.93) < 0.005);
  CHECK(std::abs(j["lack_of_fit"]["p"].get<double>() - 0.1301) < 0.00005);
  CHECK(j["lack_of_fit"]["df"] == 10);
  CHECK(std::abs(j["pure_error"]["ss"].get<double>() - 147.50) < 0.005);
  CHECK(j["pure_error"]["df"] == 4);
  CHECK(j["pure_error"]["f"].is_null());  // no F for pure error: null, not NaN
  CHECK(std::abs(j["model_anova"]["ss"].get<double>() - 2.572e5) < 50.0);

  // The readable table carries the same numbers.
  const std::string table_log = dir.file("table.txt");
  REQUIRE(
      furrowsim({"doe", "fit", kData + "rolling_bbd_runs.tsv", "--response", "rolling_distance_mm"},
                table_log) == 0);
  const std::string table = read_text(table_log);
  CHECK(table.find("lack of fit") != std::string::npos);
  CHECK(table.find("2521.8") != std::string::npos);
  CHECK(table.find("R^2 0.9947") != std::string::npos);
}

TEST_CASE("doe fit --coded --model linear on the PB runs: Table 12 effects", "[doe]") {
  TempDir dir;
  const std::string out = dir.file("pb.json");
  REQUIRE(furrowsim({"doe", "fit", kData + "bond_pb_runs.tsv", "--response", "compaction_kPa",
                     "--coded", "--model", "linear", "--json", "--out", out},
                    dir.file("log.txt")) == 0);
  const json j = json::parse(read_text(out));
  CHECK(std::abs(2 * term(j["coefficients"], "S_n_coded")["coded"].get<double>() - 141.72) < 0.005);
  CHECK(std::abs(2 * term(j["coefficients"], "tau_c_coded")["coded"].get<double>() - 87.62) <
        0.005);
  CHECK(std::abs(term(j["coefficients"], "S_n_coded")["p"].get<double>() - 0.0062) < 0.00005);
  CHECK(j["residual"]["df"] == 7);
  CHECK(j["coding"].get<std::string>().find("--coded") != std::string::npos);
}

TEST_CASE("doe design -> add a response -> doe fit recovers the polynomial", "[doe]") {
  TempDir dir;
  const std::string design = dir.file("ccf.tsv");
  REQUIRE(furrowsim({"doe", "design", "--type", "ccf", "--factors", "3", "--center", "3", "--seed",
                     "5", "--factor", "speed_kmh:3:7", "--factor", "depth_mm:30:70", "--factor",
                     "preload_mm:10:50", "--out", design},
                    dir.file("log.txt")) == 0);
  const furrow::doe::DataTable t = furrow::doe::read_data_table(design);
  REQUIRE(t.rows() == 8 + 6 + 3);
  CHECK(t.names() == std::vector<std::string>{"run", "std_order", "point_type", "speed_kmh",
                                              "depth_mm", "preload_mm"});
  CHECK(t.numeric("run").front() == 1.0);
  // Natural units: the levels are the given ranges' low, centre, high.
  for (double v : t.numeric("depth_mm")) CHECK((v == 30.0 || v == 50.0 || v == 70.0));
  // The rows are in run order; std_order is a permutation of 1 … 17, not the identity.
  std::vector<double> so = t.numeric("std_order");
  bool identity = true;
  for (std::size_t i = 0; i < so.size(); ++i) identity = identity && so[i] == double(i + 1);
  CHECK_FALSE(identity);
  std::sort(so.begin(), so.end());
  for (std::size_t i = 0; i < so.size(); ++i) CHECK(so[i] == double(i + 1));

  // Append y = 1 + 2 s − 0.1 d + 0.01 s d + 0.003 p² (exact) and fit through the CLI.
  std::ifstream in(design);
  std::ostringstream data;
  std::string line;
  bool header = true;
  std::size_t row = 0;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      data << line << "\ty\n";
      header = false;
      continue;
    }
    const double s = t.numeric("speed_kmh")[row], d = t.numeric("depth_mm")[row],
                 p = t.numeric("preload_mm")[row];
    char buf[64];
    std::snprintf(buf, sizeof buf, "%.17g", 1 + 2 * s - 0.1 * d + 0.01 * s * d + 0.003 * p * p);
    data << line << "\t" << buf << "\n";
    ++row;
  }
  const std::string with_y = dir.write("with_y.tsv", data.str());
  const std::string out = dir.file("fit.json");
  REQUIRE(furrowsim({"doe", "fit", with_y, "--response", "y", "--json", "--out", out},
                    dir.file("fit_log.txt")) == 0);
  const json j = json::parse(read_text(out));
  REQUIRE(j["coefficients"].size() == 10);  // run and std_order are not factors
  CHECK(std::abs(term(j["coefficients"], "speed_kmh")["natural"].get<double>() - 2.0) < 1e-9);
  CHECK(std::abs(term(j["coefficients"], "speed_kmh*depth_mm")["natural"].get<double>() - 0.01) <
        1e-11);
  CHECK(std::abs(term(j["coefficients"], "preload_mm^2")["natural"].get<double>() - 0.003) < 1e-12);
  CHECK(std::abs(term(j["coefficients"], "depth_mm^2")["natural"].get<double>()) < 1e-12);
}

TEST_CASE("doe design: BBD 4 factors with 5 centre points, coded", "[doe]") {
  TempDir dir;
  const std::string log = dir.file("bbd.tsv");
  REQUIRE(furrowsim({"doe", "design", "--type", "bbd", "--factors", "4", "--center", "5",
                     "--no-randomise"},
                    log) == 0);
  const furrow::doe::DataTable t = furrow::doe::parse_data_table(read_text(log), log);
  REQUIRE(t.rows() == 29);
  int centre = 0;
  for (const std::string& c : t.columns()[2].cells) centre += c == "centre" ? 1 : 0;
  CHECK(centre == 5);
  CHECK(t.numeric("std_order") == t.numeric("run"));
}

TEST_CASE("doe optimize and steepest through the command line", "[doe]") {
  TempDir dir;
  const std::string out = dir.file("opt.json");
  REQUIRE(furrowsim({"doe", "optimize", kData + "rolling_bbd_runs.tsv", "--response",
                     "rolling_distance_mm", "--target", "197.97", "--json", "--out", out},
                    dir.file("log.txt")) == 0);
  const json j = json::parse(read_text(out));
  CHECK(j["unique"] == false);
  CHECK(j["solution_dimension"] == 3);
  CHECK(std::abs(j["best"]["predicted"].get<double>() - 197.97) < 1e-3);
  CHECK(j["best"]["natural"].contains("mu_r"));
  CHECK(j["note"].get<std::string>().find("nearest the design centre") != std::string::npos);
  CHECK(!j["alternatives"].empty());

  const std::string steep = dir.file("steep.json");
  REQUIRE(furrowsim({"doe", "steepest", kData + "bond_pb_runs.tsv", "--response", "compaction_kPa",
                     "--coded", "--step", "0.5", "--points", "4", "--json", "--out", steep},
                    dir.file("log2.txt")) == 0);
  const json s = json::parse(read_text(steep));
  CHECK(s["lead_factor"] == "S_n_coded");
  REQUIRE(s["path"].size() == 5);
  CHECK(std::abs(s["path"][2]["coded"]["S_n_coded"].get<double>() - 1.0) < 1e-12);
  // Every factor moves in proportion to its effect: tau_c / S_n = 87.62 / 141.72.
  CHECK(std::abs(s["path"][2]["coded"]["tau_c_coded"].get<double>() - 87.62 / 141.72) < 1e-4);
}

TEST_CASE("doe: bad input exits non-zero naming the file, option or value", "[doe]") {
  TempDir dir;
  const auto fails_with = [&](std::vector<std::string> args, const std::string& expected) {
    const std::string log = dir.file("err.txt");
    const int code = furrowsim(std::move(args), log);
    const std::string text = read_text(log);
    INFO(text);
    CHECK(code == 2);
    CHECK(text.find(expected) != std::string::npos);
  };
  const std::string rolling = kData + "rolling_bbd_runs.tsv";
  fails_with({"doe", "fit", rolling, "--response", "distance"}, "no column 'distance'");
  fails_with({"doe", "fit", rolling, "--response", "rolling_distance_mm", "--factors", "mu_s,nope"},
             "no column 'nope'");
  fails_with({"doe", "fit", rolling, "--response", "rolling_distance_mm", "--model", "cubic"},
             "--model 'cubic'");
  const std::string bad = dir.write("bad.tsv", "a\tb\ty\n1\t2\t3\n2\tx2\t4\n3\t1\t5\n");
  fails_with({"doe", "fit", bad, "--response", "y", "--factors", "a,b"}, "bad.tsv:3: column 'b'");
  fails_with({"doe", "fit", bad, "--response", "y", "--factors", "a,b"}, "'x2'");
  const std::string few = dir.write("few.tsv", "a\tb\ty\n-1\t-1\t1\n1\t-1\t2\n-1\t1\t3\n1\t1\t5\n");
  fails_with({"doe", "fit", few, "--response", "y"}, "at least 6 runs");
  fails_with({"doe", "design", "--type", "taguchi", "--factors", "3"},
             "allowed: pb, full, fractional, ccf, ccd, bbd");
  fails_with({"doe", "design", "--type", "fractional", "--factors", "5", "--generators", "E=AB;F"},
             "generator 'F'");
  fails_with({"doe", "design", "--type", "full", "--factor", "speed:7:3"}, "--factor 'speed:7:3'");
  fails_with({"doe", "optimize", rolling, "--response", "rolling_distance_mm"},
             "exactly one of --target V, --minimize, --maximize");
}
