#!/usr/bin/env bash
# zone.adaptive against the zone drawn in advance (issue "model only what the scene
# requires"): each pair runs the same deck with -D adaptive=0 (the PNMM zone drawn) and
# -D adaptive=1 (the same range left to a zone.adaptive), one after the other on one
# thread, and bench/adaptive_compare.py prints their measures side by side with the
# wall-time ratio (ratios only: both runs of a pair see the same machine).
#   bash bench/adaptive_compare.sh [BUILD_DIR] [OUT_DIR]    (default build/release, out/adaptive)
#   PAIRS="disc_peak" bash bench/adaptive_compare.sh         (some pairs only)
# Pairs: disc_break (examples/brazilian_disc to the peak load, 1.46 ms, the first links
# broken at 1.315 ms), disc_peak (to 1.5 ms, just past the peak load), disc (to its end,
# 1.76 ms, the disc shattered), bar_break (examples/spalling_bar, explicit, to 0.245 ms,
# just past its first broken link at 0.2417 ms), bar (to its end), tunnel_a
# (examples/tunnel_rockburst case a, the default size). About 15 minutes here.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="${1:-$root/build/release}"
out="${2:-$root/out/adaptive}"
mkdir -p "$out"

pair() {  # pair <name> <deck> <-D parameters...>
  local name="$1" deck="$2"; shift 2
  local args=()
  for p in "$@"; do args+=(-D "$p"); done
  for a in 0 1; do
    echo "== $name adaptive=$a: $*" >&2
    rm -rf "${out:?}/${name}_$a"
    OMP_NUM_THREADS=1 "$build/nmmkit" run "$deck" --threads 1 --out "$out/${name}_$a" -D "adaptive=$a" "${args[@]}" \
      > "$out/${name}_$a.log" 2>&1
  done
}

for p in ${PAIRS:-disc_break disc_peak disc bar_break bar tunnel_a}; do
  case "$p" in
    disc_break) pair disc_break "$root/examples/brazilian_disc/deck.lua" scheme=explicit every=100000 time=1.46e-3 ;;
    bar_break) pair bar_break "$root/examples/spalling_bar/deck.lua" scheme=explicit every=100000 time=2.45e-4 ;;
    disc_peak) pair disc_peak "$root/examples/brazilian_disc/deck.lua" scheme=explicit every=100000 time=1.5e-3 ;;
    disc) pair disc "$root/examples/brazilian_disc/deck.lua" scheme=explicit every=100000 ;;
    bar) pair bar "$root/examples/spalling_bar/deck.lua" scheme=explicit every=100000 ;;
    tunnel_a) pair tunnel_a "$root/examples/tunnel_rockburst/deck.lua" case=a ;;
    *) echo "unknown pair $p" >&2; exit 2 ;;
  esac
done
/usr/bin/python3 "$root/bench/adaptive_compare.py" "$out" | tee "$out/table.md"
