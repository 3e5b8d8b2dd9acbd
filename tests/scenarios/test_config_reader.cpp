// Tests of the schema-checked YAML reader (scenarios/config_reader.h) on a small demo schema.
#include <catch2/catch.hpp>

#include "scenarios/config_reader.h"
#include "tests/scenarios/config_test_util.h"
#include "tests/support/replace_once.h"

#include <array>
#include <cmath>
#include <optional>
#include <string>
#include <vector>

using Catch::Matchers::Contains;
using furrow::scenarios::apply_overrides;
using furrow::scenarios::ConfigError;
using furrow::scenarios::ConfigReader;
using furrow::scenarios::ConfigSource;
using furrow::scenarios::load_config_file;
using furrow::scenarios::OverrideLog;
using furrow::scenarios::parse_config_text;
using furrow::scenarios::Range;
using furrow::scenarios::test::config_error_of;
using furrow::scenarios::test::TempDir;
using furrow::test::replace_once;

namespace {

// Line numbers below refer to this text (1-based).
const std::string kDemo =
    "time:\n"                           // 1
    "  duration_s: 0.5\n"               // 2
    "  fraction: 0.25\n"                // 3
    "count: 100\n"                      // 4
    "gravity: [0, 0, -9.81]\n"          // 5
    "mode: fast\n"                      // 6
    "classes:\n"                        // 7
    "  - {radius_mm: 5, weight: 1}\n"   // 8
    "  - {radius_mm: 3, weight: 2}\n";  // 9

struct Demo {
  double duration_s = 0;
  std::optional<double> dt_s;
  double fraction = 0;
  std::int64_t count = 0;
  std::array<double, 3> gravity{};
  bool flag = false;
  std::string mode;
  std::vector<double> radii_mm;
  std::string resolved;
};

Demo read_demo(ConfigSource src) {
  const ConfigReader reader(std::move(src));
  const auto root = reader.root({"time", "count", "gravity", "flag", "mode", "classes"});
  Demo d;
  const auto time = root.map("time", {"duration_s", "dt_s", "fraction"});
  d.duration_s = time.number("duration_s", Range::open_closed(0, 1e4));
  d.dt_s = time.number_or_keyword("dt_s", "auto", Range::above(0), true);
  d.fraction = time.number("fraction", Range::closed(0, 1), 0.2);
  d.count = root.integer("count", 1, 1000);
  d.gravity = root.numbers<3>("gravity", Range::any(), std::array<double, 3>{0, 0, -1});
  d.flag = root.boolean("flag", true);
  d.mode = root.choice("mode", {"slow", "fast"}, "slow");
  for (const auto& c : root.list("classes", 1)) {
    const auto m = c.map({"radius_mm", "weight"});
    d.radii_mm.push_back(m.number("radius_mm", Range::above(0)));
    m.number("weight", Range::above(0));
  }
  d.resolved = reader.resolved_yaml();
  return d;
}

// Writes `text` as demo.yaml, loads it (with overrides) and reads the demo schema.
Demo load_demo(const TempDir& dir, const std::string& text,
               const std::vector<std::string>& sets = {}) {
  ConfigSource src = load_config_file(dir.write("demo.yaml", text));
  apply_overrides(src, sets);
  return read_demo(std::move(src));
}

}  // namespace

TEST_CASE("valid document reads with its values and defaults", "[config]") {
  TempDir dir;
  const Demo d = load_demo(dir, kDemo);
  CHECK(d.duration_s == 0.5);
  CHECK_FALSE(d.dt_s.has_value());  // default "auto"
  CHECK(d.fraction == 0.25);
  CHECK(d.count == 100);
  CHECK(d.gravity == std::array<double, 3>{0, 0, -9.81});
  CHECK(d.flag);  // default
  CHECK(d.mode == "fast");
  CHECK(d.radii_mm == std::vector<double>{5, 3});
}

