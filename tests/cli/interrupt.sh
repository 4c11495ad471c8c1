#!/usr/bin/env bash
# interrupt.sh <nmmkit> <source dir> <out dir> [signal]: starts a long run, sends it SIGINT
# (or the given signal) once it is stepping, and checks that it stops cleanly: status
# 128 + the signal's number, every output complete and consistent (check_outputs.sh:
# summary.json parses, history.csv rows have the header's columns, the .pvd lists only
# frames that are there), summary.json "stopped" saying where, and the last history row
# at that time.
set -u
nmmkit="$1" src="$2" out="$3" sig="${4:-INT}"
fail() { echo "FAIL: $*"; [ -f "$out.log" ] && tail -n 5 "$out.log"; exit 1; }
rm -rf "$out"
"$nmmkit" run "$src/tests/cli/decks/long_run.lua" --out "$out" --threads 1 > "$out.log" 2>&1 &
pid=$!
for _ in $(seq 1 600); do  # up to 60 s for the model to build and the steps to start
  grep -q "explicit step" "$out.log" 2> /dev/null && break
  kill -0 "$pid" 2> /dev/null || fail "the run ended before it was stopped"
  sleep 0.1
done
grep -q "explicit step" "$out.log" || fail "the run did not start stepping within 60 s"
kill "-$sig" "$pid"
wait "$pid"
status=$?
expected=$((128 + $(kill -l "$sig")))
[ "$status" -eq "$expected" ] || fail "status $status, expected $expected"
grep -q "stopped on request at t = " "$out.log" || fail "no 'stopped on request' log line"
bash "$src/tests/examples/check_outputs.sh" "$out" 2 || fail "inconsistent outputs"
if [ -x /usr/bin/python3 ]; then
  /usr/bin/python3 - "$out" <<'PY' || fail "summary.json's stop does not match history.csv"
import csv, json, sys
out = sys.argv[1]
stopped = json.load(open(out + "/summary.json"))["stopped"]
assert stopped and stopped["where"] == "in" and stopped["line"] == 14, stopped
last = list(csv.DictReader(open(out + "/history.csv")))[-1]
assert float(last["time"]) == stopped["time"], (last["time"], stopped["time"])
print("stopped at t =", stopped["time"], "s; history ends there")
PY
else
  grep -q '"stopped":{' "$out/summary.json" || fail "summary.json has no stop"
fi
echo "ok: stopped by SIG$sig with status $status, outputs consistent"
