// The registry of candidate mechanisms (diagnosis/mechanism.h), built from a base scenario.
#include "diagnosis/mechanism.h"
#include "scenarios/calibration_config.h"  // materials_set_entries

#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>

using namespace furrow;
using Approx = Catch::Detail::Approx;

namespace {

const diagnosis::Mechanism& find(const std::vector<diagnosis::Mechanism>& r,
                                 const std::string& id) {
  const auto it = std::find_if(r.begin(), r.end(), [&](const auto& m) { return m.id == id; });
  REQUIRE(it != r.end());
  return *it;
}

}  // namespace

TEST_CASE("the registry reads its base values from the scenario and sets real keys",
          "[diagnosis]") {
  const auto cfg = scenarios::load_furrow_config(
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml",
      {"planter.linkage_friction_nm=4"});
  const auto reg = diagnosis::standard_mechanisms(cfg);
  CHECK(reg.size() == 8);
  for (const auto& m : reg) {
    INFO(m.id);
    CHECK(m.lo <= m.base);
    CHECK(m.base <= m.hi);
    CHECK(m.probe != m.base);  // a signature needs a step
    CHECK(m.lo <= m.probe);
    CHECK(m.probe <= m.hi);
    CHECK_FALSE(m.expected.empty());
  }
  // The study's clay–65Mn surface energy (models/materials/clay_study.yaml, interactions[1]).
  const auto& adhesion = find(reg, "clay_steel_adhesion");
  CHECK(adhesion.base == 2.798);
  CHECK(find(reg, "rolling_resistance").base == 0.104);
  CHECK(find(reg, "linkage_friction").base == 4.0);  // the --set above

  std::vector<std::string> scen, mat;
  diagnosis::mechanism_settings(adhesion, 10.0, scen, mat);
  CHECK(mat == std::vector<std::string>{"interactions[1].surface_energy_jm2=10"});
  CHECK(scen.empty());
  scen.clear();
  mat.clear();
  // Bond strength is a factor on both strengths (Table 16: 2.75e6 Pa and 23080 Pa).
  diagnosis::mechanism_settings(find(reg, "bond_strength"), 2.0, scen, mat);
  CHECK(mat == std::vector<std::string>{"interactions[0].bond.normal_strength_pa=5500000",
                                        "interactions[0].bond.shear_strength_pa=46160"});
  // The plough pan: a strength factor below the scenario's pan depth (not fitted).
  const auto& pan = find(reg, "plough_pan");
  CHECK(pan.base == 1.0);
  CHECK(pan.parameter.find("15 mm") != std::string::npos);  // furrow_coarse.yaml's depth
  scen.clear();
  mat.clear();
  diagnosis::mechanism_settings(pan, 3.0, scen, mat);
  CHECK(scen == std::vector<std::string>{"bin.pan_strength_factor=3"});
  CHECK(mat.empty());
  // The key must be one the furrow scenario accepts (a bad key or value would throw here).
  CHECK_NOTHROW(scenarios::load_furrow_config(
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml", scen));
  // A fixed key keeps the base scenario's value while the mechanism is at its base.
  const auto& speed = find(reg, "speed_fluctuation");
  scen.clear();
  diagnosis::mechanism_settings(speed, speed.base, scen, mat);
  CHECK(scen == std::vector<std::string>{"towing.fluctuation_kmh=0", "towing.fluctuation_hz=0"});
  scen.clear();
  diagnosis::mechanism_settings(speed, 1.0, scen, mat);
  CHECK(scen == std::vector<std::string>{"towing.fluctuation_kmh=1", "towing.fluctuation_hz=5"});
  // The undulation states its depth datum only when on: a flat base does not read the key,
  // so its base runs keep the settings (and store identity) they had without it.
  const auto& wave = find(reg, "surface_undulation");
  scen.clear();
  diagnosis::mechanism_settings(wave, wave.base, scen, mat);
  CHECK(scen == std::vector<std::string>{"bin.undulation_amplitude_mm=0",
                                         "bin.undulation_wavelength_mm=200",
                                         "bin.undulation_depth_from="});
  scen.clear();
  diagnosis::mechanism_settings(wave, 10.0, scen, mat);
  CHECK(scen == std::vector<std::string>{"bin.undulation_amplitude_mm=10",
                                         "bin.undulation_wavelength_mm=150",
                                         "bin.undulation_depth_from=local_surface"});
  const auto on = scenarios::load_furrow_config(
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml", scen);
  CHECK(on.resolved_yaml.find("undulation_depth_from: local_surface") != std::string::npos);
  // A base that has an undulation of its own keeps its datum at θ = base.
  const auto crest_base = scenarios::load_furrow_config(
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml",
      {"bin.undulation_amplitude_mm=5", "bin.undulation_depth_from=crests"});
  const auto reg2 = diagnosis::standard_mechanisms(crest_base);
  const auto& wave2 = find(reg2, "surface_undulation");
  scen.clear();
  diagnosis::mechanism_settings(wave2, wave2.base, scen, mat);
  CHECK(scen.back() == "bin.undulation_depth_from=crests");
  // ... and its probes measure as it does.
  scen.clear();
  diagnosis::mechanism_settings(wave2, 10.0, scen, mat);
  CHECK(scen.back() == "bin.undulation_depth_from=crests");
  // So does a flat base that states its datum: unset at base (not read), its own on probes.
  const auto flat_crests = scenarios::load_furrow_config(
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml",
      {"bin.undulation_depth_from=crests"});
  const auto reg3 = diagnosis::standard_mechanisms(flat_crests);
  scen.clear();
  diagnosis::mechanism_settings(find(reg3, "surface_undulation"), 0.0, scen, mat);
  CHECK(scen.back() == "bin.undulation_depth_from=");
  scen.clear();
  diagnosis::mechanism_settings(find(reg3, "surface_undulation"), 10.0, scen, mat);
  CHECK(scen.back() == "bin.undulation_depth_from=crests");
}

TEST_CASE("clay-steel adhesion moves the opener's contact and leaves the bin's walls as they are",
          "[diagnosis]") {
  const std::string path =
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml";
  const auto base = scenarios::load_furrow_config(path, {});
  const auto reg = diagnosis::standard_mechanisms(base);
  const auto& adhesion = find(reg, "clay_steel_adhesion");
  CHECK(adhesion.caveat.empty());
  std::vector<std::string> scen, mat;
  diagnosis::mechanism_settings(adhesion, 10.0, scen, mat);
  REQUIRE(mat.size() == 1);
  // As the diagnosis appends it: after the scenario's own materials_set entries.
  const std::size_t n = scenarios::materials_set_entries(path);
  scen.push_back("materials_set[" + std::to_string(n) + "]='" + mat[0] + "'");
  const auto probe = scenarios::load_furrow_config(path, scen);
  const auto* tool = probe.material_set.interaction("clay", probe.opener.material);
  const auto* walls = probe.material_set.interaction("clay", probe.bin.walls_material);
  REQUIRE(tool != nullptr);
  REQUIRE(walls != nullptr);
  CHECK(tool->surface_energy == 10.0);
  // The walls keep the base's clay–65Mn value (Table 10), which the opener had before.
  CHECK(walls->surface_energy == 2.798);
  CHECK(walls->surface_energy ==
        base.material_set.interaction("clay", base.opener.material)->surface_energy);

  // Every shipped furrow scenario keeps its walls apart from the opener, with the same clay
  // contact: the walls' pair is the opener's as the base has it, field by field.
  for (const std::string name : {"furrow_uphill.yaml", "furrow_downhill.yaml"}) {
    INFO(name);
    const auto c =
        scenarios::load_furrow_config(std::string(FURROW_SOURCE_DIR) + "/scenarios/" + name, {});
    CHECK(c.bin.walls_material != c.opener.material);
  }
  const auto* t0 = base.material_set.interaction("clay", base.opener.material);
  const auto* w0 = base.material_set.interaction("clay", base.bin.walls_material);
  CHECK(base.bin.walls_material != base.opener.material);
  CHECK(w0->static_friction == t0->static_friction);
  CHECK(w0->rolling_friction == t0->rolling_friction);
  CHECK(w0->restitution == t0->restitution);
  CHECK(w0->surface_energy == t0->surface_energy);

  // A base whose walls share the opener's material: the same key moves both, and the
  // registry says so.
  const auto shared = scenarios::load_furrow_config(path, {"bin.walls_material=steel_65Mn"});
  const auto& a2 = find(diagnosis::standard_mechanisms(shared), "clay_steel_adhesion");
  CHECK(a2.caveat.find("bin.walls_material: steel_65Mn") != std::string::npos);
  for (const auto& m : diagnosis::standard_mechanisms(shared))
    if (m.id != "clay_steel_adhesion") CHECK(m.caveat.empty());
}

TEST_CASE("a probe moved with --probe is checked against its mechanism's range", "[diagnosis]") {
  const auto cfg = scenarios::load_furrow_config(
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml", {});
  auto reg = diagnosis::standard_mechanisms(cfg);
  const double pan_probe = find(reg, "plough_pan").probe;
  diagnosis::set_probes(reg, {"clay_steel_adhesion=14", "linkage_friction=60.5"});
  CHECK(find(reg, "clay_steel_adhesion").probe == 14.0);
  CHECK(find(reg, "linkage_friction").probe == 60.5);
  CHECK(find(reg, "plough_pan").probe == pan_probe);  // the others keep the registry's
  const auto bad = [&](const std::string& p) {
    auto r = diagnosis::standard_mechanisms(cfg);
    try {
      diagnosis::set_probes(r, {p});
    } catch (const std::invalid_argument& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK_THAT(bad("clay_steel_adhesion"), Catch::Contains("expected id=value"));
  CHECK_THAT(bad("=3"), Catch::Contains("expected id=value"));
  CHECK_THAT(bad("glue=3"), Catch::Contains("'glue' is not in the registry (clay_steel_adhesion"));
  // The base is 2.798 J/m²: what is allowed is said with every refusal.
  const std::string allowed = "allowed: [0, 20] J/m², at least 0.02 J/m² from the base value 2.798";
  CHECK_THAT(bad("clay_steel_adhesion=14x"), Catch::Contains("'14x' is not a number; " + allowed));
  for (const char* text : {" 14", "14 ", "0x10", "+14", "nan", "inf", ""}) {
    INFO("'" << text << "'");
    CHECK_THAT(bad(std::string("clay_steel_adhesion=") + text), Catch::Contains("is not a number"));
  }
  CHECK_THAT(bad("clay_steel_adhesion=25"),
             Catch::Contains("--probe 'clay_steel_adhesion=25': 25 J/m² is outside the plausible "
                             "range; " +
                             allowed));
  CHECK_THAT(bad("clay_steel_adhesion=2.8"), Catch::Contains("does not move the parameter"));
  CHECK_THAT(bad("linkage_friction=0"), Catch::Contains("does not move the parameter"));
  CHECK_THAT(bad("linkage_friction=-0"), Catch::Contains("does not move the parameter"));
  CHECK(bad("linkage_friction=100").empty());  // the range's bound is allowed
  CHECK(bad("clay_steel_adhesion=1e1").empty());
  // A factor has no unit word: "7 is outside", not "7 1 is outside".
  CHECK_THAT(bad("plough_pan=7"),
             Catch::Contains("7 is outside the plausible range; allowed: [1, 6], at least"));
  // Once per mechanism, and only for one the diagnosis considers.
  auto r = diagnosis::standard_mechanisms(cfg);
  CHECK_THROWS_WITH(diagnosis::set_probes(r, {"linkage_friction=20", "linkage_friction=40"}),
                    Catch::Contains("linkage_friction is probed twice"));
  CHECK_THROWS_WITH(
      diagnosis::set_probes(r, {"linkage_friction=20"}, {"plough_pan", "clay_steel_adhesion"}),
      Catch::Contains("'linkage_friction' is not among --mechanisms (plough_pan, "
                      "clay_steel_adhesion)"));
  CHECK_NOTHROW(diagnosis::set_probes(r, {"linkage_friction=20"}, {"linkage_friction"}));
}

TEST_CASE("the far probe is halfway from the probe to the range's end on its side", "[diagnosis]") {
  const auto cfg = scenarios::load_furrow_config(
      std::string(FURROW_SOURCE_DIR) + "/scenarios/diagnosis/furrow_coarse.yaml", {});
  auto reg = diagnosis::standard_mechanisms(cfg);
  const diagnosis::Mechanism& f = find(reg, "linkage_friction");  // 0 in [0, 100], probe 30
  CHECK(diagnosis::far_probe(f) == Approx(65.0));
  diagnosis::set_probes(reg, {"linkage_friction=80"});
  CHECK(diagnosis::far_probe(find(reg, "linkage_friction")) == Approx(90.0));
  // Below the base the far probe lies toward lo.
  diagnosis::Mechanism m = f;
  m.base = 50.0;
  m.probe = 30.0;
  CHECK(diagnosis::far_probe(m) == Approx(15.0));
  for (const diagnosis::Mechanism& x : diagnosis::standard_mechanisms(cfg)) {
    INFO(x.id);
    const double far = diagnosis::far_probe(x);
    CHECK(std::abs(far - x.base) > std::abs(x.probe - x.base));
    CHECK(far >= x.lo);
    CHECK(far <= x.hi);
  }
}
