// Configuration of the "settle" scenario (particles poured into a box and left to rest)
// and of material-set files. The schema is documented key by key in
// docs/scenario-schema.md; this header only holds the parsed, SI-unit result.
//
// Input files name the unit in each key (`radius_mm`, `duration_s`); every field below is
// in SI units whatever the input used.
#pragma once

#include "dem/contact_law.h"
#include "dem/rolling_friction.h"
#include "scenarios/config_reader.h"
#include "scenarios/mesh_spec.h"

#include <array>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace furrow::scenarios {

/// One bulk material. Both moduli are filled: the file gives exactly one and the other
/// follows from isotropic elasticity, G = E / (2 (1 + nu)).
struct MaterialSpec {
  std::string name;
  double density = 0.0;         ///< kg/m³, > 0
  double poisson = 0.0;         ///< Poisson's ratio, dimensionless, in (-1, 0.5)
  double youngs_modulus = 0.0;  ///< Pa, > 0
  double shear_modulus = 0.0;   ///< Pa, > 0
};

/// Contact parameters of one unordered pair of materials (a, b as written in the file).
struct InteractionSpec {
  std::string a, b;
  double static_friction = 0.0;   ///< sliding friction coefficient, dimensionless, [0, 10]
  double rolling_friction = 0.0;  ///< rolling friction coefficient, dimensionless, [0, 10]
  double restitution = 0.0;       ///< normal coefficient of restitution, (0, 1]
  double surface_energy = 0.0;    ///< JKR surface energy γ, J/m², [0, 1000] (EDEM's convention)
  /// Bond parameters of this pair (Bonding V2); absent: this pair never bonds.
  struct Bond {
    double normal_stiffness = 0.0;  ///< S_n, N/m³ (per unit area), > 0
    double shear_stiffness = 0.0;   ///< S_t, N/m³, > 0
    double normal_strength = 0.0;   ///< σ_c, Pa, > 0
    double shear_strength = 0.0;    ///< τ_c, Pa, > 0
    double damping_ratio = 0.0;     ///< ζ, dimensionless, [0, 10]; 0: undamped (EDEM)
  };
  std::optional<Bond> bond;
};

struct MaterialSetSpec {
  std::vector<MaterialSpec> materials;        ///< in file order
  std::vector<InteractionSpec> interactions;  ///< exactly one per unordered pair

  /// Index of the material called `name`, or -1.
  [[nodiscard]] int index_of(std::string_view name) const;
  /// The interaction of the unordered pair (a, b), or nullptr.
  [[nodiscard]] const InteractionSpec* interaction(std::string_view a, std::string_view b) const;
};

using dem::RollingModel;  // none | standard | epsd, as the scenario file spells them

/// "none" | "standard" | "epsd".
std::string_view to_string(RollingModel model);

/// One particle size class. `radius` is the radius as written (radius_mm / 1000); the
/// generated particles have radius * SettleConfig::radius_scale.
struct SizeClass {
  double radius = 0.0;         ///< m, before coarse-graining by radius_scale
  double mass_fraction = 0.0;  ///< share of the total particle mass, (0, 1]; classes sum to 1
};

struct OutputSpec {
  double snapshot_interval = 0.05;  ///< s, between HDF5/VTK snapshots
  double series_interval = 0.001;   ///< s, between time-series rows
  bool hdf5 = true;
  bool vtk = true;
  bool csv = true;
};

struct SettleConfig {
  std::uint64_t seed = 1;  ///< RNG seed of particle generation
  MaterialSetSpec material_set;
  std::string materials_path;  ///< material-set file as resolved (empty if given inline)

  // time
  double duration = 0.0;           ///< s, simulated time
  std::optional<double> dt;        ///< s; nullopt = auto (rayleigh_fraction of the Rayleigh step)
  double rayleigh_fraction = 0.2;  ///< dimensionless, (0, 1]; used when dt is auto

  std::array<double, 3> gravity{0.0, 0.0, -9.81};  ///< m/s²

  // domain (axis-aligned box)
  std::array<double, 3> domain_min{};  ///< m
  std::array<double, 3> domain_max{};  ///< m, each > domain_min
  std::array<bool, 3> periodic{};      ///< per axis x, y, z; z is never periodic
  bool plane_walls = true;             ///< close the non-periodic faces with planes
  std::string walls_material;          ///< material of the box walls (every non-periodic face)
  bool open_top = true;                ///< no wall at max z

  std::vector<MeshSpec> meshes;  ///< rigid mesh bodies (mesh_spec.h)

