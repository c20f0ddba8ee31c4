#!/usr/bin/env bash
# spectrogram --installation: natural-frequency and excitation overlay on a travel record.
# Usage: overlay.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 src=$2 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
# A synthetic constant-speed travel of the lab rig: car rope 6.6 -> 2.1 m in 6 s
# (0.75 m/s up), sampled at 1024 Hz; the car vibrates at the 2x electrical
# excitation frequency 2 p v / (2 pi r) = 2 * 6 * 0.75 / (2 pi 0.065) = 22.04 Hz.
rec="$scratch/travel.csv"
awk 'BEGIN { print "t,car_rope,v_car,a_car"; pi = 3.141592653589793; f = 2 * 6 * 0.75 / (2 * pi * 0.065);
  for (i = 0; i < 6144; i++) { t = i / 1024; printf "%.9f,%.9f,0.75,%.9f\n", t, 6.6 - 0.75 * t,
    sin(2 * pi * f * t) + 0.1 * sin(2 * pi * 40 * t) + 0.05 * (rand() - 0.5) } }' >"$rec"
"$bin" spectrogram "$rec" --column a_car --fmax 64 --block 128 --order 40 \
  --installation "$src/examples/lab-1to1.yaml" --plot "$scratch/overlay.png" >"$scratch/out" 2>"$scratch/err" ||
  fail "overlay spectrogram exited $?: $(cat "$scratch/err")"
[ "$(head -c 8 "$scratch/overlay.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] ||
  fail "overlay.png is not a PNG"
# the default installation (no file) works too
"$bin" spectrogram "$rec" --column a_car --fmax 64 --block 128 --order 40 --installation "" \
  --plot "$scratch/o2.png" >/dev/null 2>&1 && fail "empty installation path accepted"
# errors: no --plot, missing columns, bad installation file
"$bin" spectrogram "$rec" --column a_car --installation "$src/examples/lab-1to1.yaml" --csv "$scratch/x.csv" \
  >/dev/null 2>"$scratch/err"
[ $? -eq 2 ] || fail "--installation without --plot: expected exit 2"
cut -d, -f1,4 "$rec" >"$scratch/nocols.csv"
"$bin" spectrogram "$scratch/nocols.csv" --column a_car --fmax 64 --block 128 --order 40 \
  --installation "$src/examples/lab-1to1.yaml" --plot "$scratch/y.png" >/dev/null 2>"$scratch/err"
[ $? -eq 2 ] || fail "missing car_rope column: expected exit 2"
grep -q "car_rope" "$scratch/err" || fail "missing column message: $(cat "$scratch/err")"
[ -e "$scratch/y.png" ] && fail "a failed overlay left a plot"
"$bin" spectrogram "$rec" --column a_car --fmax 64 --installation "$scratch/missing.yaml" \
  --plot "$scratch/z.png" >/dev/null 2>"$scratch/err"
[ $? -eq 2 ] || fail "missing installation: expected exit 2"
[ "$fails" -eq 0 ] && echo "overlay: all checks passed"
exit $((fails > 0))
