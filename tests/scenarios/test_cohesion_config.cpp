// The cohesion and bond keys of material sets and settle scenarios: the study's values are
// read, the defaults apply, and bad values give errors naming the file, key and value.
#include <catch2/catch.hpp>

#include "dem/solver.h"
#include "scenarios/material_set.h"
#include "scenarios/settle_config.h"
#include "scenarios/settle_scene.h"
#include "tests/scenarios/config_test_util.h"

#include <string>

using Catch::Matchers::Contains;
using furrow::scenarios::load_settle_config;
using furrow::scenarios::SettleConfig;
using furrow::scenarios::test::config_error_of;
using furrow::scenarios::test::TempDir;

namespace {

const std::string kScenario =
    "kind: settle\n"
    "materials: mats.yaml\n"
    "time: {duration_s: 0.5}\n"
    "domain: {min_m: [0, 0, 0], max_m: [0.05, 0.05, 0.1], walls_material: steel}\n"
    "particles:\n"
    "  material: clay\n"
    "  count: 100\n"
    "  size_classes: [{radius_mm: 2, mass_fraction: 1}]\n";

const std::string kBond =
    "    bond: {normal_stiffness_npm3: 4.71e7, shear_stiffness_npm3: 2.32e6,\n"
    "           normal_strength_pa: 2.75e6, shear_strength_pa: 23080}\n";

std::string materials(const std::string& gamma, const std::string& bond) {
  return "materials:\n"
         "  clay: {density_kgm3: 1689, poisson: 0.4, shear_modulus_pa: 1.0e7}\n"
         "  steel: {density_kgm3: 7850, poisson: 0.3, youngs_modulus_pa: 7.9e10}\n"
         "interactions:\n"
         "  - pair: [clay, clay]\n"
         "    static_friction: 0.742\n"
         "    rolling_friction: 0.104\n"
         "    restitution: 0.355\n" +
         gamma + bond +
         "  - {pair: [clay, steel], static_friction: 0.438, rolling_friction: 0.069,\n"
         "     restitution: 0.238, surface_energy_jm2: 2.798}\n";
}

SettleConfig load(const TempDir& dir, const std::string& scenario, const std::string& mats) {
  dir.write("mats.yaml", mats);
  return load_settle_config(dir.write("scenario.yaml", scenario));
}

}  // namespace

TEST_CASE("the study's material set carries JKR and bond parameters", "[config][jkr][bond]") {
  const SettleConfig c =
      load_settle_config(std::string(FURROW_SOURCE_DIR) + "/scenarios/settle.yaml");
  const auto* cc = c.material_set.interaction("clay", "clay");
  const auto* cs = c.material_set.interaction("clay", "steel_65Mn");
  REQUIRE(cc != nullptr);
  REQUIRE(cs != nullptr);
  CHECK(cc->surface_energy == 6.520);  // Table 7
  CHECK(cs->surface_energy == 2.798);  // Table 10
  REQUIRE(cc->bond.has_value());       // Table 16
  CHECK(cc->bond->normal_stiffness == 4.71e7);
  CHECK(cc->bond->shear_stiffness == 2.32e6);
  CHECK(cc->bond->normal_strength == 2.75e6);
  CHECK(cc->bond->shear_strength == 23080);
  CHECK(cc->bond->damping_ratio == 0.0);
  CHECK_FALSE(cs->bond.has_value());  // clay–65Mn: JKR only
  // The shipped settle scenario is the cohesionless peer baseline.
  CHECK(c.normal_model == furrow::dem::NormalModel::kHertz);
  CHECK_FALSE(c.bonds.has_value());
}

