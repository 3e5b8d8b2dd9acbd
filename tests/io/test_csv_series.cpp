// CsvSeries: header format, exact round trip of doubles, and what is on disk when.
#include <array>
#include <catch2/catch.hpp>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "io/csv_series.h"
#include "io_test_support.h"

namespace {

using furrow::io::CsvSeries;
using furrow::io::test::read_file;
using furrow::io::test::run_in_dying_child;
using furrow::io::test::TempDir;

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<double> parse_row(const std::string& line) {
  std::vector<double> out;
  std::istringstream in(line);
  for (std::string cell; std::getline(in, cell, ',');) {
    char* end = nullptr;
    out.push_back(std::strtod(cell.c_str(), &end));
    CHECK(*end == '\0');  // the whole cell is one number
  }
  return out;
}

}  // namespace

TEST_CASE("CsvSeries writes a unit-tagged header and round-trips doubles exactly", "[io][csv]") {
  TempDir dir;
  const auto path = dir.path() / "out" / "series.csv";
  const std::vector<std::array<double, 3>> rows{
      {0.0, 0.1, 1.0 / 3.0},
      {1e-300, -2.5e300, std::nextafter(1.0, 2.0)},
      {-0.0, 123456789.123456789, std::numeric_limits<double>::denorm_min()},
  };
  {
    CsvSeries csv(path);
    csv.add_series("drawbar_force", "N");
    csv.add_series("tool_speed", "m/s");
    for (std::size_t i = 0; i < rows.size(); ++i) {
      csv.append_row(0.5 * static_cast<double>(i), {rows[i].data() + 1, 2});
    }
    CHECK(csv.row_count() == 3);
  }
  const auto l = lines(read_file(path));
  REQUIRE(l.size() == 4);
  CHECK(l[0] == "time_s,drawbar_force_N,tool_speed_m/s");
  for (std::size_t i = 0; i < rows.size(); ++i) {
    const auto v = parse_row(l[i + 1]);
    REQUIRE(v.size() == 3);
    CHECK(v[0] == 0.5 * static_cast<double>(i));
    CHECK(v[1] == rows[i][1]);  // exact, not approximate
    CHECK(v[2] == rows[i][2]);
  }
  CHECK(std::signbit(parse_row(l[3])[0]) == false);
  CHECK(l[3].rfind("1,", 0) == 0);  // shortest form: 1, not 1.0000000000000000
}

TEST_CASE("CsvSeries writes only whole blocks of lines until flushed", "[io][csv]") {
  TempDir dir;
  const auto path = dir.path() / "flush.csv";
  CsvSeries csv(path);
  csv.set_rows_per_flush(10);
  csv.add_series("x", "1");
  for (int i = 0; i < 25; ++i) {
    const std::array<double, 1> v{static_cast<double>(i)};
    csv.append_row(0.1 * i, v);
  }
  CHECK(lines(read_file(path)).size() == 1 + 20);  // two blocks of 10 are on disk
  csv.flush();
  const auto l = lines(read_file(path));
  REQUIRE(l.size() == 1 + 25);
  CHECK(parse_row(l.back()) == std::vector<double>{0.1 * 24, 24.0});
  CHECK_THROWS_AS(csv.add_series("late", "1"), std::logic_error);
  const std::array<double, 2> wrong{1.0, 2.0};
  CHECK_THROWS_AS(csv.append_row(0.0, wrong), std::invalid_argument);
  csv.close();
  csv.close();
  CHECK_THROWS_AS(csv.append_row(0.0, {wrong.data(), 1}), std::logic_error);
}

TEST_CASE("CsvSeries leaves complete lines when the process dies", "[io][csv]") {
  TempDir dir;
  const auto path = dir.path() / "crash.csv";
  const int status = run_in_dying_child([&] {
    auto& csv = *new CsvSeries(path);  // leaked: never destroyed, as in a crash
    csv.add_series("sinkage", "m");
    for (int i = 0; i < 150; ++i) {
      const std::array<double, 1> v{0.001 * i};
      csv.append_row(0.01 * i, v);
    }
  });
  REQUIRE(status == 0);
  const std::string text = read_file(path);
  REQUIRE_FALSE(text.empty());
  CHECK(text.back() == '\n');
  const auto l = lines(text);
  REQUIRE(l.size() == 1 + CsvSeries::kDefaultRowsPerFlush);
  CHECK(l[0] == "time_s,sinkage_m");
  CHECK(parse_row(l.back()) == std::vector<double>{0.01 * 99, 0.001 * 99});
}

TEST_CASE("CsvSeries validates names and reports unopenable files", "[io][csv]") {
  TempDir dir;
  CsvSeries csv(dir.path() / "v.csv");
  CHECK_THROWS_AS(csv.add_series("a,b", "N"), std::invalid_argument);
  CHECK_THROWS_AS(csv.add_series("a", ""), std::invalid_argument);
  CHECK_THROWS_AS(csv.add_series("a\nb", "N"), std::invalid_argument);
  const auto blocked = dir.path() / "a_directory.csv";
  std::filesystem::create_directories(blocked);
  CHECK_THROWS_WITH(CsvSeries(blocked), Catch::Contains(blocked.string()));

  // Zero series still yields a header and time column.
  const auto only_time = dir.path() / "t.csv";
  {
    CsvSeries t(only_time);
    t.append_row(2.0, {});
  }
  CHECK(read_file(only_time) == "time_s\n2\n");
}
