#!/usr/bin/env bash
# Installs the Debian 12 packages iksph builds, tests and plots with, skipping those present.
# Run as root on a fresh machine; it is what both set-up commands in README.md start with.
set -euo pipefail
packages=(g++ cmake ninja-build git libeigen3-dev catch2 libtomlplusplus-dev libbenchmark-dev
          python3 python3-numpy python3-matplotlib python3-vtk9
          clang libclang-rt-14-dev)  # clang: the scene parser's fuzz target (tests/fuzz)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "install-deps: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
