#!/usr/bin/env bash
# Compare furrowsim's DEM throughput with the peers (LAMMPS, LIGGGHTS) on the "settle"
# workload of shared/peers (RESULTS.md). See docs/benchmarks.md.
#
#   bench/compare_peers.sh                    # 20k and 100k, 1 and 2 threads, 1 run each
#   REPS=3 bench/compare_peers.sh             # 3 runs per case, median reported
#   RUN_PEERS=1 bench/compare_peers.sh        # also run LAMMPS/LIGGGHTS fresh, here, now,
#                                             # and bench furrowsim on their settled bed
#
# Environment knobs:
#   NS="20000 100000"   sizes          THREADS="1 2"   furrowsim OpenMP threads (= peer ranks)
#   REPS=1              repeats (repeats outermost, so cases interleave; median reported)
#   PEER_REPS=$REPS     repeats of the fresh peer runs (RUN_PEERS=1)
#   BUILD=/tmp/build-bench   build dir (built here if furrowsim_bench is missing)
#   CACHE=/tmp          settle cache directory of furrowsim_bench (settle once per N)
#   PEERS=/work/shared/peers   peers' folder: RESULTS.md, decks, scripts (read-only is fine)
#   BED=own|peers       furrowsim's bed: its own settle, or the peers' settled_N.data (needs
#                       RUN_PEERS=1 or PEERS_DATA=DIR); default peers with RUN_PEERS=1, else own
#   PEERS_DATA=DIR      folder with the peers' settled_N.data (default: the fresh run's copy)
#   OUT=DIR             where logs and JSON lines go (default: a new /tmp/furrow-compare.*)
#   WAIT_QUIET=0        before each furrowsim run, wait up to this many seconds until the
#                       other processes use < 10 % of the CPUs (measured over 2 s)
#   CLEAN_MIN=0.97      runs whose cpu_use (CPU time / (wall x threads)) is below this were
#                       starved by other jobs: left out of the median, counted as "excluded"
#   TABLE_ONLY="F1 F2"  only print the table from these furrowsim JSON-lines files (no runs)
#   STEPS, RELAX        override the timed / untimed steps (default: the peers' 2000 and
#                       500 at 20k, 200 at 100k)
set -euo pipefail

HERE=$(cd "$(dirname "$0")" && pwd)
ROOT=$(dirname "$HERE")
NS=${NS:-"20000 100000"}
THREADS=${THREADS:-"1 2"}
REPS=${REPS:-1}
PEER_REPS=${PEER_REPS:-$REPS}
BUILD=${BUILD:-/tmp/build-bench}
BIN=${BIN:-$BUILD/bench/furrowsim_bench}
CACHE=${CACHE:-/tmp}
PEERS=${PEERS:-/work/shared/peers}
RUN_PEERS=${RUN_PEERS:-0}
OUT=${OUT:-$(mktemp -d /tmp/furrow-compare.XXXXXX)}
mkdir -p "$OUT" "$CACHE"
CLEAN_MIN=${CLEAN_MIN:-0.97}
if [ -z "${BED:-}" ]; then  # default: the peers' bed when they ran here, else our own
  if [ "$RUN_PEERS" = 1 ]; then BED=peers; else BED=own; fi
fi

if [ -n "${TABLE_ONLY:-}" ]; then RUN_PEERS=0; fi
if [ ! -x "$BIN" ] && [ -z "${TABLE_ONLY:-}" ]; then
  echo "== building furrowsim_bench in $BUILD"
  cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release >"$OUT/cmake.log"
  cmake --build "$BUILD" -j2 --target furrowsim_bench >>"$OUT/cmake.log"
fi

echo "== output in $OUT; load average at start: $(cut -d' ' -f1-3 /proc/loadavg)"

