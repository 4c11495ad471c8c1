#!/usr/bin/env bash
# bench/scheme_table.sh [nmmkit]: explicit against Newmark wall time for every PNMM example,
# both measured in this run on this machine (compare the ratios, not the times across
# runs). Each example runs as its deck is (Newmark with gamma = 0.6, beta = 0.3025) and
# with -D scheme=explicit (the library's explicit defaults, dt the deck's output grid),
# and prints one result per run so the two can be checked against each other:
#   brazilian_disc  peak bottom wall force / (pi D t st / 2)
#   spalling_bar    first broken links' distance from the free end against delta (%)
#   sliding_block   slide at 1 s against 1/2 g (sin theta - cos theta tan phi) t^2 (%)
# The full Brazilian disc makes this take about 7 minutes here.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
nmmkit=${1:-$root/build/release/nmmkit}
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT

result() {  # case out_dir -> one number
  case $1 in
    brazilian_disc)
      /usr/bin/python3 -c "
import csv, math
rows = list(csv.DictReader(open('$2/history.csv')))
print('%.3f' % (max(abs(float(r['F_bottom'])) for r in rows) / (math.pi * 0.1 * 1.0 * 10e6 / 2)))" ;;
    spalling_bar)
      /usr/bin/python3 "$root/tests/examples/check_spall.py" "$2" 1 | sed -n 's/.*first broken links:.*(\(.*\) %).*/\1/p' ;;
    sliding_block)
      /usr/bin/python3 -c "
import csv, math
rows = list(csv.DictReader(open('$2/history.csv')))
t, th, ph = float(rows[-1]['time']), math.radians(30), math.radians(20)
exact = 0.5 * 9.81 * (math.sin(th) - math.cos(th) * math.tan(ph)) * t * t
print('%+.2f' % (100 * (float(rows[-1]['ux']) / exact - 1)))" ;;
  esac
}

printf '%-16s %12s %12s %10s %14s %14s\n' example newmark_s explicit_s ratio newmark_result explicit_result
for case in brazilian_disc spalling_bar sliding_block; do
  deck=$root/examples/$case/deck.lua
  extra=()
  [ "$case" = spalling_bar ] && extra=(-D every=1000)   # the frames check_spall.py reads
  [ "$case" = brazilian_disc ] && extra=(-D every=100000)
  declare -A wall res
  for scheme in newmark explicit; do
    args=("${extra[@]}")
    [ "$scheme" = explicit ] && args+=(-D scheme=explicit)
    dir=$out/$case-$scheme
    start=$(date +%s%N)
    "$nmmkit" run "$deck" "${args[@]}" --out "$dir" > "$dir.log" 2>&1 || { echo "$case $scheme failed: $(tail -2 "$dir.log")"; exit 1; }
    wall[$scheme]=$(awk -v a="$start" -v b="$(date +%s%N)" 'BEGIN { printf "%.3f", (b - a) / 1e9 }')
    res[$scheme]=$(result "$case" "$dir")
  done
  printf '%-16s %12.1f %12.1f %10.2f %14s %14s\n' "$case" "${wall[newmark]}" "${wall[explicit]}" \
    "$(awk -v a="${wall[explicit]}" -v b="${wall[newmark]}" 'BEGIN { print a / b }')" "${res[newmark]}" "${res[explicit]}"
done
