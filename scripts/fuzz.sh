#!/usr/bin/env bash
# Builds the libFuzzer targets (preset `fuzz`: clang-14, ASan + UBSan, fuzz/ only) and runs
# each for a fixed, seeded number of inputs (ctest -L fuzz; fuzz/run_fuzzer.sh does one
# run). Exits non-zero on any crash, sanitizer report, hang (> 10 s on one input), leak or
# uncaught exception other than the reader's own error type. docs/reliability.md.
#   scripts/fuzz.sh              FURROW_FUZZ_RUNS inputs per target (default: CMake cache)
#   FUZZ_RUNS=200000 scripts/fuzz.sh   a longer run
# Reproducers of findings: build-fuzz/fuzz_runs/<target>/artifacts/; replay one with
#   build-fuzz/fuzz/fuzz_<target> <file>
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup.sh
# The fuzz build's own packages: clang-14 and its sanitizer/libFuzzer runtimes (Debian).
FUZZ_PACKAGES=(clang-14 libclang-rt-14-dev libomp-14-dev)
missing=()
for p in "${FUZZ_PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "fuzz: missing packages (${missing[*]}); run this script as root" >&2
    exit 1
  fi
  echo "fuzz: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
cache_args=()
if [ -n "${FUZZ_RUNS:-}" ]; then cache_args+=("-DFURROW_FUZZ_RUNS=$FUZZ_RUNS"); fi
if command -v ccache >/dev/null; then cache_args+=("-DCMAKE_CXX_COMPILER_LAUNCHER=ccache"); fi
cmake --preset fuzz "${cache_args[@]}" >/dev/null
cmake --build --preset fuzz -j"$(nproc)"
ctest --preset fuzz
