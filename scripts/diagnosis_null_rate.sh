#!/usr/bin/env bash
# How often does a diagnosis name a mechanism when nothing is concealed? The harness' null
# case (scenarios/diagnosis/case_null.yaml) drawn again on COUNT independent sets of truth
# beds (seeds FIRST, FIRST+1, … one per repeat, each condition's offset by 100,000 × its rank
# among the names, diagnosis/bed_seeds.h; then FIRST+STEP, …) and noise seeds, each diagnosed
# as the harness does. Prints one line per set and the count that named something: the
# false-positive rate of the naming rule (docs/diagnosis.md#how-often-the-null-is-named).
#   COUNT=8 bash scripts/diagnosis_null_rate.sh
# CASE=adhesion draws another case the same way (is its result the case's or its beds'?); the
# count is then of the sets whose check failed (any of the harness' three criteria not met,
# as diagnose-check scores it):
#   CASE=adhesion FIRST=711 STEP=10 COUNT=2 bash scripts/diagnosis_null_rate.sh
# Environment: FURROWSIM (default build/app/furrowsim), OUT (default out/null_rate), RUNS (the
# store of diagnosis runs, default $OUT/runs: point it at a harness' store to reuse its base
# and signature runs), COUNT (default 8), FIRST (default 1001), STEP (between sets' first
# beds, default 100), CASE (default null), JOBS, BUDGET (default 363: twelve beds), DIAGNOSE_ARGS,
# REPEATS (passes per condition instead of the case file's; 16 with BUDGET=483 as in
# scripts/diagnosis_harness.sh).
# Resumable: finished truth and diagnosis runs are kept.
set -euo pipefail
cd "$(dirname "$0")/.."
FURROWSIM=${FURROWSIM:-build/app/furrowsim}
OUT=${OUT:-out/null_rate}
RUNS=${RUNS:-$OUT/runs}
COUNT=${COUNT:-8}
FIRST=${FIRST:-1001}
STEP=${STEP:-100}
CASE=${CASE:-null}
GEN=scenarios/diagnosis/case_$CASE.yaml
[ -f "$GEN" ] || { echo "no such case: $GEN" >&2; exit 2; }
# Each set uses as many beds as the case has repeats: a smaller step would share beds between sets.
FILE_REPEATS=$(sed -n 's/^repeats: *\([0-9]*\).*/\1/p' "$GEN")
: "${FILE_REPEATS:?$GEN has no repeats: line}"
[[ -z "${REPEATS:-}" || "$REPEATS" =~ ^[1-9][0-9]*$ ]] ||
  { echo "REPEATS=$REPEATS: passes per condition, a whole number from 1" >&2; exit 2; }
REPEATS=${REPEATS:-$FILE_REPEATS}
[ "$STEP" -ge "$REPEATS" ] || { echo "STEP=$STEP: the sets' first beds must be at least $REPEATS apart (the repeats per condition: REPEATS, or $GEN's)" >&2; exit 2; }
# Each condition's beds start 100,000 further (diagnosis/bed_seeds.h): the sets must end below that.
LAST=$((FIRST + STEP * (COUNT - 1) + REPEATS - 1))
[ "$LAST" -lt 100000 ] || { echo "FIRST=$FIRST STEP=$STEP COUNT=$COUNT: the last set's last bed, $LAST, must stay below 100000, where the next condition's beds begin" >&2; exit 2; }
JOBS=${JOBS:-$(nproc)}
BUDGET=${BUDGET:-363}
BASE=scenarios/diagnosis/furrow_coarse.yaml
scenario=$(realpath scenarios/diagnosis/furrow_coarse.yaml)
mkdir -p "$OUT"
failed=0
lines=""
for k in $(seq 1 "$COUNT"); do
  seed=$((FIRST + STEP * (k - 1)))
  dir=$OUT/${CASE}_$seed
  mkdir -p "$dir"
  # The case's generator with its beds, noise seed and an absolute scenario path.
  sed -e "s|^scenario: .*|scenario: $scenario|" \
    -e "s|^seed: .*|seed: $seed|" \
    -e "s|^  seed: .*|  seed: $((seed + 7))|" \
    -e "s|^repeats: *[0-9]*|repeats: $REPEATS|" \
    "$GEN" >"$dir/generator.yaml"
  echo "=== $CASE set $k: beds from $seed (truth.json lists each condition's)"
  "$FURROWSIM" synthesize "$dir/generator.yaml" --out "$dir/truth" --jobs "$JOBS"
  # shellcheck disable=SC2086
  "$FURROWSIM" diagnose --scenario "$BASE" --recordings "$dir/truth/recordings" \
    --fit-on uphill --budget "$BUDGET" --jobs "$JOBS" --out "$dir/diagnosis" --runs "$RUNS" \
    ${DIAGNOSE_ARGS:-} | tee "$dir/diagnose.txt"
  verdict=$(grep -m1 '^diagnosis: ' "$dir/diagnose.txt" | cut -c12-)
  if "$FURROWSIM" diagnose-check --truth "$dir/truth/truth.json" \
    --diagnosis "$dir/diagnosis/diagnosis.json" >"$dir/check.txt"; then
    result=$([ "$CASE" = null ] && echo "nothing named" || echo "check passed")
  else
    result=$([ "$CASE" = null ] && echo "NAMED" || echo "check FAILED")
    failed=$((failed + 1))
  fi
  lines+="beds from $seed: $result: $verdict"$'\n'
done
echo "=== the $CASE case on $COUNT independent sets of truth beds"
printf '%s' "$lines"
if [ "$CASE" = null ]; then
  echo "named a mechanism in $failed of $COUNT"
else
  echo "the check failed in $failed of $COUNT"
fi
