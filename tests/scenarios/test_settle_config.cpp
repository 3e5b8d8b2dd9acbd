// Tests of the settle-scenario and material-set schemas (scenarios/settle_config.h).
#include <catch2/catch.hpp>

#include "scenarios/settle_config.h"
#include "tests/scenarios/config_test_util.h"

#include <sstream>
#include <string>
#include <vector>

using Catch::Matchers::Contains;
using Catch::Matchers::EndsWith;
using furrow::scenarios::ConfigError;
using furrow::scenarios::load_material_set;
using furrow::scenarios::load_settle_config;
using furrow::scenarios::MaterialSetSpec;
using furrow::scenarios::RollingModel;
using furrow::scenarios::SettleConfig;
using furrow::scenarios::test::config_error_of;
using furrow::scenarios::test::TempDir;

namespace {

// Line numbers in the tests refer to these texts (1-based).
const std::string kScenario =
    "kind: settle\n"                                // 1
    "materials: mats.yaml\n"                        // 2
    "time:\n"                                       // 3
    "  duration_s: 0.5\n"                           // 4
    "domain:\n"                                     // 5
    "  min_m: [0, 0, 0]\n"                          // 6
    "  max_m: [0.1, 0.1, 0.3]\n"                    // 7
    "  walls_material: steel\n"                     // 8
    "particles:\n"                                  // 9
    "  material: clay\n"                            // 10
    "  count: 1000\n"                               // 11
    "  size_classes:\n"                             // 12
    "    - {radius_mm: 2, mass_fraction: 0.25}\n"   // 13
    "    - {radius_mm: 1, mass_fraction: 0.75}\n";  // 14

const std::
    string
        kMaterials =
            "materials:\n"                                                             // 1
            "  clay: {density_kgm3: 1500, poisson: 0.3, youngs_modulus_pa: 2.6e7}\n"   // 2
            "  steel: {density_kgm3: 7800, poisson: 0.3, shear_modulus_pa: 8.0e10}\n"  // 3
            "interactions:\n"                                                          // 4
            "  - {pair: [clay, clay], static_friction: 0.5, rolling_friction: 0.1, restitution: "
            "0.4}\n"  // 5
            "  - {pair: [steel, clay], static_friction: 0.4, rolling_friction: 0.05, restitution: "
            "0.3}\n"  // 6
            "  - {pair: [steel, steel], static_friction: 0.3, rolling_friction: 0, restitution: "
            "0.5}\n";  // 7

std::string replace(std::string text, const std::string& from, const std::string& to) {
  const auto pos = text.find(from);
  REQUIRE(pos != std::string::npos);
  return text.replace(pos, from.size(), to);
}

// Writes the scenario and material files into `dir` and loads the scenario.
SettleConfig load(const TempDir& dir, const std::string& scenario,
                  const std::vector<std::string>& sets = {},
                  const std::string& materials = kMaterials) {
  dir.write("mats.yaml", materials);
  return load_settle_config(dir.write("scenario.yaml", scenario), sets);
}

std::string without_comments(const std::string& text) {
  std::istringstream in(text);
  std::string line, out;
  while (std::getline(in, line)) {
    if (!line.starts_with("#")) out += line + "\n";
  }
  return out;
}

}  // namespace

