#!/usr/bin/env bash
# The main job: install, build, and write the full report of the built-in default
# installation (the thesis's 1:1 laboratory rig) to ./out/report/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
# RelWithDebInfo: the optimised configuration the test suite builds and checks in CI.
cmake -S . -B build -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLIFTVIB_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)" >/dev/null
index=$(build/liftvib report --out out/report)
echo
echo "report written: $(pwd)/$index"
echo "(figures, summary.json and sweep.csv beside it; open index.html in a browser)"
