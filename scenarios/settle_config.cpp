#include "scenarios/settle_config.h"

#include "scenarios/contact_section.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <numbers>
#include <utility>

namespace furrow::scenarios {

namespace {

namespace fs = std::filesystem;

constexpr double kMassFractionTolerance = 1e-6;
constexpr const char* kModulusChoice = "exactly one of shear_modulus_pa / youngs_modulus_pa";

std::string triple_text(const std::array<double, 3>& v) {
  // Appended piecewise: GCC 12 -O3 gives a false -Wrestrict on "[" + std::string&&.
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) {
    if (i > 0) s += ", ";
    s += format_number(v[i]);
  }
  s += "]";
  return s;
}

constexpr const char* kAxis[3] = {"x", "y", "z"};

MaterialSpec read_material(const std::string& name, const ConfigValue& value) {
  const ConfigMap m =
      value.map({"density_kgm3", "poisson", "shear_modulus_pa", "youngs_modulus_pa"});
  MaterialSpec spec;
  spec.name = name;
  spec.density = m.number("density_kgm3", Range::above(0.0));
  spec.poisson = m.number("poisson", Range::open(-1.0, 0.5));
  const auto g = m.find("shear_modulus_pa");
  const auto e = m.find("youngs_modulus_pa");
  // Giving both would invite an inconsistent pair; the other one is derived.
  if (g && e) e->fail("both moduli given", kModulusChoice);
  if (!g && !e) m.fail("no elastic modulus given", kModulusChoice);
  const double two_one_plus_nu = 2.0 * (1.0 + spec.poisson);
  if (g) {
    spec.shear_modulus = g->number(Range::above(0.0));
    spec.youngs_modulus = spec.shear_modulus * two_one_plus_nu;
  } else {
    spec.youngs_modulus = e->number(Range::above(0.0));
    spec.shear_modulus = spec.youngs_modulus / two_one_plus_nu;
  }
  return spec;
}

// Loads a material-set file with its own reader (so errors name that file) and hands
// back what it read, for embedding in the scenario's resolved config.
MaterialSetSpec load_material_set_impl(const std::string& path,
                                       const std::vector<std::string>& overrides,
                                       YAML::Node* resolved) {
  ConfigSource src = load_config_file(path);
  apply_overrides(src, overrides);
  const ConfigReader reader(std::move(src));
  MaterialSetSpec set = read_material_set(reader.document());
  if (resolved != nullptr) *resolved = YAML::Clone(reader.resolved());
  return set;
}

}  // namespace

int MaterialSetSpec::index_of(std::string_view name) const {
  for (std::size_t i = 0; i < materials.size(); ++i) {
    if (materials[i].name == name) return static_cast<int>(i);
  }
  return -1;
}

const InteractionSpec* MaterialSetSpec::interaction(std::string_view a, std::string_view b) const {
  for (const auto& it : interactions) {
    if ((it.a == a && it.b == b) || (it.a == b && it.b == a)) return &it;
  }
  return nullptr;
}

std::string_view to_string(RollingModel model) {
  switch (model) {
    case RollingModel::kNone:
      return "none";
    case RollingModel::kStandard:
      return "standard";
    case RollingModel::kEpsd:
      return "epsd";
  }
  return "?";
}

