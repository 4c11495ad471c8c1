#!/usr/bin/env bash
# Fuzzes the deck reader and the model build (fuzz/README.md) for a set time, outside CI.
#
#   scripts/fuzz.sh [seconds]        (default 3600; 0: build and seed only)
#
# Installs clang, its sanitizer runtimes and libomp if missing, configures and builds
# build/fuzz (clang, -fsanitize=address,undefined + libFuzzer coverage on the whole
# project), seeds build/fuzz/corpus with every deck in the repository, runs fuzz_deck with
# one worker, and prints a summary. Findings land in build/fuzz/artifacts
# (crash-*, timeout-*, oom-*, leak-*); rerun one with build/fuzz/fuzz/fuzz_deck <file>.
# Environment: FUZZ_JOBS (build jobs, default 2), FUZZ_ARGS (extra libFuzzer flags).
set -euo pipefail

seconds="${1:-3600}"
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
build="$root/build/fuzz"
jobs="${FUZZ_JOBS:-2}"

# --- packages (nothing is touched when all are present) -------------------------------
"$root/scripts/install-deps.sh" clang libclang-rt-14-dev libomp-14-dev

# --- build ------------------------------------------------------------------------------
# -O1 -g without NDEBUG: assertions (Eigen's bounds checks among them) stay on. UBSan
# reports abort (no recovery), so libFuzzer records them as crashes.
# fuzz/ubsan_ignore.txt: third-party code left out of one check (CGAL's vptr downcasts).
san="-fsanitize=address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer"
san="$san -fsanitize-ignorelist=$root/fuzz/ubsan_ignore.txt"
if [ ! -f "$build/build.ninja" ]; then
  CC=clang CXX=clang++ cmake -S "$root" -B "$build" -G Ninja \
    -DCMAKE_BUILD_TYPE=Fuzz \
    -DCMAKE_CXX_FLAGS_FUZZ="-O1 -g" \
    -DCMAKE_CXX_FLAGS="$san -fsanitize=fuzzer-no-link" \
    -DCMAKE_EXE_LINKER_FLAGS="$san" \
    -DNMMKIT_FUZZ=ON -DNMMKIT_BUILD_TESTS=OFF -DNMMKIT_BUILD_BENCH=OFF
fi
cmake --build "$build" --target fuzz_deck --parallel "$jobs"
fuzzer="$build/fuzz/fuzz_deck"

# --- corpus -----------------------------------------------------------------------------
# Every deck of the repository, copied (the fuzzer adds to its corpus folder).
corpus="$build/corpus"
artifacts="$build/artifacts"
mkdir -p "$corpus" "$artifacts"
seeded=0
while IFS= read -r -d '' deck; do
  rel="${deck#"$root"/}"
  cp "$deck" "$corpus/seed-${rel//\//_}"
  seeded=$((seeded + 1))
done < <(find "$root/examples" "$root/tests" -name '*.lua' -print0)
echo "fuzz: $seeded seed decks in $corpus ($(find "$corpus" -type f | wc -l) files in all)"

if [ "$seconds" -eq 0 ]; then exit 0; fi  # libFuzzer's -max_total_time=0 would run for ever

# --- run --------------------------------------------------------------------------------
# One worker: one libFuzzer process at a time. libFuzzer stops at its first finding (its
# file goes to the artifacts), so the script starts it again on the grown corpus for the
# time left, until the time is spent. -timeout: one input may take 20 s (a model of ~20k
# elements under the sanitizers); -rss_limit_mb: the process may grow to 4 GiB.
# fuzz/ubsan.supp: CGAL's vptr downcasts at geometry/'s call sites (ubsan_ignore.txt covers
# its headers).
log="$build/fuzz-$(date +%Y%m%d-%H%M%S).log"
echo "fuzz: running $fuzzer for $seconds s; log $log"
stamp="$build/.run-start"
touch "$stamp"
start=$(date +%s)
deadline=$((start + seconds))
round=0
status=0
while :; do
  left=$((deadline - $(date +%s)))
  if [ "$left" -le 0 ]; then break; fi
  round=$((round + 1))
  before=$(find "$artifacts" -type f | wc -l)
  echo "fuzz: round $round, $left s left" | tee -a "$log"
  set +e
  ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" \
  UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:suppressions=$root/fuzz/ubsan.supp}" \
    "$fuzzer" "$corpus" -dict="$root/fuzz/deck.dict" -max_total_time="$left" -timeout=20 \
    -rss_limit_mb=4096 -artifact_prefix="$artifacts/" -print_final_stats=1 ${FUZZ_ARGS:-} >>"$log" 2>&1
  status=$?
  set -e
  if [ "$status" -eq 0 ]; then break; fi  # the time ran out
  if [ "$(find "$artifacts" -type f | wc -l)" -eq "$before" ]; then
    echo "fuzz: round $round failed (status $status) without a new finding: see $log"
    break
  fi
  echo "fuzz: round $round stopped at a finding (status $status); going on"
done
elapsed=$(($(date +%s) - start))

# --- summary ----------------------------------------------------------------------------
execs=$(awk '/^stat::number_of_executed_units:/ {n += $2} END {print n + 0}' "$log")
last=$(grep -E '^#[0-9]+' "$log" | tail -n 1 || true)
echo "fuzz: $elapsed s in $round round(s), $execs executions ($((execs / (elapsed > 0 ? elapsed : 1))) exec/s)"
echo "fuzz: last status line: $last"
for kind in crash timeout oom leak; do
  echo "fuzz: $kind files this run: $(find "$artifacts" -type f -name "$kind-*" -newer "$stamp" | wc -l)"
done
# Inputs over libFuzzer's -report_slow_units (10 s) but under -timeout: not findings.
echo "fuzz: slow units (over 10 s, under the timeout; not findings): $(find "$artifacts" -type f \
  -name "slow-unit-*" -newer "$stamp" | wc -l)"
echo "fuzz: corpus now $(find "$corpus" -type f | wc -l) files"
grep -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|SUMMARY:|fuzz_deck: .* threw' "$log" \
  | sort | uniq -c | head -n 20 || true
found=$(find "$artifacts" -type f -newer "$stamp" ! -name "slow-unit-*" | wc -l)
if [ "$found" -gt 0 ]; then
  echo "fuzz: $found finding(s) in $artifacts"
  exit 1
fi
exit "$status"
