#include "dem/time_step.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace furrow::dem {

double rayleigh_time_step(double radius, const Material& m) {
  return std::numbers::pi * radius * std::sqrt(m.density / m.shear_modulus) /
         (0.1631 * m.poisson + 0.8766);
}

double rayleigh_time_step(const ParticleState& s, const MaterialTable& materials) {
  double t = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < s.size(); ++i)
    t = std::min(t, rayleigh_time_step(s.radius[i], materials.material(s.material[i])));
  return t;
}

double choose_time_step(double requested, double fraction, double rayleigh) {
  if (!(fraction > 0.0 && fraction <= kMaxRayleighFraction)) {
    std::ostringstream os;
    os << "Rayleigh fraction " << fraction << " is outside (0, " << kMaxRayleighFraction << "]";
    throw std::invalid_argument(os.str());
  }
  if (requested > 0.0) {
    const double limit = kMaxRayleighFraction * rayleigh;
    if (requested > limit) {
      std::ostringstream os;
      os.precision(4);
      os << "time step " << requested << " s is above the stable limit " << limit << " s ("
         << kMaxRayleighFraction * 100 << " % of the Rayleigh step " << rayleigh
         << " s of the smallest particle); use dt_s <= " << limit << " or dt_s: auto";
      throw std::invalid_argument(os.str());
    }
    return requested;
  }
  return fraction * rayleigh;
}

double bond_time_step(const ParticleState& s, const BondSettings& b) {
  double t = std::numeric_limits<double>::infinity();
  const std::size_t nm = b.material_count;
  // The most bonds a particle can have: 12 equal spheres touch one (ratio 1); pairs formed
  // out to ratio·(R_i + R_j) scale with the volume, ratio³.
  const double ratio = b.contact_radius_ratio;
  const double bonds_per_particle = 12.0 * ratio * ratio * ratio;
  for (std::size_t i = 0; i < s.size(); ++i) {
    const std::uint16_t a = s.material[i];
    if (a >= nm) continue;
    double sn = 0.0, st = 0.0;  // stiffest enabled pair of this material, N/m³
    for (std::size_t m = 0; m < nm; ++m) {
      const BondPairSettings& p = b.pair(a, static_cast<std::uint16_t>(m));
      if (!p.enabled) continue;
      sn = std::max(sn, p.normal_stiffness);
      st = std::max(st, p.shear_stiffness);
    }
    if (sn == 0.0 && st == 0.0) continue;
    const double r = s.radius[i], m = s.mass[i], ip = 0.4 * m * r * r;
    const double rb = b.disk_radius_ratio * r;
    const double area = std::numbers::pi * rb * rb, ib = area * rb * rb / 4.0, j = 2.0 * ib;
    const double w2 = bonds_per_particle *
                      std::max({sn * area / m, 3.5 * st * area / m, sn * ib / ip, st * j / ip});
    t = std::min(t, 2.0 / std::sqrt(w2));
  }
  return t;
}

double choose_time_step(double requested, double fraction, double rayleigh, double bond) {
  if (!(bond < rayleigh)) return choose_time_step(requested, fraction, rayleigh);
  const double limit = kMaxRayleighFraction * bond;
  if (requested > limit) {
    std::ostringstream os;
    os.precision(4);
    os << "time step " << requested << " s is above the stable limit " << limit << " s ("
       << kMaxRayleighFraction * 100 << " % of the bond step " << bond
       << " s of the smallest bonded particle, which is below its Rayleigh step " << rayleigh
       << " s; docs/dem-physics.md#time-step); use dt_s <= " << limit << " or dt_s: auto";
    throw std::invalid_argument(os.str());
  }
  return choose_time_step(requested, fraction, bond);
}

}  // namespace furrow::dem