TEST_CASE("resolved YAML holds every value read, defaults included, and reads back", "[config]") {
  TempDir dir;
  const Demo d = load_demo(dir, kDemo);
  // Defaults not written in the file:
  CHECK_THAT(d.resolved, Contains("dt_s: auto"));
  CHECK_THAT(d.resolved, Contains("flag: true"));
  // Values from the file, lists in flow style:
  CHECK_THAT(d.resolved, Contains("duration_s: 0.5"));
  CHECK_THAT(d.resolved, Contains("gravity: [0, 0, -9.81]"));
  CHECK_THAT(d.resolved, Contains("- {radius_mm: 5, weight: 1}"));
  // Same values again when the resolved text is the input.
  const Demo again = read_demo(parse_config_text(d.resolved, "resolved.yaml"));
  CHECK(again.duration_s == d.duration_s);
  CHECK(again.dt_s == d.dt_s);
  CHECK(again.fraction == d.fraction);
  CHECK(again.count == d.count);
  CHECK(again.gravity == d.gravity);
  CHECK(again.flag == d.flag);
  CHECK(again.mode == d.mode);
  CHECK(again.radii_mm == d.radii_mm);
  CHECK(again.resolved == d.resolved);

  // A default chosen differently shows in the resolved text.
  const Demo with_flag = load_demo(dir, kDemo + "flag: false\n");
  CHECK_THAT(with_flag.resolved, Contains("flag: false"));
}

TEST_CASE("unknown key: file, line, column, path, value, allowed keys, suggestion", "[config]") {
  TempDir dir;
  const auto e = config_error_of(
      [&] { load_demo(dir, replace_once(kDemo, "  duration_s: 0.5", "  duraton_s: 0.5")); });
  CHECK(e.line() == 2);
  CHECK(e.column() == 3);
  CHECK(e.key_path() == "time.duraton_s");
  CHECK_THAT(e.what(), Contains("demo.yaml:2:3"));
  CHECK_THAT(e.what(), Contains("time.duraton_s"));
  CHECK_THAT(e.what(), Contains("unknown key"));
  CHECK_THAT(e.what(), Contains("'0.5'"));
  CHECK_THAT(e.what(), Contains("duration_s, dt_s, fraction"));
  CHECK_THAT(e.what(), Contains("did you mean 'duration_s'?"));

  // A key that lacks its unit suffix is pointed to the suffixed one.
  const auto e2 =
      config_error_of([&] { load_demo(dir, replace_once(kDemo, "radius_mm: 3", "radius: 3")); });
  CHECK(e2.key_path() == "classes[1].radius");
  CHECK(e2.line() == 9);
  CHECK_THAT(e2.what(), Contains("did you mean 'radius_mm'?"));

  // Nothing close: no suggestion, but the allowed list.
  const auto e3 = config_error_of([&] { load_demo(dir, kDemo + "zzzzzz: 1\n"); });
  CHECK(e3.line() == 10);
  CHECK_THAT(e3.what(), Contains("top level: time, count, gravity, flag, mode, classes"));
  CHECK_THAT(e3.what(), !Contains("did you mean"));
}

TEST_CASE("duplicate keys are detected", "[config]") {
  SECTION("yaml-cpp keeps both entries and node[key] returns the first") {
    // The behaviour the reader guards against: a later value would be silently ignored.
    const YAML::Node n = YAML::Load("a: 1\nb: 2\na: 3\n");
    std::size_t entries = 0;
    for (auto it = n.begin(); it != n.end(); ++it) ++entries;
    CHECK(entries == 3);
    CHECK(n["a"].as<int>() == 1);
  }
  TempDir dir;
  SECTION("top-level duplicate names both lines") {
    const auto e = config_error_of([&] { load_demo(dir, kDemo + "count: 200\n"); });
    CHECK(e.line() == 10);
    CHECK(e.column() == 1);
    CHECK(e.key_path() == "count");
    CHECK_THAT(e.what(), Contains("demo.yaml:10:1"));
    CHECK_THAT(e.what(), Contains("duplicate key"));
    CHECK_THAT(e.what(), Contains("'200'"));
    CHECK_THAT(e.what(), Contains("first defined at line 4"));
  }
  SECTION("duplicate inside a flow map in a list") {
    const auto e = config_error_of([&] {
      load_demo(dir,
                replace_once(kDemo, "{radius_mm: 3, weight: 2}", "{radius_mm: 3, radius_mm: 4}"));
    });
    CHECK(e.key_path() == "classes[1].radius_mm");
    CHECK(e.line() == 9);
    CHECK_THAT(e.what(), Contains("'4'"));
  }
  SECTION("duplicate in a section the schema never reads is still an error") {
    const auto e = config_error_of([] { parse_config_text("x:\n  y: 1\n  y: 1\n", "mem.yaml"); });
    CHECK(e.key_path() == "x.y");
    CHECK_THAT(e.what(), Contains("mem.yaml:3:3"));
  }
}

