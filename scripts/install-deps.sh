#!/usr/bin/env bash
# Installs the Debian packages liftvib needs to build, run and test (as root).
#   scripts/install-deps.sh          build and run (with Debian's python3, numpy and matplotlib
#                                    for the Python package and its tour, docs/python.md)
#   scripts/install-deps.sh --test   also the test references (GNU Octave + signal, Chromium),
#                                    libpng (test_plot reads a heat map's pixels back)
#                                    and Open MPI (studies across ranks, tests/cli/study.sh)
#                                    and clang for the libFuzzer harnesses
set -euo pipefail
# plplot-driver-cairo: PLplot's pngcairo, svgcairo and pdfcairo devices (figures by extension)
pkgs=(build-essential cmake pkg-config
      libyaml-dev liblapacke-dev libopenblas-dev libsundials-dev libfftw3-dev libgsl-dev
      libplplot-dev plplot-driver-cairo fonts-dejavu-core libmatio-dev zlib1g-dev
      python3 python3-numpy python3-matplotlib)
if [ "${1:-}" = "--test" ]; then
  pkgs+=(libcmocka-dev libpng-dev octave octave-signal chromium libopenmpi-dev openmpi-bin clang)
fi
missing=()
for p in "${pkgs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ "${#missing[@]}" -gt 0 ]; then
  if [ "$(id -u)" -ne 0 ]; then
    echo "install-deps: need root to install: ${missing[*]}" >&2
    exit 1
  fi
  export DEBIAN_FRONTEND=noninteractive
  apt-get update -qq
  apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
