#!/usr/bin/env bash
# Issue 18 reproducers: hostile and extreme input gives one clear message and exit 2 (or a
# numerical failure, exit 1), memory is bounded before allocation, no NaN/inf is written, and
# no output or temporary is left behind by a failed or interrupted command.
# Usage: robust.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 src=$2 scratch=$3
mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
rm -rf "${scratch:?}"/*
out="$scratch/out"

# expect CODE PATTERN CMD...: exit code CODE, stderr matching PATTERN, nothing left in $scratch/o
expect() {
  local code=$1 pat=$2
  shift 2
  rm -rf "$scratch/o"
  mkdir -p "$scratch/o"
  "$@" >"$out" 2>&1
  local rc=$?
  [ "$rc" = "$code" ] || fail "$* exited $rc, expected $code: $(head -c 600 "$out")"
  grep -Eq -- "$pat" "$out" || fail "$*: message does not match '$pat': $(head -c 600 "$out")"
  [ -z "$(ls -A "$scratch/o")" ] || fail "$*: left $(ls -A "$scratch/o")"
}

# --- item 1: resampling bounded before allocation (was 3.9 GB, 800 GB, size_t overflow)
printf 't,a_car\n0,0\n1e-6,0\n2e-6,0\n100,0\n' >"$scratch/r1.csv"
printf 't,a_car\n0,0\n1e-9,0\n2e-9,0\n100,0\n' >"$scratch/r2.csv"
printf 't,a_car\n0,0\n1e-15,0\n2e-15,0\n1e6,0\n' >"$scratch/r3.csv"
for f in r1 r2 r3; do
  expect 2 "interpolated across gaps" "$bin" ride "$scratch/$f.csv" --json
done

# --- item 3: PSD sizes checked against the signal and the budget before allocating
awk 'BEGIN { print "t,x"; for (i = 0; i < 4096; i++) printf "%.6g,%.6g\n", i / 1000, sin(i / 10) }' \
  >"$scratch/s.csv"
expect 2 "shorter than one segment" "$bin" psd "$scratch/s.csv" --column x --segment 67108864 \
  --csv "$scratch/o/p.csv"
expect 2 "needs about 24 GiB, more than the memory budget of 2 GiB" \
  "$bin" psd "$scratch/s.csv" --column x --nfft 1073741824 --csv "$scratch/o/p.csv"
expect 2 "burg .* needs about .*memory budget of 1 MiB" \
  "$bin" psd "$scratch/s.csv" --column x --method burg --nfft 65536 --max-memory 1M \
  --csv "$scratch/o/p.csv"
expect 2 "max-memory 'lots'" "$bin" psd "$scratch/s.csv" --column x --max-memory lots
# constant signal: no -inf dB
awk 'BEGIN { print "t,x"; for (i = 0; i < 4096; i++) printf "%.6g,3\n", i / 1000 }' >"$scratch/c.csv"
expect 2 "x is constant" "$bin" psd "$scratch/c.csv" --column x --csv "$scratch/o/p.csv"

expect 2 "column 'x' is constant" "$bin" spectrogram "$scratch/c.csv" --column x --csv "$scratch/o/s.csv"
# exact zeros in part of a record (simulated data before the start): finite dB, exit 0
awk 'BEGIN { print "t,x"; for (i = 0; i < 4096; i++) printf "%.6g,%.6g\n", i / 1000, (i < 2000 ? 0 : sin(i / 3) + 0.01 * sin(i * i)) }' \
  >"$scratch/z.csv"
"$bin" spectrogram "$scratch/z.csv" --column x --csv "$scratch/zs.csv" >"$out" 2>&1 || fail "spectrogram with zeros: $(cat "$out")"
awk -F, 'NR > 1 && ($4 != $4 + 0 || $4 < -3077) { exit 1 }' "$scratch/zs.csv" || fail "spectrogram with zeros: bad dB"

# --- item 2: loaders stay linear: YAML size and nesting, CSV header width
awk 'BEGIN { for (i = 0; i < 100000; i++) printf "["; for (i = 0; i < 100000; i++) printf "]"; print "" }' \
  >"$scratch/deep.yaml"
expect 2 "deep.yaml:1: maps and lists nested more than 32 deep" "$bin" check "$scratch/deep.yaml"
awk 'BEGIN { for (i = 0; i < 100000; i++) printf "{a: "; for (i = 0; i < 100000; i++) printf "}"; print "" }' \
  >"$scratch/deep2.yaml"
expect 2 "nested more than 32 deep" "$bin" check "$scratch/deep2.yaml"
awk 'BEGIN { for (i = 0; i < 70000; i++) print "# padding line of a file far too large....." }' \
  >"$scratch/big.yaml"
expect 2 "larger than 1048576 bytes, the limit for installation files" \
  "$bin" check "$scratch/big.yaml"
awk 'BEGIN { for (i = 0; i < 80000; i++) printf "%sc%d", (i ? "," : ""), i; print "" }' >"$scratch/wide.csv"
expect 2 "header: more than 10000 columns" "$bin" psd "$scratch/wide.csv" --column c1
awk 'BEGIN { for (i = 0; i < 9000; i++) printf "c%d,", i; print "c5"; for (i = 0; i < 9000; i++) printf "0,"; print "0" }' \
  >"$scratch/dup.csv"
expect 2 "column name 'c5' appears twice \(columns 6 and 9001\)" "$bin" psd "$scratch/dup.csv" --column c1
printf 't,\0\0\0\n0,1\n1,2\n' >"$scratch/nul.csv"
expect 2 "holds a NUL byte" "$bin" psd "$scratch/nul.csv" --column t

# --- installation values beyond physical magnitudes, explicit tags
sed '/^  flux_linkage_rms:/d; s/^  torque_constant:.*/  flux_linkage_rms: 1e308/' "$src/examples/lab-1to1.yaml" >"$scratch/fl.yaml"
expect 2 "motor.flux_linkage_rms: 1e\+308 is out of the range of physical values" "$bin" check "$scratch/fl.yaml"
sed 's/^  mass: 70.5/  mass: !!str 70.5/' "$src/examples/lab-1to1.yaml" >"$scratch/tag.yaml"
expect 2 "tag.yaml:[0-9]+: explicit YAML tags" "$bin" check "$scratch/tag.yaml"