TEST_CASE("wrong types name the value and the expected type", "[config]") {
  TempDir dir;
  SECTION("string where a number is expected") {
    const auto e = config_error_of(
        [&] { load_demo(dir, replace_once(kDemo, "duration_s: 0.5", "duration_s: fast")); });
    CHECK(e.key_path() == "time.duration_s");
    CHECK_THAT(e.what(), Contains("demo.yaml:2:15"));
    CHECK_THAT(e.what(), Contains("not a number"));
    CHECK_THAT(e.what(), Contains("'fast'"));
    CHECK_THAT(e.what(), Contains("a number in (0, 10000]"));
  }
  SECTION("quoted number is a string") {
    const auto e = config_error_of(
        [&] { load_demo(dir, replace_once(kDemo, "duration_s: 0.5", "duration_s: \"0.5\"")); });
    CHECK_THAT(e.what(), Contains("'0.5' (a quoted string)"));
  }
  SECTION("scalar where a list is expected") {
    const auto e =
        config_error_of([&] { load_demo(dir, replace_once(kDemo, "[0, 0, -9.81]", "9.81")); });
    CHECK(e.key_path() == "gravity");
    CHECK(e.line() == 5);
    CHECK_THAT(e.what(), Contains("wrong type"));
    CHECK_THAT(e.what(), Contains("'9.81'"));
    CHECK_THAT(e.what(), Contains("a list of 3 numbers"));
  }
  SECTION("2-element list where 3 are required") {
    const auto e = config_error_of(
        [&] { load_demo(dir, replace_once(kDemo, "[0, 0, -9.81]", "[0, -9.81]")); });
    CHECK(e.key_path() == "gravity");
    CHECK_THAT(e.what(), Contains("wrong length"));
    CHECK_THAT(e.what(), Contains("a list of 2 elements [0, -9.81]"));
    CHECK_THAT(e.what(), Contains("a list of 3 numbers"));
  }
  SECTION("list element of the wrong type") {
    const auto e = config_error_of(
        [&] { load_demo(dir, replace_once(kDemo, "[0, 0, -9.81]", "[0, x, -9.81]")); });
    CHECK(e.key_path() == "gravity[1]");
    CHECK_THAT(e.what(), Contains("demo.yaml:5:14"));
    CHECK_THAT(e.what(), Contains("'x'"));
  }
  SECTION("list where a map is expected") {
    const auto e = config_error_of(
        [&] { load_demo(dir, "time: [1, 2]\ncount: 1\nclasses: [{radius_mm: 1, weight: 1}]\n"); });
    CHECK(e.key_path() == "time");
    CHECK_THAT(e.what(), Contains("a list of 2 elements [1, 2]"));
    CHECK_THAT(e.what(), Contains("a map with keys: duration_s, dt_s, fraction"));
  }
  SECTION("map where a scalar is expected") {
    const auto e = config_error_of(
        [&] { load_demo(dir, replace_once(kDemo, "count: 100", "count: {n: 1}")); });
    CHECK(e.key_path() == "count");
    CHECK_THAT(e.what(), Contains("a map {n: 1}"));
    CHECK_THAT(e.what(), Contains("an integer in [1, 1000]"));
  }
  SECTION("non-integer where an integer is expected; exact 1e2 is fine") {
    const auto e =
        config_error_of([&] { load_demo(dir, replace_once(kDemo, "count: 100", "count: 1.5")); });
    CHECK_THAT(e.what(), Contains("not an integer"));
    CHECK_THAT(e.what(), Contains("'1.5'"));
    CHECK(load_demo(dir, replace_once(kDemo, "count: 100", "count: 1e2")).count == 100);
  }
  SECTION("yaml-cpp's 'yes' is not a boolean here") {
    const auto e = config_error_of([&] { load_demo(dir, kDemo + "flag: yes\n"); });
    CHECK(e.key_path() == "flag");
    CHECK_THAT(e.what(), Contains("'yes'"));
    CHECK_THAT(e.what(), Contains("true or false"));
  }
  SECTION("enum value not in the list") {
    const auto e =
        config_error_of([&] { load_demo(dir, replace_once(kDemo, "mode: fast", "mode: fats")); });
    CHECK(e.key_path() == "mode");
    CHECK_THAT(e.what(), Contains("'fats'"));
    CHECK_THAT(e.what(), Contains("one of: slow, fast"));
    CHECK_THAT(e.what(), Contains("did you mean 'fast'?"));
  }
  SECTION("keyword-or-number") {
    const auto e = config_error_of(
        [&] { load_demo(dir, replace_once(kDemo, "  fraction", "  dt_s: quick\n  fraction")); });
    CHECK(e.key_path() == "time.dt_s");
    CHECK_THAT(e.what(), Contains("'quick'"));
    CHECK_THAT(e.what(), Contains("'auto' or a number in (0, inf)"));
    CHECK(load_demo(dir, replace_once(kDemo, "  fraction", "  dt_s: 1e-5\n  fraction")).dt_s ==
          1e-5);
  }
}

