#!/usr/bin/env bash
# liftvib simulate: the default travel writes the CSV with the interface columns, a JSON summary
# with the documented fields, the three figures; bad options give exit 2 with one message and
# leave no output behind; a DPM on 2:1 and a DPM without modes are rejected clearly.
# Usage: simulate.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 src=$2 scratch=$3
mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

"$bin" simulate --help | grep -q "usage: liftvib simulate" || fail "--help"

# A short run (3 s: start and acceleration) at 16384 Hz with everything written.
"$bin" simulate --duration 3 --rate 16384 --csv "$scratch/sim.csv" --json "$scratch/sim.json" \
  --plot "$scratch/sim" >"$scratch/out" 2>"$scratch/err" || fail "simulate exited $?: $(cat "$scratch/err")"
[ -s "$scratch/err" ] && fail "simulate wrote to stderr: $(cat "$scratch/err")"
grep -q "energy: work" "$scratch/out" || fail "no text summary"
head -1 "$scratch/sim.csv" | grep -q "^t,car_rope,counterweight_rope,v_ref,v_car,a_car,a_cw,a_sheave,torque,torque_ripple,i_d,i_q,i_a,i_b,i_c,omega_m" ||
  fail "CSV header: $(head -1 "$scratch/sim.csv")"
rows=$(($(wc -l <"$scratch/sim.csv") - 1))
[ "$rows" -eq $((3 * 16384 + 1)) ] || fail "CSV rows $rows, expected $((3 * 16384 + 1))"
for f in speed accel torque; do
  [ -s "$scratch/sim-$f.png" ] || fail "figure sim-$f.png missing"
done
if command -v python3 >/dev/null; then
  python3 - "$scratch/sim.json" "$scratch/sim.csv" <<'PY' || fail "JSON/CSV content"
import csv, json, sys
s = json.load(open(sys.argv[1]))
for k in ["travel_time", "max_speed_error", "car_acceleration_max", "car_acceleration_rms",
          "energy_balance_residual", "solver", "energy"]:
    assert k in s, k
assert abs(s["travel_time"] - 12.55) < 1e-9, s["travel_time"]
assert s["energy_balance_residual"] < 1e-6, s["energy_balance_residual"]
assert s["solver"]["steps"] > 0
rows = list(csv.DictReader(open(sys.argv[2])))
last = rows[-1]
# signs: the car goes up (car rope shortens), omega_m > 0, the torque lifts the car
assert float(last["v_car"]) > 0.3 and float(last["omega_m"]) > 0 and float(last["torque"]) > 0
assert float(last["car_rope"]) < 6.6 and abs(float(last["car_rope"]) + float(last["counterweight_rope"]) - 8.6) < 1e-9
PY
fi

# --json - prints only the object
"$bin" simulate --duration 1 --json - >"$scratch/j" 2>&1 || fail "--json - failed"
python3 -c "import json,sys; json.load(open('$scratch/j'))" 2>/dev/null || fail "--json - is not JSON"

# bad input: exit 2, one message naming the option, no output left
check_bad() {
  local what=$1; shift
  rm -f "$scratch/bad.csv"
  "$bin" simulate "$@" --csv "$scratch/bad.csv" >/dev/null 2>"$scratch/err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$what: exit $rc, expected 2"
  grep -q -- "$what" "$scratch/err" || fail "$what: message '$(cat "$scratch/err")'"
  [ -e "$scratch/bad.csv" ] && fail "$what: output left behind"
}
# ride lines: milli-g, limits with the verdict, the jerk note (the lab's ~34 m/s^3 against its
# 1 m/s^3 profile), no nan; --quiet leaves standard error empty (the passenger lift runs > 2 s)
"$bin" simulate --ride-units mg --limit a95_pk_pk=0.15 --rate 512 >"$scratch/ride.txt" 2>"$scratch/err" ||
  fail "simulate --ride-units --limit: $(cat "$scratch/err")"
grep -q "constant speed: max pk-pk [0-9.]* mg" "$scratch/ride.txt" || fail "ride values not in mg"
grep -q "^verdict: FAIL" "$scratch/ride.txt" || fail "no verdict: $(tail -5 "$scratch/ride.txt")"
grep -q "is vibration in the 10 Hz low-pass band" "$scratch/ride.txt" || fail "no jerk note"
grep -qi "nan" "$scratch/ride.txt" && fail "nan in the text"
"$bin" simulate "$src/examples/passenger-1to1.yaml" --rate 256 --quiet >"$scratch/p.txt" 2>"$scratch/err" ||
  fail "simulate passenger --quiet"
[ -s "$scratch/err" ] && fail "--quiet: stderr not empty: $(cat "$scratch/err")"
grep -q "constant speed: max pk-pk n/a (below the 0.005 m/s² hysteresis)" "$scratch/p.txt" ||
  fail "passenger n/a text: $(grep vibration "$scratch/p.txt")"
check_bad "--limit" --limit nonsense=1
check_bad "--rate" --rate 0
check_bad "--lpm-masses" --lpm-masses -1
check_bad "--modes" --model dpm --modes 0
check_bad "--modes" --modes 5
check_bad "plain 1:1" --model dpm "$src/examples/lab-2to1.yaml"

[ $fails -eq 0 ] && echo "simulate CLI: all checks passed"
exit $((fails > 0))
