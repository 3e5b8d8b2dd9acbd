#!/usr/bin/env bash
# How often does a diagnosis name a mechanism when nothing is concealed? The harness' null
# case (scenarios/diagnosis/case_null.yaml) drawn again on COUNT independent sets of truth
# beds (seeds FIRST, FIRST+1, … FIRST+5; then FIRST+100, …) and noise seeds, each diagnosed
# as the harness does. Prints one line per set and the count that named something: the
# false-positive rate of the naming rule (docs/diagnosis.md#how-often-the-null-is-named).
#   COUNT=8 bash scripts/diagnosis_null_rate.sh
# Environment: FURROWSIM (default build/app/furrowsim), OUT (default out/null_rate), RUNS (the
# store of diagnosis runs, default $OUT/runs: point it at a harness' store to reuse its base
# and signature runs), COUNT (default 8), FIRST (default 1001), JOBS, BUDGET (default 183),
# DIAGNOSE_ARGS. Resumable: finished truth and diagnosis runs are kept.
set -euo pipefail
cd "$(dirname "$0")/.."
FURROWSIM=${FURROWSIM:-build/app/furrowsim}
OUT=${OUT:-out/null_rate}
RUNS=${RUNS:-$OUT/runs}
COUNT=${COUNT:-8}
FIRST=${FIRST:-1001}
JOBS=${JOBS:-$(nproc)}
BUDGET=${BUDGET:-183}
BASE=scenarios/diagnosis/furrow_coarse.yaml
scenario=$(realpath scenarios/diagnosis/furrow_coarse.yaml)
mkdir -p "$OUT"
named=0
lines=""
for k in $(seq 1 "$COUNT"); do
  seed=$((FIRST + 100 * (k - 1)))
  dir=$OUT/null_$seed
  mkdir -p "$dir"
  # The null case's generator with its beds, noise seed and an absolute scenario path.
  sed -e "s|^scenario: .*|scenario: $scenario|" \
    -e "s|^seed: .*|seed: $seed|" \
    -e "s|^  seed: .*|  seed: $((seed + 7))|" \
    scenarios/diagnosis/case_null.yaml >"$dir/generator.yaml"
  echo "=== null set $k: beds $seed-$((seed + 5))"
  "$FURROWSIM" synthesize "$dir/generator.yaml" --out "$dir/truth" --jobs "$JOBS"
  # shellcheck disable=SC2086
  "$FURROWSIM" diagnose --scenario "$BASE" --recordings "$dir/truth/recordings" \
    --fit-on uphill --budget "$BUDGET" --jobs "$JOBS" --out "$dir/diagnosis" --runs "$RUNS" \
    ${DIAGNOSE_ARGS:-} | tee "$dir/diagnose.txt"
  verdict=$(grep -m1 '^diagnosis: ' "$dir/diagnose.txt" | cut -c12-)
  if "$FURROWSIM" diagnose-check --truth "$dir/truth/truth.json" \
    --diagnosis "$dir/diagnosis/diagnosis.json" >"$dir/check.txt"; then
    result="nothing named"
  else
    result="NAMED"
    named=$((named + 1))
  fi
  lines+="beds $seed-$((seed + 5)): $result: $verdict"$'\n'
done
echo "=== the null on $COUNT independent sets of truth beds"
printf '%s' "$lines"
echo "named a mechanism in $named of $COUNT"