MaterialSetSpec read_material_set(const ConfigValue& value) {
  const ConfigMap root = value.map({"materials", "interactions"});
  MaterialSetSpec set;

  const ConfigValue mats = root.at("materials",
                                   "a map from material name to {density_kgm3, poisson, "
                                   "shear_modulus_pa or youngs_modulus_pa}");
  const auto entries = mats.free_map().entries();
  if (entries.empty()) mats.fail("no materials", "at least one material");
  std::vector<std::string> names;
  for (const auto& [name, v] : entries) {
    if (name.empty()) v.fail("empty material name", "a non-empty name");
    set.materials.push_back(read_material(name, v));
    names.push_back(name);
  }

  const ConfigValue inter = root.at("interactions",
                                    "a list of {pair, static_friction, "
                                    "rolling_friction, restitution, surface_energy_jm2}");
  const auto items = inter.list(1);
  // Which list entry defined each unordered pair, to name both sides of a repeat.
  std::vector<std::pair<std::pair<int, int>, std::size_t>> seen;
  for (std::size_t k = 0; k < items.size(); ++k) {
    const ConfigMap m = items[k].map({"pair", "static_friction", "rolling_friction", "restitution",
                                      "surface_energy_jm2", "bond"});
    const ConfigValue pair_value = m.at("pair", "a list of 2 material names");
    const auto pair_items = pair_value.list(2, 2);
    InteractionSpec spec;
    spec.a = pair_items[0].one_of(names);
    spec.b = pair_items[1].one_of(names);
    const int ia = set.index_of(spec.a);
    const int ib = set.index_of(spec.b);
    const std::pair<int, int> key{std::min(ia, ib), std::max(ia, ib)};
    const auto prev =
        std::find_if(seen.begin(), seen.end(), [&](const auto& s) { return s.first == key; });
    if (prev != seen.end()) {
      pair_value.fail("repeated pair (already given at " + inter.path() + "[" +
                          std::to_string(prev->second) + "])",
                      "each unordered pair of materials exactly once");
    }
    seen.emplace_back(key, k);
    spec.static_friction = m.number("static_friction", Range::closed(0.0, 10.0));
    spec.rolling_friction = m.number("rolling_friction", Range::closed(0.0, 10.0));
    spec.restitution = m.number("restitution", Range::open_closed(0.0, 1.0));
    spec.surface_energy = m.number("surface_energy_jm2", Range::closed(0.0, 1000.0), 0.0);
    if (m.has("bond")) {
      const ConfigMap b =
          m.map("bond", {"normal_stiffness_npm3", "shear_stiffness_npm3", "normal_strength_pa",
                         "shear_strength_pa", "damping_ratio"});
      InteractionSpec::Bond bond;
      bond.normal_stiffness = b.number("normal_stiffness_npm3", Range::above(0.0));
      bond.shear_stiffness = b.number("shear_stiffness_npm3", Range::above(0.0));
      bond.normal_strength = b.number("normal_strength_pa", Range::above(0.0));
      bond.shear_strength = b.number("shear_strength_pa", Range::above(0.0));
      bond.damping_ratio = b.number("damping_ratio", Range::closed(0.0, 10.0), 0.0);
      spec.bond = bond;
    }
    set.interactions.push_back(spec);
  }
  // Pairs that never meet (steel on steel when both are walls) may be left out: each
  // scenario checks the pairs its particles and walls need (see require_interaction).
  return set;
}

fs::path material_sets_dir() {
  // FURROW_MODELS_DIR in the environment overrides the models/ of the source tree this
  // binary was built from.
  if (const char* env = std::getenv("FURROW_MODELS_DIR"); env != nullptr && *env != '\0')
    return fs::path(env) / "materials";
  return fs::path(FURROW_MODELS_DIR) / "materials";
}

MaterialSetSpec load_material_set(const std::string& path,
                                  const std::vector<std::string>& overrides) {
  return load_material_set_impl(path, overrides, nullptr);
}

double mean_particle_volume(const std::vector<SizeClass>& classes, double scale) {
  double per_volume = 0.0;  // Σ w_k / V_k
  for (const SizeClass& c : classes) {
    const double r = c.radius * scale;
    per_volume += c.mass_fraction / (4.0 / 3.0 * std::numbers::pi * r * r * r);
  }
  return 1.0 / per_volume;
}

std::vector<SizeClass> study_size_classes() {
  return {{0.005, 0.2442}, {0.003, 0.3929}, {0.001, 0.3629}};
}

std::vector<SizeClass> read_size_classes(const ConfigMap& map) {
  std::vector<SizeClass> out;
  double sum = 0.0;
  for (const auto& c : map.list("size_classes", 1)) {
    const ConfigMap m = c.map({"radius_mm", "mass_fraction"});
    SizeClass sc;
    sc.radius = m.number("radius_mm", Range::open_closed(0.0, 1000.0)) / 1000.0;
    sc.mass_fraction = m.number("mass_fraction", Range::open_closed(0.0, 1.0));
    sum += sc.mass_fraction;
    out.push_back(sc);
  }
  if (std::fabs(sum - 1.0) > kMassFractionTolerance) {
    map.at("size_classes", "")
        .fail("mass fractions sum to " + format_number(sum),
              "mass_fraction values summing to 1 within " + format_number(kMassFractionTolerance));
  }
  return out;
}

