#include "dem/particle_state.h"

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace furrow::dem {

void ParticleState::reserve(std::size_t n) {
  position.reserve(n);
  velocity.reserve(n);
  angular_velocity.reserve(n);
  force.reserve(n);
  torque.reserve(n);
  radius.reserve(n);
  inv_mass.reserve(n);
  inv_inertia.reserve(n);
  orientation.reserve(n);
  mass.reserve(n);
  material.reserve(n);
  id.reserve(n);
}

void ParticleState::check_consistent() const {
  const std::size_t n = size();
  const std::pair<const char*, std::size_t> sizes[] = {
      {"velocity", velocity.size()},
      {"angular_velocity", angular_velocity.size()},
      {"force", force.size()},
      {"torque", torque.size()},
      {"radius", radius.size()},
      {"inv_mass", inv_mass.size()},
      {"inv_inertia", inv_inertia.size()},
      {"orientation", orientation.size()},
      {"mass", mass.size()},
      {"material", material.size()},
      {"id", id.size()}};
  for (const auto& [field, count] : sizes)
    if (count != n)
      throw std::invalid_argument("ParticleState." + std::string(field) + " has " +
                                  std::to_string(count) + " entries but position has " +
                                  std::to_string(n));
}

std::size_t ParticleState::add_sphere(const Vec3& x, double r, double density,
                                      std::uint16_t material_index) {
  const double m = density * 4.0 / 3.0 * std::numbers::pi * r * r * r;
  const double inertia = 0.4 * m * r * r;  // solid sphere
  position.push_back(x);
  velocity.push_back(Vec3::Zero());
  angular_velocity.push_back(Vec3::Zero());
  force.push_back(Vec3::Zero());
  torque.push_back(Vec3::Zero());
  radius.push_back(r);
  inv_mass.push_back(1.0 / m);
  inv_inertia.push_back(1.0 / inertia);
  orientation.push_back(Quat::Identity());
  mass.push_back(m);
  material.push_back(material_index);
  id.push_back(next_id_++);
  return size() - 1;
}

namespace {
template <class T>
void apply_order(std::vector<T>& v, const std::vector<std::uint32_t>& order) {
  std::vector<T> out;
  out.reserve(v.size());
  for (std::uint32_t k : order) out.push_back(v[k]);
  v.swap(out);
}
}  // namespace

void ParticleState::permute(const std::vector<std::uint32_t>& order) {
  apply_order(position, order);
  apply_order(velocity, order);
  apply_order(angular_velocity, order);
  apply_order(force, order);
  apply_order(torque, order);
  apply_order(radius, order);
  apply_order(inv_mass, order);
  apply_order(inv_inertia, order);
  apply_order(orientation, order);
  apply_order(mass, order);
  apply_order(material, order);
  apply_order(id, order);
}

}  // namespace furrow::dem
