// The closed-form JKR contact radius (jkr.h): out of line, so that the per-step law, which
// needs it only near tear-off, stays small enough to inline into the contact loop.
#include "dem/jkr.h"

#include <algorithm>

namespace furrow::dem {

double jkr_contact_radius(double delta, double r_eff, double e_star, double gamma) {
  if (!(gamma > 0.0)) return delta > 0.0 ? std::sqrt(r_eff * delta) : 0.0;
  const double a0 = std::cbrt(4.0 * std::numbers::pi * gamma * r_eff * r_eff / e_star);
  if (!(a0 > 0.0)) return delta > 0.0 ? std::sqrt(r_eff * delta) : 0.0;  // γ underflows
  const double d = delta * r_eff / (a0 * a0);
  constexpr double kDc = -0.47247039570001;  // −(27/256)^{1/3}
  constexpr double kYc = 0.62996052494744;   // 4^{−1/3}: y at tear-off, where 4y³ = 1
  if (d <= kDc) return a0 * kYc * kYc;
  double y;
  if (d > 1e4) {
    const double s = std::sqrt(std::sqrt(d));
    y = s + 0.25 / (s * s);
  } else {
    // Cubic m³ + d m − 1/8 = 0 (Cardano, the real root): m = t − d/(3t).
    const double disc = 1.0 / 256.0 + d * d * d / 27.0;  // > 0 for d > d_c
    const double t = std::cbrt(1.0 / 16.0 + std::sqrt(std::max(disc, 0.0)));
    const double m = t - d / (3.0 * t);
    const double s2m = std::sqrt(2.0 * std::max(m, 1e-300));
    y = 0.5 * (s2m + std::sqrt(std::max(2.0 / s2m - 2.0 * m, 0.0)));
  }
  // Newton on h(y) = y⁴ − y − d. Near tear-off h has a double root and the closed form is
  // the better of the two, so a step is taken only while it shrinks the residual.
  for (int it = 0; it < 3; ++it) {
    const double y3 = y * y * y;
    const double h = y3 * y - y - d;
    const double dh = 4.0 * y3 - 1.0;
    if (!(dh > 1e-12)) break;
    const double yn = std::max(y - h / dh, kYc);
    const double hn = yn * yn * yn * yn - yn - d;
    if (!(std::abs(hn) < std::abs(h))) break;
    y = yn;
  }
  return a0 * y * y;
}

}  // namespace furrow::dem