TEST_CASE("non-finite numbers are rejected", "[config]") {
  TempDir dir;
  for (const std::string bad : {".nan", ".NaN", ".inf", "-.inf", "+.Inf", "1e999"}) {
    CAPTURE(bad);
    const auto e = config_error_of([&] { load_demo(dir, replace_once(kDemo, "-9.81", bad)); });
    CHECK(e.key_path() == "gravity[2]");
    CHECK(e.line() == 5);
    CHECK(e.column() == 17);
    CHECK_THAT(e.what(), Contains("not a finite number"));
    CHECK_THAT(e.what(), Contains("'" + bad + "'"));
    CHECK_THAT(e.what(), Contains("a finite number"));
  }
  const auto e = config_error_of(
      [&] { load_demo(dir, replace_once(kDemo, "duration_s: 0.5", "duration_s: .inf")); });
  CHECK_THAT(e.what(), Contains("not a finite number"));
  CHECK_THAT(e.what(), Contains("(0, 10000]"));
}

TEST_CASE("range bounds: inclusive and exclusive ends are enforced and stated", "[config]") {
  TempDir dir;
  SECTION("(0, 1e4]: 0 is out, 1e4 is in, just above is out") {
    const auto e = config_error_of(
        [&] { load_demo(dir, replace_once(kDemo, "duration_s: 0.5", "duration_s: 0")); });
    CHECK(e.key_path() == "time.duration_s");
    CHECK_THAT(e.what(), Contains("out of range"));
    CHECK_THAT(e.what(), Contains("got '0'"));
    CHECK_THAT(e.what(), Contains("a number in (0, 10000]"));
    CHECK(load_demo(dir, replace_once(kDemo, "duration_s: 0.5", "duration_s: 1e4")).duration_s ==
          1e4);
    CHECK_THROWS_AS(load_demo(dir, replace_once(kDemo, "duration_s: 0.5", "duration_s: 10000.001")),
                    ConfigError);
  }
  SECTION("[0, 1]: both ends are in") {
    CHECK(load_demo(dir, replace_once(kDemo, "fraction: 0.25", "fraction: 0")).fraction == 0);
    CHECK(load_demo(dir, replace_once(kDemo, "fraction: 0.25", "fraction: 1")).fraction == 1);
    const auto e = config_error_of(
        [&] { load_demo(dir, replace_once(kDemo, "fraction: 0.25", "fraction: -0.1")); });
    CHECK_THAT(e.what(), Contains("demo.yaml:3:13"));
    CHECK_THAT(e.what(), Contains("'-0.1'"));
    CHECK_THAT(e.what(), Contains("a number in [0, 1]"));
  }
  SECTION("integer range") {
    const auto e =
        config_error_of([&] { load_demo(dir, replace_once(kDemo, "count: 100", "count: 1001")); });
    CHECK_THAT(e.what(), Contains("demo.yaml:4:8"));
    CHECK_THAT(e.what(), Contains("'1001'"));
    CHECK_THAT(e.what(), Contains("an integer in [1, 1000]"));
  }
  SECTION("Range::contains and describe") {
    CHECK(Range::open_closed(0, 1).describe() == "a number in (0, 1]");
    CHECK(Range::closed_open(0, 1).describe() == "a number in [0, 1)");
    CHECK(Range::open(-1, 0.5).describe() == "a number in (-1, 0.5)");
    CHECK(Range::above(0).describe() == "a number in (0, inf)");
    CHECK(Range::at_least(0).describe() == "a number in [0, inf)");
    CHECK(Range::any().describe() == "a finite number");
    CHECK_FALSE(Range::open_closed(0, 1).contains(0));
    CHECK(Range::open_closed(0, 1).contains(1));
    CHECK(Range::closed_open(0, 1).contains(0));
    CHECK_FALSE(Range::closed_open(0, 1).contains(1));
  }
}

