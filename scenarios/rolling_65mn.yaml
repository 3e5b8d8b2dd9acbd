# Rolling on 65Mn (study §3): a clay ball R = 5 mm released at rest at the top of a 65Mn
# incline (200 mm long, top H = 29 mm) runs onto a flat 65Mn plate; the horizontal distance
# it rolls on the flat is the result (summary.json: rolling_distance_mm).
#   build/app/furrowsim run scenarios/rolling_65mn.yaml --out out/rolling_65mn
# Procedure, choices and results: docs/calibration-lab.md (rolling); keys:
# docs/scenario-schema.md ("kind: rolling").
kind: rolling
materials: clay_study          # the study's clay and clay–65Mn parameters (Tables 7, 10)
# The study's clay modulus, E = 1e9 Pa (G = E/(2(1 + 0.4))), not the set's reduced 1e7 Pa:
# one ball costs nothing, and the kink loss depends on it (docs/calibration-lab.md (rolling)).
# A calibration's --set materials_set=[...] replaces this list: repeat this entry in it.
materials_set: ["materials.clay.shear_modulus_pa=3.5714e8"]
particles:
  material: clay
contact:
  rolling_model: standard      # EDEM's constant-torque model, as the study used
  # Our JKR law limits friction and rolling by the repulsive part of the normal force, which
  # for a lone ball is ~60x its weight: the ball does not roll at all. The study's data
  # (distances 130–450 mm, γ hardly matters) imply the net normal force (docs).
  jkr_friction_load: net
ball:
  radius_mm: 5
  release_from_top_mm: 0
rig:
  incline_length_mm: 200
  top_height_mm: 29
  flat_length_mm: 700          # assumed: the study's runs roll up to 449 mm (μr 0.04)
  width_mm: 100
  material: steel_65Mn
stop:
  rest_speed_mmps: 1
  rest_hold_s: 0.1
  max_duration_s: 30
measured:
  value_mm: 197.97
  sd_mm: 9.23
  source: "clay-furrow-study §3, physical rolling test on 65Mn"
output:
  series_interval_s: 0.002
  snapshot_interval_s: 0.05
