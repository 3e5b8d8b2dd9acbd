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
# DIAGNOSE_ARGS (extra diagnose options). Every case's runs go to one store, $OUT/runs, so the
# base and signature runs are made once for all cases.
# Every step is resumable: rerun the script after an interruption and finished runs are kept.
set -euo pipefail
cd "$(dirname "$0")/.."
FURROWSIM=${FURROWSIM:-build/app/furrowsim}
OUT=${OUT:-out/harness}
JOBS=${JOBS:-$(nproc)}
BUDGET=${BUDGET:-363}
BASE=scenarios/diagnosis/furrow_coarse.yaml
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
