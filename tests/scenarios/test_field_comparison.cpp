// The field file (the study's values as data), its errors, and the comparison table/JSON
// with relative errors computed by hand.
#include <catch2/catch.hpp>

#include "config_test_util.h"
#include "scenarios/field_comparison.h"

#include <cmath>
#include <string>
#include <vector>

using namespace furrow::scenarios;
using furrow::scenarios::test::config_error_of;
using furrow::test::TempDir;

namespace {

const std::string kMinimal = R"(kind: field_measurements
target_depth_mm: 50
tolerance_mm: 5
conditions:
  - name: uphill
    slope_deg: 15
    field: {depth_mean_mm: 40, qualified_rate_pct: 80, cv_pct: 5}
  - name: downhill
    slope_deg: -15
    field: {cv_pct: 8}
    study_relative_error_pct: {depth_mean: 6.89}
)";

}  // namespace

TEST_CASE("the project's field file holds the study's values", "[scenarios][field]") {
  const FieldData d = load_field_data(default_field_file().string());
  CHECK(d.target_depth_mm == 50);
  CHECK(d.tolerance_mm == 5);
  CHECK(d.depth_settings().target == Approx(0.05));
  CHECK(d.depth_settings().tolerance == Approx(0.005));
  CHECK(d.sampling_areas == 4);
  CHECK(d.points_per_area == 7);
  const FieldCondition* up = d.find("uphill");
  REQUIRE(up != nullptr);
  CHECK(up->slope_deg == 15);
  CHECK(up->field.depth_mean_mm == 51.58);
  CHECK(up->field.qualified_rate_pct == 89.18);
  CHECK(up->field.cv_pct == 5.48);
  CHECK(up->study_simulated.depth_mean_mm == 50.02);
  CHECK(up->study_simulated.qualified_rate_pct == 97.78);
  CHECK(up->study_simulated.cv_pct == 4.75);
  const FieldCondition* down = d.find("downhill");
  REQUIRE(down != nullptr);
  CHECK(down->slope_deg == -15);
  CHECK_FALSE(down->field.depth_mean_mm.has_value());  // the study gives no value
  CHECK_FALSE(down->field.qualified_rate_pct.has_value());
  CHECK(down->field.cv_pct == 7.14);
  CHECK(down->study_simulated.cv_pct == 6.31);
  CHECK(down->study_relative_error_pct.depth_mean_mm == 6.89);
  CHECK(down->study_relative_error_pct.qualified_rate_pct == 8.54);
}

TEST_CASE("the comparison table has the study's form and relative errors", "[scenarios][field]") {
  TempDir dir;
  const FieldData d = load_field_data(dir.write("field.yaml", kMinimal));
  // 42 mm vs 40 → 5 %; 76 % vs 80 → 5 %; CV 6 % vs 5 → 20 %; downhill CV 6 vs 8 → 25 %.
  const std::vector<SimulatedCondition> sim{{"uphill", 15, 42, 76, 6, 28},
                                            {"downhill", -15, 55, 70, 6, 28}};
  const FieldComparison c = compare_with_field(d, sim);
  REQUIRE(c.conditions.size() == 2);
  const auto& up = c.conditions[0].rows;
  REQUIRE(up.size() == 3);
  CHECK(up[0].key == "depth_mean_mm");
  CHECK(*up[0].relative_error == Approx(5.0));
  CHECK(*up[1].relative_error == Approx(5.0));
  CHECK(*up[2].relative_error == Approx(20.0));
  CHECK_FALSE(up[0].study_simulated.has_value());
  const auto& down = c.conditions[1].rows;
  CHECK_FALSE(down[0].field.has_value());
  CHECK_FALSE(down[0].relative_error.has_value());
  CHECK(*down[0].study_relative_error == 6.89);
  CHECK(down[0].study_relative_error_given);
  CHECK(*down[2].relative_error == Approx(25.0));

  const std::string table = comparison_table(c);
  CHECK(table.find("uphill, slope 15°") != std::string::npos);
  CHECK(table.find("downhill, slope -15°") != std::string::npos);
  CHECK(table.find("mean depth (mm)") != std::string::npos);
  CHECK(table.find("42.00") != std::string::npos);
  CHECK(table.find("20.00 %") != std::string::npos);
  CHECK(table.find("25.00 %") != std::string::npos);
  CHECK(table.find("n/a (the study gives no field value)") != std::string::npos);
  CHECK(table.find("6.89 % (given)") != std::string::npos);

  const nlohmann::json j = comparison_json(c);
  CHECK(j["conditions"][0]["metrics"]["cv_pct"]["relative_error_pct"].get<double>() ==
        Approx(20.0));
  CHECK(j["conditions"][1]["metrics"]["depth_mean_mm"]["field"].is_null());
  CHECK(j["conditions"][1]["metrics"]["depth_mean_mm"]["study_relative_error_source"] == "study");
  CHECK(j["conditions"][1]["metrics"]["depth_mean_mm"]["simulated"].get<double>() == 55.0);
}

