#!/usr/bin/env bash
# Installs what is missing, builds (Release unless NMMKIT_BUILD_TYPE says otherwise)
# and runs every test with ctest. Extra arguments go to ctest (e.g. -R deck).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
# OpenBLAS (pthread) would start one thread per core inside CHOLMOD; the timings and the
# tests were measured with one BLAS thread, and ctest -j already fills the cores.
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
# The same for the OpenMP step loops: ctest -j runs one test per core, and two threads
# per test on a full machine wait at every loop's barrier for a core (a 2080-element bar
# stepped 15 times slower on two threads than on one next to a busy process). The tests
# that compare thread counts set theirs (set_threads).
export OMP_NUM_THREADS="${OMP_NUM_THREADS:-1}"
dir="$("$root/scripts/build.sh" | tail -n 1)"
cd "$dir"
ctest --output-on-failure --timeout 900 -j "${NMMKIT_JOBS:-$(nproc)}" "$@"
