#!/usr/bin/env bash
# Configures and builds nmmkit in build/<type> (default Release). Used by run.sh and test.sh.
set -euo pipefail
root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
type="${NMMKIT_BUILD_TYPE:-Release}"
dir="$root/build/${type,,}"
jobs="${NMMKIT_JOBS:-$(nproc)}"
generator=()
command -v ninja >/dev/null && generator=(-G Ninja)
if [ ! -f "$dir/CMakeCache.txt" ]; then
  cmake -S "$root" -B "$dir" "${generator[@]}" -DCMAKE_BUILD_TYPE="$type" ${NMMKIT_CMAKE_ARGS:-} >/dev/null
fi
cmake --build "$dir" --parallel "$jobs"
echo "$dir"
