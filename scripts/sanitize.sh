#!/usr/bin/env bash
# Sets up, builds and runs one sanitizer preset's tests (CMakePresets.json); exits non-zero
# on any finding.
#   scripts/sanitize.sh asan   ASan + UBSan (GCC), the default suite (label unit)
#   scripts/sanitize.sh asan-dem   ASan + UBSan on the DEM tests only (a much shorter build)
#   scripts/sanitize.sh tsan   ThreadSanitizer (clang + libomp's Archer), the DEM tests
# Every sanitizer report of every process also goes to build-<preset>/sanitizer-reports/:
# the sweep tests' child runs write their stderr to logs the test may never show, so a
# report there would otherwise pass unseen. Any file in that folder is a finding.
# Extra arguments go to ctest (e.g. -R 'bit-identical').
set -euo pipefail
cd "$(dirname "$0")/.."
preset=${1:-asan}
shift || true
config=()
target=()
case "$preset" in
  asan) scripts/setup.sh ;;
  asan-dem)
    # Same preset and folder as asan: switching between the two rebuilds only the tests.
    scripts/setup.sh
    preset=asan
    config=(-DFURROW_TESTS_DEM_ONLY=ON)
    target=(--target furrowsim_tests)
    ;;
  tsan) scripts/setup.sh tsan ;;
  *)
    echo "usage: scripts/sanitize.sh [asan|asan-dem|tsan] [ctest arguments]" >&2
    exit 2
    ;;
esac

launcher=()
if command -v ccache >/dev/null; then launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache); fi
cmake --preset "$preset" "${launcher[@]}" "${config[@]}" >/dev/null
cmake --build --preset "$preset" -j"$(nproc)" "${target[@]}"

reports="$PWD/build-$preset/sanitizer-reports"
rm -rf "$reports"
mkdir -p "$reports"
# The test presets append these to their own options ($penv{...}).
export ASAN_OPTIONS="log_path=$reports/asan" UBSAN_OPTIONS="log_path=$reports/ubsan"
export TSAN_OPTIONS="log_path=$reports/tsan"

status=0
# 3000 s: the slowest unit test (the furrow run, 80 s in Release) takes several times
# longer instrumented, more with two tests sharing the cores.
ctest --preset "$preset" --output-on-failure -j"$(nproc)" --timeout 3000 "$@" || status=$?

found=("$reports"/*)
if [ -e "${found[0]}" ]; then
  echo "sanitize: ${#found[@]} report file(s) in $reports:" >&2
  for f in "${found[@]}"; do
    echo "==== $f" >&2
    cat "$f" >&2
  done
  status=1
fi
if [ "$status" -eq 0 ]; then
  echo "sanitize: $preset clean"
else
  echo "sanitize: $preset FAILED (status $status)" >&2
fi
exit "$status"
