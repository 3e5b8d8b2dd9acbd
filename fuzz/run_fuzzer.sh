#!/usr/bin/env bash
# One fixed-length, seeded libFuzzer run (what ctest -L fuzz and scripts/fuzz.sh run):
#   fuzz/run_fuzzer.sh <fuzzer binary> <work dir> <runs> <max seconds> <seed files...>
# The seeds are copied into a fresh <work dir>/corpus (the repository is never written);
# crash, leak, timeout and out-of-memory reproducers go to <work dir>/artifacts/. Exits
# with libFuzzer's status: non-zero on any finding.
set -euo pipefail
fuzzer=$1 work=$2 runs=$3 max_time=$4
shift 4
rm -rf "$work"
mkdir -p "$work/corpus" "$work/artifacts"
cp "$@" "$work/corpus/"
# -timeout: one input taking over 10 s is a hang; -rss_limit_mb: a 2 GB input is a bug too.
# -max_len 65536: room for the largest seed (a 26 kB binary STL) and its growth.
"$fuzzer" -runs="$runs" -seed=1 -max_total_time="$max_time" -timeout=10 -rss_limit_mb=2048 \
  -max_len=65536 -print_final_stats=1 -artifact_prefix="$work/artifacts/" "$work/corpus" \
  2>&1 | tee "$work/fuzz.log"
# The time guard ends a run early with status 0; say so, since fewer inputs were tried.
grep -q "^Done $runs runs" "$work/fuzz.log" ||
  echo "run_fuzzer: WARNING: stopped by -max_total_time=$max_time before $runs runs" >&2
