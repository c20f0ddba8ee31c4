#!/usr/bin/env bash
# liftvib resonance: table, JSON fields of summary.json's `resonances`, plot, errors.
# Usage: resonance.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 src=$2 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
"$bin" resonance --plot "$scratch/map.png" >"$scratch/out" 2>"$scratch/err" || fail "resonance: $(cat "$scratch/err")"
grep -q "2x electrical .* near" "$scratch/out" || fail "lab rig: no near approach of the 2x electrical order"
[ -s "$scratch/map.png" ] || fail "no plot"
"$bin" resonance --json >"$scratch/j" || fail "resonance --json"
for k in order reference mode car_rope time excitation_hz natural_hz; do
  grep -q "\"$k\"" "$scratch/j" || fail "json lacks $k"
done
"$bin" resonance "$src/examples/passenger-1to1.yaml" --margin 0.05 >/dev/null || fail "passenger example"
"$bin" resonance --margin 2 >/dev/null 2>&1
[ $? -eq 2 ] || fail "bad margin: expected exit 2"
printf 'roping: "1:1"\nrope: {linear_density: 0.1, axial_stiffness: 1e6, length: 8}\ncar: {mass: 50}\ncounterweight: {mass: 40}\nsheave: {radius: 0.1, inertia: 0.2}\n' >"$scratch/nomotor.yaml"
"$bin" resonance "$scratch/nomotor.yaml" >/dev/null 2>"$scratch/err"
[ $? -eq 2 ] || fail "no motor block: expected exit 2"
grep -q "motor and travel" "$scratch/err" || fail "no motor message: $(cat "$scratch/err")"
[ "$fails" -eq 0 ] && echo "resonance: all checks passed"
exit $((fails > 0))
