// Velocity Verlet for translation and rotation of spheres (isotropic inertia, so no
// gyroscopic term). A step is: kick_drift (v, ω half-kick with the old forces; x drift;
// orientation update) → forces at the new positions → kick (second half-kick).
// Velocity-dependent forces (damping) see the half-step velocity, as in LAMMPS nve/sphere.
#pragma once

#include "dem/particle_state.h"

namespace furrow::dem {

/// v += dt/2 F/m, ω += dt/2 T/I, x += dt v, q ← (1, ω dt/2) ⊗ q normalised. dt in s.
void kick_drift(ParticleState& s, double dt);

/// v += dt/2 F/m, ω += dt/2 T/I. dt in s.
void kick(ParticleState& s, double dt);

}  // namespace furrow::dem