# ---- peers: run them fresh on this machine, or use the recorded RESULTS.md ------------------
PEER_TABLE="$OUT/peers_table.md"
if [ "$RUN_PEERS" = 1 ]; then
  for b in /usr/bin/lmp /usr/bin/liggghts /usr/bin/mpirun; do
    if [ ! -x "$b" ]; then
      echo "RUN_PEERS=1 but $b is missing (Debian packages lammps, liggghts, openmpi-bin)" >&2
      exit 1
    fi
  done
  # shared/ is read-only and run_peers.sh writes next to itself: run a copy.
  cp -r "$PEERS" "$OUT/peers"
  rm -rf "$OUT/peers/logs"
  echo "== running the peers fresh in $OUT/peers (NS=\"$NS\" RANKS=\"$THREADS\" REPS=$PEER_REPS)"
  echo "   load average before: $(cut -d' ' -f1-3 /proc/loadavg)"
  (cd "$OUT/peers" && NS="$NS" RANKS="$THREADS" REPS="$PEER_REPS" ./run_peers.sh) | tee "$OUT/peers.log"
  echo "   load average after: $(cut -d' ' -f1-3 /proc/loadavg)" | tee -a "$OUT/peers.log"
  python3 "$OUT/peers/parse_logs.py" "$OUT/peers/logs" >"$PEER_TABLE"
  PEERS_DATA=${PEERS_DATA:-$OUT/peers}
  PEER_SOURCE="fresh run in $OUT/peers ($(date -u +%Y-%m-%dT%H:%MZ))"
else
  cp "$PEERS/RESULTS.md" "$PEER_TABLE"
  PEER_SOURCE="$PEERS/RESULTS.md (recorded 2026-12-13, medians of 3)"
fi

# ---- furrowsim --------------------------------------------------------------------------
bed_args() { # N
  if [ "$BED" = peers ]; then
    local f=${PEERS_DATA:-$PEERS}/settled_$1.data
    if [ ! -f "$f" ]; then echo "BED=peers but $f does not exist" >&2; exit 1; fi
    echo "--lammps-data $f"
  else
    echo "--settle-cache $CACHE"
  fi
}
extra=()
[ -n "${STEPS:-}" ] && extra+=(--steps "$STEPS")
[ -n "${RELAX:-}" ] && extra+=(--relax "$RELAX")

if [ "$BED" = own ]; then
  for n in $NS; do  # the settle is untimed and cached: do it before any timed run
    echo "== furrowsim settle N=$n (cached in $CACHE after the first time)"
    "$BIN" --n "$n" --settle-cache "$CACHE" --settle-only 2>&1 | tail -2
  done
fi

# Percent of all CPUs busy over 2 s (from /proc/stat), i.e. what other jobs use right now.
cpu_busy() {
  local a b
  read -r -a a < <(grep '^cpu ' /proc/stat)
  sleep 2
  read -r -a b < <(grep '^cpu ' /proc/stat)
  local idle=$(( (b[4] + b[5]) - (a[4] + a[5]) )) total=0 i
  for i in 1 2 3 4 5 6 7 8; do total=$(( total + b[i] - a[i] )); done
  echo $(( total > 0 ? 100 * (total - idle) / total : 0 ))
}
wait_quiet() {
  local waited=0 busy
  busy=$(cpu_busy)
  while [ "$busy" -ge 10 ] && [ "$waited" -lt "${WAIT_QUIET:-0}" ]; do
    sleep 8; waited=$((waited + 10)); busy=$(cpu_busy)
  done
  echo "$busy"
}

JSONL="$OUT/furrowsim.jsonl"
: >"$JSONL"
if [ -n "${TABLE_ONLY:-}" ]; then
  # shellcheck disable=SC2086
  cat $TABLE_ONLY >"$JSONL"
  REPS=0
fi
for rep in $(seq 1 "$REPS"); do
  for n in $NS; do
    for t in $THREADS; do
      tag=furrowsim_${n}_t${t}_r${rep}
      busy=$(wait_quiet)
      echo "== $tag (CPUs busy with other jobs just before: ${busy} %)"
      # shellcheck disable=SC2046
      "$BIN" --n "$n" --threads "$t" $(bed_args "$n") "${extra[@]}" >"$OUT/$tag.log" 2>"$OUT/$tag.err"
      grep '^furrowsim ' "$OUT/$tag.log" | sed 's/^/   /'
      grep '^{' "$OUT/$tag.log" >>"$JSONL"
    done
  done
done

# ---- the table --------------------------------------------------------------------------
python3 - "$JSONL" "$PEER_TABLE" "$PEER_SOURCE" "$BED" "$CLEAN_MIN" <<'EOF'
import json, statistics, sys