# --- item 6: the import mapping file is as strict as installation files
printf 't,acc,b\n0,1,2\n0.1,2,3\n0.2,3,4\n' >"$scratch/in.csv"
printf 'time_column: t\ntime_column: x\ncolumns:\n  a_car: acc\n' >"$scratch/m1.yaml"
printf 'time_column: t\ncolumns:\n  a_car: acc\n---\ntime_column: x\n' >"$scratch/m2.yaml"
printf 'time_column: t\ntime_unit: g\ncolumns:\n  a_car: acc\n' >"$scratch/m3.yaml"
printf 'time_column: t\ncolumns:\n  a_car: acc\n  a_car: b\n' >"$scratch/m4.yaml"
expect 2 "m1.yaml:2: time_column: duplicate key" "$bin" import "$scratch/in.csv" --map "$scratch/m1.yaml" --csv "$scratch/o/i.csv"
expect 2 "m2.yaml:5: a second YAML document" "$bin" import "$scratch/in.csv" --map "$scratch/m2.yaml" --csv "$scratch/o/i.csv"
expect 2 "unknown time unit 'g'" "$bin" import "$scratch/in.csv" --map "$scratch/m3.yaml" --csv "$scratch/o/i.csv"
expect 2 "a_car: named twice under columns" "$bin" import "$scratch/in.csv" --map "$scratch/m4.yaml" --csv "$scratch/o/i.csv"

# --- item 7 (import): too few rows, decreasing time, overflowing scale, a second 't'
printf 't,acc\n' >"$scratch/i0.csv"
printf 't,acc\n0,1\n' >"$scratch/i1.csv"
printf 't,acc\n0,1\n1,2\n0.5,3\n' >"$scratch/idec.csv"
printf 't,acc\n0,1\n1,2\n2,3\n' >"$scratch/i3.csv"
expect 2 "0 data rows \(no data\); a time series needs at least 2" "$bin" import "$scratch/i0.csv" --map-column a_car=acc --csv "$scratch/o/i.csv"
expect 2 "1 data rows \(a single row\); a time series needs at least 2" "$bin" import "$scratch/i1.csv" --map-column a_car=acc --csv "$scratch/o/i.csv"
expect 2 "does not increase at data row 3" "$bin" import "$scratch/idec.csv" --map-column a_car=acc --csv "$scratch/o/i.csv"
expect 2 "a_car = 1e\+308 \* \(2 - 0\) overflows at data row 2" "$bin" import "$scratch/i3.csv" --map-column 'a_car=acc*1e308' --csv "$scratch/o/i.csv"
expect 2 "'t' is the output's time column" "$bin" import "$scratch/i3.csv" --map-column t=acc --csv "$scratch/o/i.csv"

