# Bin size: the steady-region statistics against bin width and length (docs/coupling.md#bin-size),
# uphill, at particle scale 4 to keep it to minutes. The steady region (280–470 mm of tip travel)
# is the same in every case; a longer bin only moves the far end wall away.
kind: sweep
scenarios: [furrow_uphill.yaml]
variables:
  - {key: bin.width_mm, values: [120, 160, 200]}
  - {key: bin.length_mm, values: [500, 600]}
metrics: [depth_mean_mm, qualified_rate_pct, cv_pct, draft_mean_N, vertical_mean_N, particles]
set: ["bin.particle_scale=4", "output.vtk=false"]
parallel: {threads_per_job: 1}
