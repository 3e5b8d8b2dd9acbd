#include "dem/time_step.h"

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

}  // namespace furrow::dem
