#!/usr/bin/env bash
# expect_error.sh <nmmkit> <deck> <exit status> <line> <message fragment> [run args...]
# Runs the deck (with the extra `nmmkit run` arguments, e.g. -D key=value) and checks: the
# exact exit status, that stderr names "<deck>:<line>:" (line "-": no line to name) and
# holds the fragment, and that the failed run wrote nothing (no output folder).
set -u
nmmkit="$1" deck="$2" want_status="$3" line="$4" fragment="$5"
shift 5
out="$(mktemp -d)/out"
err="$("$nmmkit" run "$deck" --out "$out" "$@" 2>&1 >/dev/null)"
status=$?
fail() { echo "FAIL: $*"; echo "--- stderr:"; echo "$err"; exit 1; }
[ "$status" -eq "$want_status" ] || fail "exit status $status, expected $want_status"
if [ "$line" != "-" ]; then
  case "$err" in *"$deck:$line:"*) ;; *) fail "message does not name $deck:$line:" ;; esac
fi
case "$err" in *"$fragment"*) ;; *) fail "message lacks '$fragment'" ;; esac
[ ! -e "$out" ] || fail "the failed run wrote $out"
echo "ok: $err"
