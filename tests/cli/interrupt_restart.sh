#!/usr/bin/env bash
# interrupt_restart.sh <nmmkit> <source dir> <out dir>: a run stopped by SIGINT continues
# from the checkpoint the stop wrote to the very same bits. Runs tests/cli/decks/long_run.lua
# for a finite time (-D time) three ways: through (A); stopped by SIGINT once it is
# stepping (B: status 130, a checkpoint.nmmck); continued from B's checkpoint into another
# folder (C). C's history.csv and .pvd listing must equal A's byte for byte.
set -u
nmmkit="$1" src="$2" out="$3"
deck="$src/tests/cli/decks/long_run.lua"
fail() { echo "FAIL: $*"; for f in "$out"/*.log; do [ -f "$f" ] && { echo "== $f"; tail -n 5 "$f"; }; done; exit 1; }
rm -rf "$out" && mkdir -p "$out"
time=6  # about 4 s of steps here; stopped after 1 s (the first progress line)
"$nmmkit" run "$deck" -D time=$time -D vtk_every=20000 --out "$out/A" --threads 1 > "$out/A.log" 2>&1 || fail "the run through failed"
"$nmmkit" run "$deck" -D time=$time -D vtk_every=20000 --out "$out/B" --threads 1 > "$out/B.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do
  grep -q "explicit step" "$out/B.log" 2> /dev/null && break
  kill -0 "$pid" 2> /dev/null || fail "the run ended before it was stopped"
  sleep 0.1
done
kill -INT "$pid"
wait "$pid"
status=$?
[ "$status" -eq 130 ] || fail "status $status after SIGINT, expected 130"
[ -f "$out/B/checkpoint.nmmck" ] || fail "the stop wrote no checkpoint"
rows_b=$(wc -l < "$out/B/history.csv")
rows_a=$(wc -l < "$out/A/history.csv")
[ "$rows_b" -lt "$rows_a" ] || fail "the stopped run has all $rows_a rows: it was not stopped half-way"
"$nmmkit" run "$deck" --out "$out/C" --threads 2 --restart "$out/B/checkpoint.nmmck" > "$out/C.log" 2>&1 ||
  fail "the restart failed"
cmp "$out/A/history.csv" "$out/C/history.csv" || fail "history.csv of the restart differs from the run through"
cmp "$out/A/vtk/long_run.pvd" "$out/C/vtk/long_run.pvd" || fail "the .pvd listing differs"
for f in "$out"/A/vtk/*.vtu; do
  cmp -s "$f" "$out/C/vtk/$(basename "$f")" || fail "$(basename "$f") differs"
done
echo "ok: stopped at row $rows_b of $rows_a; continued from its checkpoint to the same bits"