TEST_CASE("the shipped settle scenario and clay material set load", "[config]") {
  const std::string path = std::string(FURROW_SOURCE_DIR) + "/scenarios/settle.yaml";
  const SettleConfig c = load_settle_config(path, {});
  CHECK(c.source_path == path);
  CHECK_THAT(c.materials_path, EndsWith("models/materials/clay_study.yaml"));
  CHECK(c.seed == 12345);
  CHECK(c.duration == Approx(0.35));
  CHECK_FALSE(c.dt.has_value());
  CHECK(c.rayleigh_fraction == Approx(0.2));
  CHECK(c.gravity == std::array<double, 3>{0, 0, -9.81});
  CHECK(c.domain_min == std::array<double, 3>{0, 0, 0});
  CHECK(c.domain_max == std::array<double, 3>{0.1, 0.1, 0.3});
  CHECK(c.periodic == std::array<bool, 3>{false, false, false});
  CHECK(c.walls_material == "steel_65Mn");
  CHECK(c.open_top);
  CHECK(c.particle_material == "clay");
  CHECK(c.count == 50000);
  CHECK(c.radius_scale == 1.0);
  REQUIRE(c.size_classes.size() == 3);
  CHECK(c.size_classes[0].radius == Approx(0.005));  // metres
  CHECK(c.size_classes[1].radius == Approx(0.003));
  CHECK(c.size_classes[2].radius == Approx(0.001));
  CHECK(c.size_classes[0].mass_fraction == Approx(0.2442));
  CHECK(c.size_classes[1].mass_fraction == Approx(0.3929));
  CHECK(c.size_classes[2].mass_fraction == Approx(0.3629));
  CHECK(c.insert_min == std::array<double, 3>{0, 0, 0});
  CHECK(c.insert_max == std::array<double, 3>{0.1, 0.1, 0.28});
  CHECK(c.rolling_model == RollingModel::kStandard);
  CHECK(c.output.snapshot_interval == Approx(0.05));
  CHECK(c.output.series_interval == Approx(0.001));

  const MaterialSetSpec& m = c.material_set;
  const int clay = m.index_of("clay");
  const int steel = m.index_of("steel_65Mn");
  REQUIRE(clay >= 0);
  REQUIRE(steel >= 0);
  CHECK(m.index_of("granite") == -1);
  CHECK(m.materials[clay].density == 1689);
  CHECK(m.materials[clay].poisson == 0.4);
  CHECK(m.materials[clay].shear_modulus == 1e7);
  CHECK(m.materials[clay].youngs_modulus == Approx(2.0 * 1e7 * 1.4));  // E = 2G(1+nu)
  CHECK(m.materials[steel].density == 7850);
  CHECK(m.materials[steel].youngs_modulus == 7.9e10);
  CHECK(m.materials[steel].shear_modulus == Approx(7.9e10 / 2.6));  // G = E/(2(1+nu))
  const auto* cc = m.interaction("clay", "clay");
  const auto* cs = m.interaction("steel_65Mn", "clay");  // unordered
  REQUIRE(cc != nullptr);
  REQUIRE(cs != nullptr);
  CHECK(cc->static_friction == 0.742);
  CHECK(cc->rolling_friction == 0.104);
  CHECK(cc->restitution == 0.355);
  CHECK(cs->static_friction == 0.438);
  CHECK(cs->rolling_friction == 0.069);
  CHECK(cs->restitution == 0.238);

  // The material file on its own, with the same checks.
  const MaterialSetSpec alone =
      load_material_set(std::string(FURROW_SOURCE_DIR) + "/models/materials/clay_study.yaml");
  CHECK(alone.materials.size() == m.materials.size());
  CHECK(alone.interactions.size() == m.interactions.size());
}

TEST_CASE("settle defaults are applied and appear in the resolved YAML", "[config]") {
  TempDir dir;
  const SettleConfig c = load(dir, kScenario);
  CHECK(c.seed == 1);
  CHECK_FALSE(c.dt.has_value());
  CHECK(c.rayleigh_fraction == 0.2);
  CHECK(c.gravity == std::array<double, 3>{0, 0, -9.81});
  CHECK(c.open_top);
  CHECK(c.radius_scale == 1.0);
  CHECK(c.insert_min == c.domain_min);
  CHECK(c.insert_max == c.domain_max);
  CHECK(c.rolling_model == RollingModel::kStandard);
  CHECK(c.epsd_viscous_damping == 0.3);
  CHECK(c.skin_fraction == 0.3);
  CHECK(c.output.hdf5);
  CHECK(c.output.vtk);
  CHECK(c.output.csv);
  for (const std::string line :
       {"seed: 1", "dt_s: auto", "rayleigh_fraction: 0.2", "gravity_mps2: [0, 0, -9.81]",
        "periodic: [false, false, false]", "open_top: true", "radius_scale: 1",
        "insert_min_m: [0, 0, 0]", "insert_max_m: [0.1, 0.1, 0.3]",
        "initial_velocity_mps: [0, 0, 0]", "rolling_model: standard", "epsd_viscous_damping: 0.3",
        "skin_fraction: 0.3", "snapshot_interval_s: 0.05", "series_interval_s: 0.001", "hdf5: true",
        "vtk: true", "csv: true"}) {
    CHECK_THAT(c.resolved_yaml, Contains(line));
  }
  // The material set is embedded, so the resolved text stands alone.
  CHECK_THAT(c.resolved_yaml, Contains("youngs_modulus_pa: 26000000"));
  CHECK_THAT(c.resolved_yaml, Contains("pair: [steel, clay]"));
}

