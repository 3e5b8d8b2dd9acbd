# Blinded harness: concealed clay–steel adhesion. The truth's clay sticks to the 65Mn opener
# with a JKR surface energy of 14 J/m² (the base model has the study's 2.798 J/m²) — a wet,
# sticky clay as field engineers meet it (EDEM calibrations of sticky soils: 5–15 J/m²).
kind: synthetic_recordings
scenario: furrow_coarse.yaml
set:
  - "materials_set[1]=interactions[1].surface_energy_jm2=14"
truth: {mechanism: clay_steel_adhesion, value: 14}
conditions:
  - {name: uphill, slope_deg: 15, speed_kmh: 5, spring_precompression_mm: 30}
  - {name: downhill, slope_deg: -15, speed_kmh: 5, spring_precompression_mm: 30}
  - {name: uphill_7kmh, slope_deg: 15, speed_kmh: 7, spring_precompression_mm: 30}  # held out: another speed
repeats: 12                # twelve passes per condition, a replicated field trial (six until 2026-12-22: docs/diagnosis.md, the thirteenth look)
seed: 701                  # the first bed: downhill 701-, uphill 100701-, uphill_7kmh 200701- (each case and condition its own, diagnosis/bed_seeds.h; 601 lost a pass to the overlap check, docs/diagnosis.md); the diagnosis uses 11-, 100011-, 200011-
beds: per_condition        # each condition over ground of its own, as a field trial's passes (shared until 2026-12-25: docs/diagnosis.md, the seventeenth look)
noise:                     # white measurement noise, one sd per sample
  depth_mm: 1.0
  draft_N: 15
  vertical_N: 15
  spring_deflection_mm: 0.2
  profile_mm: 2
  seed: 12
nuisance:                  # not a candidate: a small 7 Hz speed ripple and a travel registration error
  speed_jitter_kmh: 0.15
  speed_jitter_hz: 7
  travel_offset_mm: 3
spacing_mm: 5
