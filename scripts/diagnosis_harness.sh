#!/usr/bin/env bash
# The blinded diagnosis harness (docs/diagnosis.md#the-blinded-harness): for each case,
# synthesize recordings from its concealed truth (a separate process, its own beds), diagnose
# them from the base scenario alone, and score the diagnosis against the truth.
#   bash scripts/diagnosis_harness.sh                 # every case in scenarios/diagnosis/
#   bash scripts/diagnosis_harness.sh null adhesion   # some of them
# Environment: FURROWSIM (the binary, default build/app/furrowsim), OUT (default out/harness),
# JOBS (runs at once, default: the core count), BUDGET (runs per diagnosis, default 363: twelve
# beds and three fit levels with the cases' three conditions, 183 for six until 2026-12-22;
# docs/diagnosis.md#budget-and-cost),
# REPEATS (passes per condition instead of each case file's 12: the case files are copied to
# $OUT/cases/ with that count; 16 with BUDGET=483 is the fourteenth look's sixteen passes and
# sixteen beds), DIAGNOSE_ARGS (extra diagnose options). Every case's runs go to one store, $OUT/runs, so the
# base and signature runs are made once for all cases.
# Every step is resumable: rerun the script after an interruption and finished runs are kept.
set -euo pipefail
cd "$(dirname "$0")/.."
FURROWSIM=${FURROWSIM:-build/app/furrowsim}
OUT=${OUT:-out/harness}
JOBS=${JOBS:-$(nproc)}
BUDGET=${BUDGET:-363}
BASE=scenarios/diagnosis/furrow_coarse.yaml
[[ -z "${REPEATS:-}" || "$REPEATS" =~ ^[1-9][0-9]*$ ]] ||
  { echo "REPEATS=$REPEATS: passes per condition, a whole number from 1" >&2; exit 2; }
cases=("$@")
if [ ${#cases[@]} -eq 0 ]; then
  for f in scenarios/diagnosis/case_*.yaml; do
    c=$(basename "$f" .yaml)
    cases+=("${c#case_}")
  done
fi
status=0
summary=""
for c in "${cases[@]}"; do
  gen=scenarios/diagnosis/case_$c.yaml
  [ -f "$gen" ] || { echo "no such case: $gen" >&2; exit 2; }
  if [ -n "${REPEATS:-}" ]; then
    # A copy with REPEATS passes; its base scenario's path made absolute, so that it resolves
    # from $OUT/cases/ to the same file (and the truth runs it shares keep their identity).
    mkdir -p "$OUT/cases"
    copy=$OUT/cases/case_$c.yaml
    sed -e "s#^scenario: furrow_coarse.yaml#scenario: $(realpath scenarios/diagnosis/furrow_coarse.yaml)#" \
      -e "s/^repeats: *[0-9]*/repeats: $REPEATS/" "$gen" > "$copy"
    grep -q "^repeats: $REPEATS\b" "$copy" && grep -q "^scenario: /" "$copy" ||
      { echo "$gen: no 'repeats:' or 'scenario: furrow_coarse.yaml' line to set REPEATS=$REPEATS in" >&2; exit 2; }
    gen=$copy
  fi
  echo "=== case $c"
  start=$(date +%s)
  "$FURROWSIM" synthesize "$gen" --out "$OUT/$c/truth" --jobs "$JOBS"
  # The diagnosis sees the recordings and the base scenario, nothing else.
  # shellcheck disable=SC2086
  "$FURROWSIM" diagnose --scenario "$BASE" --recordings "$OUT/$c/truth/recordings" \
    --fit-on uphill --budget "$BUDGET" --jobs "$JOBS" --out "$OUT/$c/diagnosis" --runs "$OUT/runs" ${DIAGNOSE_ARGS:-}
  if "$FURROWSIM" diagnose-check --truth "$OUT/$c/truth/truth.json" \
    --diagnosis "$OUT/$c/diagnosis/diagnosis.json" | tee "$OUT/$c/check.txt"; then
    result=passed
  else
    result=FAILED
    status=1
  fi
  summary+="$c: $result ($(( $(date +%s) - start )) s)"$'\n'
done
echo "=== harness"
printf "%s" "$summary"
exit $status