jsonl, peer_table, peer_source, bed, clean_min = sys.argv[1:6]
clean_min = float(clean_min)
runs, excluded = {}, {}
for line in open(jsonl):
    d = json.loads(line)
    if d.get("bench") != "settle":
        continue
    key = (d["n"], d["threads"])
    if d.get("cpu_use", 0.0) < clean_min:  # starved by other jobs (or no cpu_use recorded)
        excluded.setdefault(key, []).append(d)
        continue
    runs.setdefault(key, []).append(d)

# Peer rows of RESULTS.md / parse_logs.py: | code | N | R x 1 | steps | runs | loop | proc | p-s/s | neighs | contacts | pair% | builds |
peers = {}
for line in open(peer_table):
    cells = [c.strip() for c in line.strip().strip("|").split("|")]
    if len(cells) < 12 or cells[0] not in ("LAMMPS", "LIGGGHTS"):
        continue
    try:
        n, ranks, steps = int(cells[1]), int(cells[2].split("x")[0]), int(cells[3])
        peers[(cells[0], n, ranks)] = {"pss": float(cells[7]), "neigh": float(cells[8]),
                                       "contacts": float(cells[9]), "builds": cells[11],
                                       "steps": steps}
    except ValueError:
        continue

def fmt(x):
    return f"{x:.3g}" if x is not None else "-"

print()
print(f"furrowsim bed: {bed};  peers: {peer_source}")
print("ratio = furrowsim particle-steps/s ÷ peer particle-steps/s at the same N and "
      "threads = MPI ranks (> 1: furrowsim faster)")
print()
print("| N | threads (peer ranks) | furrowsim p-steps/s, median [min-max] (runs, excluded) | LAMMPS | ratio | "
      "LIGGGHTS | ratio | contacts/particle fs / LAMMPS / LIGGGHTS | pairs/particle fs / LAMMPS neighs/atom "
      "| builds fs / LAMMPS | memory B/particle (solver) | max RSS MiB | cpu_use (median run) |")
print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
for (n, t) in sorted(runs):
    rs = runs[(n, t)]
    v = [r["particle_steps_per_s"] for r in rs]
    med = statistics.median(v)
    r0 = min(rs, key=lambda r: abs(r["particle_steps_per_s"] - med))
    la, li = peers.get(("LAMMPS", n, t)), peers.get(("LIGGGHTS", n, t))
    ra = f"{med / la['pss']:.2f}" if la else "-"
    ri = f"{med / li['pss']:.2f}" if li else "-"
    steps_note = "" if not la or la["steps"] == r0["timed_steps"] else f" (fs {r0['timed_steps']} steps)"
    nx = len(excluded.get((n, t), []))
    print(f"| {n} | {t} | {med:.3g} [{min(v):.3g}-{max(v):.3g}] ({len(v)}, {nx}){steps_note} | "
          f"{fmt(la['pss'] if la else None)} | {ra} | {fmt(li['pss'] if li else None)} | {ri} | "
          f"{r0['mean_contacts_per_particle']:.2f} / {la['contacts'] if la else '-'} / "
          f"{li['contacts'] if li else '-'} | {r0['neighbor_pairs_per_particle']:.2f} / "
          f"{la['neigh'] if la else '-'} | {r0['neighbor_builds']} / {la['builds'] if la else '-'} | "
          f"{r0['memory_bytes_per_particle']:.0f} | {r0['max_rss_kib'] / 1024:.0f} | "
          f"{r0.get('cpu_use', float('nan')):.2f} |")
for key in sorted(set(excluded) - set(runs)):
    print(f"| {key[0]} | {key[1]} | no clean run ({len(excluded[key])} excluded) | | | | | | | | | | |")
print()
if excluded:
    print(f"excluded (cpu_use < {clean_min}):",
          "; ".join(f"{r['n']}/t{r['threads']}: {r['particle_steps_per_s']:.3g} at cpu_use "
                    f"{r.get('cpu_use', float('nan')):.2f}" for k in sorted(excluded) for r in excluded[k]))
print("load average at the runs' start/end:",
      "; ".join(f"{r['n']}/t{r['threads']}: {r['loadavg_start']} -> {r['loadavg_end']}"
                for k in sorted(runs) for r in runs[k]))
EOF
echo "== JSON lines: $JSONL"
