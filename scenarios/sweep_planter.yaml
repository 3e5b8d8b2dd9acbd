# The row unit alone (scenarios/planter.yaml, prescribed soil force) over travel speed and
# spring pre-compression, uphill and downhill: 3 × 3 × 2 = 18 cases of 6 s each, about 13 s
# wall time on 2 cores. `furrowsim sweep scenarios/sweep_planter.yaml` (docs/sweeps.md);
# results in out/sweep_planter/ (sweep.csv, sweep.json, plots/).
kind: sweep
scenarios: [planter.yaml]            # relative to this file
variables:                           # full factorial; the last one varies fastest
  - {key: towing.speed_kmh, values: [3, 5, 7]}
  # The planter scenario passes spring settings to its model file through model_set; the
  # template turns each number into that list entry (model_set[0] is the scenario's own).
  - key: model_set[1]
    name: spring.precompression_mm
    values: [20, 30, 40]
    template: "spring.precompression_mm={}"
  - {key: slope_deg, values: [15, -15]}   # uphill, downhill
set: [time.duration_s=6, time.settle_s=3, output.hdf5=false, output.csv=false]
metrics: [mean_depth_m, depth_cv, qualified_rate, mean_spring_force_n, mean_towing_force_n]
parallel: {jobs: 2, threads_per_job: 1}
