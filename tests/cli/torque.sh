#!/usr/bin/env bash
# liftvib torque: currents built from a known i_q with a known ripple (the rig's measured
# harmonics, model-notes section 2) at a known angle, analysed with the encoder angle, the
# integrated speed and the current angle; the harmonic table must give the ripple back. Then
# a liftvib simulate run when that command exists; error cases give exit 2 and no output.
# Usage: torque.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 src=$2 scratch=$3
mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
rm -f "$scratch"/*.csv "$scratch"/*.png "$scratch"/*.json

# 14 s at 2048 Hz: rest, 2 s ramp to 6 rad/s, 8 s constant, ramp down, rest. i_d = 0,
# i_q = tau / K_t with tau = 120 + 2.0 sin(th + .3) [1x shaft] + 0.3 sin(p th + 1) [1x el]
# + 3.5 sin(2 p th - .4) + 0.3 sin(6 p th + 2) + 0.5 sin(12 p th + .7); p = 6, K_t = 10.44;
# i_a = -i_q sin(p th), b and c at -/+ 2 pi / 3 (lv_drive_dq_to_abc with i_d = 0).
rec="$scratch/run.csv"
awk 'BEGIN { fs = 2048; pi = atan2(0, -1); p = 6; kt = 10.44; W = 6.0; print "t,ia,ib,ic,omega,theta";
  th = 0.4; for (i = 0; i < 14 * fs; i++) { t = i / fs;
    if (t < 1) w = 0; else if (t < 3) w = W * (t - 1) / 2; else if (t < 11) w = W;
    else if (t < 13) w = W * (13 - t) / 2; else w = 0;
    if (i > 0) th += 0.5 * (w + wp) / fs; wp = w;
    tau = 120 + 2.0 * sin(th + 0.3) + 0.3 * sin(p * th + 1) + 3.5 * sin(2 * p * th - 0.4) \
          + 0.3 * sin(6 * p * th + 2) + 0.5 * sin(12 * p * th + 0.7);
    iq = tau / kt; ts = p * th;
    printf "%.10g,%.10g,%.10g,%.10g,%.10g,%.10g\n", t, -iq * sin(ts), -iq * sin(ts - 2 * pi / 3),
      -iq * sin(ts + 2 * pi / 3), w, th }}' >"$rec"

# expected: "order reference amplitude"; found within 1 % (the Hann interpolation is exact
# for one tone; the neighbours are > 10 bins away, leakage < 0.3 % of the weakest)
check_table() { # $1 = text output, $2 = label
  awk -v label="$2" 'BEGIN { n = split("1 m 2.0|1 e 0.3|2 e 3.5|6 e 0.3|12 e 0.5", E, "|") }
    /^ *[0-9.]+ +[0-9.e+-]+ +[0-9.]+ +[0-9.]+$/ { f[++k] = $1; a[k] = $2; oe[k] = $3; om[k] = $4 }
    END { bad = 0
      for (i = 1; i <= n; i++) { split(E[i], q, " "); hit = 0
        for (j = 1; j <= k; j++) { o = q[2] == "e" ? oe[j] : om[j]
          if (o > q[1] - 0.01 && o < q[1] + 0.01 && a[j] > 0.99 * q[3] && a[j] < 1.01 * q[3]) hit = 1 }
        if (!hit) { print label ": order " q[1] q[2] " amplitude " q[3] " not found"; bad = 1 } }
      if (k != n) { print label ": " k " harmonics listed, expected " n; bad = 1 }
      exit bad }' "$1"
}
for mode in "--angle-column theta" "--speed-column omega" ""; do
  "$bin" torque "$rec" --currents ia,ib,ic $mode >"$scratch/out" 2>&1 || fail "torque $mode exited $?: $(cat "$scratch/out")"
  check_table "$scratch/out" "torque ${mode:-(current angle)}" || fail "$(cat "$scratch/out")"
done
grep -q "offset 2.4000 rad" <("$bin" torque "$rec" --currents ia,ib,ic --speed-column omega 2>&1) ||
  fail "speed-column offset: expected p * theta0 = 2.4 rad"

# measurement import: the same run in ms, mA and rpm, mapped by a YAML description that names
# the recording; the table must be the same (units converted exactly up to printed digits)
awk -F, 'NR == 1 { print "Time_ms,IA_mA,IB_mA,IC_mA,Enc_rpm"; next }
  { printf "%.12g,%.12g,%.12g,%.12g,%.12g\n", $1 * 1000, $2 * 1000, $3 * 1000, $4 * 1000, $5 * 60 / (2 * 3.14159265358979324) }' \
  "$rec" >"$scratch/raw.csv"
cat >"$scratch/map.yaml" <<'YAML'
file: raw.csv
time_column: Time_ms
time_unit: ms
columns:
  i_a: {column: IA_mA, unit: mA}
  i_b: {column: IB_mA, unit: mA}
  i_c: {column: IC_mA, unit: mA}
  omega_m: {column: Enc_rpm, unit: rpm}
YAML
"$bin" torque --map "$scratch/map.yaml" --currents i_a,i_b,i_c --speed-column omega_m >"$scratch/out" 2>&1 ||
  fail "torque --map exited $?: $(cat "$scratch/out")"
check_table "$scratch/out" "torque --map" || fail "$(cat "$scratch/out")"
"$bin" torque "$scratch/raw.csv" --time-column Time_ms --map-column i_a=IA_mA:furlong --currents i_a,i_b,i_c \
  >"$scratch/out" 2>&1; [ $? -eq 2 ] && grep -q furlong "$scratch/out" || fail "torque --map-column with a bad unit: $(cat "$scratch/out")"

# CSV columns and the torque itself: K_t i_q reproduces tau (1e-6 N m: 10 digits written)
"$bin" torque "$rec" --currents ia,ib,ic --angle-column theta --csv "$scratch/tq.csv" \
  --plot "$scratch/tq.png" --json >"$scratch/tq.json" 2>"$scratch/err" || fail "torque --csv exited $?: $(cat "$scratch/err")"
head -1 "$scratch/tq.csv" | grep -q '^t,torque,i_d,i_q' || fail "torque CSV columns: $(head -1 "$scratch/tq.csv")"
paste -d, "$rec" "$scratch/tq.csv" | awk -F, 'NR > 1 { p = 6; th = $6;
  tau = 120 + 2.0 * sin(th + 0.3) + 0.3 * sin(p * th + 1) + 3.5 * sin(2 * p * th - 0.4) \
        + 0.3 * sin(6 * p * th + 2) + 0.5 * sin(12 * p * th + 0.7);
  d = $8 - tau; if (d < 0) d = -d; if (d > m) m = d; e = $9 < 0 ? -$9 : $9; if (e > md) md = e }
  END { if (m > 1e-6 || md > 1e-6) { print "max torque error " m ", max |i_d| " md; exit 1 } }' ||
  fail "torque time series differs from K_t i_q"
for key in '"harmonics"' '"frequency_hz"' '"amplitude"' '"order_electrical"' '"order_mechanical"'; do
  grep -q "$key" "$scratch/tq.json" || fail "torque --json lacks $key"
done
head -c 8 "$scratch/tq.png" | grep -q PNG || fail "torque --plot wrote no PNG"

# a liftvib simulate run (when the command exists): the built-in rig with its configured ripple
# (1x shaft, 1x, 2x, 6x, 12x electrical). The ripple acts on the air-gap torque; the currents
# carry the speed controller's answer to it, so K_t i_q shows every configured order (with
# closed-loop amplitudes, not the configured ones). The transform itself is checked exactly:
# i_q from i_a, i_b, i_c and omega_m equals the simulator's i_q column (10 printed digits).
if "$bin" simulate --help >/dev/null 2>&1; then
  if "$bin" simulate --csv "$scratch/sim.csv" >"$scratch/simout" 2>&1; then
    "$bin" torque "$scratch/sim.csv" --currents i_a,i_b,i_c --speed-column omega_m --fmax 150 \
      --json --csv "$scratch/simtq.csv" >"$scratch/sim.json" 2>"$scratch/err" ||
      fail "torque of simulate output: $(cat "$scratch/err")"
    for spec in "order_electrical 1" "order_electrical 2" "order_electrical 6" "order_electrical 12" "order_mechanical 1"; do
      set -- $spec
      awk -v k="\"$1\"" -v o="$2" '$1 == k":" { v = $2; gsub(/[^0-9.eE+-]/, "", v); if (v > o - 0.02 && v < o + 0.02) hit = 1 }
        END { exit !hit }' "$scratch/sim.json" || fail "simulate ripple: $1 $2 not found"
    done
    iq_col=$(head -1 "$scratch/sim.csv" | tr , '\n' | grep -n '^i_q$' | cut -d: -f1)
    paste -d, "$scratch/simtq.csv" "$scratch/sim.csv" | awk -F, -v c=$((5 + iq_col)) 'NR > 1 {
      d = $4 - $c; if (d < 0) d = -d; a = $c < 0 ? -$c : $c; if (a > m) m = a; if (d > md) md = d }
      END { if (md > 1e-7 * m + 1e-9) { print "max |i_q - simulated i_q| " md " of " m; exit 1 } }' ||
      fail "i_q from the simulated currents differs from the simulated i_q"
  else
    fail "liftvib simulate failed: $(tail -3 "$scratch/simout")"
  fi
else
  echo "note: liftvib simulate not available; simulation round trip skipped" >&2
fi

# --- errors: exit 2, one message, no output file
expect2() { # message-regex, args...
  local re=$1; shift
  "$bin" torque "$@" --csv "$scratch/bad.csv" >"$scratch/out" 2>&1; rc=$?
  [ $rc -eq 2 ] || fail "torque $* exited $rc, expected 2"
  grep -qi -e "$re" "$scratch/out" || fail "torque $*: message '$(cat "$scratch/out")' lacks '$re'"
  [ ! -e "$scratch/bad.csv" ] || fail "torque $* left an output file"
}
expect2 "no column 'ix'" "$rec" --currents ia,ib,ix
expect2 "three column names" "$rec" --currents ia,ib
expect2 "--currents" "$rec"
expect2 "either" "$rec" --currents ia,ib,ic --speed-column omega --angle-column theta
expect2 "no column 'speed'" "$rec" --currents ia,ib,ic --speed-column speed
head -200 "$rec" >"$scratch/short.csv"
expect2 "1 s" "$scratch/short.csv" --currents ia,ib,ic
expect2 "installation\|no such\|cannot" "$rec" /nonexistent.yaml --currents ia,ib,ic

[ $fails -eq 0 ] && echo "torque CLI: all checks passed"
exit $((fails > 0))
