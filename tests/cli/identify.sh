#!/usr/bin/env bash
# liftvib identify ea|decay|friction: the thesis's Table 6.2 (EA per row by the exact rod-mass
# equation, checked by hand for row 1), a synthetic decay with known frequency and damping
# (noise and offset added), a synthetic constant-speed run with known friction; error cases.
# Usage: identify.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 src=$2 scratch=$3
mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
rm -f "$scratch"/*.csv "$scratch"/*.png "$scratch"/*.json
num() { grep "\"$1\"" "$2" | head -1 | sed 's/.*: *//; s/,$//'; }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t * (b < 0 ? -b : b)) }'; }

# --- ea: Table 6.2
tab="$src/examples/suspended-mass-tests.csv"
# the same table as MAT files written by Octave (an independent writer): version 7
# (compressed) vectors and a version 6 struct of row vectors give the CSV's results exactly
if command -v octave >/dev/null; then
  rm -f "$scratch"/ea*.mat
  octave --no-gui --quiet --norc --eval "d = dlmread('$tab', ',', 5, 0);
    mass = d(:,1); length = d(:,2); frequency = d(:,3); damping_ratio = d(:,4);
    save('-v7', '$scratch/ea7.mat', 'mass', 'length', 'frequency', 'damping_ratio');
    tests = struct('mass', mass', 'length', length', 'frequency', frequency');
    save('-v6', '$scratch/ea6.mat', 'tests');" 2>/dev/null || fail "octave could not write the MAT tables"
  "$bin" identify ea "$tab" --termination --json >"$scratch/ea_csv.json" 2>/dev/null
  "$bin" identify ea "$scratch/ea7.mat" --termination --json >"$scratch/ea_mat.json" 2>"$scratch/err" ||
    fail "identify ea MAT 7 exited $?: $(cat "$scratch/err")"
  cmp -s "$scratch/ea_csv.json" "$scratch/ea_mat.json" || fail "identify ea: MAT 7 results differ from the CSV's"
  "$bin" identify ea "$scratch/ea6.mat" --json >"$scratch/ea_mat6.json" 2>"$scratch/err" ||
    fail "identify ea MAT 6 struct exited $?: $(cat "$scratch/err")"
  [ "$(num axial_stiffness "$scratch/ea_mat6.json")" = "$(num axial_stiffness "$scratch/ea_csv.json")" ] ||
    fail "identify ea: MAT 6 struct row 1 EA $(num axial_stiffness "$scratch/ea_mat6.json") differs from the CSV's"
else
  fail "octave not installed (Debian: apt-get install octave)"
fi
"$bin" identify ea "$tab" --termination --json --plot "$scratch/ea.png" --csv "$scratch/ea.csv" \
  >"$scratch/ea.json" 2>"$scratch/err" || fail "identify ea exited $?: $(cat "$scratch/err")"
for key in '"rows"' '"mass"' '"length"' '"frequency"' '"axial_stiffness"' '"fits"' \
  '"linear_tension"' '"termination_linear_tension"' '"termination_stiffness"'; do
  grep -q "$key" "$scratch/ea.json" || fail "identify ea --json lacks $key"
done
# row 1 (33 kg, 6 m, 9.6 Hz): beta tan beta = 0.095 * 6 / 33 -> beta = 0.131057...;
# EA = 0.095 (2 pi 6 9.6 / beta)^2 = 7.2454e5 N (awk Newton iteration as the independent value)
ea1=$(awk 'BEGIN { q = 0.095 * 6 / 33; b = sqrt(q); for (i = 0; i < 50; i++) b -= (b * sin(b) / cos(b) - q) / (sin(b) / cos(b) + b / cos(b)^2);
  pi = atan2(0, -1); printf "%.10g", 0.095 * (2 * pi * 6 * 9.6 / b)^2 }')
got=$(awk -F, 'NR == 2 { print $6 }' "$scratch/ea.csv")
near "$got" "$ea1" 1e-8 || fail "EA row 1: $got, expected $ea1"
mean=$(grep -A1 '"mean"' "$scratch/ea.json" | sed -n 2p | sed 's/.*: *//; s/,$//')
near "$mean" 1e6 0.15 || fail "mean EA $mean not within 15 % of the thesis's 1e6 N"
head -c 8 "$scratch/ea.png" | grep -q PNG || fail "identify ea --plot wrote no PNG"
"$bin" identify ea "$tab" >"$scratch/out" 2>&1 || fail "identify ea (text) failed"
grep -q "mean EA" "$scratch/out" || fail "identify ea text output: $(head -3 "$scratch/out")"

# --- decay: 9.9 Hz, zeta 0.036, 33 kg -> c = 2 zeta omega m = 147.8 kg/s (eq 5.53); noise
# 0.5 % of the initial amplitude, offset 0.2, impact at t = 1 s of a 5 s record at 2048 Hz
awk 'BEGIN { fs = 2048; pi = atan2(0, -1); z = 0.036; wn = 2 * pi * 9.9; wd = wn * sqrt(1 - z * z); srand(5);
  print "t,a"; for (i = 0; i < 5 * fs; i++) { t = i / fs; x = 0.2 + 0.005 * (rand() + rand() + rand() - 1.5) * 2;
    if (t >= 1) x += exp(-z * wn * (t - 1)) * sin(wd * (t - 1)); printf "%.9g,%.9g\n", t, x } }' >"$scratch/decay.csv"
"$bin" identify decay "$scratch/decay.csv" --column a --mass 33 --json >"$scratch/d.json" 2>"$scratch/err" ||
  fail "identify decay exited $?: $(cat "$scratch/err")"
