// Stable time step of the particle set (EDEM's Rayleigh criterion).
#pragma once

#include "dem/bond_set.h"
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

/// The bonds' counterpart of the Rayleigh step, s (+∞ with no enabled pair): the critical
/// explicit step 2/ω of the smallest particle of a bonded material held by n_b bonds to fixed
/// neighbours, ω² = n_b k/m (a bound on the stiffest mode: the sum of the springs), with
/// n_b = 12 ratio³ (12 equal spheres can touch one; bonds formed out to ratio (R_i + R_j)
/// grow with the volume) and k/m the stiffest of — S_n A/m (stretch),
/// 3.5 S_t A/m (shear: the spring at the contact turns the sphere as well, 1 + m r²/I = 3.5),
/// S_n I_b/I_p (bending) and S_t J/I_p (twist), with R_b = λ r, I_p = 0.4 m r². It is used with
/// the same fractions as T_R (auto 20 %, refused above 40 %): 0.4 T_b stays well inside the
/// stability of a bonded lattice, and far below EDEM's "δt ≪ 2π√(m*/(S_n A))". Bonds add to the
/// Hertz contact, whose own limit T_R still applies.
double bond_time_step(const ParticleState& s, const BondSettings& bonds);

/// choose_time_step against both limits, each named in the error: min(T_R, T_b) decides.
double choose_time_step(double requested, double fraction, double rayleigh, double bond);

}  // namespace furrow::dem
