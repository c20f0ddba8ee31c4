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
[ "$fails" -eq 0 ] && echo "simulate ride: all checks passed"
exit $((fails > 0))
