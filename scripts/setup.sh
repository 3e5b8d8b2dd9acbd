#!/usr/bin/env bash
# Installs every Debian bookworm package furrowsim needs. Run as root. Idempotent, and fast
# when everything is already there (no apt-get update then).
#   scripts/setup.sh        what the build and the default suite need
#   scripts/setup.sh tsan   also clang and LLVM's libomp (with Archer), for the tsan preset
set -euo pipefail

PACKAGES=(
  build-essential cmake pkg-config git
  libeigen3-dev            # Eigen 3.4: small fixed-size vectors and quaternions
  libhdf5-dev              # HDF5 1.10: run output with units as attributes
  libyaml-cpp-dev          # yaml-cpp: scenario files
  libcli11-dev             # CLI11: the command line
  nlohmann-json3-dev       # nlohmann/json: JSON summaries
  catch2                   # Catch2 2.13: the test suite
  libcairo2-dev            # cairo: the PNG plots (io/png_plot.cpp)
  fonts-dejavu-core        # a sans-serif font for the PNG plots' text (cairo finds it via fontconfig)
  libdart-dev libdart-utils-urdf-dev libdart-external-ikfast-dev  # DART 6.12 (mbd/)
  libopenmpi-dev openmpi-bin  # OpenMPI: `furrowsim sweep` under mpirun (app/ only) and its test
  libboost-dev             # Boost.Math (header-only): F and t distributions of the DOE ANOVA (doe/)
  python3                  # bench/ scripts
)
if [ "${1:-}" = tsan ]; then
  # ThreadSanitizer needs an OpenMP runtime that tells it about fork, join and barriers:
  # libomp's Archer does, GCC's libgomp does not (docs/reliability.md, Sanitizers).
  PACKAGES+=(clang-14 libomp-14-dev)
fi

missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "setup: all ${#PACKAGES[@]} packages already installed"
  exit 0
fi
if [ "$(id -u)" -ne 0 ]; then
  echo "setup: missing packages (${missing[*]}); run this script as root" >&2
  exit 1
fi
echo "setup: installing ${missing[*]}"
export DEBIAN_FRONTEND=noninteractive
apt-get update -qq
apt-get install -y -qq --no-install-recommends "${missing[@]}"
