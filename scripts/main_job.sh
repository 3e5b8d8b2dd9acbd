#!/usr/bin/env bash
# Sets up, builds and runs the main job: the opener cutting the clay bin uphill and
# downhill (scenarios/furrow_uphill.yaml, scenarios/furrow_downhill.yaml), then the study's
# table of simulated vs field depth statistics (models/field/clay_study_field.yaml).
# Outputs: out/furrow_uphill/, out/furrow_downhill/, out/comparison/. Prepared beds are
# cached in out/beds/ (FURROW_BED_CACHE overrides), so later runs skip the bed preparation.
# Extra arguments go to both runs, e.g. --set bin.particle_scale=2.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
start=$(date +%s)
./build/app/furrowsim run scenarios/furrow_uphill.yaml --out out/furrow_uphill "$@"
./build/app/furrowsim run scenarios/furrow_downhill.yaml --out out/furrow_downhill "$@"
./build/app/furrowsim compare out/furrow_uphill out/furrow_downhill --out out/comparison
echo "main job: $(( $(date +%s) - start )) s of wall time for both runs and the comparison"
