# Blinded harness: concealed friction in the depth-control linkage: 60 N·m of Coulomb
# friction at the lower link's frame pin (bushings packed with dried clay, a bent link: about
# a fifth of the spring's torque about the pin). At 25 N·m the harness found it within noise.
kind: synthetic_recordings
scenario: furrow_coarse.yaml
set:
  - planter.linkage_friction_nm=60
truth: {mechanism: linkage_friction, value: 60}
conditions:
  - {name: uphill, slope_deg: 15, speed_kmh: 5, spring_precompression_mm: 30}
  - {name: downhill, slope_deg: -15, speed_kmh: 5, spring_precompression_mm: 30}
  # Held out: the spring at half its pre-compression, where the friction shows as it does on
  # the fitted uphill (uphill at 7 km/h until 2026-12-25: no held-out channel reached 3σ there,
  # docs/diagnosis.md, the seventeenth and eighteenth looks).
  - {name: uphill_15mm, slope_deg: 15, speed_kmh: 5, spring_precompression_mm: 15}
repeats: 12                # twelve passes per condition, a replicated field trial (six until 2026-12-22: docs/diagnosis.md, the thirteenth look)
seed: 501                  # the first bed: downhill 501-, uphill 100501-, uphill_15mm 200501- (each case and condition its own, diagnosis/bed_seeds.h); the diagnosis uses 11-, 100011-, 200011-
beds: per_condition        # each condition over ground of its own, as a field trial's passes (shared until 2026-12-25: docs/diagnosis.md, the seventeenth look)
noise:                     # white measurement noise, one sd per sample
  depth_mm: 1.0
  draft_N: 15
  vertical_N: 15
  spring_deflection_mm: 0.2
  profile_mm: 2
  seed: 11
nuisance:                  # not a candidate: a small 7 Hz speed ripple and a travel registration error
  speed_jitter_kmh: 0.15
  speed_jitter_hz: 7
  travel_offset_mm: 3
spacing_mm: 5
