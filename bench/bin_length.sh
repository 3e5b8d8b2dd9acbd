#!/usr/bin/env bash
# Does the soil bin's length change the furrow run (docs/diagnosis.md, the eighth look)? The
# same steady region is run in bins of each length in LENGTHS, on the beds SEEDS for the base
# model and VARIANT_SEEDS for each variant in VARIANTS (pan: the plough pan at 3; bond: bond
# strength × 2.5; adhesion: clay–steel surface energy 8.9 J/m²; adhesion14: 14 J/m² — the
# harness' probes, and the adhesion case's truth), then scripts/end_wall_study.py prints per
# length the base's steady draft and depth and the end wall's share of the draft, and per
# variant its paired effect on the window features (mean / t over the beds). The variants'
# values are the registry's probes as of today (diagnosis/mechanism.cpp), written out here: a
# changed probe must be changed here too.
#
#   bench/bin_length.sh                     furrow_coarse.yaml, 400 and 600 mm: 40 runs, about
#                                           8 min on 2 cores
#   SCENARIO=scenarios/furrow_uphill.yaml LENGTHS="500 800" SEEDS="1 2 3 4" VARIANTS= \
#     STEADY_MM=280:470 OUT=out/bench_bin_length_main bench/bin_length.sh
#                                           the main job, base only (~12 min)
#   LENGTHS=400 VARIANTS="adhesion adhesion14" WALLS=steel_65Mn OUT=out/bench_walls_opener \
#     bench/bin_length.sh       the bin's walls of the opener's material (the ninth look)
#   OUT=DIR (default out/bench_bin_length), JOBS=N (default: the core count), WALLS=MATERIAL
#   (bin.walls_material; default the scenario's)
# STEADY_MM=A:B: the scenario's steady region for the tables (default furrow_coarse.yaml's,
# 250:370). Resumable: a run whose summary.json exists is not rerun; a run the overlap check
# stops is reported, left out of the tables, and tried again on the next call.
set -euo pipefail
set -f  # no globbing: the --set values hold brackets (materials_set[1]=...)
cd "$(dirname "$0")/.."
BIN=build/app/furrowsim
[ -x "$BIN" ] || scripts/build.sh
SCENARIO=${SCENARIO:-scenarios/diagnosis/furrow_coarse.yaml}
OUT=${OUT:-out/bench_bin_length}
JOBS=${JOBS:-$(nproc)}
LENGTHS=${LENGTHS:-"400 600"}
SEEDS=${SEEDS:-"11 12 13 14 15 16 17 18"}
VARIANT_SEEDS=${VARIANT_SEEDS:-"12 13 14 15 16 17"}
VARIANTS=${VARIANTS-"pan bond"}
WALLS=${WALLS:-}
mkdir -p "$OUT"
# The run folders do not name the walls: one OUT holds one WALLS setting, or resuming would
# reuse the other's runs.
walls_file=$OUT/walls.txt
if [ -f "$walls_file" ] && [ "$(cat "$walls_file")" != "${WALLS:-scenario}" ]; then
  echo "$OUT holds runs with WALLS=$(cat "$walls_file"), not ${WALLS:-scenario}:" \
    "use another OUT" >&2
  exit 2
fi
echo "${WALLS:-scenario}" >"$walls_file"
jobs_file=$OUT/jobs.txt
: >"$jobs_file"
for L in $LENGTHS; do
  for s in $SEEDS; do echo "base $L $s" >>"$jobs_file"; done
  for v in $VARIANTS; do
    for s in $VARIANT_SEEDS; do echo "$v $L $s" >>"$jobs_file"; done
  done
done
run_one() {
  local v=$1 L=$2 s=$3 dir=$OUT/${1}_L${2}_s${3}
  [ -f "$dir/summary.json" ] && return 0
  local extra=()
  [ -n "$WALLS" ] && extra+=(--set "bin.walls_material=$WALLS")
  case $v in
    base) ;;
    pan) extra+=(--set bin.pan_strength_factor=3) ;;
    bond) extra+=(--set "materials_set[1]=interactions[0].bond.normal_strength_pa=6875000"
      --set "materials_set[2]=interactions[0].bond.shear_strength_pa=57700") ;;
    # interactions[1]: [clay, steel_65Mn], the opener's pair (and the walls' when WALLS says so)
    adhesion) extra+=(--set "materials_set[1]=interactions[1].surface_energy_jm2=8.899") ;;
    adhesion14) extra+=(--set "materials_set[1]=interactions[1].surface_energy_jm2=14") ;;
    *) echo "unknown variant $v" >&2; return 2 ;;
  esac
  if ! "$BIN" run "$SCENARIO" --quiet --threads 1 --out "$dir" --set "seed=$s" \
    --set "bin.length_mm=$L" --set output.vtk=false --set output.hdf5=false \
    --set output.plots=false "${extra[@]}" >"$dir.log" 2>&1; then
    echo "$v, $L mm, bed $s: stopped ($(tail -2 "$dir.log" | head -1 | cut -c1-120))"
  fi
}
export -f run_one
export BIN SCENARIO OUT WALLS
# shellcheck disable=SC2016  # $0… are run_one's arguments, expanded by the child bash
xargs -P "$JOBS" -L 1 bash -c 'run_one "$0" "$1" "$2"' <"$jobs_file"
python3 scripts/end_wall_study.py bins "$OUT"