  // particles
  std::string particle_material;
  std::int64_t count = 0;     ///< number of particles, [1, 5e7]
  double radius_scale = 1.0;  ///< coarse-graining factor on every radius, (0, 100]
  std::vector<SizeClass> size_classes;
  std::array<double, 3> insert_min{};        ///< m, within the domain
  std::array<double, 3> insert_max{};        ///< m, within the domain, each > insert_min
  std::array<double, 3> initial_velocity{};  ///< m/s

  // contact
  RollingModel rolling_model = RollingModel::kStandard;
  /// Normal part: Hertz, or JKR with each pair's surface energy. contact.cohesion: none | jkr;
  /// absent, JKR when any interaction of the material set has a surface energy > 0.
  dem::NormalModel normal_model = dem::NormalModel::kHertz;
  /// contact.jkr_friction_load: which JKR normal force limits friction and rolling (jkr.h).
  dem::JkrFrictionLoad jkr_friction_load = dem::JkrFrictionLoad::kRepulsive;

  /// The scenario's `bonds` section: when and how bonds form between the particles whose
  /// material pair has bond parameters. Absent: no bonds.
  struct Bonds {
    double form_at = 0.0;                   ///< s, [0, duration]; 0: at the start
    double disk_radius_ratio = 1.1;         ///< λ, (0, 10]: R_b = λ min(R_i, R_j)
    double contact_radius_ratio = 1.0;      ///< [1, 2]: pairs closer than ratio (R_i + R_j) bond
    bool base_contact_while_bonded = true;  ///< EDEM / the study: true
  };
  std::optional<Bonds> bonds;
  double epsd_viscous_damping = 0.3;  ///< eta_r of the type-C model, dimensionless, [0, 1]

  // neighbour search
  double skin_fraction = 0.3;  ///< Verlet skin / smallest particle radius (after scaling), (0, 2]

  OutputSpec output;

  std::string resolved_yaml;  ///< every key used with its final value; loads back as-is
  std::string source_path;    ///< scenario file path as given

  /// Radius of particles of size class i, m (radius_scale applied).
  [[nodiscard]] double particle_radius(std::size_t i) const {
    return size_classes.at(i).radius * radius_scale;
  }
};

/// Loads a settle scenario: parses `path`, applies `overrides` (`key.path=value`, see
/// apply_overrides), checks every key against the schema, loads the material set
/// (`materials:` is a path relative to the scenario file's directory, or an inline map).
/// Throws ConfigError on any problem.
SettleConfig load_settle_config(const std::string& path,
                                const std::vector<std::string>& overrides = {});

/// Loads a material-set file (same checks, errors name that file).
MaterialSetSpec load_material_set(const std::string& path,
                                  const std::vector<std::string>& overrides = {});

/// The `materials:` key of a scenario's root map: a file path (relative to the directory of
/// the scenario file `path`), a set's name in material_sets_dir(), or an inline set. The
/// resolved set is recorded into the map's resolved YAML (embedded, so the run reproduces
/// by itself); `materials_path` receives the file used ("" for an inline set).
/// `overrides` (`key.path=value`) are applied to a material-set file before it is read.
MaterialSetSpec resolve_material_set(const ConfigMap& root, const std::string& path,
                                     std::string& materials_path,
                                     const std::vector<std::string>& overrides = {});

/// The `size_classes` list of `map`: {radius_mm, mass_fraction} entries, at least one, the
/// fractions summing to 1 (ConfigError otherwise). Radii in m, as written (unscaled).
std::vector<SizeClass> read_size_classes(const ConfigMap& map);

/// Mean particle volume of a size distribution (m³): the mass fractions over one density,
/// every radius times `scale`. Used to size a fill from a solid volume.
double mean_particle_volume(const std::vector<SizeClass>& classes, double scale);

/// The study's size distribution by mass (clay-furrow-study.md, "Soil and steel"): radii 5,
/// 3 and 1 mm with mass fractions 0.2442, 0.3929 and 0.3629. Radii in m, unscaled.
std::vector<SizeClass> study_size_classes();

/// Reads a material set from an already-opened map: {materials: ..., interactions: ...}.
MaterialSetSpec read_material_set(const ConfigValue& value);

/// Where material sets named in a scenario (`materials: clay_study`) are looked up:
/// $FURROW_MODELS_DIR/materials, else the source tree's models/materials.
std::filesystem::path material_sets_dir();

}  // namespace furrow::scenarios