TEST_CASE("the resolved YAML loads back to the same configuration", "[config]") {
  TempDir dir;
  const SettleConfig a = load(dir, kScenario, {"time.dt_s=2e-6", "contact.rolling_model=epsd"});
  const std::string again_path = dir.write("resolved.yaml", a.resolved_yaml);
  const SettleConfig b = load_settle_config(again_path, {});
  CHECK(b.seed == a.seed);
  CHECK(b.duration == a.duration);
  CHECK(b.dt == a.dt);
  CHECK(b.gravity == a.gravity);
  CHECK(b.domain_min == a.domain_min);
  CHECK(b.domain_max == a.domain_max);
  CHECK(b.walls_material == a.walls_material);
  CHECK(b.count == a.count);
  REQUIRE(b.size_classes.size() == a.size_classes.size());
  CHECK(b.size_classes[1].radius == a.size_classes[1].radius);
  CHECK(b.rolling_model == RollingModel::kEpsd);
  REQUIRE(b.material_set.materials.size() == 2);
  CHECK(b.material_set.materials[1].shear_modulus == a.material_set.materials[1].shear_modulus);
  CHECK(b.materials_path.empty());  // inline now
  CHECK(without_comments(b.resolved_yaml) == without_comments(a.resolved_yaml));
}

TEST_CASE("overrides apply to the settle scenario and unknown override keys are rejected",
          "[config]") {
  TempDir dir;
  const SettleConfig c = load(
      dir, kScenario,
      {"particles.count=5e3", "gravity_mps2=[0, 0, -1.62]", "particles.size_classes[0].radius_mm=4",
       "domain.open_top=false", "particles.radius_scale=2"});
  CHECK(c.count == 5000);
  CHECK(c.gravity == std::array<double, 3>{0, 0, -1.62});
  CHECK(c.size_classes[0].radius == Approx(0.004));
  CHECK(c.particle_radius(0) == Approx(0.008));  // radius_scale applied on demand
  CHECK_FALSE(c.open_top);
  CHECK_THAT(c.resolved_yaml, Contains("count: 5000"));
  CHECK_THAT(c.resolved_yaml, Contains("# --set particles.count=5e3"));

  const auto e = config_error_of([&] { load(dir, kScenario, {"particles.cout=5"}); });
  CHECK(e.key_path() == "particles.cout");
  CHECK(e.line() == 0);
  CHECK_THAT(e.what(), Contains("scenario.yaml: --set 'particles.cout=5'"));
  CHECK_THAT(e.what(), Contains("unknown key"));
  CHECK_THAT(e.what(), Contains("did you mean 'count'?"));

  const auto e2 = config_error_of([&] { load(dir, kScenario, {"output.every_s=1"}); });
  CHECK(e2.key_path() == "output.every_s");
  CHECK_THAT(e2.what(), Contains("snapshot_interval_s, series_interval_s, hdf5, vtk, csv"));
}

TEST_CASE("size-class mass fractions must sum to 1", "[config]") {
  TempDir dir;
  const auto e = config_error_of([&] { load(dir, replace(kScenario, "0.25}", "0.3}")); });
  CHECK(e.key_path() == "particles.size_classes");
  CHECK(e.line() == 13);
  CHECK_THAT(e.what(), Contains("scenario.yaml:13:"));
  CHECK_THAT(e.what(), Contains("mass fractions sum to 1.05"));
  CHECK_THAT(e.what(), Contains("summing to 1 within 1e-06"));
  // Within the tolerance is fine.
  CHECK_NOTHROW(load(dir, replace(kScenario, "0.25}", "0.2500001}")));
  // Each fraction is range-checked too.
  const auto e2 = config_error_of([&] { load(dir, replace(kScenario, "0.25}", "0}")); });
  CHECK(e2.key_path() == "particles.size_classes[0].mass_fraction");
  CHECK_THAT(e2.what(), Contains("(0, 1]"));
  // At least one class.
  const auto e3 = config_error_of([&] {
    load(dir, replace(replace(kScenario, "    - {radius_mm: 2, mass_fraction: 0.25}\n", ""),
                      "    - {radius_mm: 1, mass_fraction: 0.75}\n", "    []\n"));
  });
  CHECK(e3.key_path() == "particles.size_classes");
  CHECK_THAT(e3.what(), Contains("at least 1"));
}

