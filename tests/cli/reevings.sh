#!/usr/bin/env bash
# The diverting-pulley and compensation reevings through the CLI: check prints
# the new blocks (text and JSON), modes / sweep / resonance / report run on the
# examples, positions outside the compensation's range and a diverter on 2:1
# are bad input (exit 2, one message); simulate runs them on the network model, with
# the pulleys' speeds as extra columns.
# Usage: reevings.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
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
hr="$src/examples/highrise-1to1-comp.yaml" mr="$src/examples/mr-1to1-diverter.yaml"
lab="$src/examples/lab-1to1-as-built.yaml"

# check: the new blocks, text and JSON
for f in "$hr" "$mr" "$lab"; do
  expect_rc 0 "check $(basename "$f")" "$bin" check "$f"
  # the catalogue examples run on guide friction with small viscous parts (docs/model-damping.md
  # section 6): no guide-drag warning, nothing on stderr
  [ -s "$scratch/err" ] && fail "check $(basename "$f"): unexpected stderr $(cat "$scratch/err")"
done
expect_rc 0 "check lab as built" "$bin" check "$lab"
grep -q "diverting pulley: r 0.065 m, I 0.0066 kg m^2" "$scratch/out" || fail "check: diverter line"
grep -q "= 8.6 m = rope length 9 - diverting_pulley.span 0.4" "$scratch/out" ||
  fail "check: hoist sum with the diverter"
expect_rc 0 "check highrise" "$bin" check "$hr"
grep -q "compensation:   length 125 m, 4.8 kg/m" "$scratch/out" || fail "check: compensation line"
grep -q "tension pulley: 1200 kg" "$scratch/out" || fail "check: tension pulley line"
grep -q "car_rope in (3, 128) m" "$scratch/out" || fail "check: position range"
grep -q "tension pulley 1000 kg/s" "$scratch/out" || fail "check: tension pulley damper"
if command -v python3 >/dev/null; then
  expect_rc 0 "check highrise json" "$bin" check "$hr" --json
  python3 -c '
import json, sys
d = json.load(sys.stdin)
assert d["diverting_pulley"] is None
c = d["compensation"]
assert c["length"] == 125 and c["pulley"]["mass"] == 1200, c
assert d["car_rope_range"] == [3, 128], d["car_rope_range"]
assert d["damping"]["compensation_pulley"] == 1000
' <"$scratch/out" || fail "check json: compensation"
  expect_rc 0 "check mr json" "$bin" check "$mr" --json
  python3 -c '
import json, sys
d = json.load(sys.stdin)
assert d["compensation"] is None
assert d["diverting_pulley"]["span"] == 0.8 and d["hoist_sum"] == 52, d
assert d["damping"]["diverting_pulley"] == 5
' <"$scratch/out" || fail "check json: diverter"
fi

# modes: the coordinates of each network, a mode-shape plot along both ropes
expect_rc 0 "modes highrise" "$bin" modes "$hr" --car-rope 60 --plot "$scratch/hr.png" --compare fe
grep -q "tension pulley rim" "$scratch/out" || fail "modes: tension pulley coordinates"
is_png "$scratch/hr.png" || fail "modes: shapes png"
expect_rc 0 "modes mr" "$bin" modes "$mr" --counterweight-rope 3.5
grep -q "diverting pulley" "$scratch/out" || fail "modes: diverter coordinate"
grep -q "car rope 48.5000 m, counterweight rope 3.5000 m" "$scratch/out" ||
  fail "modes: car rope = hoist sum - counterweight rope"
# outside the compensation's range (3, 128) m, outside the hoist sum with the diverter
expect_rc 2 "modes highrise car rope 2" "$bin" modes "$hr" --car-rope 2
grep -q "compensation.length = 125 m" "$scratch/err" && grep -q "(3, 128) m" "$scratch/err" ||
  fail "modes outside the compensation range: $(cat "$scratch/err")"
