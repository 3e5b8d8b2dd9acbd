# Bad input: an interaction names a material the set does not define.
materials:
  clay: {density_kgm3: 1689, poisson: 0.4, shear_modulus_pa: 1.0e7}
interactions:
  - {pair: [clay, clay], static_friction: 0.742, rolling_friction: 0.104, restitution: 0.355}
  - {pair: [clay, steel], static_friction: 0.438, rolling_friction: 0.069, restitution: 0.238}