TEST_CASE("material sets: pairs at most once and those the scene needs, moduli and ranges checked",
          "[config]") {
  TempDir dir;
  auto error_for_materials = [&](const std::string& mats) {
    return config_error_of([&] { load(dir, kScenario, {}, mats); });
  };
  SECTION("a pair that never meets may be left out") {
    const auto cfg = load(dir, kScenario, {},
                          replace(kMaterials, kMaterials.substr(kMaterials.rfind("  - ")), ""));
    CHECK(cfg.material_set.interactions.size() == 2);
  }
  SECTION("a pair the scene needs (particles on the walls) is required") {
    const auto e = error_for_materials(replace(kMaterials,
                                               "  - {pair: [steel, clay], static_friction: 0.4, "
                                               "rolling_friction: 0.05, restitution: 0.3}\n",
                                               ""));
    CHECK(e.key_path() == "particles.material");
    CHECK_THAT(e.what(), Contains("no interaction [clay, steel]"));
  }
  SECTION("repeated pair, in either order") {
    const auto e = error_for_materials(replace(kMaterials, "[steel, steel]", "[clay, steel]"));
    CHECK(e.key_path() == "interactions[2].pair");
    CHECK(e.line() == 7);
    CHECK_THAT(e.what(), Contains("repeated pair (already given at interactions[1])"));
    CHECK_THAT(e.what(), Contains("[clay, steel]"));
  }
  SECTION("unknown material in a pair") {
    const auto e = error_for_materials(replace(kMaterials, "[steel, steel]", "[steel, steal]"));
    CHECK(e.key_path() == "interactions[2].pair[1]");
    CHECK_THAT(e.what(), Contains("'steal'"));
    CHECK_THAT(e.what(), Contains("one of: clay, steel"));
  }
  SECTION("both moduli") {
    const auto e = error_for_materials(replace(kMaterials, "youngs_modulus_pa: 2.6e7",
                                               "youngs_modulus_pa: 2.6e7, shear_modulus_pa: 1e7"));
    CHECK(e.key_path() == "materials.clay.youngs_modulus_pa");
    CHECK(e.line() == 2);
    CHECK_THAT(e.what(), Contains("exactly one of shear_modulus_pa / youngs_modulus_pa"));
  }
  SECTION("no modulus") {
    const auto e = error_for_materials(replace(kMaterials, ", youngs_modulus_pa: 2.6e7", ""));
    CHECK(e.key_path() == "materials.clay");
    CHECK_THAT(e.what(), Contains("no elastic modulus"));
  }
  SECTION("Poisson's ratio 0.5 is excluded") {
    const auto e =
        error_for_materials(replace(kMaterials, "poisson: 0.3, shear", "poisson: 0.5, shear"));
    CHECK(e.key_path() == "materials.steel.poisson");
    CHECK(e.line() == 3);
    CHECK_THAT(e.what(), Contains("'0.5'"));
    CHECK_THAT(e.what(), Contains("a number in (-1, 0.5)"));
  }
  SECTION("restitution 0 is excluded, friction above 10 too") {
    const auto e = error_for_materials(replace(kMaterials, "restitution: 0.4", "restitution: 0"));
    CHECK(e.key_path() == "interactions[0].restitution");
    CHECK_THAT(e.what(), Contains("(0, 1]"));
    const auto e2 =
        error_for_materials(replace(kMaterials, "static_friction: 0.5", "static_friction: 11"));
    CHECK_THAT(e2.what(), Contains("[0, 10]"));
  }
  SECTION("unknown key in a material") {
    const auto e = error_for_materials(replace(kMaterials, "density_kgm3: 1500", "density: 1500"));
    CHECK(e.key_path() == "materials.clay.density");
    CHECK_THAT(e.what(), Contains("did you mean 'density_kgm3'?"));
  }
}

