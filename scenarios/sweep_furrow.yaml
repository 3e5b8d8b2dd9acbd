# Issue 7's sweep: the furrow co-simulation over travel speed × spring pre-compression,
# uphill and downhill (3 × 3 × 2 = 18 cases, some 5 min each at the scenarios' particle
# scale 3 on one core: about 45 min on this 2-core machine once both beds are cached; the
# `set:` line below trades resolution for speed). Slurm: docs/sweeps.md
# (`#SBATCH --array=0-17`, then `--merge`); MPI: `mpirun -n K furrowsim sweep ...`.
kind: sweep
scenarios: [furrow_uphill.yaml, furrow_downhill.yaml]   # a factor of its own ("scenario")
variables:
  - {key: towing.speed_kmh, values: [3, 5, 7]}
  - {key: planter.spring_precompression_mm, values: [20, 30, 40]}
metrics: [depth_mean_mm, qualified_rate_pct, cv_pct, draft_mean_N, vertical_mean_N,
          furrow_width_mm, ridge_height_mm]
parallel: {threads_per_job: 1}      # jobs: the core count
# set: ["bin.particle_scale=5"]     # a coarse first look: seconds per case
