# Blinded harness: a hard concealed compacted layer (plough pan), set past the detection limit
# the other cases' diagnoses report for it (docs/diagnosis.md, the seventh look: the pan is
# nameable from about 3-4 on these beds at scale 5). Below 15 mm (the depth the base scenario
# states, as a penetrometer would find it) the truth's clay aggregates are bonded 5 times as
# strongly as above; the base model's bed is uniform (factor 1). A hard pan under repeated
# tillage; the registry's range is 1-6 and it probes at 3, not at the truth.
kind: synthetic_recordings
scenario: furrow_coarse.yaml
set:
  - "bin.pan_strength_factor=5"
truth: {mechanism: plough_pan, value: 5}
conditions:
  - {name: uphill, slope_deg: 15, speed_kmh: 5, spring_precompression_mm: 30}
  - {name: downhill, slope_deg: -15, speed_kmh: 5, spring_precompression_mm: 30}
  - {name: uphill_7kmh, slope_deg: 15, speed_kmh: 7, spring_precompression_mm: 30}  # held out: another speed
repeats: 12                # twelve passes per condition, a replicated field trial (six until 2026-12-22: docs/diagnosis.md, the thirteenth look)
seed: 801                  # the first bed: downhill 801-, uphill 100801-, uphill_7kmh 200801- (each case and condition its own, diagnosis/bed_seeds.h); the diagnosis uses 11-, 100011-, 200011-
beds: per_condition        # each condition over ground of its own, as a field trial's passes (shared until 2026-12-25: docs/diagnosis.md, the seventeenth look)
noise:                     # white measurement noise, one sd per sample
  depth_mm: 1.0
  draft_N: 15
  vertical_N: 15
  spring_deflection_mm: 0.2
  profile_mm: 2
  seed: 13
nuisance:                  # not a candidate: a small 7 Hz speed ripple and a travel registration error
  speed_jitter_kmh: 0.15
  speed_jitter_hz: 7
  travel_offset_mm: 3
spacing_mm: 5
