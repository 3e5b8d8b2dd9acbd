// Stable time step of the particle set (EDEM's Rayleigh criterion).
#pragma once

#include "dem/material.h"
#include "dem/particle_state.h"

namespace furrow::dem {

/// Largest fraction of the Rayleigh step a requested time step may use. EDEM recommends
/// 20 % for dense beds (coordination ≥ 4) and up to 40 % for loose flows; above 40 % the
/// explicit integration of a Hertz contact is no longer reliable, so it is refused.
inline constexpr double kMaxRayleighFraction = 0.4;
/// Fraction used by the automatic time step (EDEM's default, dense-bed safe).
inline constexpr double kDefaultRayleighFraction = 0.2;

/// Rayleigh time step of one sphere, s: T_R = π R √(ρ/G) / (0.1631 ν + 0.8766).
double rayleigh_time_step(double radius, const Material& m);

/// Smallest Rayleigh step over all particles, s (+∞ for an empty set).
double rayleigh_time_step(const ParticleState& s, const MaterialTable& materials);

/// The step to use: `requested` if given (> 0), checked against kMaxRayleighFraction × T_R
/// (std::invalid_argument stating both numbers if above); else fraction × T_R.
double choose_time_step(double requested, double fraction, double rayleigh);

}  // namespace furrow::dem