# --- item 7: smaller ones
printf 't,x\n0,\001\377\376\033[31m\n' >"$scratch/bin.csv"
expect 2 "not a number '\\\\x01\\\\xFF\\\\xFE\\\\x1B\[31m'" "$bin" psd "$scratch/bin.csv" --column x
printf 't,x\n0,1\n1,2\n' | "$bin" psd - --column y >"$out" 2>&1
grep -q "<stdin>: no column 'y'" "$out" || fail "stdin not named <stdin>: $(cat "$out")"
expect 2 "i3.csv: column 'acc': 3 samples are too few for a spectrum" "$bin" psd "$scratch/i3.csv" --column acc --fs 10 \
  --csv "$scratch/o/p.csv"

"$bin" sweep --from 5 --to 1 --points 3 --csv "$scratch/sw.csv" >"$out" 2>&1 || fail "sweep --from 5 --to 1: $(cat "$out")"
grep -q "the sweep runs downwards, from 5 to 1" "$out" || fail "descending sweep not mentioned: $(cat "$out")"

# --- item 4: no NaN or inf with exit 0
awk 'BEGIN { pi = atan2(0, -1); print "t,x"; for (i = 0; i < 10000; i++) { t = i / 1000;
  printf "%.9g,%.12g\n", t, 1.1 * sin(2 * pi * 5 * t + 0.3) } }' >"$scratch/hp.csv"
for fc in 1e-6 1e-4; do
  "$bin" filter "$scratch/hp.csv" --column x --highpass $fc --csv "$scratch/hp_out.csv" >"$out" 2>&1 ||
    fail "filter --highpass $fc exited $?: $(cat "$out")"
  # the 5 Hz tone passes unchanged up to a constant offset (cut-off far below 1 / duration)
  awk -F, 'NR > 1 { pi = atan2(0, -1); d = $2 - 1.1 * sin(2 * pi * 5 * $1 + 0.3); if (NR == 2) d0 = d;
    if (d != d || (d - d0) > 0.02 || (d0 - d) > 0.02 || d0 > 2.2 || d0 < -2.2) { print $0; exit 1 } }' \
    "$scratch/hp_out.csv" || fail "filter --highpass $fc: not the tone plus an offset"
done
awk 'BEGIN { print "t,x"; for (i = 0; i < 4096; i++) printf "%.6g,%s\n", i / 1000, (i % 2 ? "1e308" : "-1e308") }' \
  >"$scratch/huge.csv"
expect 1 "numerical failure" "$bin" psd "$scratch/huge.csv" --column x --csv "$scratch/o/p.csv"
expect 1 "numerical failure" "$bin" filter "$scratch/huge.csv" --column x --lowpass 100 --csv "$scratch/o/f.csv"

# --- simulate --duration 1e4: refused with its estimate before it starts (it grew to 3 GB)
expect 2 "the time series of 2.05e\+07 samples needs about 2.9 GiB" \
  "$bin" simulate --duration 1e4 --csv "$scratch/o/s.csv"

expect 1 "block 1 is nan at 0 Hz .the block.s values overflow" "$bin" spectrogram "$scratch/huge.csv" --column x --csv "$scratch/o/s.csv"
awk 'BEGIN { print "t,x"; for (i = 0; i < 8192; i++) printf "%.6g,%.6g\n", i / 1024, sin(i / 5) }' >"$scratch/norm.csv"
awk 'BEGIN { print "t,x"; for (i = 0; i < 8192; i++) printf "%.6g,%s\n", i / 1024, (i % 2 ? "1e308" : "-1e308") }' \
  >"$scratch/huge2.csv"
expect 1 "huge2.csv: value 1 of the high-passed signal is nan \(numerical failure" \
  "$bin" compare "$scratch/huge2.csv" "$scratch/norm.csv" --column x --align none --json --plot "$scratch/o/c.png"
