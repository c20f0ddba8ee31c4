#!/usr/bin/env bash
# liftvib modes / sweep as a user runs them: outputs, files, exit codes, errors.
# Usage: modal.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 src=$2 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
expect_rc() { # expected-rc description command...
  local want=$1 what=$2
  shift 2
  "$@" >"$scratch/out" 2>"$scratch/err"
  local rc=$?
  [ "$rc" -eq "$want" ] || fail "$what: exit $rc, expected $want ($(head -c 300 "$scratch/err"))"
}

# --help for both commands
expect_rc 0 "modes --help" "$bin" modes --help
grep -q -- "--counterweight-rope" "$scratch/out" || fail "modes --help lacks options"
expect_rc 0 "sweep --help" "$bin" sweep --help

# modes --json on the default installation: the interfaces example (9.2499 Hz).
expect_rc 0 "modes json" "$bin" modes --car-rope 6.6 --json
grep -q '"roping": "1:1"' "$scratch/out" || fail "modes json: roping"
grep -q '"model": "dpm"' "$scratch/out" || fail "modes json: model"
grep -q '"counterweight_rope": 2' "$scratch/out" || fail "modes json: counterweight_rope"
grep -q '"frequency_hz": 9.2499' "$scratch/out" || fail "modes json: 9.2499 Hz"
[ "$(grep -c '"index"' "$scratch/out")" -eq 6 ] || fail "modes json: default count 6"
if command -v python3 >/dev/null; then
  python3 -c 'import json,sys; d=json.load(sys.stdin); assert d["modes"][0]["frequency_hz"]==0' \
    <"$scratch/out" || fail "modes json does not parse or rigid mode is not first"
fi
# the same position given by the other rope, and by a file
expect_rc 0 "modes by counterweight rope" "$bin" modes "$src/examples/lab-1to1.yaml" --counterweight-rope 2.0 --json
grep -q '"frequency_hz": 9.2499' "$scratch/out" || fail "modes by counterweight rope: 9.2499 Hz"
# LPM N=1 gives 5 modes only (5 DOF), FE many
expect_rc 0 "modes lpm" "$bin" modes --car-rope 6.6 --model lpm --lpm-masses 1 --count 8 --json
[ "$(grep -c '"index"' "$scratch/out")" -eq 5 ] || fail "lpm N=1 has 5 modes"
expect_rc 0 "modes fe fmax" "$bin" modes --car-rope 6.6 --model fe --lpm-masses 50 --fmax 750 --json
[ "$(grep -c '"index"' "$scratch/out")" -eq 6 ] || fail "fe: 6 modes below 750 Hz"
# a shape plot
expect_rc 0 "modes plot" "$bin" modes --car-rope 6.6 --plot "$scratch/shapes.png"
[ "$(head -c 8 "$scratch/shapes.png" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] ||
  fail "shapes.png is not a PNG"

# bad input: exit 2, one message, no output file
# no position: the travel block's start (6.6 m on the default rig: 9.2499 Hz as above)
expect_rc 0 "no position" "$bin" modes --json
grep -q '"car_rope": 6.6' "$scratch/out" || fail "no position: not the travel start"
grep -q '"frequency_hz": 9.2499' "$scratch/out" || fail "no position: 9.2499 Hz"
expect_rc 0 "modes text" "$bin" modes
[ "$(head -1 "$scratch/out" | grep -o '1:1' | wc -l)" -eq 1 ] || fail "modes heading: roping not said once"
expect_rc 2 "both positions" "$bin" modes --car-rope 3 --counterweight-rope 3
expect_rc 2 "outside rope" "$bin" modes --car-rope 9.0
grep -q "8.6" "$scratch/err" || fail "outside rope: message lacks the valid range"
expect_rc 2 "bad number" "$bin" modes --car-rope abc
grep -q -- "--car-rope" "$scratch/err" || fail "bad number: message lacks the option"
expect_rc 2 "bad model" "$bin" modes --car-rope 3 --model xyz
expect_rc 2 "bad count" "$bin" modes --car-rope 3 --count 0
expect_rc 2 "unknown option" "$bin" modes --car-rope 3 --colour red
expect_rc 2 "missing file" "$bin" modes "$scratch/nope.yaml" --car-rope 3
expect_rc 2 "unknown command" "$bin" frobnicate

# sweep: CSV and plot files, columns per model
expect_rc 0 "sweep" "$bin" sweep --from 1 --to 7 --points 25 --count 4 --csv "$scratch/s.csv" \
  --plot "$scratch/s.png" --shapes-plot "$scratch/sh.png"
head -1 "$scratch/s.csv" | grep -q "^car_rope,counterweight_rope,dpm_f1,dpm_f2,dpm_f3,dpm_f4,lpm_f1," ||
  fail "sweep csv header: $(head -1 "$scratch/s.csv")"
[ "$(wc -l <"$scratch/s.csv")" -eq 26 ] || fail "sweep csv rows"
[ -s "$scratch/s.png" ] && [ -s "$scratch/sh.png" ] || fail "sweep plots missing"
# the sweep agrees with modes at one of its points (car rope 4.0 m: point 13)
f_sweep=$(sed -n 14p "$scratch/s.csv" | cut -d, -f4)
"$bin" modes --car-rope 4 --json >"$scratch/m.json"
grep -q "\"frequency_hz\": ${f_sweep:0:9}" "$scratch/m.json" || fail "sweep point != modes ($f_sweep)"
# CSV to stdout when no file is given
expect_rc 0 "sweep stdout" "$bin" sweep --from 2 --to 3 --points 3 --model dpm
[ "$(wc -l <"$scratch/out")" -eq 4 ] || fail "sweep to stdout"
# bad sweep input leaves no file behind
rm -f "$scratch/bad.csv"
expect_rc 2 "sweep bad range" "$bin" sweep --from 1 --to 20 --csv "$scratch/bad.csv"
[ -e "$scratch/bad.csv" ] && fail "bad sweep left a file"
expect_rc 2 "sweep bad model list" "$bin" sweep --model dpm,dpm
expect_rc 2 "sweep bad by" "$bin" sweep --by car
ls -a "$scratch" | grep -q "\.tmp\." && fail "temporary files left behind"

[ "$fails" -eq 0 ] && echo "modal CLI: all checks passed"
exit $((fails > 0))
