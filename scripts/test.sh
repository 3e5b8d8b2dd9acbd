#!/usr/bin/env bash
# Sets up, builds and runs the default test suite (everything not tagged [validation]).
#   scripts/test.sh               the default suite (CI)
#   scripts/test.sh validation    the slow validation runs only
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
scripts/build.sh
label=${1:-unit}
cd build
ctest -L "$label" --output-on-failure -j"$(nproc)" --timeout 1500
