#!/usr/bin/env bash
# The cost of cohesion: particle-steps/s of the settle workload's bed (the peers' bed, at rest)
# with the base Hertz–Mindlin contact, + JKR, + the study's bonds, and both; each variant run
# REPEAT times, interleaved, best kept (the machine's noise is one-sided). docs/benchmarks.md.
#   bench/cohesion_bench.sh [N] [THREADS] [REPEAT]        (defaults 20000 1 3)
# Needs a release build (scripts/build.sh); the settled bed is cached in /tmp.
set -euo pipefail
cd "$(dirname "$0")/.."
n=${1:-20000}
threads=${2:-1}
repeat=${3:-3}
bench=build/bench/furrowsim_bench
variants=("base:" "jkr:--cohesion jkr" "bonds:--bonds" "jkr+bonds:--cohesion jkr --bonds")
out=$(mktemp)
for ((r = 0; r < repeat; ++r)); do
  for v in "${variants[@]}"; do
    name=${v%%:*}
    args=${v#*:}
    # shellcheck disable=SC2086
    line=$(OMP_NUM_THREADS=$threads $bench --n "$n" --threads "$threads" --steps 1000 \
      --relax 200 $args 2>/dev/null | grep '^{"bench":"settle"')
    echo "$name $line" >>"$out"
  done
done
/usr/bin/python3 - "$out" <<'EOF'
import json, sys
best, bonds = {}, {}
for line in open(sys.argv[1]):
    name, js = line.split(" ", 1)
    j = json.loads(js)
    best[name] = max(best.get(name, 0.0), j["particle_steps_per_s"])
    bonds[name] = j["bonds"]
    n, threads = j["n"], j["threads"]
base = best["base"]
print(f"N={n} threads={threads}: best particle-steps/s over the repeats")
print(f"{'variant':<10} {'p-steps/s':>12} {'x base':>7} {'bonds':>7}")
for name in ["base", "jkr", "bonds", "jkr+bonds"]:
    print(f"{name:<10} {best[name]:12.4g} {base / best[name]:7.2f} {bonds[name]:7d}")
EOF
rm -f "$out"
