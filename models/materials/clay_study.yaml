# Material set of the clay soil-bin study (Qianxi clay, DEM in EDEM 2022.3).
# Schema: docs/scenario-schema.md ("Material-set files").
#
# Source of the values, per key:
#   clay density 1689 kg/m3, Poisson's ratio 0.4: the study's clay parameters.
#   clay modulus: the study gives E = 1e9 Pa. Here the DEM shear modulus is reduced to
#     G = 1e7 Pa, as DEM practice does, so that the Rayleigh time step is feasible
#     (the peers' benchmark uses the same G). E then follows as 2 G (1 + nu) = 2.8e7 Pa.
#   65Mn steel: density 7850 kg/m3, Poisson's ratio 0.3, modulus 7.9e10 Pa; the study
#     calls it the "elastic modulus", we treat it as Young's modulus.
#   clay-clay contact: the study's Table 7 (calibrated static friction 0.742,
#     rolling friction 0.104, restitution 0.355, JKR surface energy 6.520 J/m2).
#   clay-65Mn contact: the study's Table 10 (static friction 0.438,
#     rolling friction 0.069, restitution 0.238, JKR surface energy 2.798 J/m2).
#   Surface energies are EDEM's (the study calibrated them in EDEM 2022.3): jkr.h and
#   docs/dem-physics.md#jkr give the convention. A scenario using this set gets JKR cohesion
#   (contact.cohesion defaults to jkr when any surface energy is > 0); say
#   contact.cohesion: none to switch it off.
#   clay-clay bonds (Bonding V2): the study's Table 16 (S_n 4.71e7 N/m3, S_t 2.32e6 N/m3,
#     sigma_c 2.75e6 Pa, tau_c 23080 Pa); the disk ratio lambda = 1.1 (the study's text) is a
#     scenario key (bonds.disk_radius_ratio, default 1.1). Bonds form only in scenarios with a
#     bonds section. No bonds with 65Mn (the study: clay-65Mn is JKR only).
#   bin_steel: the soil bin's floor and walls, 65Mn as the opener and with the same clay
#     contact (Table 10), but a material of its own: what changes the opener's contact (the
#     diagnosis' clay-steel adhesion candidate, a calibration of the tool) must not change the
#     bin's, since a field has no walls (docs/diagnosis.md, the ninth look). Any change to
#     steel_65Mn or its clay pair that should hold for the bin too is made to both.
materials:
  clay:
    density_kgm3: 1689
    poisson: 0.4
    shear_modulus_pa: 1.0e7      # reduced DEM value; the study's E is 1e9 Pa
  steel_65Mn:
    density_kgm3: 7850
    poisson: 0.3
    youngs_modulus_pa: 7.9e10    # the study's "elastic modulus"
  bin_steel:                     # the bin's floor and walls: 65Mn, as steel_65Mn
    density_kgm3: 7850
    poisson: 0.3
    youngs_modulus_pa: 7.9e10

interactions:
  - pair: [clay, clay]           # Table 7
    static_friction: 0.742
    rolling_friction: 0.104
    restitution: 0.355
    surface_energy_jm2: 6.520    # Table 7
    bond:                        # Table 16
      normal_stiffness_npm3: 4.71e7
      shear_stiffness_npm3: 2.32e6
      normal_strength_pa: 2.75e6
      shear_strength_pa: 23080
  - pair: [clay, steel_65Mn]     # Table 10
    static_friction: 0.438
    rolling_friction: 0.069
    restitution: 0.238
    surface_energy_jm2: 2.798    # Table 10
  - pair: [clay, bin_steel]      # Table 10, as [clay, steel_65Mn]
    static_friction: 0.438
    rolling_friction: 0.069
    restitution: 0.238
    surface_energy_jm2: 2.798
