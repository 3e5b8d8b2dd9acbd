# Blinded harness: a small concealed surface undulation, 4 mm (crest to trough) at a 150 mm
# wavelength, about twice its detection limit (1.89 and 2.11 mm in the 20 mm and null cases'
# reports): a seedbed rolled flatter after the harrow. The 20 mm case's conditions, on beds
# and measurement noise of its own (docs/diagnosis.md, the twentieth and twenty-first looks).
kind: synthetic_recordings
scenario: furrow_coarse.yaml
set:
  - bin.undulation_amplitude_mm=4
  - bin.undulation_wavelength_mm=150
truth: {mechanism: surface_undulation, value: 4}
conditions:
  - {name: uphill, slope_deg: 15, speed_kmh: 5, spring_precompression_mm: 30}
  - {name: downhill, slope_deg: -15, speed_kmh: 5, spring_precompression_mm: 30}
  - {name: uphill_7kmh, slope_deg: 15, speed_kmh: 7, spring_precompression_mm: 30}  # held out: another speed
repeats: 12                # twelve passes per condition, a replicated field trial (measured with REPEATS=16)
seed: 451                  # the first bed: downhill 451-, uphill 100451-, uphill_7kmh 200451- (each case and condition its own, diagnosis/bed_seeds.h); the diagnosis uses 11-, 100011-, 200011-
beds: per_condition        # each condition over ground of its own, as a field trial's passes
noise:                     # white measurement noise, one sd per sample
  depth_mm: 1.0
  draft_N: 15
  vertical_N: 15
  spring_deflection_mm: 0.2
  profile_mm: 2
  seed: 41
nuisance:                  # not a candidate: a small 7 Hz speed ripple and a travel registration error
  speed_jitter_kmh: 0.15
  speed_jitter_hz: 7
  travel_offset_mm: 3
spacing_mm: 5
