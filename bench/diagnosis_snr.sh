#!/usr/bin/env bash
# Signal against bed noise for the diagnosis (docs/diagnosis.md#signal-and-bed-noise): at each
# particle scale, the uphill furrow of scenarios/diagnosis/furrow_coarse.yaml is run on several
# beds (seeds) for the base model and for concealed mechanisms at the harness' magnitudes. For
# each steady-state channel it prints the bed-to-bed sd of the base and, per mechanism, the
# mean effect (mechanism − base, paired by seed) in units of that sd, and the mechanism's own
# sd. One pass against one bed reaches z ≈ effect / (√2 sd); R passes against S beds
# effect / (sd √(1/R + 1/S)). The diagnosis can only name what stands above that.
#
#   bench/diagnosis_snr.sh                       scales 5 and 4, seeds 11-14, JOBS runs at once
#   SCALES="5" SEEDS="11 12 13" bench/diagnosis_snr.sh
#   OUT=DIR (default out/bench_snr), JOBS=N (default: the core count)
#   EXTRA="key=value ..." more --set overrides for every run, e.g. a longer bin and steady
#     region: EXTRA="bin.length_mm=600 travel.steady_end_mm=570" (use its own OUT)
# Resumable: a run whose summary.json exists is not rerun.
set -euo pipefail
set -f  # no globbing: the --set values hold brackets (materials_set[1]=...)
cd "$(dirname "$0")/.."
BIN=build/app/furrowsim
[ -x "$BIN" ] || scripts/build.sh
OUT=${OUT:-out/bench_snr}
JOBS=${JOBS:-$(nproc)}
SCALES=${SCALES:-"5 4"}
SEEDS=${SEEDS:-"11 12 13 14"}
EXTRA=${EXTRA:-}
BASE=scenarios/diagnosis/furrow_coarse.yaml
# name|--set arguments (the harness' case magnitudes, scenarios/diagnosis/case_*.yaml)
VARIANTS=(
  "base|"
  "rolling_0.3|materials_set[1]=interactions[0].rolling_friction=0.3"
  "adhesion_14|materials_set[1]=interactions[1].surface_energy_jm2=14"
  "pan_2.5x|bin.pan_strength_factor=2.5"
)
mkdir -p "$OUT"
jobs_file="$OUT/jobs.txt"
: >"$jobs_file"
for scale in $SCALES; do
  for seed in $SEEDS; do
    for v in "${VARIANTS[@]}"; do
      name=${v%%|*}
      sets=${v#*|}
      dir="$OUT/scale$scale/$name/seed$seed"
      [ -f "$dir/summary.json" ] && continue
      args="--set seed=$seed --set bin.particle_scale=$scale"
      for s in $sets $EXTRA; do args+=" --set $s"; done
      echo "$dir $args" >>"$jobs_file"
    done
  done
done
# Beds are cached per (scale, seed): the base runs go first so two runs never settle the same
# bed at once (a failed base run leaves its bed to its variants; rolling friction, part of the
# bed's cache key, settles its own bed from the seed). OUT must not contain spaces.
run_one() {
  local dir=$1
  shift
  mkdir -p "$dir"
  "$BIN" run "$BASE" --out "$dir" --threads 1 --quiet "$@" >"$dir.log" 2>&1 ||
    echo "FAILED: $dir (log $dir.log)" >&2
}
export -f run_one
export BIN BASE
grep '/base/' "$jobs_file" | xargs -r -P "$JOBS" -L 1 bash -c 'run_one "$@"' _ || true
grep -v '/base/' "$jobs_file" | xargs -r -P "$JOBS" -L 1 bash -c 'run_one "$@"' _ || true

python3 - "$OUT" "$SCALES" "$SEEDS" "${VARIANTS[@]%%|*}" <<'PY'
import json, os, statistics as st, sys
out, scales, seeds, variants = sys.argv[1], sys.argv[2].split(), sys.argv[3].split(), sys.argv[4:]
channels = [("depth_mean_mm", "mm"), ("draft_mean_N", "N"), ("vertical_mean_N", "N"),
            ("spring_force_mean_N", "N")]
def load(scale, v, seed):
    p = os.path.join(out, f"scale{scale}", v, f"seed{seed}", "summary.json")
    return json.load(open(p)) if os.path.exists(p) else None
for scale in scales:
    base = {s: load(scale, "base", s) for s in seeds}
    ok = [s for s in seeds if base[s]]
    if len(ok) < 2:
        print(f"scale {scale}: fewer than 2 base runs"); continue
    walls = [base[s]["wall_time_s"] for s in ok]
    print(f"\nscale {scale}: {base[ok[0]]['particles']} particles, base run "
          f"{st.mean(walls):.0f} s on 1 thread (mean of {len(ok)})")
    print("%-22s" % "channel" + "".join("%21s" % c for c, _ in channels))
    sd = {}
    row = "%-22s" % "base mean ± bed sd"
    for c, u in channels:
        vals = [base[s][c] for s in ok]
        sd[c] = st.stdev(vals)
        row += "%21s" % f"{st.mean(vals):.1f}±{sd[c]:.1f}"
    print(row)
    for v in variants[1:]:
        row = "%-22s" % (v + " Δ/sd")
        for c, _ in channels:
            d = [load(scale, v, s)[c] - base[s][c] for s in ok if load(scale, v, s)]
            row += "%21s" % (f"{st.mean(d) / sd[c]:+.2f} (n={len(d)})" if d and sd[c] > 0 else "-")
        print(row)
        row = "%-22s" % ("  its own sd / base sd")
        for c, _ in channels:
            vals = [load(scale, v, s)[c] for s in ok if load(scale, v, s)]
            row += "%21s" % (f"{st.stdev(vals) / sd[c]:.2f}" if len(vals) > 1 and sd[c] > 0 else "-")
        print(row)
PY
