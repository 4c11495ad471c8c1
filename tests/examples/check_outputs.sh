#!/usr/bin/env bash
# check_outputs.sh <out dir> <least history rows>
# Checks what `nmmkit run ... --out <out dir>` wrote (io/run.cpp):
#   summary.json  exists and parses as JSON (with /usr/bin/python3 where there is one,
#                 otherwise it must at least be a non-empty object: '{' ... '}');
#   history.csv   a header line and at least <least history rows> data rows (a static-only
#                 deck records one row per stage, a dynamic one a row per step);
#   vtk/*.pvd     exactly one collection, listing at least one frame, every listed file
#                 present and not empty.
set -u
out="$1" min_rows="$2"
fail() { echo "FAIL: $*"; exit 1; }

[ -d "$out" ] || fail "no output folder $out"

summary="$out/summary.json"
[ -s "$summary" ] || fail "$summary is missing or empty"
if [ -x /usr/bin/python3 ]; then
  /usr/bin/python3 -c 'import json, sys; d = json.load(open(sys.argv[1])); assert isinstance(d, dict) and d, "not a non-empty object"' \
    "$summary" || fail "$summary does not parse as a JSON object"
else
  head -c 1 "$summary" | grep -q '{' || fail "$summary does not start with '{'"
  tail -c 2 "$summary" | grep -q '}' || fail "$summary does not end with '}'"
fi

history="$out/history.csv"
[ -s "$history" ] || fail "$history is missing or empty"
header="$(head -n 1 "$history")"
case "$header" in
  time,*|step,*|*time*) ;;
  *) fail "$history header '$header' names no time column" ;;
esac
columns="$(awk -F, 'NR == 1 { print NF }' "$history")"
rows="$(awk 'NR > 1 && NF > 0' "$history" | wc -l)"
[ "$rows" -ge "$min_rows" ] || fail "$history has $rows data rows, expected at least $min_rows"
bad="$(awk -F, -v n="$columns" 'NR > 1 && NF > 0 && NF != n { print NR; exit }' "$history")"
[ -z "$bad" ] || fail "$history line $bad does not have the header's $columns columns"

shopt -s nullglob
pvds=("$out"/vtk/*.pvd)
[ ${#pvds[@]} -eq 1 ] || fail "expected one .pvd in $out/vtk, found ${#pvds[@]}"
pvd="${pvds[0]}"
grep -q '<VTKFile type="Collection"' "$pvd" || fail "$pvd is not a VTK collection"
mapfile -t files < <(grep -o 'file="[^"]*"' "$pvd" | sed 's/^file="//; s/"$//')
[ ${#files[@]} -ge 1 ] || fail "$pvd lists no frame"
for f in "${files[@]}"; do
  [ -s "$out/vtk/$f" ] || fail "$pvd lists $f, which is missing or empty"
done

echo "ok: $out: summary.json parses, history.csv $rows rows x $columns columns, ${#files[@]} frame files"
