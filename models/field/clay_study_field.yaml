# Field measurements of the clay furrow study (Qianxi clay, 65Mn opener, seeder at 5 km/h,
# spring pre-compression 30 mm, rotary-tilled 15° slope, 3 repeats per direction), for
# comparing furrowsim's depth statistics with the field. Schema: docs/furrow-metrics.md
# ("The field file"). Replace this file (or pass another) to compare with your own data.
#
# Source: ../shared/reference/clay-furrow-study.md, section "Furrowing: field and
# co-simulation" (the study's uphill table and the downhill sentence below it; the
# statistics are its eqs. 20-22: mean depth, qualified rate, CV).
#   uphill 15°: field mean 51.58 mm, qualified rate 89.18 %, CV 5.48 %;
#               the study's own co-simulation: 50.02 mm, 97.78 %, 4.75 %.
#   downhill -15°: field CV 7.14 %, the study's simulated CV 6.31 %. For the mean depth and
#               the qualified rate the study gives only the relative errors of its simulation
#               against the field (6.89 % and 8.54 %), not the values: the field and
#               simulated values are therefore absent here, and the errors recorded as such.
# Field sampling: 4 sampling areas x 7 points per slope direction.
kind: field_measurements
study: clay furrow study (Qianxi clay, 15° slope)
target_depth_mm: 50      # the depth the qualified rate is measured against
tolerance_mm: 5          # qualified: |depth - target| <= tolerance
sampling_areas: 4
points_per_area: 7
conditions:
  - name: uphill
    slope_deg: 15
    field:
      depth_mean_mm: 51.58
      qualified_rate_pct: 89.18
      cv_pct: 5.48
    study_simulated:
      depth_mean_mm: 50.02
      qualified_rate_pct: 97.78
      cv_pct: 4.75
  - name: downhill
    slope_deg: -15
    field:
      cv_pct: 7.14
    study_simulated:
      cv_pct: 6.31
    study_relative_error_pct:
      depth_mean: 6.89
      qualified_rate: 8.54