TEST_CASE("missing required keys name the path, the map and what is expected", "[config]") {
  TempDir dir;
  const auto e =
      config_error_of([&] { load_demo(dir, replace_once(kDemo, "  duration_s: 0.5\n", "")); });
  CHECK(e.key_path() == "time.duration_s");
  CHECK(e.line() == 2);  // the 'time' map starts at its first remaining key
  CHECK_THAT(e.what(), Contains("missing required key 'duration_s' in 'time'"));
  CHECK_THAT(e.what(), Contains("present: fraction"));
  CHECK_THAT(e.what(), Contains("a number in (0, 10000]"));

  // An absent section is an empty map: its required keys are reported.
  const auto e2 =
      config_error_of([&] { load_demo(dir, "count: 5\nclasses: [{radius_mm: 1, weight: 1}]\n"); });
  CHECK(e2.key_path() == "time.duration_s");
  CHECK_THAT(e2.what(), Contains("demo.yaml:1:1"));

  const auto e3 = config_error_of([&] { load_demo(dir, replace_once(kDemo, "count: 100\n", "")); });
  CHECK(e3.key_path() == "count");
  CHECK_THAT(e3.what(), Contains("at the top level"));

  // An empty file is an empty top-level map.
  const auto e4 = config_error_of([&] { load_demo(dir, ""); });
  CHECK(e4.key_path() == "time.duration_s");
  CHECK(e4.line() == 1);
}

TEST_CASE("unreadable files and YAML syntax errors name the file and line", "[config]") {
  TempDir dir;
  SECTION("missing file") {
    const std::string path = dir.file("does_not_exist.yaml");
    const auto e = config_error_of([&] { load_config_file(path); });
    CHECK(e.file() == path);
    CHECK_THAT(e.what(), Contains(path));
    CHECK_THAT(e.what(), Contains("cannot open"));
  }
  SECTION("unterminated flow list") {
    const std::string path = dir.write("broken.yaml", "a: 1\nb: [1, 2\nc: 3\n");
    const auto e = config_error_of([&] { load_config_file(path); });
    CHECK(e.line() >= 2);
    CHECK_THAT(e.what(), Contains(path + ":" + std::to_string(e.line()) + ":"));
    CHECK_THAT(e.what(), Contains("YAML syntax error"));
  }
  SECTION("bad indentation") {
    const std::string path = dir.write("indent.yaml", "a:\n  b: 1\n c: 2\n");
    const auto e = config_error_of([&] { load_config_file(path); });
    CHECK(e.line() == 3);
    CHECK_THAT(e.what(), Contains("indent.yaml:3:"));
  }
  SECTION("more than one document") {
    const auto e = config_error_of([] { parse_config_text("a: 1\n---\nb: 2\n", "two.yaml"); });
    CHECK_THAT(e.what(), Contains("two.yaml:"));
    CHECK_THAT(e.what(), Contains("exactly one"));
  }
  SECTION("a stray ',' where a value should start is an error, not an endless parse") {
    // yaml-cpp 0.7's LoadAll never returns on these (jbeder/yaml-cpp#1040): its parser
    // reports an empty document at the ',' again and again.
    auto e = config_error_of([] { parse_config_text(",", "comma.yaml"); });
    CHECK_THAT(e.what(), Contains("comma.yaml:1:1:"));
    CHECK_THAT(e.what(), Contains("YAML syntax error: unexpected ','"));
    e = config_error_of([] { parse_config_text("# kind: settle\n,no\n", "comma.yaml"); });
    CHECK(e.line() == 2);
    CHECK_THAT(e.what(), Contains("unexpected ','"));
    e = config_error_of([] { parse_config_text("a: 1\n---\n,\n", "comma.yaml"); });
    CHECK(e.line() == 3);
    CHECK_THAT(e.what(), Contains("unexpected ','"));
  }
}

