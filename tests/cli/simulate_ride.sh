#!/usr/bin/env bash
# The simulate summary carries the ISO 18738-1 values of the simulated car acceleration,
# identical to `liftvib ride` on the simulation's CSV, and consistent with the reference
# travel (speed and travel time).
# Usage: simulate_ride.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
"$bin" simulate --rate 1024 --csv "$scratch/sim.csv" --json "$scratch/sim.json" >/dev/null 2>"$scratch/err" ||
  fail "simulate: $(cat "$scratch/err")"
for k in vibration_max_pk_pk vibration_a95_pk_pk acceleration_max acceleration_a95 deceleration_max \
  deceleration_a95 jerk_max speed_max speed_v95 travel_time regions; do
  grep -q "\"$k\"" "$scratch/sim.json" || fail "simulate summary lacks ride.$k"
done
"$bin" ride "$scratch/sim.csv" --no-offset --json >"$scratch/ride.json" 2>/dev/null || fail "ride on the simulation"
if command -v python3 >/dev/null; then
  python3 - "$scratch/sim.json" "$scratch/ride.json" <<'PY' || fail "ride values inconsistent"
import json, sys
s = json.load(open(sys.argv[1])); r = json.load(open(sys.argv[2]))
ride = s["ride"]
for k in ["vibration_max_pk_pk", "vibration_a95_pk_pk", "acceleration_max", "jerk_max", "speed_max", "travel_time"]:
    assert abs(ride[k] - r[k]) <= 1e-6 * max(1.0, abs(r[k])), (k, ride[k], r[k])
# the speed integrated from the acceleration matches the simulated travel (vibration adds a few %)
assert abs(ride["speed_max"] - s["speed_peak"]) < 0.05 * s["speed_peak"], (ride["speed_max"], s["speed_peak"])
assert abs(ride["travel_time"] - s["travel_time"]) < 0.1, (ride["travel_time"], s["travel_time"])
PY
fi
# limits and verdict in simulate --json as in ride --json (same field names, same values)
"$bin" simulate --rate 1024 --limit a95_pk_pk=0.15 --limit jerk_max=100 --json "$scratch/lim.json" \
  >/dev/null 2>"$scratch/err" || fail "simulate --limit --json: $(cat "$scratch/err")"
"$bin" ride "$scratch/sim.csv" --no-offset --limit a95_pk_pk=0.15 --limit jerk_max=100 --json \
  >"$scratch/ride_lim.json" 2>/dev/null || fail "ride --limit on the simulation"
"$bin" simulate --rate 1024 --duration 2 --json "$scratch/short.json" >/dev/null 2>&1 ||
  fail "simulate --duration --json"
if command -v python3 >/dev/null; then
  python3 - "$scratch/sim.json" "$scratch/lim.json" "$scratch/ride_lim.json" "$scratch/short.json" <<'PY' || fail "simulate limits and verdict"
import json, sys
plain, s, r, short = (json.load(open(a)) for a in sys.argv[1:5])
# no limits: an empty list and no verdict, as ride --json
assert plain["ride"]["limits"] == [] and plain["ride"]["verdict"] is None, plain["ride"]
sl, rl = s["ride"]["limits"], r["limits"]
assert [x["key"] for x in sl] == [x["key"] for x in rl] == ["vibration_a95_pk_pk", "jerk_max"], (sl, rl)
for a, b in zip(sl, rl):
    assert a["limit"] == b["limit"] and a["pass"] == b["pass"], (a, b)
    assert abs(a["value"] - b["value"]) <= 1e-6 * max(1.0, abs(b["value"])), (a, b)
# the lab rig's 1.4 m/s^2 against 0.15: fails; its jerk (34 m/s^3) passes 100
assert [x["pass"] for x in sl] == [False, True], sl
assert s["ride"]["verdict"] == r["verdict"] == "fail", (s["ride"]["verdict"], r["verdict"])
assert s["ride"]["jerk_over_profile"] > 1.5, s["ride"]
# a run cut short has no ride object at all
assert short["ride"] is None and "ride_error" in short, short
PY
fi
[ "$fails" -eq 0 ] && echo "simulate ride: all checks passed"
exit $((fails > 0))
