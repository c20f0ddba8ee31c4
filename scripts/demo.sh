#!/usr/bin/env bash
# The main job: install, build, and analyse the built-in default installation
# (the thesis's 1:1 laboratory rig). Outputs go to ./out/.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release -DLIFTVIB_TESTS=OFF >/dev/null
cmake --build build -j"$(nproc)" >/dev/null
mkdir -p out
bin=build/liftvib
"$bin" check
echo
"$bin" modes --car-rope 6.6 --plot out/mode-shapes.png
"$bin" modes --car-rope 6.6 --json >out/modes.json
"$bin" sweep --by counterweight-rope --from 0.1 --to 8.5 --points 400 --count 6 \
  --model dpm,lpm --csv out/sweep.csv --plot out/sweep.png
echo
echo "outputs in $(pwd)/out:"
ls -1 out | sed 's/^/  /'