TEST_CASE("contact.cohesion defaults to jkr when a surface energy is set", "[config][jkr]") {
  TempDir dir;
  SECTION("gamma given: jkr") {
    const SettleConfig c = load(dir, kScenario, materials("    surface_energy_jm2: 6.52\n", ""));
    CHECK(c.normal_model == furrow::dem::NormalModel::kJkr);
    CHECK_THAT(c.resolved_yaml, Contains("cohesion: jkr"));
  }
  SECTION("no gamma anywhere: none") {
    std::string m = materials("", "");
    m.replace(m.find(", surface_energy_jm2: 2.798"),
              std::string(", surface_energy_jm2: 2.798").size(), "");
    const SettleConfig c = load(dir, kScenario, m);
    CHECK(c.normal_model == furrow::dem::NormalModel::kHertz);
  }
  SECTION("explicitly off") {
    const SettleConfig c = load(dir, kScenario + "contact: {cohesion: none}\n",
                                materials("    surface_energy_jm2: 6.52\n", ""));
    CHECK(c.normal_model == furrow::dem::NormalModel::kHertz);
  }
}

TEST_CASE("the bonds section builds the solver's bond settings", "[config][bond]") {
  TempDir dir;
  const SettleConfig c = load(dir,
                              kScenario +
                                  "bonds: {form_at_s: 0.2, disk_radius_ratio: 1.2, "
                                  "contact_radius_ratio: 1.05, base_contact_while_bonded: false}\n",
                              materials("", kBond));
  REQUIRE(c.bonds.has_value());
  CHECK(c.bonds->form_at == 0.2);
  CHECK(c.bonds->disk_radius_ratio == 1.2);
  CHECK(c.bonds->contact_radius_ratio == 1.05);
  CHECK_FALSE(c.bonds->base_contact_while_bonded);
  const auto b = furrow::scenarios::make_bond_settings(c.material_set, 1.2, 1.05);
  REQUIRE(b.material_count == 2);
  CHECK(b.pair(0, 0).enabled);
  CHECK(b.pair(0, 0).normal_stiffness == 4.71e7);
  CHECK_FALSE(b.pair(0, 1).enabled);
  CHECK_FALSE(b.pair(1, 1).enabled);
  const furrow::scenarios::SettleScene scene = furrow::scenarios::build_settle_scene(c);
  const auto& st = scene.solver.settings();
  REQUIRE(st.bonds.has_value());
  CHECK(st.bond_formation_time == 0.2);
  CHECK_FALSE(st.base_contact_while_bonded);
  CHECK(st.bonds->disk_radius_ratio == 1.2);
  // Defaults.
  const SettleConfig d = load(dir, kScenario + "bonds: {}\n", materials("", kBond));
  REQUIRE(d.bonds.has_value());
  CHECK(d.bonds->form_at == 0.0);
  CHECK(d.bonds->disk_radius_ratio == 1.1);
  CHECK(d.bonds->contact_radius_ratio == 1.0);
  CHECK(d.bonds->base_contact_while_bonded);
}

