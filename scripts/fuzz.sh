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

# --- packages (as scripts/install-deps.sh: nothing is touched when all are present) ----
packages=(clang libclang-rt-14-dev libomp-14-dev)
missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "fuzz: installing ${missing[*]}"
  SUDO=""
  if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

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
log="$build/fuzz-$(date +%Y%m%d-%H%M%S).log"
echo "fuzz: running $fuzzer for $seconds s; log $log"
before=$(find "$artifacts" -type f | wc -l)
stamp="$build/.run-start"
touch "$stamp"
set +e
# One worker (-fork=1: one child process at a time, restarted after a finding, so the
# whole time is fuzzed and every finding kept); -timeout: one input may take 20 s (a model
# of ~20k elements under the sanitizers); -rss_limit_mb: a child may grow to 4 GiB.
# fuzz/ubsan.supp: CGAL's vptr downcasts at geometry/'s call sites (ubsan_ignore.txt covers
# its headers).
ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1}" \
UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1:suppressions=$root/fuzz/ubsan.supp}" \
  "$fuzzer" "$corpus" -dict="$root/fuzz/deck.dict" -max_total_time="$seconds" -timeout=20 \
  -rss_limit_mb=4096 -fork=1 -ignore_crashes=1 -ignore_timeouts=1 -ignore_ooms=1 \
  -artifact_prefix="$artifacts/" ${FUZZ_ARGS:-} >"$log" 2>&1
status=$?
set -e

# --- summary ----------------------------------------------------------------------------
# The fork driver's status lines: "#<execs>: cov: .. ft: .. corp: .. exec/s: ..
# oom/timeout/crash: o/t/c time: <s>s job: .."
last=$(grep -E '^#[0-9]+: cov:' "$log" | tail -n 1 || true)
echo "fuzz: exit status $status"
echo "fuzz: last status line: $last"
new=$(( $(find "$artifacts" -type f | wc -l) - before ))
for kind in crash timeout oom leak slow-unit; do
  n=$(find "$artifacts" -type f -name "$kind-*" -newer "$stamp" 2>/dev/null | wc -l || true)
  echo "fuzz: $kind files this run: $n"
done
echo "fuzz: corpus now $(find "$corpus" -type f | wc -l) files"
echo "fuzz: new artifacts this run: $new (in $artifacts)"
grep -E 'ERROR: (AddressSanitizer|LeakSanitizer|libFuzzer)|runtime error:|SUMMARY:|fuzz_deck: .* threw' "$log" \
  | sort | uniq -c | head -n 20 || true
exit "$status"
