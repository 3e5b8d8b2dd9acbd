# The main job, uphill half: the DART row unit draws the 65Mn opener up a 15° slope at
# 5 km/h with the spring pre-compressed 30 mm, through a bonded, cohesive clay bin with the
# study's calibrated parameters (models/materials/clay_study.yaml). Every key and its
# default: docs/scenario-schema.md#furrow. `furrowsim run scenarios/furrow_uphill.yaml`.
kind: furrow
seed: 11
materials: clay_study
materials_set:              # the study's clay modulus, E = 1e9 Pa (G = E / 2(1 + 0.4)): the
  - materials.clay.shear_modulus_pa=3.571e8  # file's reduced G = 1e7 Pa lets coarse particles
                                             # under the opener's ~1 kN overlap by > 50 %
slope_deg: 15               # + uphill: the machine's weight pulls back against the tow

planter:
  model: ../models/planter/row_unit.yaml
  spring_precompression_mm: 30   # the study's "spring initial increment"
  start_clearance_mm: 5          # the tip starts just above the surface and sinks in

towing:
  speed_kmh: 5

opener:
  file: ../models/meshes/opener_default.stl
  unit: mm
  material: steel_65Mn

bin:
  length_mm: 500
  width_mm: 160
  depth_mm: 90
  periodic_y: true           # no side walls: the furrow sees an endless field across
  particle_material: clay
  walls_material: bin_steel   # 65Mn, but not the opener's: a tool change leaves the bin as it is
  particle_scale: 4          # radii 20, 12, 4 mm (the study's 5/3/1 mm x 4); --set bin.particle_scale=1 for the real sizes
  settle_s: 0.3

travel:
  start_mm: 150              # tip x at t = 0 (the opener reaches 136 mm behind its tip)
  steady_start_mm: 280       # statistics from here...
  steady_end_mm: 470         # ...to here, where the run stops
  sample_spacing_mm: 10      # a depth sample every 10 mm of travel

depth:
  target_mm: 50
  tolerance_mm: 5

coupling:
  step_s: 1.0e-4             # the study's co-simulation step

output:
  series_interval_s: 0.001
  snapshot_interval_s: 0.02
