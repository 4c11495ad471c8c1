#!/usr/bin/env bash
# check_table.sh <regex> <count> [<regex> <count> ...] -- <bench> [args...]
# Runs the bench and checks that it exits with status 0 and that its output has at least
# <count> lines matching each extended regular expression (grep -E): the rows of the
# tables it prints. (ctest's PASS_REGULAR_EXPRESSION alone would ignore the exit status.)
set -u
checks=()
while [ $# -gt 0 ] && [ "$1" != "--" ]; do
  [ $# -ge 2 ] || { echo "usage: $0 <regex> <count> ... -- <bench> [args...]"; exit 2; }
  checks+=("$1" "$2")
  shift 2
done
[ "${1:-}" = "--" ] && [ $# -ge 2 ] || { echo "usage: $0 <regex> <count> ... -- <bench> [args...]"; exit 2; }
shift
output="$("$@" 2>&1)"
status=$?
printf '%s\n' "$output"
[ "$status" -eq 0 ] || { echo "FAIL: $1 exited with status $status"; exit 1; }
for ((i = 0; i < ${#checks[@]}; i += 2)); do
  re="${checks[i]}" want="${checks[i + 1]}"
  got="$(printf '%s\n' "$output" | grep -E -c -- "$re")"
  [ "$got" -ge "$want" ] || { echo "FAIL: $got lines match '$re', expected at least $want"; exit 1; }
done
echo "ok: exit status 0, $(( ${#checks[@]} / 2 )) table checks"
