# Direct shear, Bonding V2 alone (no JKR): the study found it over-predicted, with the right trend.
# Everything else as scenarios/direct_shear.yaml (its comments give the reasons).
kind: direct_shear
seed: 1
materials: clay_study          # Tables 7, 10, 16
# The set's reduced clay modulus (G = 1e7 Pa) cannot carry 200 kPa: force chains through the
# 5 mm particles pinch the 1 mm ones past the solver's 50 % overlap limit at ~30 kPa
# (docs/calibration-lab.md (direct shear)). The study's E = 1e9 Pa (G = E / 2.8) is used.
materials_set: ["materials.clay.shear_modulus_pa=3.571e8"]
particles:
  material: clay
  particle_scale: 1.5          # radii 1.5, 4.5, 7.5 mm (the study: 1, 3, 5 mm)
bonds:
  enabled: true
contact:
  cohesion: none
shear_box:
  inner_side_mm: 60
  lower_depth_mm: 20
  upper_height_mm: 80          # 20 mm ring + fill collar in one piece
  wall_thickness_mm: 10        # > the shear displacement: the rims keep overlapping
  material: steel_65Mn         # the study gives clay-steel contact only for 65Mn
sample:
  height_mm: 36
  solid_fraction: 0.58
  settle_s: 0.12
consolidation:
  normal_stress_kpa: 200
  servo_gain_mps: 2.0
  servo_max_speed_mps: 0.3
  servo_filter_s: 5.0e-5
  band_fraction: 0.05
  hold_s: 0.01
  max_s: 0.3
shearing:
  speed_mm_s: 50
  displacement_mm: 6
  smoothing_mm: 0.3
measured:
  value_kpa: 104.26
  source: "the study's direct shear test, clay at 200 kPa vertical pressure, 0.2 mm/min"
output:
  series_interval_s: 5.0e-4
  snapshot_interval_s: 0.02
  hdf5: false
  vtk: true
  csv: true
