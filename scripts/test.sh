#!/usr/bin/env bash
# The whole test suite: install (with the Octave and Chromium references), build
# normally, in Release (compile check) and with ASan+UBSan, run every test in the
# normal and the sanitizer builds, and fuzz the loaders (clang libFuzzer, about 3 minutes
# after its build).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh --test
jobs=$(nproc)
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build build -j"$jobs"
(cd build && ctest --output-on-failure -j"$jobs")
# Release (-O3) must compile warning-free as well: its flow analysis warns differently.
cmake -S . -B build-release -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build-release -j"$jobs"
cmake -S . -B build-sanitize -DCMAKE_BUILD_TYPE=Debug -DLIFTVIB_SANITIZE=ON -DLIFTVIB_BENCH=OFF >/dev/null
cmake --build build-sanitize -j"$jobs"
(cd build-sanitize && ctest --output-on-failure -j"$jobs")
# libFuzzer: replay the seed corpus, then 45 s per harness (docs/limits.md).
scripts/fuzz.sh 45