TEST_CASE("bad cohesion and bond parameters name the key and the value", "[config][jkr][bond]") {
  TempDir dir;
  struct Case {
    const char* what;
    std::string scenario, mats, key, value;
  };
  const std::string good_bond = kBond;
  auto bond_with = [&](const std::string& from, const std::string& to) {
    std::string b = good_bond;
    b.replace(b.find(from), from.size(), to);
    return b;
  };
  const Case cases[] = {
      {"negative surface energy", kScenario, materials("    surface_energy_jm2: -1\n", ""),
       "surface_energy_jm2", "-1"},
      {"disk ratio zero", kScenario + "bonds: {disk_radius_ratio: 0}\n", materials("", kBond),
       "disk_radius_ratio", "0"},
      {"disk ratio negative", kScenario + "bonds: {disk_radius_ratio: -1.1}\n",
       materials("", kBond), "disk_radius_ratio", "-1.1"},
      {"contact ratio below 1", kScenario + "bonds: {contact_radius_ratio: 0.9}\n",
       materials("", kBond), "contact_radius_ratio", "0.9"},
      {"zero normal strength", kScenario + "bonds: {}\n",
       materials("", bond_with("normal_strength_pa: 2.75e6", "normal_strength_pa: 0")),
       "normal_strength_pa", "0"},
      {"negative shear strength", kScenario + "bonds: {}\n",
       materials("", bond_with("shear_strength_pa: 23080", "shear_strength_pa: -5")),
       "shear_strength_pa", "-5"},
      {"zero stiffness", kScenario + "bonds: {}\n",
       materials("", bond_with("normal_stiffness_npm3: 4.71e7", "normal_stiffness_npm3: 0")),
       "normal_stiffness_npm3", "0"},
      {"bonds before the particles exist (t < 0)", kScenario + "bonds: {form_at_s: -0.1}\n",
       materials("", kBond), "form_at_s", "-0.1"},
      {"bonds after the run ends", kScenario + "bonds: {form_at_s: 2}\n", materials("", kBond),
       "form_at_s", "2"},
      {"bonds asked without parameters", kScenario + "bonds: {}\n", materials("", ""), "bonds",
       "bond parameters"},
      {"misspelt bond key", kScenario + "bonds: {}\n",
       materials("", bond_with("shear_strength_pa", "shear_strenght_pa")), "shear_strenght_pa",
       "shear_strenght_pa"},
  };
  for (const Case& c : cases) {
    INFO(c.what);
    const auto e = config_error_of([&] { (void)load(dir, c.scenario, c.mats); });
    const std::string msg = e.what();
    INFO(msg);
    CHECK_THAT(msg, Contains(c.key));
    CHECK_THAT(msg, Contains(c.value));
    CHECK_THAT(msg, Contains(".yaml"));
  }
}

TEST_CASE("a JKR scenario builds a JKR solver whose lists reach the tear-off gap",
          "[config][jkr]") {
  TempDir dir;
  const SettleConfig c = load(dir, kScenario, materials("    surface_energy_jm2: 6.52\n", ""));
  const furrow::scenarios::SettleScene scene = furrow::scenarios::build_settle_scene(c);
  CHECK(scene.solver.settings().normal == furrow::dem::NormalModel::kJkr);
  // |δ_c| = (27π²γ²R*/(16E*²))^{1/3} for the clay–steel pair at R* = 2 mm (the largest):
  // E* = 1/((1−0.16)/2.8e7 + (1−0.09)/7.9e10) and γ = 6.52 (clay–clay) at R* = 2 mm is larger.
  const double e_cc = 1.0 / (2 * (1 - 0.16) / 2.8e7);
  const double pi = 3.14159265358979323846;
  const double dc = std::cbrt(27 * pi * pi * 6.52 * 6.52 * 2e-3 / (16 * e_cc * e_cc));
  CHECK(scene.solver.contact_reach() == Approx(dc).epsilon(1e-9));
}

TEST_CASE("a scenario includes a material set of models/materials by name", "[config]") {
  TempDir dir;
  std::string sc = kScenario;
  sc.replace(sc.find("materials: mats.yaml"), std::string("materials: mats.yaml").size(),
             "materials: clay_study");
  sc.replace(sc.find("walls_material: steel"), std::string("walls_material: steel").size(),
             "walls_material: steel_65Mn");
  const SettleConfig c = load_settle_config(dir.write("scenario.yaml", sc));
  CHECK(c.materials_path ==
        (furrow::scenarios::material_sets_dir() / "clay_study.yaml").lexically_normal().string());
  REQUIRE(c.material_set.interaction("clay", "clay") != nullptr);
  CHECK(c.material_set.interaction("clay", "clay")->surface_energy == 6.520);
  // An unknown name lists the sets there.
  sc.replace(sc.find("materials: clay_study"), std::string("materials: clay_study").size(),
             "materials: clay_studdy");
  const auto e = config_error_of([&] { (void)load_settle_config(dir.write("s2.yaml", sc)); });
  CHECK_THAT(std::string(e.what()), Contains("clay_studdy") && Contains("clay_study"));
}
