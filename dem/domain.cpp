#include "dem/domain.h"

namespace furrow::dem {

std::vector<Plane> box_walls(const Domain& d, std::uint16_t material, bool open_top,
                             std::vector<std::string>* names) {
  std::vector<Plane> walls;
  const char* axis[3] = {"x", "y", "z"};
  for (int k = 0; k < 3; ++k) {
    if (d.periodic[k]) continue;
    Plane low;
    low.point = d.lo;
    low.normal = Vec3::Unit(k);
    low.material = material;
    walls.push_back(low);
    if (names) names->push_back(std::string(axis[k]) + "min");
    if (k == 2 && open_top) continue;
    Plane high;
    high.point = d.hi;
    high.normal = -Vec3::Unit(k);
    high.material = material;
    walls.push_back(high);
    if (names) names->push_back(std::string(axis[k]) + "max");
  }
  return walls;
}

}  // namespace furrow::dem
