#!/usr/bin/env bash
# liftvib compare: a "measured" record (512 Hz, motion from 1.7 s, 12 Hz at 0.06 and 36 Hz at
# 0.02, noise) against a "simulated" one (1024 Hz, motion from 1.0 s, 12 Hz at 0.05, 36 Hz at
# 0.02): alignment by the v_car column, band RMS ratios, matched peaks; error cases.
# Usage: compare.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 scratch=$3
mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
rm -f "$scratch"/*.csv "$scratch"/*.png "$scratch"/*.json
awk 'BEGIN { pi = atan2(0,-1); srand(3); print "t,a_car,v_car"; for (i = 0; i < 12*512; i++) { t = i/512;
  on = t > 1.7 && t < 10.7; a = on ? 0.06*sin(2*pi*12*t) + 0.02*sin(2*pi*36*t) : 0;
  printf "%.8g,%.8g,%.6g\n", t, a + 0.001*(rand()-0.5), on ? 0.4 : 0 } }' >"$scratch/meas.csv"
awk 'BEGIN { pi = atan2(0,-1); print "t,a_car,v_car"; for (i = 0; i < 11*1024; i++) { t = i/1024;
  on = t > 1.0 && t < 10.0; a = on ? 0.05*sin(2*pi*12*t) + 0.02*sin(2*pi*36*t) : 0;
  printf "%.8g,%.8g,%.6g\n", t, a, on ? 0.4 : 0 } }' >"$scratch/sim.csv"
"$bin" compare "$scratch/meas.csv" "$scratch/sim.csv" --column a_car --json --plot "$scratch/c.png" \
  >"$scratch/c.json" 2>"$scratch/err" || fail "compare exited $?: $(cat "$scratch/err")"
num() { grep "\"$1\"" "$scratch/c.json" | head -1 | sed 's/.*: *//; s/,$//'; }
near() { awk -v a="$1" -v b="$2" -v t="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= t) }'; }
# starts: first sample above 2 % of max |v_car|: within one sample of 1.7 s and 1.0 s
near "$(num measured_start)" 1.7 0.004 || fail "measured start $(num measured_start)"
near "$(num simulated_start)" 1.0 0.002 || fail "simulated start $(num simulated_start)"
# band 10-20 Hz holds the 12 Hz tones: ratio 0.05/0.06 = 0.833; band 20-50 the equal 36 Hz
# tones: 1. Tolerance 0.05: the tones switch on and off, which leaks broadband energy into
# every band (about 3 % here), and the measured noise adds < 0.1 %.
awk '/"low_hz"/ { b = 0 } /"low_hz": 10,/ { b = 1 } /"low_hz": 20,/ { b = 2 } /"ratio"/ { gsub(/[^0-9.eE+-]/, "", $2); r[b] = $2 }
  END { d1 = r[1] - 0.8333; d2 = r[2] - 1; if (d1 < 0) d1 = -d1; if (d2 < 0) d2 = -d2;
        if (d1 > 0.05 || d2 > 0.05) { print "ratios " r[1] " " r[2]; exit 1 } }' "$scratch/c.json" ||
  fail "band RMS ratios wrong"
for f in 12 36; do
  awk -v f="$f" '/"frequency_measured_hz"/ { gsub(/[^0-9.eE+-]/, "", $2); m = $2 }
    /"frequency_simulated_hz"/ { gsub(/[^0-9.eE+-]/, "", $2); if (m > f - 0.5 && m < f + 0.5 && $2 > f - 0.5 && $2 < f + 0.5) hit = 1 }
    END { exit !hit }' "$scratch/c.json" || fail "peak at $f Hz not matched"
done
head -c 8 "$scratch/c.png" | grep -q PNG || fail "compare --plot wrote no PNG"
"$bin" compare "$scratch/meas.csv" "$scratch/sim.csv" --column a_car --align none >"$scratch/out" 2>&1 ||
  fail "compare --align none: $(cat "$scratch/out")"
grep -q "band lo Hz" "$scratch/out" || fail "compare text table missing"

expect2() { local re=$1; shift
  "$bin" compare "$@" --plot "$scratch/bad.png" >"$scratch/out" 2>&1; rc=$?
  [ $rc -eq 2 ] || fail "compare $* exited $rc, expected 2"
  grep -qi -e "$re" "$scratch/out" || fail "compare $*: '$(cat "$scratch/out")' lacks '$re'"
  [ ! -e "$scratch/bad.png" ] || fail "compare $* left a plot"; }
expect2 "no column 'a_cw'" "$scratch/meas.csv" "$scratch/sim.csv" --column a_cw
expect2 "--column" "$scratch/meas.csv" "$scratch/sim.csv"
expect2 "expected MEASURED" "$scratch/meas.csv" --column a_car
expect2 "overlap" "$scratch/meas.csv" "$scratch/sim.csv" --column a_car --align 100
expect2 "Nyquist" "$scratch/meas.csv" "$scratch/sim.csv" --column a_car --fmax 400
expect2 "no motion column" "$scratch/meas.csv" "$scratch/sim.csv" --column a_car --motion-column w

[ $fails -eq 0 ] && echo "compare CLI: all checks passed"
exit $((fails > 0))
