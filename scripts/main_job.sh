#!/usr/bin/env bash
# Sets up, builds and runs the main job. For now: the default settle scenario
# (scenarios/settle.yaml), printing its summary; outputs go to out/settle/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
./build/app/furrowsim run scenarios/settle.yaml --out out/settle "$@"
