# Angle of repose by the lifted cylinder (study §1): a steel tube of 70 mm inner diameter
# standing on a 250 × 250 mm steel plate is filled with clay, lifted vertically at 8.33 mm/s,
# and the left and right flanks of the pile that remains are fitted and averaged (summary.json:
# angle_of_repose_deg).
#   build/app/furrowsim run scenarios/repose_cylinder.yaml --out out/repose_cylinder
# Reduced fill and size distribution so that it runs in minutes on 2 cores: why, and what
# they change, in docs/calibration-lab.md (angle of repose); keys: docs/scenario-schema.md
# ("kind: repose"). Calibration overrides, e.g. clay–clay γ:
#   --set 'materials_set=["interactions[0].surface_energy_jm2=8"]'
kind: repose
materials: clay_study          # the study's clay and clay–65Mn parameters (Tables 7, 10)
particles:
  material: clay
  particle_scale: 1
  # Two classes inside the study's 1–5 mm radius range instead of its 5/3/1 mm mix: the 1 mm
  # class alone would be 12,000 grains and a 4x smaller time step (docs).
  size_classes:
    - {radius_mm: 3.5, mass_fraction: 0.5}
    - {radius_mm: 2.5, mass_fraction: 0.5}
contact:
  rolling_model: standard      # EDEM's constant-torque model
  cohesion: jkr                # for the lift and the pile (fill.cohesion: for the fill)
tube:
  inner_diameter_mm: 70        # study
  height_mm: 210               # study
  wall_thickness_mm: 3         # assumed
  material: steel_65Mn         # the study's tube is Q235; it gives clay–steel only for 65Mn
plate:
  side_mm: 250                 # study; open rim: grains leave it freely
  material: steel_65Mn
fill:
  height_mm: 50                # study: 210 mm (the tube filled level); reduced for cost
  settle_s: 0.5
  # Rained in without cohesion, JKR switched on for the lift: grains raining into the tube
  # with JKR stick where they first touch and freeze into a column at a solid fraction of ~0.3
  # that stands after the lift (docs). true: cohesion on from the start.
  cohesion: false
lift:
  speed_mmps: 8.33             # study
  distance_mm: auto            # fill top + 6 largest radii
stop:
  rest_speed_mmps: 2           # rms speed of the grains on the plate
  max_settle_s: 3
profile:
  slab_half_width_mm: auto     # 2 largest radii
  bin_mm: auto                 # half the largest radius
  fit_from: 0.2                # flank fit between 20 % and 80 % of the pile height
  fit_to: 0.8
  toe_mm: auto                 # and never below 3 largest radii (the one-grain toe layer)
measured:
  value_deg: 34.85
  source: "clay-furrow-study §1, lifted-cylinder test"
output:
  series_interval_s: 0.01
  snapshot_interval_s: 0.25