MaterialSetSpec resolve_material_set(const ConfigMap& root, const std::string& path,
                                     std::string& materials_path,
                                     const std::vector<std::string>& overrides) {
  MaterialSetSpec set;
  // materials: a file path (relative to this file) or the set itself, inline.
  const ConfigValue mv = root.at("materials", "a material-set file path or an inline material set");
  if (mv.is_map()) {
    set = read_material_set(mv);
  } else {
    constexpr const char* kExpected =
        "a path to a material-set file (relative to the scenario file's directory), the name of "
        "a set in models/materials (e.g. clay_study), or an inline {materials, interactions} map";
    if (!mv.is_scalar() || mv.node().Scalar().empty()) mv.fail("wrong type", kExpected);
    const std::string text = mv.node().Scalar();
    fs::path p(text);
    std::error_code ec;
    if (text.find('/') == std::string::npos && p.extension().empty()) {
      // A set by name: models/materials/<name>.yaml of this installation.
      const fs::path dir = material_sets_dir();
      p = dir / (text + ".yaml");
      if (!fs::is_regular_file(p, ec)) {
        std::string known;
        for (const auto& e : fs::directory_iterator(dir, ec))
          if (e.path().extension() == ".yaml")
            known += (known.empty() ? "" : ", ") + e.path().stem().string();
        mv.fail("no material set named '" + text + "' in " + dir.string() +
                    " (there: " + (known.empty() ? std::string("none") : known) + ")",
                kExpected);
      }
    } else {
      if (p.is_relative()) p = fs::path(path).parent_path() / p;
      p = p.lexically_normal();
      if (!fs::is_regular_file(p, ec)) {
        mv.fail("material-set file not found (looked for '" + p.string() + "')", kExpected);
      }
    }
    YAML::Node resolved;
    set = load_material_set_impl(p.string(), overrides, &resolved);
    // Embedded, not the path: the resolved config must reproduce the run by itself.
    mv.record(resolved);
    materials_path = p.string();
  }
  return set;
}

