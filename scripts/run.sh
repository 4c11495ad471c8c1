#!/usr/bin/env bash
# Installs what is missing, builds Release and runs a deck.
#   scripts/run.sh                      # the Kirsch example
#   scripts/run.sh my.lua --out res -D h=0.1
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
# OpenBLAS (pthread) would start one thread per core inside CHOLMOD; the timings and
# run times in the READMEs were measured with one BLAS thread. Set it to use more.
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
dir="$("$root/scripts/build.sh" | tail -n 1)"
deck="${1:-$root/examples/kirsch/deck.lua}"
[ $# -gt 0 ] && shift
exec "$dir/nmmkit" run "$deck" "$@"
