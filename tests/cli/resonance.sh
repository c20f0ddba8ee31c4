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
# MRL 2:1, start of travel (car rope 32.5 -> 32 m): at two of the 400 positions
# the rigid-body mode used to come out at 2.3e-7 Hz as the first elastic mode
# (the Wittrick-Williams count near 0 Hz was decided by rounding of the static
# stiffness), every mode index shifted by one there, and the map listed
# crossings with "natural frequencies" of 0.03-4.8 Hz below the lowest elastic
# one (5.56 Hz). Every entry there must now be the frequency `modes` gives for
# that mode at that rope length, to the interpolation error between samples.
"$bin" resonance "$src/examples/mrl-2to1.yaml" --json >"$scratch/mrl.json" || fail "mrl-2to1 map"
awk '/"mode"/ {m = $2} /"car_rope"/ {r = $2} /"natural_hz"/ {f = $2; gsub(",", "", m);
     gsub(",", "", r); gsub(",", "", f); if (r + 0 > 32.0) print m, r, f}' "$scratch/mrl.json" >"$scratch/mrl.start"
[ "$(wc -l <"$scratch/mrl.start")" -ge 5 ] || fail "mrl-2to1: too few entries above 32 m to check"
while read -r mode rope fnat; do
  fmodes=$("$bin" modes "$src/examples/mrl-2to1.yaml" --car-rope "$rope" --count "$mode" |
    awk -v m="$mode" '$1 == m {print $2}')
  awk -v a="$fnat" -v b="$fmodes" 'BEGIN {d = a - b; if (d < 0) d = -d; exit !(b > 5.0 && d <= 2e-3 * b)}' ||
    fail "mrl-2to1 at car rope $rope m: mode $mode listed at $fnat Hz, modes gives ${fmodes:-nothing}"
done <"$scratch/mrl.start"
"$bin" resonance --margin 2 >/dev/null 2>&1
[ $? -eq 2 ] || fail "bad margin: expected exit 2"
printf 'roping: "1:1"\nrope: {linear_density: 0.1, axial_stiffness: 1e6, length: 8}\ncar: {mass: 50}\ncounterweight: {mass: 40}\nsheave: {radius: 0.1, inertia: 0.2}\n' >"$scratch/nomotor.yaml"
"$bin" resonance "$scratch/nomotor.yaml" >/dev/null 2>"$scratch/err"
[ $? -eq 2 ] || fail "no motor block: expected exit 2"
grep -q "motor and travel" "$scratch/err" || fail "no motor message: $(cat "$scratch/err")"
[ "$fails" -eq 0 ] && echo "resonance: all checks passed"
exit $((fails > 0))