sed 's/^\([0-9.]*\),\([0-9.]*\),[0-9.]*,/\1,\2,1e300,/' "$src/examples/suspended-mass-tests.csv" >"$scratch/ea.csv"
# a frequency of 1e300 Hz is out of range (exit 2 naming the column and the range), not an
# overflow of EA (it was exit 1, "is inf")
expect 2 "ea.csv: frequency: data row 1: 1e\+300 is outside the valid range \(0, 100000\] Hz" \
  "$bin" identify ea "$scratch/ea.csv" --json --csv "$scratch/o/ea.csv"

# --- item 5: a failing later output rolls back the earlier ones
expect 1 "/dev/null is not a directory" "$bin" simulate --csv "$scratch/o/s.csv" --json /dev/null/j.json

# --- item 5: SIGINT or SIGTERM at any moment leaves either the complete output or nothing, and
# never a temporary (the moment the signal lands varies: both outcomes are checked)
awk 'BEGIN { print "t,x"; for (i = 0; i < 400000; i++) printf "%.9g,%.9g\n", i / 1000, sin(i / 7) }' \
  >"$scratch/long.csv"
for sig in INT TERM; do
  for delay in 0.05 0.3; do
    rm -rf "$scratch/o"; mkdir -p "$scratch/o"
    "$bin" filter "$scratch/long.csv" --column x --lowpass 50 --csv "$scratch/o/f.csv" >"$out" 2>&1 &
    pid=$!
    sleep $delay
    kill -$sig $pid 2>/dev/null
    wait $pid
    rc=$?
    left=$(ls -A "$scratch/o")
    case "$rc" in
      0) [ "$left" = "f.csv" ] || fail "SIG$sig after ${delay}s, exit 0: left '$left'" ;;
      130 | 143) [ -z "$left" ] || fail "SIG$sig after ${delay}s, exit $rc: left '$left'" ;;
      *) fail "SIG$sig after ${delay}s: exit $rc: $(cat "$out")" ;;
    esac
  done
done

# an interrupted report leaves no folder (it created it) and no partial figures
for delay in 0.3 1.5; do
  rm -rf "$scratch/rep"
  "$bin" report --out "$scratch/rep/deep" >"$out" 2>&1 &
  pid=$!
  sleep $delay
  kill -INT $pid 2>/dev/null
  wait $pid
  rc=$?
  case "$rc" in
    0) [ -f "$scratch/rep/deep/index.html" ] || fail "report exit 0 without index.html" ;;
    130) [ ! -e "$scratch/rep" ] || fail "interrupted report left $(find "$scratch/rep" | head -5)" ;;
    *) fail "report interrupted after ${delay}s: exit $rc: $(tail -3 "$out")" ;;
  esac
done

# --- degenerate time columns: every command reading a recording names the file, the column
# and the cause (all stamps equal, a repeated stamp, reverse order, a single row, no rows,
# too few samples for the method)
d="$scratch/deg"
mkdir -p "$d"
printf 't,a\n1,0.1\n1,0.2\n1,0.3\n1,0.4\n' >"$d/equal.csv"
printf 't,a\n0,0.1\n0,0.2\n0.01,0.3\n0.02,0.4\n0.03,0.2\n' >"$d/repeat.csv"
printf 't,a\n0.03,0.1\n0.02,0.2\n0.01,0.3\n0,0.4\n' >"$d/reverse.csv"
printf 't,a\n0,0.1\n0.01,0.2\n0.02,0.1\n0.01,0.3\n' >"$d/back.csv"
printf 't,a\n0,0.1\n' >"$d/single.csv"
printf 't,a\n' >"$d/empty.csv"
printf 't,a\n0,0\n0.01,0\n' >"$d/two.csv"
cause_equal="equal.csv: time column 't': all 4 time stamps are equal \(1 s\)"
cause_repeat="repeat.csv: time column 't' does not increase at data row 2: time stamp 0 s repeated"
cause_reverse="reverse.csv: time column 't' does not increase: it decreases from 0.03 to 0 s"
cause_back="back.csv: time column 't' does not increase at data row 4: time goes back"
cause_single="single.csv: time column 't': 1 data rows \(a single row\)"
cause_empty="empty.csv: time column 't': 0 data rows \(no data\)"
for cmd in "psd --column a" "spectrogram --column a" "filter --column a --lowpass 10"; do
  for k in equal repeat reverse back single empty; do
    eval "pat=\$cause_$k"
    expect 2 "$pat" "$bin" $cmd "$d/$k.csv" --csv "$scratch/o/x.csv"
  done
