// The clay sample every virtual calibration test shares (angle of repose, cone
// penetrometer, direct shear; the rolling test uses its material and contact keys): which
// material set with which overrides, the particle material, its size distribution and
// coarse-graining scale, the seed, the time-step fraction, the contact and bond options.
// Keys (docs/scenario-schema.md#calibration-lab): seed, materials, materials_set,
// particles {material, particle_scale, size_classes}, time {rayleigh_fraction}, contact,
// bonds {enabled, disk_radius_ratio, contact_radius_ratio, base_contact_while_bonded},
// neighbor {skin_fraction}.
#pragma once

#include "scenarios/config_reader.h"
#include "scenarios/contact_section.h"
#include "scenarios/settle_config.h"

#include <array>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace furrow::scenarios {

struct LabSoilSpec {
  MaterialSetSpec material_set;              ///< with `materials_set` overrides applied
  std::string materials_path;                ///< the material-set file ("" if inline)
  std::vector<std::string> materials_set;    ///< its overrides as given (already applied)
  std::string particle_material;             ///< a material of the set, default "clay"
  double particle_scale = 1.0;               ///< coarse-graining factor on every radius, (0, 100]
  std::vector<SizeClass> size_classes;       ///< unscaled; default the study's distribution
  std::uint64_t seed = 1;                    ///< particle generation
  double rayleigh_fraction = 0.2;            ///< DEM step / Rayleigh step of the smallest particle
  ContactSection contact;                    ///< cohesion defaults to what the set implies
  std::optional<SettleConfig::Bonds> bonds;  ///< absent: no bonds (bonds.enabled false)
  double skin_fraction = 0.3;                ///< Verlet skin / smallest scaled radius

  /// Radius of size class i after scaling, m.
  [[nodiscard]] double radius(std::size_t i) const {
    return size_classes.at(i).radius * particle_scale;
  }
  [[nodiscard]] double min_radius() const;  ///< m, smallest scaled radius
  [[nodiscard]] double max_radius() const;  ///< m, largest scaled radius
};

/// The root keys read_lab_soil reads; a lab kind lists them with its own in reader.root().
inline constexpr std::array<std::string_view, 8> kLabSoilKeys = {
    "seed", "materials", "materials_set", "particles", "time", "contact", "bonds", "neighbor"};

/// kLabSoilKeys followed by a kind's own root keys, for ConfigReader::root.
std::vector<std::string_view> lab_root_keys(std::initializer_list<std::string_view> own);

/// Reads the sample keys of `root` (scenario file `path`). `default_scale` is the kind's
/// default particles.particle_scale; `default_bonds` whether bonds are on when
/// bonds.enabled is absent (and the set has bond parameters). Throws ConfigError.
LabSoilSpec read_lab_soil(const ConfigMap& root, const std::string& path, double default_scale,
                          bool default_bonds);

/// The resolved configuration text of a lab scenario of kind `kind` read by `reader` from
/// `path`: a header naming the kind, the source, the material-set file, its overrides and
/// every --set, then every key used with its final value (ConfigReader::resolved_yaml).
std::string lab_resolved_yaml(const ConfigReader& reader, const LabSoilSpec& soil,
                              std::string_view kind, const std::string& path);

/// A SettleConfig carrying the sample (materials, particles, contact, skin, seed, step
/// fraction; no bonds: the lab test forms them when its procedure says). The caller sets
/// the domain, walls, meshes, insertion box, count, gravity and duration.
SettleConfig lab_settle_base(const LabSoilSpec& soil, const std::string& source_path);

}  // namespace furrow::scenarios
