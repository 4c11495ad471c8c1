#!/usr/bin/env bash
# Installs the Debian packages nmmkit builds and tests with, and any package named as an
# argument (scripts/fuzz.sh adds clang and its runtimes). Idempotent: packages already installed are skipped, and apt is not touched at all
# when nothing is missing.
set -euo pipefail

packages=(
  build-essential cmake ninja-build pkg-config
  libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev
  libsuitesparse-dev
  libopenblas0-pthread  # becomes the libblas.so.3 / liblapack.so.3 alternative (priority 100
                        # over the reference BLAS's 10): CHOLMOD's supernodal kernels use it
  libvtk9-dev
  liblua5.4-dev
  libcli11-dev libspdlog-dev libfmt-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3-matplotlib python3-numpy python3-vtk9  # the examples' figures (plot.py)
)
packages+=("$@")

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