done
for k in equal repeat reverse back single empty; do
  eval "pat=\$cause_$k"
  expect 2 "$pat" "$bin" import "$d/$k.csv" --map-column a_car=a --csv "$scratch/o/x.csv"
  expect 2 "$pat" "$bin" compare "$d/$k.csv" "$d/$k.csv" --column a
done
expect 2 "two.csv: column 'a': 2 samples are too few for a spectrum" "$bin" psd "$d/two.csv" --column a --csv "$scratch/o/x.csv"
expect 2 "two.csv: column 'a': welch: the window of a 2-sample segment is all zero" "$bin" psd "$d/two.csv" --column a --segment 2 --csv "$scratch/o/x.csv"
expect 2 "two.csv: column 'a': spectrogram: 2 samples at 100 Hz are fewer than one block" "$bin" spectrogram "$d/two.csv" --column a --csv "$scratch/o/x.csv"
expect 2 "two.csv: column 'a': filtfilt: signal of 2 samples too short" "$bin" filter "$d/two.csv" --column a --lowpass 10 --csv "$scratch/o/x.csv"
expect 2 "two.csv: column 'a': 2 rows \(too few samples\)" "$bin" compare "$d/two.csv" "$d/two.csv" --column a
expect 2 "single.csv: column 'a': 1 data rows \(a single row\)" "$bin" psd "$d/single.csv" --column a --fs 100 --csv "$scratch/o/x.csv"
# ride resamples (a repeated stamp is dropped with a warning): its causes and the location line
expect 2 "all 4 time stamps are equal \(1 s\)" "$bin" ride "$d/equal.csv" --column a
grep -q "equal.csv, column 'a', time column 't'" "$out" || fail "ride: location not named: $(cat "$out")"
expect 2 "1 samples \(a single row\)" "$bin" ride "$d/single.csv" --column a
expect 2 "time stamps decrease at sample 2" "$bin" ride "$d/reverse.csv" --column a

# --- fuzzing findings (fuzz/corpus/*/regress-*, replayed by scripts/fuzz.sh as well)
cp "$src/fuzz/corpus/uff/regress-ord-type-huge.uff" "$scratch/huge-ord.uff"
expect 2 "record 7: ordinate data type must be 2, 4" "$bin" import "$scratch/huge-ord.uff" --list
cp "$src/fuzz/corpus/uff/regress-abscissa-overflow.uff" "$scratch/abscissa.uff"
expect 2 "is not finite" "$bin" import "$scratch/abscissa.uff" --csv "$scratch/o/abscissa.csv"
cp "$src/fuzz/corpus/mat/regress-v5-flags-length.mat" "$scratch/flags.mat"
expect 2 "MAT 5: the variable at byte 128 declares more than the file holds" "$bin" import "$scratch/flags.mat" --list
cp "$src/fuzz/corpus/mat/regress-v4-damaged-header.mat" "$scratch/damaged.mat"
expect 2 "no valid MAT 4 header at byte 86" "$bin" import "$scratch/damaged.mat" --list
cp "$src/fuzz/corpus/mat/regress-v5-dims-1.9GB.mat" "$scratch/dims.mat"
expect 2 "MAT 5: the variable at byte 128 declares more than the file holds" "$bin" import "$scratch/dims.mat" --list
cp "$src/fuzz/corpus/mat/regress-v5-compressed-damaged.mat" "$scratch/zdamaged.mat"
expect 2 "MAT 5: the variable at byte 128 declares more than the file holds" "$bin" import "$scratch/zdamaged.mat" --list
printf 'vary:\n  car.mass: [70.5, heavy]\n' >"$scratch/badlist.yaml"
expect 2 "badlist.yaml:2: vary.car.mass" "$bin" study "$scratch/badlist.yaml" --case 0

[ "$fails" -eq 0 ] || { echo "$fails failure(s)" >&2; exit 1; }
echo "robust: all checks passed"