TEST_CASE("the study's own uphill errors, computed from the file", "[scenarios][field]") {
  const FieldData d = load_field_data(default_field_file().string());
  // |50.02 − 51.58| / 51.58 = 3.0244 %; |97.78 − 89.18| / 89.18 = 9.6434 %;
  // |4.75 − 5.48| / 5.48 = 13.3212 %.
  const std::vector<SimulatedCondition> sim{{"uphill", 15, 50.02, 97.78, 4.75, 28}};
  const FieldComparison c = compare_with_field(d, sim);
  const auto& rows = c.conditions[0].rows;
  CHECK(*rows[0].relative_error == Approx(3.0244).epsilon(1e-4));
  CHECK(*rows[1].relative_error == Approx(9.6434).epsilon(1e-4));
  CHECK(*rows[2].relative_error == Approx(13.3212).epsilon(1e-4));
  CHECK(*rows[0].study_relative_error == Approx(*rows[0].relative_error));
  CHECK_FALSE(rows[0].study_relative_error_given);
}

TEST_CASE("simulated conditions from depth statistics in mm and %", "[scenarios][field]") {
  furrow::coupling::DepthStats s;
  s.samples = 28;
  s.mean = 0.05158;
  s.cv = 0.0548;
  s.qualified_rate = 0.8918;
  const SimulatedCondition c = simulated_condition("uphill", 15, s);
  CHECK(c.depth_mean_mm == Approx(51.58));
  CHECK(c.cv_pct == Approx(5.48));
  CHECK(c.qualified_rate_pct == Approx(89.18));
  CHECK(c.samples == 28);
}

TEST_CASE("field file errors name the file, key, value and what is allowed", "[scenarios][field]") {
  TempDir dir;
  const auto missing = dir.file("nope.yaml");
  const ConfigError e1 = config_error_of([&] { load_field_data(missing); });
  CHECK(std::string(e1.what()).find(missing) != std::string::npos);

  std::string text = kMinimal;
  text.replace(text.find("target_depth_mm: 50\n"), 20, "");
  const ConfigError e2 = config_error_of([&] { load_field_data(dir.write("a.yaml", text)); });
  CHECK(std::string(e2.what()).find("target_depth_mm") != std::string::npos);
  CHECK(std::string(e2.what()).find("a.yaml") != std::string::npos);

  text = kMinimal;
  text.replace(text.find("cv_pct: 5}"), 10, "cv_pct: -5}");
  const ConfigError e3 = config_error_of([&] { load_field_data(dir.write("b.yaml", text)); });
  CHECK(e3.key_path() == "conditions[0].field.cv_pct");
  CHECK(std::string(e3.what()).find("-5") != std::string::npos);
  CHECK(std::string(e3.what()).find("(0, inf)") != std::string::npos);

  text = kMinimal;
  text.replace(text.find("cv_pct: 8"), 9, "cv: 8");  // a misspelt key
  const ConfigError e4 = config_error_of([&] { load_field_data(dir.write("c.yaml", text)); });
  CHECK(e4.key_path() == "conditions[1].field.cv");
  CHECK(std::string(e4.what()).find("cv_pct") != std::string::npos);

  text = kMinimal;
  text.replace(text.find("name: downhill"), 14, "name: uphill");
  const ConfigError e5 = config_error_of([&] { load_field_data(dir.write("d.yaml", text)); });
  CHECK(std::string(e5.what()).find("duplicate condition name") != std::string::npos);

  text = kMinimal;
  text.replace(text.find("    slope_deg: -15\n"), 19, "");
  const ConfigError e6 = config_error_of([&] { load_field_data(dir.write("e.yaml", text)); });
  CHECK(e6.key_path() == "conditions[1].slope_deg");
}

TEST_CASE("comparing a condition the field file lacks, or at another slope", "[scenarios][field]") {
  TempDir dir;
  const FieldData d = load_field_data(dir.write("field.yaml", kMinimal));
  const std::vector<SimulatedCondition> flat{{"level", 0, 50, 90, 5, 28}};
  CHECK_THROWS_WITH(compare_with_field(d, flat),
                    Catch::Contains("no condition 'level'") && Catch::Contains("uphill, downhill"));
  const std::vector<SimulatedCondition> steep{{"uphill", 20, 50, 90, 5, 28}};
  CHECK_THROWS_WITH(compare_with_field(d, steep), Catch::Contains("slope_deg = 15"));
  CHECK_THROWS_AS(relative_error_pct(1.0, 0.0), std::invalid_argument);
}
