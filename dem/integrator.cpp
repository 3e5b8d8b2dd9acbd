#include "dem/integrator.h"

#include <cmath>

namespace furrow::dem {

namespace {
inline void half_kick(ParticleState& s, std::size_t i, double h) {
  s.velocity[i] += (h * s.inv_mass[i]) * s.force[i];
  s.angular_velocity[i] += (h * s.inv_inertia[i]) * s.torque[i];
}
}  // namespace

void kick_drift(ParticleState& s, double dt) {
  const std::size_t n = s.size();
  const double h = 0.5 * dt;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    half_kick(s, i, h);
    s.position[i] += dt * s.velocity[i];
    // q ← q + dt/2 (0, ω) ⊗ q, renormalised: second-order accurate in ω dt (≪ 1 at any
    // stable step) and free of the sin/cos of the exact exponential map.
    const Vec3 w = h * s.angular_velocity[i];
    Quat& q = s.orientation[i];
    const double qw = q.w() - w.dot(q.vec());
    const Vec3 qv = q.vec() + q.w() * w + w.cross(q.vec());
    q = Quat(qw, qv.x(), qv.y(), qv.z()).normalized();
  }
}

void kick(ParticleState& s, double dt) {
  const std::size_t n = s.size();
  const double h = 0.5 * dt;
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) half_kick(s, i, h);
}

}  // namespace furrow::dem