TEST_CASE("apply_overrides sets keys by dotted path and list index", "[config]") {
  TempDir dir;
  const Demo d = load_demo(
      dir, kDemo,
      {"time.duration_s=2", "gravity=[0, 0, -1.62]", "classes[1].radius_mm=4",
       "classes[2]={radius_mm: 1, weight: 1}", "flag=false", "mode=slow", "time.dt_s=1e-4"});
  CHECK(d.duration_s == 2);
  CHECK(d.gravity == std::array<double, 3>{0, 0, -1.62});
  CHECK(d.radii_mm == std::vector<double>{5, 4, 1});  // [2] appended
  CHECK_FALSE(d.flag);
  CHECK(d.mode == "slow");
  CHECK(d.dt_s == 1e-4);
  CHECK_THAT(d.resolved, Contains("duration_s: 2"));
  CHECK_THAT(d.resolved, Contains("gravity: [0, 0, -1.62]"));

  SECTION("missing maps along the path are created; empty sections filled") {
    YAML::Node root = YAML::Load("a:\nb: 1\n");
    OverrideLog log;
    apply_overrides(root, {"a.x.y=3", "c[0]=7", "a.z=[1, 2]"}, log);
    CHECK(root["a"]["x"]["y"].as<int>() == 3);
    CHECK(root["c"][0].as<int>() == 7);
    CHECK(root["a"]["z"].size() == 2);
    CHECK(root["b"].as<int>() == 1);
    REQUIRE(log.origin_of("a.x.y") != nullptr);
    CHECK(*log.origin_of("a.x.y") == "a.x.y=3");
    CHECK(*log.origin_of("a.x") == "a.x.y=3");  // created by it
    CHECK(log.origin_of("a") == nullptr);       // existed before
    CHECK(log.origin_of("b") == nullptr);
  }
  SECTION("an override of an aliased value does not change the other uses") {
    YAML::Node root = YAML::Load("a: &v 1\nb: *v\n");
    OverrideLog log;
    apply_overrides(root, {"a=2"}, log);
    CHECK(root["a"].as<int>() == 2);
    CHECK(root["b"].as<int>() == 1);
  }
}

TEST_CASE("bad overrides are errors naming the --set argument", "[config]") {
  YAML::Node root = YAML::Load("a: 1\nl: [1, 2]\n");
  OverrideLog log;
  auto error_for = [&](const std::string& arg) {
    return config_error_of([&] { apply_overrides(root, {arg}, log, "x.yaml"); });
  };
  for (const std::string bad : {"a", "=3", "a..b=1", "a[x]=1", "[0]=1", "a.=1"}) {
    CAPTURE(bad);
    const auto e = error_for(bad);
    CHECK_THAT(e.what(), Contains("--set '" + bad + "'"));
    CHECK_THAT(e.what(), Contains("key.path=value"));
  }
  CHECK_THAT(error_for("l[5]=1").what(),
             Contains("index out of range: got 5; expected an index in [0, 2]"));
  CHECK_THAT(error_for("a.b=1").what(), Contains("cannot set a key inside 'a': got '1'"));
  CHECK_THAT(error_for("a=[1,").what(), Contains("not valid YAML"));
  CHECK(error_for("a=[1,").line() == 0);
}

TEST_CASE("keys and values from --set are checked like file values, origin --set", "[config]") {
  TempDir dir;
  const auto e = config_error_of([&] { load_demo(dir, kDemo, {"time.duraton_s=1"}); });
  CHECK(e.key_path() == "time.duraton_s");
  CHECK(e.line() == 0);
  CHECK_THAT(e.what(), Contains("demo.yaml: --set 'time.duraton_s=1'"));
  CHECK_THAT(e.what(), Contains("unknown key"));
  CHECK_THAT(e.what(), Contains("did you mean 'duration_s'?"));

  const auto e2 = config_error_of([&] { load_demo(dir, kDemo, {"nosuch.section.key=1"}); });
  CHECK(e2.key_path() == "nosuch");
  CHECK_THAT(e2.what(), Contains("--set 'nosuch.section.key=1'"));

  const auto e3 = config_error_of([&] { load_demo(dir, kDemo, {"gravity=[0, .nan, 1]"}); });
  CHECK(e3.key_path() == "gravity[1]");
  CHECK_THAT(e3.what(), Contains("--set 'gravity=[0, .nan, 1]'"));
  CHECK_THAT(e3.what(), Contains("not a finite number"));

  // Values not touched by --set keep their file location.
  const auto e4 = config_error_of([&] {
    load_demo(dir, replace_once(kDemo, "count: 100", "count: 0"), {"time.duration_s=1"});
  });
  CHECK_THAT(e4.what(), Contains("demo.yaml:4:8"));
  CHECK(e4.line() == 4);
}

TEST_CASE("number formatting and suggestions helpers", "[config]") {
  using furrow::scenarios::edit_distance;
  using furrow::scenarios::format_number;
  CHECK(format_number(0.1) == "0.1");
  CHECK(format_number(-9.81) == "-9.81");
  CHECK(format_number(10000) == "10000");
  CHECK(format_number(7.9e10) == "7.9e+10");
  CHECK(std::stod(format_number(1.0 / 3.0)) == 1.0 / 3.0);  // round-trips
  CHECK(edit_distance("duraton_s", "duration_s") == 1);
  CHECK(edit_distance("", "abc") == 3);
  CHECK(edit_distance("kitten", "sitting") == 3);
}