TEST_CASE("settle scenario errors point at the file line and key", "[config]") {
  TempDir dir;
  SECTION("kind") {
    const auto e =
        config_error_of([&] { load(dir, replace(kScenario, "kind: settle", "kind: settl")); });
    CHECK(e.key_path() == "kind");
    CHECK_THAT(e.what(), Contains("scenario.yaml:1:7"));
    CHECK_THAT(e.what(), Contains("one of: settle"));
  }
  SECTION("material-set file not found") {
    const auto e =
        config_error_of([&] { load(dir, replace(kScenario, "mats.yaml", "nope.yaml")); });
    CHECK(e.key_path() == "materials");
    CHECK_THAT(e.what(), Contains("scenario.yaml:2:12"));
    CHECK_THAT(e.what(), Contains("not found"));
    CHECK_THAT(e.what(), Contains("nope.yaml"));
  }
  SECTION("unknown particle material lists the set's names") {
    const auto e =
        config_error_of([&] { load(dir, replace(kScenario, "material: clay", "material: cley")); });
    CHECK(e.key_path() == "particles.material");
    CHECK(e.line() == 10);
    CHECK_THAT(e.what(), Contains("'cley'"));
    CHECK_THAT(e.what(), Contains("one of: clay, steel"));
    CHECK_THAT(e.what(), Contains("did you mean 'clay'?"));
  }
  SECTION("walls material is required") {
    const auto e =
        config_error_of([&] { load(dir, replace(kScenario, "  walls_material: steel\n", "")); });
    CHECK(e.key_path() == "domain.walls_material");
    CHECK_THAT(e.what(), Contains("missing required key 'walls_material' in 'domain'"));
  }
  SECTION("z periodic is not allowed") {
    const auto e = config_error_of([&] {
      load(dir, replace(kScenario, "  walls_material",
                        "  periodic: [true, false, true]\n  walls_material"));
    });
    CHECK(e.key_path() == "domain.periodic[2]");
    CHECK_THAT(e.what(), Contains("scenario.yaml:8:"));
    CHECK_THAT(e.what(), Contains("z cannot be periodic"));
  }
  SECTION("domain max must exceed min") {
    const auto e = config_error_of(
        [&] { load(dir, replace(kScenario, "[0.1, 0.1, 0.3]", "[0.1, -0.1, 0.3]")); });
    CHECK(e.key_path() == "domain.max_m[1]");
    CHECK_THAT(e.what(), Contains("scenario.yaml:7:16"));
    CHECK_THAT(e.what(), Contains("'-0.1'"));
    CHECK_THAT(e.what(), Contains("> min_m[1] = 0"));
  }
  SECTION("insert box must lie within the domain") {
    const auto e = config_error_of([&] {
      load(dir,
           replace(kScenario, "  count: 1000", "  count: 1000\n  insert_max_m: [0.1, 0.1, 0.5]"));
    });
    CHECK(e.key_path() == "particles.insert_max_m[2]");
    CHECK(e.line() == 12);
    CHECK_THAT(e.what(), Contains("'0.5'"));
    CHECK_THAT(e.what(), Contains("within the domain [0, 0.3]"));
  }
  SECTION("count, radius_scale, skin_fraction, dt ranges") {
    const auto e =
        config_error_of([&] { load(dir, replace(kScenario, "count: 1000", "count: 0")); });
    CHECK_THAT(e.what(), Contains("scenario.yaml:11:10"));
    CHECK_THAT(e.what(), Contains("an integer in [1, 50000000]"));
    const auto e2 = config_error_of([&] { load(dir, kScenario, {"particles.radius_scale=0"}); });
    CHECK_THAT(e2.what(), Contains("(0, 100]"));
    const auto e3 = config_error_of([&] { load(dir, kScenario, {"neighbor.skin_fraction=2.5"}); });
    CHECK(e3.key_path() == "neighbor.skin_fraction");
    CHECK_THAT(e3.what(), Contains("(0, 2]"));
    const auto e4 = config_error_of([&] { load(dir, kScenario, {"time.dt_s=0"}); });
    CHECK_THAT(e4.what(), Contains("'auto' or a number in (0, inf)"));
    const auto e5 = config_error_of([&] { load(dir, kScenario, {"time.duration_s=2e4"}); });
    CHECK_THAT(e5.what(), Contains("(0, 10000]"));
  }
  SECTION("scenario file that does not exist") {
    const auto e = config_error_of([&] { load_settle_config(dir.file("missing.yaml"), {}); });
    CHECK_THAT(e.what(), Contains("missing.yaml"));
  }
}

TEST_CASE("a material set may be given inline", "[config]") {
  TempDir dir;
  std::string inline_set = "materials:\n";
  std::istringstream in(kMaterials);
  for (std::string line; std::getline(in, line);) inline_set += "  " + line + "\n";
  const SettleConfig c = load(dir, replace(kScenario, "materials: mats.yaml\n", inline_set));
  CHECK(c.materials_path.empty());
  CHECK(c.material_set.materials.size() == 2);
  CHECK(c.material_set.interaction("clay", "steel") != nullptr);
  // Errors inside name the scenario file and the nested path.
  const auto e = config_error_of([&] {
    load(dir, replace(replace(kScenario, "materials: mats.yaml\n", inline_set),
                      "poisson: 0.3, youngs", "poisson: 1.3, youngs"));
  });
  CHECK(e.key_path() == "materials.materials.clay.poisson");
  CHECK_THAT(e.what(), Contains("scenario.yaml:4:"));
}
