#!/usr/bin/env bash
# Installs the Debian 12 packages the suite needs (only those missing), then configures and builds
# in Release. Sourced by run_validation.sh and run_tests.sh; safe to run again (a no-op when all is there).
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
BUILD="${MPSFEM_BUILD_DIR:-$ROOT/build/release}"

PACKAGES=(build-essential cmake git libeigen3-dev libsuitesparse-dev libhdf5-dev libgmsh-dev libhypre-dev
          libtomlplusplus-dev libcli11-dev libgtest-dev python3-numpy python3-matplotlib python3-h5py
          paraview python3-paraview)  # pvpython: the io test that opens results.xdmf in ParaView (~1 min to install)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "== installing: ${missing[*]}"
  SUDO=""
  [ "$(id -u)" -eq 0 ] || SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

echo "== configuring and building in $BUILD"
mkdir -p "$BUILD"
# /usr/bin/python3 is the interpreter that sees Debian's numpy/matplotlib; `python3` on PATH may not.
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=Release -DMPSFEM_PYTHON=/usr/bin/python3 > "$BUILD/configure.log" 2>&1 \
  || { cat "$BUILD/configure.log"; exit 1; }
cmake --build "$BUILD" -j"$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)" 2>&1 | grep -E "error|warning: unused|Linking CXX executable" || true
test -x "$BUILD/app/mpsfem" || { echo "build failed"; cmake --build "$BUILD" -j1 2>&1 | tail -40; exit 1; }

# Public reference curves live outside the repository (../shared/reference_data); CI passes the path.
if [ -z "${MPSFEM_REFERENCE_DIR:-}" ] && [ -d "$ROOT/../shared/reference_data" ]; then
  export MPSFEM_REFERENCE_DIR="$(cd "$ROOT/../shared/reference_data" && pwd)"
fi
echo "== reference data: ${MPSFEM_REFERENCE_DIR:-<none: validation gates that need public curves will fail>}"
