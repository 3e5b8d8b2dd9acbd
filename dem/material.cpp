#include "dem/material.h"

#include <cmath>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace furrow::dem {

double edem_beta(double e) {
  if (e >= 1.0) return 0.0;
  const double l = std::log(e);
  return l / std::sqrt(l * l + std::numbers::pi * std::numbers::pi);
}

std::uint16_t MaterialTable::add(const Material& m) {
  if (!(m.density > 0.0) || !(m.youngs_modulus > 0.0) || !(m.shear_modulus > 0.0) ||
      !(m.poisson > -1.0 && m.poisson < 0.5))
    throw std::invalid_argument(
        "material '" + m.name +
        "': density and moduli must be > 0 and Poisson's ratio in (-1, 0.5)");
  materials_.push_back(m);
  const std::size_t n = materials_.size();
  interactions_.assign(n * n, PairInteraction{});
  set_.assign(n * n, false);
  pairs_.clear();
  return static_cast<std::uint16_t>(n - 1);
}

void MaterialTable::set_interaction(std::uint16_t a, std::uint16_t b, const PairInteraction& p) {
  const std::size_t n = materials_.size();
  if (a >= n || b >= n) throw std::out_of_range("set_interaction: material index out of range");
  auto bad = [&](const char* key, double v, const char* allowed) {
    std::ostringstream os;
    os << "interaction " << materials_[a].name << "-" << materials_[b].name << ": " << key << " = "
       << v << " is not allowed; it must be " << allowed;
    throw std::invalid_argument(os.str());
  };
  if (!(p.restitution > 0.0 && p.restitution <= 1.0))
    bad("restitution", p.restitution, "in (0, 1]");
  if (!(p.static_friction >= 0.0) || !std::isfinite(p.static_friction))
    bad("static_friction", p.static_friction, ">= 0");
  if (!(p.rolling_friction >= 0.0) || !std::isfinite(p.rolling_friction))
    bad("rolling_friction", p.rolling_friction, ">= 0");
  if (!(p.surface_energy >= 0.0) || !std::isfinite(p.surface_energy))
    bad("surface_energy (J/m^2)", p.surface_energy, ">= 0 and finite");
  interactions_[a * n + b] = interactions_[b * n + a] = p;
  set_[a * n + b] = set_[b * n + a] = true;
}

void MaterialTable::finalize(double rolling_damping) {
  const std::size_t n = materials_.size();
  pairs_.assign(n * n, PairParams{});
  for (std::size_t a = 0; a < n; ++a) {
    for (std::size_t b = 0; b < n; ++b) {
      if (!set_[a * n + b]) continue;  // pairs never used need no entry; used ones are checked
      const Material& ma = materials_[a];
      const Material& mb = materials_[b];
      const PairInteraction& in = interactions_[a * n + b];
      PairParams& p = pairs_[a * n + b];
      p.e_star = 1.0 / ((1.0 - ma.poisson * ma.poisson) / ma.youngs_modulus +
                        (1.0 - mb.poisson * mb.poisson) / mb.youngs_modulus);
      p.g_star =
          1.0 / ((2.0 - ma.poisson) / ma.shear_modulus + (2.0 - mb.poisson) / mb.shear_modulus);
      p.beta = edem_beta(in.restitution);
      p.static_friction = in.static_friction;
      p.rolling_friction = in.rolling_friction;
      p.restitution = in.restitution;
      p.rolling_damping = rolling_damping;
      p.surface_energy = in.surface_energy;
    }
  }
}

bool MaterialTable::has_pair(std::uint16_t a, std::uint16_t b) const {
  return set_[static_cast<std::size_t>(a) * materials_.size() + b];
}

std::uint16_t MaterialTable::index_of(const std::string& name) const {
  for (std::size_t i = 0; i < materials_.size(); ++i)
    if (materials_[i].name == name) return static_cast<std::uint16_t>(i);
  throw std::out_of_range("unknown material '" + name + "'");
}

}  // namespace furrow::dem
