#!/usr/bin/env bash
# Times each virtual calibration-lab test at its default resolution (issue 5: "each virtual
# test at default resolution finishes in a few minutes on 2 cores"), and prints its result
# next to the study's measurement. Results: docs/benchmarks.md#calibration-lab.
#
#   bench/lab_tests.sh                  every lab scenario, 2 threads, once
#   THREADS=1 bench/lab_tests.sh        one thread
#   ONLY="repose_cylinder" bench/lab_tests.sh
#   OUT=DIR                             where the runs go (default out/bench_lab)
set -euo pipefail
cd "$(dirname "$0")/.."
THREADS=${THREADS:-2}
OUT=${OUT:-out/bench_lab}
ONLY=${ONLY:-"repose_cylinder rolling_65mn cone_penetrometer direct_shear"}
BIN=build/app/furrowsim
[ -x "$BIN" ] || scripts/build.sh
mkdir -p "$OUT"
printf '%-20s %8s %8s %10s %-26s %12s %10s %8s\n' scenario threads wall_s particles result value measured rel_err
for s in $ONLY; do
  start=$(date +%s.%N)
  "$BIN" run "scenarios/$s.yaml" --out "$OUT/$s" --threads "$THREADS" --quiet >"$OUT/$s.log" 2>&1 ||
    { echo "$s: FAILED (log $OUT/$s.log)"; continue; }
  end=$(date +%s.%N)
  python3 - "$OUT/$s/summary.json" "$s" "$THREADS" "$start" "$end" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
keys = ["angle_of_repose_deg", "rolling_distance_mm", "cone_pressure_kPa", "peak_shear_stress_kPa"]
key = next((k for k in keys if k in j), "?")
m = j.get("measured") or {}
rel = j.get("relative_error")
v = j.get(key)
print("%-20s %8s %8.1f %10s %-26s %12s %10s %8s" % (
    sys.argv[2], sys.argv[3], float(sys.argv[5]) - float(sys.argv[4]), j.get("particles", "?"), key,
    "null" if v is None else "%.4g" % v, m.get("value", "-"),
    "-" if rel is None else "%+.1f%%" % (100 * rel)))
PY
done
