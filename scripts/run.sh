#!/usr/bin/env bash
# Installs what is missing, builds Release and runs a deck.
#   scripts/run.sh                      # the tunnel rockburst example: figure and burst summary
#   scripts/run.sh my.lua --out res -D h=0.1
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
"$root/scripts/install-deps.sh"
# OpenBLAS (pthread) would start one thread per core inside CHOLMOD; the timings and
# run times in the READMEs were measured with one BLAS thread. Set it to use more.
export OPENBLAS_NUM_THREADS="${OPENBLAS_NUM_THREADS:-1}"
dir="$("$root/scripts/build.sh" | tail -n 1)"
if [ $# -gt 0 ]; then
  deck="$1"
  shift
  exec "$dir/nmmkit" run "$deck" "$@"
fi

# No deck: the tunnel rockburst (examples/tunnel_rockburst, case a at the default size,
# 86 s on 2 cores), its figure, and the burst summary in words.
example="$root/examples/tunnel_rockburst"
out="$root/out/tunnel_rockburst"
"$dir/nmmkit" run "$example/deck.lua" --out "$out"
if /usr/bin/python3 -c "import matplotlib, vtk" 2>/dev/null; then
  MPLBACKEND=Agg /usr/bin/python3 "$example/plot.py" "$out" "$out/figure.png" > /dev/null
fi
echo
/usr/bin/python3 "$example/summary.py" "$out"