SettleConfig load_settle_config(const std::string& path,
                                const std::vector<std::string>& overrides) {
  ConfigSource src = load_config_file(path);
  apply_overrides(src, overrides);
  const ConfigReader reader(std::move(src));
  SettleConfig cfg;
  cfg.source_path = path;

  const ConfigMap root =
      reader.root({"kind", "seed", "materials", "time", "gravity_mps2", "domain", "particles",
                   "contact", "bonds", "neighbor", "output", "meshes"});
  root.choice("kind", {"settle"});
  cfg.seed = root.uint64("seed", 1);

  cfg.material_set = resolve_material_set(root, path, cfg.materials_path);
  std::vector<std::string> names;
  for (const auto& m : cfg.material_set.materials) names.push_back(m.name);

  // --- time
  const ConfigMap time = root.map("time", {"duration_s", "dt_s", "rayleigh_fraction"});
  cfg.duration = time.number("duration_s", Range::open_closed(0.0, 1e4));
  cfg.dt = time.number_or_keyword("dt_s", "auto", Range::above(0.0), true);
  cfg.rayleigh_fraction = time.number("rayleigh_fraction", Range::open_closed(0.0, 1.0), 0.2);

  cfg.gravity = root.numbers<3>("gravity_mps2", Range::any(), std::array<double, 3>{0, 0, -9.81});

  // --- domain
  const ConfigMap domain =
      root.map("domain", {"min_m", "max_m", "periodic", "walls", "walls_material", "open_top"});
  cfg.domain_min = domain.numbers<3>("min_m", Range::any());
  cfg.domain_max = domain.numbers<3>("max_m", Range::any());
  for (std::size_t i = 0; i < 3; ++i) {
    if (!(cfg.domain_max[i] > cfg.domain_min[i])) {
      domain.at("max_m", "")
          .list(3, 3)[i]
          .fail(std::string("max not above min on axis ") + kAxis[i],
                "a value > min_m[" + std::to_string(i) + "] = " + format_number(cfg.domain_min[i]));
    }
  }
  cfg.periodic = domain.booleans<3>("periodic", std::array<bool, 3>{false, false, false});
  if (cfg.periodic[2]) {
    domain.at("periodic", "")
        .list(3, 3)[2]
        .fail("z cannot be periodic", "false (gravity acts along -z onto the floor wall)");
  }
  // z is never periodic, so with plane walls the floor always is a wall and walls_material
  // is required ("required if any face is non-periodic"). With walls: none, meshes (or
  // nothing) hold the particles.
  cfg.plane_walls = domain.choice("walls", {"planes", "none"}, "planes") == "planes";
  if (cfg.plane_walls) {
    cfg.walls_material = domain.one_of("walls_material", names);
    cfg.open_top = domain.boolean("open_top", true);
  }
  cfg.meshes = read_mesh_specs(root, path, names);

  // --- particles
  const ConfigMap particles =
      root.map("particles", {"material", "count", "radius_scale", "size_classes", "insert_min_m",
                             "insert_max_m", "initial_velocity_mps"});
  cfg.particle_material = particles.one_of("material", names);
  // The pairs this scene brings into contact must be in the material set.
  std::vector<std::string> partners = {cfg.particle_material};
  if (cfg.plane_walls) partners.push_back(cfg.walls_material);
  for (const MeshSpec& m : cfg.meshes) partners.push_back(m.material);
  for (const std::string& other : partners) {
    if (cfg.material_set.interaction(cfg.particle_material, other) == nullptr) {
      particles.at("material", "")
          .fail(
              "the material set has no interaction [" + cfg.particle_material + ", " + other + "]",
              "a material whose pairs with itself, the walls' and the meshes' materials are "
              "listed under interactions");
    }
  }
  cfg.count = particles.integer("count", 1, 50'000'000);
  cfg.radius_scale = particles.number("radius_scale", Range::open_closed(0.0, 100.0), 1.0);
  cfg.size_classes = read_size_classes(particles);
  cfg.insert_min = particles.numbers<3>("insert_min_m", Range::any(), cfg.domain_min);
  cfg.insert_max = particles.numbers<3>("insert_max_m", Range::any(), cfg.domain_max);
  // Defaults are the domain bounds, which pass these checks; so a failing bound was
  // written by the user and has a node to point at.
  auto element = [&](std::string_view key, std::size_t i) {
    return particles.at(key, "").list(3, 3)[i];
  };
  for (std::size_t i = 0; i < 3; ++i) {
    const std::string axis = std::string(" on axis ") + kAxis[i];
    const std::string within = "a value within the domain [" + format_number(cfg.domain_min[i]) +
                               ", " + format_number(cfg.domain_max[i]) + "]";
    if (cfg.insert_min[i] < cfg.domain_min[i] || cfg.insert_min[i] >= cfg.domain_max[i]) {
      element("insert_min_m", i).fail("insert box outside the domain" + axis, within);
    }
    if (cfg.insert_max[i] > cfg.domain_max[i] || cfg.insert_max[i] <= cfg.domain_min[i]) {
      element("insert_max_m", i).fail("insert box outside the domain" + axis, within);
    }
    if (!(cfg.insert_max[i] > cfg.insert_min[i])) {
      const bool max_given = particles.has("insert_max_m");
      element(max_given ? "insert_max_m" : "insert_min_m", i)
          .fail("empty insert box" + axis, "insert_max_m[" + std::to_string(i) +
                                               "] > insert_min_m[" + std::to_string(i) +
                                               "] (insert box " + triple_text(cfg.insert_min) +
                                               " to " + triple_text(cfg.insert_max) + ")");
    }
  }
  cfg.initial_velocity =
      particles.numbers<3>("initial_velocity_mps", Range::any(), std::array<double, 3>{0, 0, 0});

  // --- contact
  {
    const ContactSection c = read_contact_section(root, cohesion_implied_by(cfg.material_set));
    cfg.rolling_model = c.rolling_model;
    cfg.epsd_viscous_damping = c.epsd_viscous_damping;
    cfg.normal_model = c.normal_model;
    cfg.jkr_friction_load = c.jkr_friction_load;
  }

  // --- bonds
  if (root.has("bonds")) {
    const ConfigMap b = root.map("bonds", {"form_at_s", "disk_radius_ratio", "contact_radius_ratio",
                                           "base_contact_while_bonded"});
    SettleConfig::Bonds bonds = read_bond_options(b);
    bonds.form_at = b.number("form_at_s", Range::closed(0.0, cfg.duration), 0.0);
    require_bond_parameters(b, cfg.material_set, cfg.particle_material);
    cfg.bonds = bonds;
  }

  // --- neighbour search
  const ConfigMap neighbor = root.map("neighbor", {"skin_fraction"});
  cfg.skin_fraction = neighbor.number("skin_fraction", Range::open_closed(0.0, 2.0), 0.3);

  // --- output
  const ConfigMap output =
      root.map("output", {"snapshot_interval_s", "series_interval_s", "hdf5", "vtk", "csv"});
  cfg.output.snapshot_interval = output.number("snapshot_interval_s", Range::above(0.0), 0.05);
  cfg.output.series_interval = output.number("series_interval_s", Range::above(0.0), 0.001);
  cfg.output.hdf5 = output.boolean("hdf5", true);
  cfg.output.vtk = output.boolean("vtk", true);
  cfg.output.csv = output.boolean("csv", true);

  std::vector<std::string> header = {
      "furrowsim resolved settle scenario: every key used, "
      "defaults filled in, materials embedded",
      "source: " + path};
  if (!cfg.materials_path.empty()) header.push_back("materials from: " + cfg.materials_path);
  for (const auto& arg : reader.source().overrides.arguments()) header.push_back("--set " + arg);
  cfg.resolved_yaml = reader.resolved_yaml(header);
  return cfg;
}

}  // namespace furrow::scenarios