# tolerances: frequency 0.5 % (a fraction of the 7 % half-power band), damping 5 % (noise)
near "$(num natural_frequency_hz "$scratch/d.json")" 9.9 0.005 || fail "decay frequency $(num natural_frequency_hz "$scratch/d.json")"
near "$(num damping_ratio "$scratch/d.json")" 0.036 0.05 || fail "decay damping $(num damping_ratio "$scratch/d.json")"
near "$(num damper "$scratch/d.json")" 147.8 0.06 || fail "decay damper $(num damper "$scratch/d.json")"
grep -q '"frequency_hz"' "$scratch/d.json" || fail "decay --json lacks frequency_hz"
# a window given in the file's time
"$bin" identify decay "$scratch/decay.csv" --column a --from 1.2 --to 3 >"$scratch/out" 2>&1 ||
  fail "identify decay --from/--to: $(cat "$scratch/out")"

# --- friction: balanced run, tau = (3 + 148 + 148) r^2 w, r = 0.065 (built-in rig), 1:1
awk 'BEGIN { fs = 500; print "t,torque,omega_m"; for (i = 0; i < 12 * fs; i++) { t = i / fs;
  w = t < 1 ? 0 : t < 3 ? 3 * (t - 1) : t < 10 ? 6 : t < 12 ? 6 - 3 * (t - 10) : 0;
  printf "%.9g,%.12g,%.12g\n", t, 299 * 0.065 * 0.065 * w + 0.01 * sin(37 * t), w } }' >"$scratch/fr.csv"
"$bin" identify friction "$scratch/fr.csv" --json >"$scratch/f.json" 2>"$scratch/err" ||
  fail "identify friction exited $?: $(cat "$scratch/err")"
near "$(num sheave_damper "$scratch/f.json")" 3.0 0.01 || fail "friction c_sh $(num sheave_damper "$scratch/f.json")"

# --- running resistance: two simulated travels of the lab rig (40 N + 25 N guide friction, viscous
# guides 148 + 148 kg/s, sheave 3 kg/s) at 0.3 and 0.6 m/s: Coulomb 65 N, viscous 299 kg/s at the rim
for v in 0.3 0.6; do
  sed -e "s/^  speed: 0.4 .*/  speed: $v/" \
      -e "s/^damping:/damping:\n  car_guide_friction: 40\n  counterweight_guide_friction: 25/" \
      "$src/examples/lab-1to1.yaml" >"$scratch/lab$v.yaml"
  "$bin" simulate "$scratch/lab$v.yaml" --no-ripple --rate 512 --csv "$scratch/run$v.csv" >/dev/null 2>&1 ||
    fail "simulate at $v m/s"
done
"$bin" identify friction "$scratch/run0.3.csv" "$scratch/run0.6.csv" "$scratch/lab0.3.yaml" --json \
  >"$scratch/rr.json" 2>"$scratch/err" || fail "identify friction, two runs: exit $? $(cat "$scratch/err")"
near "$(num coulomb_force "$scratch/rr.json")" 65 0.02 || fail "Coulomb $(num coulomb_force "$scratch/rr.json")"
near "$(num viscous_rim_damper "$scratch/rr.json")" 299 0.02 || fail "viscous $(num viscous_rim_damper "$scratch/rr.json")"

# --- errors: exit 2 with a message naming the problem
expect2() { local re=$1; shift
  "$bin" identify "$@" >"$scratch/out" 2>&1; rc=$?
  [ $rc -eq 2 ] || fail "identify $* exited $rc, expected 2"
  grep -qi -e "$re" "$scratch/out" || fail "identify $*: '$(cat "$scratch/out")' lacks '$re'"; }
printf 'mass,length\n33,6\n' >"$scratch/nofreq.csv"
expect2 "no column 'frequency'" ea "$scratch/nofreq.csv"
printf 'mass,length,frequency\n33,6,9\n0,4,10\n' >"$scratch/zero.csv"
expect2 "row 2" ea "$scratch/zero.csv"
printf 'mass,length,frequency\n33,6,9\n57,6,8\n105,6,7\n153,6,6\n' >"$scratch/onelen.csv"
expect2 "one length" ea "$scratch/onelen.csv" --termination
expect2 "linear-density" ea "$tab" --linear-density -1
# a value no test can have (issue #18): an input-range error naming the column, not an overflow
printf 'mass,length,frequency\n33,6,9\n57,6,1e300\n' >"$scratch/huge.csv"
expect2 "frequency: data row 2: 1e+300 is outside the valid range (0, 100000\] Hz" ea "$scratch/huge.csv"
printf 'mass,length,frequency\n1e7,6,9\n' >"$scratch/heavy.csv"
expect2 "mass: data row 1" ea "$scratch/heavy.csv"
expect2 "no column 'b'" decay "$scratch/decay.csv" --column b
expect2 "too short" decay "$scratch/decay.csv" --column a --from 2 --to 2.15
expect2 "unknown subcommand" frobnicate
expect2 "no column 'omega'" friction "$scratch/fr.csv" --speed-column omega
expect2 "cannot be told apart" friction "$scratch/run0.3.csv" "$scratch/run0.3.csv" "$scratch/lab0.3.yaml"
expect2 "apply to one run" friction "$scratch/run0.3.csv" "$scratch/run0.6.csv" --from 2 --to 5
"$bin" identify --help >/dev/null || fail "identify --help"

[ $fails -eq 0 ] && echo "identify CLI: all checks passed"
exit $((fails > 0))