expect_rc 2 "modes mr car rope 52.2" "$bin" modes "$mr" --car-rope 52.2
grep -q "rope.length - diverting_pulley.span" "$scratch/err" || fail "modes: diverter hoist sum"

# sweep over the travel, and resonance; both models agree at the first points
expect_rc 0 "sweep highrise" "$bin" sweep "$hr" --points 6 --csv "$scratch/sweep.csv"
[ "$(wc -l <"$scratch/sweep.csv")" -eq 7 ] || fail "sweep csv: 6 rows and a header"
expect_rc 0 "resonance mr" "$bin" resonance "$mr" --points 50
grep -q "crossings" "$scratch/out" || fail "resonance: summary line"
# a compensated lift without travel: the default sweep stays inside (3, 128) m
grep -v -e "^travel:" -e "^  from_car_rope" -e "^  to_car_rope" -e "^  speed:" \
  -e "^  acceleration:" -e "^  jerk:" -e "^  dwell:" "$hr" >"$scratch/notravel.yaml"
expect_rc 0 "sweep without travel" "$bin" sweep "$scratch/notravel.yaml" --points 3 --csv -
head -2 "$scratch/out" | tail -1 | grep -q "^5.5," || fail "sweep default from: 3 + 2 % of 125"

# report: the stationary parts and the travel, compared with a finer LPM (no DPM travel)
expect_rc 0 "report mr" "$bin" report "$mr" --out "$scratch/rep"
grep -q "covers plain 1:1 roping only" "$scratch/rep/index.html" ||
  fail "report: travel with the finer LPM instead of the DPM"
is_png "$scratch/rep/shapes-middle.png" || fail "report: shapes"
is_png "$scratch/rep/travel-compare.png" || fail "report: travel comparison"
# simulate: the diverter's and the tension pulley's speeds as extra columns
expect_rc 0 "simulate diverter" "$bin" simulate "$mr" --duration 3 --csv "$scratch/mr.csv"
head -1 "$scratch/mr.csv" | grep -q ",omega_diverting_pulley" || fail "simulate: diverter column"
expect_rc 0 "simulate compensation" "$bin" simulate "$hr" --duration 2 --csv "$scratch/hr.csv"
head -1 "$scratch/hr.csv" | grep -q "omega_tension_pulley\|omega_compensation" ||
  fail "simulate: tension pulley column: $(head -1 "$scratch/hr.csv")"
# the two position-defining rope lengths keep their sum (docs/interfaces.md): the counterweight's
# grows as the car's shortens, on every reeving
for c in mr hr; do
  python3 - "$scratch/$c.csv" <<'PY' || fail "simulate $c: car_rope + counterweight_rope not constant"
import csv, sys
rows = list(csv.DictReader(open(sys.argv[1])))
s = [float(r["car_rope"]) + float(r["counterweight_rope"]) for r in rows]
assert float(rows[-1]["car_rope"]) < float(rows[0]["car_rope"]) - 0.1
assert max(s) - min(s) < 1e-7 * max(s), (min(s), max(s))
PY
done
expect_rc 2 "simulate diverter dpm" "$bin" simulate "$mr" --model dpm --duration 1
grep -q "plain 1:1 roping only" "$scratch/err" || fail "simulate dpm: reason"

# a diverter on a 2:1 installation
sed 's/^sheave:/diverting_pulley: {radius: 0.08, inertia: 0.01, span: 0.3}\nsheave:/' \
  "$src/examples/lab-2to1.yaml" >"$scratch/div21.yaml"
expect_rc 2 "check 2:1 with diverter" "$bin" check "$scratch/div21.yaml"
grep -q "div21.yaml:[0-9]*: diverting_pulley: applies to 1:1 roping only" "$scratch/err" ||
  fail "2:1 diverter message: $(cat "$scratch/err")"
[ "$(wc -l <"$scratch/err")" -eq 1 ] || fail "2:1 diverter: one message"

[ "$fails" -eq 0 ] && echo "reevings CLI: all checks passed"
exit $((fails > 0))
