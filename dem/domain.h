// The simulation box: bounds, periodicity, and the planar walls that close it.
#pragma once

#include "dem/particle_state.h"

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

namespace furrow::dem {

/// Axis-aligned box. Periodic axes wrap (minimum image); the others are closed by walls or
/// left open (a particle leaving an open face by more than the margin stops the run).
struct Domain {
  Vec3 lo = Vec3::Zero();  ///< m, lower corner
  Vec3 hi = Vec3::Ones();  ///< m, upper corner
  std::array<bool, 3> periodic{false, false, false};

  [[nodiscard]] Vec3 length() const { return hi - lo; }

  /// Minimum-image displacement along periodic axes, m.
  [[nodiscard]] Vec3 minimum_image(Vec3 d) const {
    for (int k = 0; k < 3; ++k) {
      if (periodic[k]) {
        // Positions are wrapped at every neighbour rebuild and move less than the skin
        // between rebuilds, so one shift is almost always enough; a division and a libm
        // call on every pair cost 13-22 % of the force loop (docs/benchmarks.md).
        const double l = hi[k] - lo[k];
        const double half = 0.5 * l;
        if (d[k] > half)
          d[k] -= l;
        else if (d[k] < -half)
          d[k] += l;
        if (d[k] > half || d[k] < -half) d[k] -= l * std::nearbyint(d[k] / l);  // far images
      }
    }
    return d;
  }

  /// Wraps a position into [lo, hi) along periodic axes.
  [[nodiscard]] Vec3 wrap(Vec3 x) const {
    for (int k = 0; k < 3; ++k) {
      if (periodic[k]) {
        const double l = hi[k] - lo[k];
        x[k] -= l * std::floor((x[k] - lo[k]) / l);
        if (x[k] >= hi[k]) x[k] = lo[k];  // guards the rounding edge
      }
    }
    return x;
  }
};

/// An infinite rigid plane; particles live on the side the normal points to. It may
/// translate at a constant velocity (e.g. a moving lid); contacts see that velocity.
struct Plane {
  Vec3 point = Vec3::Zero();     ///< a point on the plane, m, world frame
  Vec3 normal = Vec3::UnitZ();   ///< unit, pointing into the particle side
  Vec3 velocity = Vec3::Zero();  ///< m/s, world frame
  std::uint16_t material = 0;    ///< index into MaterialTable

  /// Signed distance of x from the plane, m (> 0 on the particle side).
  [[nodiscard]] double distance(const Vec3& x) const { return normal.dot(x - point); }
  template <class Self, class V>
  static void state_fields(Self& p, V& v) {  // checkpoints (dem/state_archive.h)
    v("point", p.point);
    v("normal", p.normal);
    v("velocity", p.velocity);
    v("material", p.material);
  }
};

/// The walls closing every non-periodic face of the domain (the top one omitted when
/// open_top), all of one material. If names is given, it receives one name per wall, in
/// the same order: "xmin", "xmax", "ymin", … (for output columns).
std::vector<Plane> box_walls(const Domain& d, std::uint16_t material, bool open_top,
                             std::vector<std::string>* names = nullptr);

}  // namespace furrow::dem
