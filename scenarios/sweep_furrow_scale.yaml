# Convergence of the furrow statistics with particle scale (docs/coupling.md#convergence):
# radii = the study's 5/3/1 mm × bin.particle_scale, uphill and downhill.
# The same 500 x 160 x 100 mm bin at every scale. Cost grows as
# scale^-4 (count ∝ scale^-3, DEM step ∝ scale): scale 2 and 1 are for bigger machines.
kind: sweep
scenarios: [furrow_uphill.yaml, furrow_downhill.yaml]
variables:
  - {key: bin.particle_scale, values: [5, 4, 3]}
metrics: [depth_mean_mm, qualified_rate_pct, cv_pct, draft_mean_N, vertical_mean_N,
          furrow_width_mm, ridge_height_mm, particles, wall_time_s]
set: ["output.vtk=false", "bin.depth_mm=100"]   # 4 radii of the coarsest scale
parallel: {threads_per_job: 1}
