#!/usr/bin/env bash
# The tunnel rockburst's speed/accuracy trade: runs examples/tunnel_rockburst over
# near-field particle size, near-field ring radius, far-field cover size, time scheme
# and time step, then prints each run's cost and its error against the finest run
# (bench/tunnel_tradeoff.py) and writes the Pareto plot.
#   bash bench/tunnel_tradeoff.sh [BUILD_DIR] [OUT_DIR]       (default build/release, out/tradeoff)
#   CASE=c bash bench/tunnel_tradeoff.sh                       (another in-situ case; default a)
#   THREADS=1 LIMIT=900 bash bench/tunnel_tradeoff.sh          (one thread per run; a run's time limit in s)
#   NEWMARK=0 bash bench/tunnel_tradeoff.sh                    (without the Newmark point)
#   SWEEP=sizes EXTRA="Gf=1000" bash bench/tunnel_tradeoff.sh  (the three particle sizes in the 3 a ring, each
#                                                               run with the extra -D parameters EXTRA)
# The runs are sequential; the whole sweep takes about 10 minutes here with one thread (6 of them Newmark).
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build/release}"
out="${2:-$root/out/tradeoff}"
case_="${CASE:-a}"
deck="$root/examples/tunnel_rockburst/deck.lua"
mkdir -p "$out"
: > "$out/runs.txt"

run() {  # run <name> <-D parameters...>
  local name="$1"; shift
  local args=()
  for p in "$@" ${EXTRA:-}; do args+=(-D "$p"); done
  echo "== $name: $*" >&2
  rm -rf "${out:?}/$name"
  # A run that does not finish within LIMIT seconds (default 1200) is listed as such.
  /usr/bin/time -f "%M" -o "$out/$name.rss" timeout "${LIMIT:-1200}" "$build/nmmkit" run "$deck" --out "$out/$name" ${THREADS:+--threads "$THREADS"} \
    -D "case=$case_" "${args[@]}" > "$out/$name.log" 2>&1 || true
  echo "$name $(grep -E '^[0-9]+$' "$out/$name.rss" | tail -n 1 || echo 0) $* ${EXTRA:-}" >> "$out/runs.txt"
}

if [ "${SWEEP:-all}" = sizes ]; then
  run finest        size=fine ring=3 h=0.125
  run default       size=default
  run hp_0.1        size=small ring=3 h=0.125
  /usr/bin/python3 "$root/bench/tunnel_tradeoff.py" "$out" | tee "$out/table.md"
  exit 0
fi

# The reference first: the finest particles in the deck's ring (3 a), the finest far field.
run finest          size=fine ring=3 h=0.125
# The deck's default (particles 0.05 m, ring 3 a, covers 0.125 m), then each knob from it.
run default         size=default
# Near-field particle size.
run hp_0.1          size=small ring=3 h=0.125
# Ring radius.
run ring_2.5        size=default ring=2.5
run ring_2.0        size=default ring=2.0
# Far-field cover size.
run far_0.25        size=default h=0.25
run far_0.5         size=default h=0.5
# Time step: half the automatic one (0.9 of the critical step, 4.57e-6 s).
run dt_half         size=default dt=2.3e-6
# The cheapest: coarse particles and far field.
run small_coarse    size=small h=0.25
# Time scheme: Newmark (implicit, average acceleration) at the particle-crossing step
# (about 15 minutes alone; NEWMARK=0 leaves it out).
if [ "${NEWMARK:-1}" != 0 ]; then run newmark_small size=small h=0.25 scheme=newmark; fi

/usr/bin/python3 "$root/bench/tunnel_tradeoff.py" "$out" "$out/pareto.png" | tee "$out/table.md"
