#!/usr/bin/env bash
# The test suite: set up, build, then run the unit tests and the coarse acceptance runs (the CI
# tiers of the validation cases). The full paper-resolution tier is not run here: see README.
set -euo pipefail
ROOT="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
source "$ROOT/scripts/setup.sh"
cd "$BUILD"
# ctest runs one test per core: one OpenMP thread each, so that two tests' threads never contend
# for the same core (OpenMP barriers with a descheduled thread cost 10x; README "Measured").
# (GNU nproc honours OMP_NUM_THREADS: asked after the export it said 1, and ctest ran every test
# one after another. The cores are counted without the OpenMP variables.)
JOBS="$(env -u OMP_NUM_THREADS -u OMP_THREAD_LIMIT nproc)"
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
ctest -L "unit|acceptance" --output-on-failure -j"$JOBS" --timeout 1800
