#!/usr/bin/env bash
# liftvib modes / sweep on 2:1 installations: outputs, files, exit codes, errors.
# Usage: modal_2to1.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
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
is_png() { [ "$(head -c 8 "$1" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ]; }
lab="$src/examples/lab-2to1.yaml" mrl="$src/examples/mrl-2to1.yaml"

# modes at the level position: text with the five coordinates, then JSON
expect_rc 0 "modes text" "$bin" modes "$lab" --car-rope 5.5
# the roping said once (the name says it already)
[ "$(head -1 "$scratch/out" | grep -o '2:1' | wc -l)" -eq 1 ] || fail "modes text: roping"
grep -q "car pulley" "$scratch/out" && grep -q "counterweight pulley" "$scratch/out" ||
  fail "modes text: pulley coordinates"
expect_rc 0 "modes json" "$bin" modes "$lab" --car-rope 5.5 --json
grep -q '"roping": "2:1"' "$scratch/out" || fail "modes json: roping 2:1"
grep -q '"counterweight_rope": 5.5' "$scratch/out" || fail "modes json: l2 = 11 - l1"
# first two elastic modes at the level position: 9.6625 and 13.2523 Hz
# (thesis section 7.3: "the first two natural frequencies (at 9 Hz and 13 Hz)")
grep -q '"frequency_hz": 9.6625' "$scratch/out" || fail "modes json: 9.6625 Hz"
grep -q '"frequency_hz": 13.252' "$scratch/out" || fail "modes json: 13.252 Hz"
[ "$(grep -c '"index"' "$scratch/out")" -eq 6 ] || fail "modes json: default count 6"
[ "$(grep -c '"rigid_body": true' "$scratch/out")" -eq 1 ] || fail "modes json: one rigid-body mode"
if command -v python3 >/dev/null; then
  python3 -c '
import json, sys
d = json.load(sys.stdin)
assert d["roping"] == "2:1"
f = [m["frequency_hz"] for m in d["modes"]]
assert f[0] == 0 and all(a < b for a, b in zip(f, f[1:])), f
names = [c["name"] for c in d["coordinates"]]
assert names == ["car", "car pulley", "sheave", "counterweight", "counterweight pulley"], names
assert all(set(m["shape"]) == set(names) for m in d["modes"])
' <"$scratch/out" || fail "modes json does not parse or is inconsistent"
fi
# the same position by the counterweight rope (l2 = 2.5 m <=> l1 = 8.5 m)
"$bin" modes "$lab" --car-rope 8.5 --json >"$scratch/a.json" 2>/dev/null
expect_rc 0 "modes by counterweight rope" "$bin" modes "$lab" --counterweight-rope 2.5 --json
cmp -s "$scratch/out" "$scratch/a.json" || fail "l1 = 8.5 m and l2 = 2.5 m differ"
# mirror position with equal masses: the same frequencies (l1 = 2.5 m)
expect_rc 0 "modes mirror" "$bin" modes "$lab" --car-rope 2.5 --json
# (to 1e-12 relative: the JSON prints 16 digits, the last ones are rounding)
paste <(grep frequency_hz "$scratch/out" | tr -d ' ,' | cut -d: -f2) \
  <(grep frequency_hz "$scratch/a.json" | tr -d ' ,' | cut -d: -f2) |
  awk '{ d = $1 - $2; if (d < 0) d = -d; if (d > 1e-12 * $2) bad = 1; n++ } END { exit (bad || n != 6) }' ||
  fail "mirror positions l1 = 2.5 / 8.5 m give different frequencies"
# discrete models, any number of elements per span
expect_rc 0 "modes fe" "$bin" modes "$lab" --car-rope 5.5 --model fe --lpm-masses 40 --json
grep -q '"elements_per_span": 40' "$scratch/out" || fail "modes fe: elements"
grep -q '"frequency_hz": 9.6625' "$scratch/out" || fail "modes fe 40: 9.6625 Hz"
# LPM N=1: 5 bodies + 4 span masses = 9 DOFs
expect_rc 0 "modes lpm" "$bin" modes "$lab" --car-rope 5.5 --model lpm --lpm-masses 1 --count 20 --json
[ "$(grep -c '"index"' "$scratch/out")" -eq 9 ] || fail "lpm N=1 has 9 modes"
# shape plots, also with a fine discrete model (more points than the DPM tables)
expect_rc 0 "modes plot" "$bin" modes "$lab" --car-rope 8.5 --plot "$scratch/shapes.png"
is_png "$scratch/shapes.png" || fail "shapes.png is not a PNG"
expect_rc 0 "modes plot fine fe" "$bin" modes "$lab" --car-rope 8.5 --plot "$scratch/fe.png" \
  --compare fe --lpm-masses 200
is_png "$scratch/fe.png" || fail "fe.png is not a PNG"

# sweep over the installation's travel (l1 8.5 -> 2.3 m) with the Fig 7.5 plot
expect_rc 0 "sweep" "$bin" sweep "$lab" --csv "$scratch/s.csv" --plot "$scratch/s.png" \
  --shapes-plot "$scratch/sh.png"
head -1 "$scratch/s.csv" | grep -q "^car_rope,counterweight_rope,dpm_f1,dpm_f2,dpm_f3,dpm_f4,dpm_f5,dpm_f6,lpm_f1," ||
  fail "sweep csv header: $(head -1 "$scratch/s.csv")"
[ "$(wc -l <"$scratch/s.csv")" -eq 201 ] || fail "sweep csv rows"
sed -n 2p "$scratch/s.csv" | grep -q "^8.5,2.5," || fail "sweep starts at l1 = 8.5 m, l2 = 2.5 m"
is_png "$scratch/s.png" && is_png "$scratch/sh.png" || fail "sweep plots missing"
# a sweep point agrees with modes (l1 = 5.5 m: point 6 of 11 from 0.5 to 10.5)
expect_rc 0 "sweep whole hoist" "$bin" sweep "$lab" --from 0.5 --to 10.5 --points 11 --model dpm,fe \
  --csv "$scratch/w.csv"
f_sweep=$(sed -n 7p "$scratch/w.csv" | cut -d, -f4)
"$bin" modes "$lab" --car-rope 5.5 --json >"$scratch/m.json"
grep -q "\"frequency_hz\": ${f_sweep:0:9}" "$scratch/m.json" || fail "sweep point != modes ($f_sweep)"
# symmetric sweep: first and last rows have the same frequencies
# (12 significant digits in the CSV, rounding-level differences allowed)
paste -d, <(sed -n 2p "$scratch/w.csv" | cut -d, -f3- | tr , '\n') \
  <(sed -n 12p "$scratch/w.csv" | cut -d, -f3- | tr , '\n') |
  awk -F, '{ d = $1 - $2; if (d < 0) d = -d; if (d > 1e-11 * $2) bad = 1; n++ } END { exit (bad || n != 12) }' ||
  fail "sweep not symmetric about l1 = 5.5 m"
# by the counterweight rope
expect_rc 0 "sweep by l2" "$bin" sweep "$lab" --by counterweight-rope --from 1 --to 10 --points 4 \
  --model dpm --plot "$scratch/b.png"
is_png "$scratch/b.png" || fail "sweep by l2: plot"
# the realistic MRL lift over its travel
expect_rc 0 "sweep mrl" "$bin" sweep "$mrl" --points 50 --model dpm,fe --csv "$scratch/mrl.csv" \
  --plot "$scratch/mrl.png"
[ "$(wc -l <"$scratch/mrl.csv")" -eq 51 ] || fail "mrl sweep rows"
is_png "$scratch/mrl.png" || fail "mrl sweep plot"

# bad input: exit 2 with the valid range, no output file
expect_rc 2 "l1 outside" "$bin" modes "$lab" --car-rope 11
grep -q "(0, 11) m" "$scratch/err" && grep -q "2:1" "$scratch/err" ||
  fail "l1 outside: message lacks the range and rule ($(cat "$scratch/err"))"
expect_rc 2 "l2 outside" "$bin" modes "$lab" --counterweight-rope 12.5
expect_rc 2 "l1 zero" "$bin" modes "$lab" --car-rope 0
rm -f "$scratch/bad.csv"
expect_rc 2 "sweep outside" "$bin" sweep "$lab" --from 1 --to 11.5 --csv "$scratch/bad.csv"
[ -e "$scratch/bad.csv" ] && fail "bad sweep left a file"
sed 's/  pulley: {radius: 0.08, inertia: 0.0029}//' "$lab" >"$scratch/nopulley.yaml"
expect_rc 2 "no pulleys" "$bin" modes "$scratch/nopulley.yaml" --car-rope 5.5
grep -q "car.pulley" "$scratch/err" || fail "no pulleys: message ($(cat "$scratch/err"))"
ls -a "$scratch" | grep -q "\.tmp\." && fail "temporary files left behind"

[ "$fails" -eq 0 ] && echo "modal 2:1 CLI: all checks passed"
exit $((fails > 0))
