#!/usr/bin/env bash
# liftvib ride: JSON fields of the contract, values of a synthetic travel (profile known in
# closed form: speed 1.6 m/s, acceleration 0.8 m/s^2 + the low-passed 6 Hz tone), the same
# result in g as in m/s^2, the figure, and bad input (exit 2, one message, no figure).
# Usage: ride.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 scratch=$3
mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
rm -f "$scratch"/*.csv "$scratch"/*.png "$scratch"/*.json

# 22 s at 500 Hz: rest 2 s, raised-cosine ramps of 1 s, hold 1 s at 0.8 m/s^2, 10 s constant
# speed (1.6 m/s), the mirror image, rest; a 6 Hz tone of 0.05 m/s^2 during the travel.
gen() { # $1 = fs, $2 = seconds, $3 = time jitter (s)
  awk -v fs="$1" -v T="$2" -v jit="$3" 'BEGIN { pi = atan2(0, -1); print "t,a_car,az_g"; srand(3);
  for (i = 0; i <= T * fs; i++) { t = i / fs; a = 0;
    if (t > 2 && t < 3) a = 0.4 * (1 - cos(pi * (t - 2))); else if (t >= 3 && t < 4) a = 0.8;
    else if (t >= 4 && t < 5) a = 0.4 * (1 + cos(pi * (t - 4)));
    else if (t > 15 && t < 16) a = -0.4 * (1 - cos(pi * (t - 15))); else if (t >= 16 && t < 17) a = -0.8;
    else if (t >= 17 && t < 18) a = -0.4 * (1 + cos(pi * (t - 17)));
    v = (t > 2 && t < 18) ? 0.05 * sin(2 * pi * 6 * t) : 0;
    printf "%.6f,%.9g,%.9g\n", t + jit * rand(), a + v, (9.80665 + a + v) / 9.80665 }}'
}
gen 500 22 0 >"$scratch/travel.csv"

"$bin" ride "$scratch/travel.csv" --json --plot "$scratch/ride.png" >"$scratch/out.json" 2>"$scratch/err" ||
  fail "ride exited $?: $(cat "$scratch/err")"
for key in vibration_max_pk_pk vibration_a95_pk_pk acceleration_max acceleration_a95 \
  deceleration_max deceleration_a95 jerk_max speed_max speed_v95 travel_time regions \
  constant_start constant_end accel_end decel_start settings warnings; do
  grep -q "\"$key\"" "$scratch/out.json" || fail "JSON has no $key"
done
num() { grep "\"$1\":" "$2" | head -1 | sed 's/.*: *//; s/,$//'; }
near() { awk -v a="$1" -v b="$2" -v tol="$3" 'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d <= tol) }'; }
# speed 0.8 * (1 + 1) = 1.6 m/s (integration of the low-passed acceleration: 1e-3)
near "$(num speed_max "$scratch/out.json")" 1.6 0.002 || fail "speed_max $(num speed_max "$scratch/out.json")"
# acceleration 0.8 + 0.05 |H(6 Hz)|^2 (= 0.9930) on the hold: 0.8497
near "$(num acceleration_max "$scratch/out.json")" 0.8497 0.002 || fail "acceleration_max"
near "$(num deceleration_max "$scratch/out.json")" 0.8497 0.002 || fail "deceleration_max"
grep -q '"constant_speed_stage": true' "$scratch/out.json" || fail "no constant-speed stage found"
grep -q '"weighting": "Wk"' "$scratch/out.json" || fail "weighting is not Wk"
head -c 8 "$scratch/ride.png" | grep -q PNG || fail "--plot wrote no PNG"

# the same travel in g: the same values
"$bin" ride "$scratch/travel.csv" --column az_g --units g --json >"$scratch/g.json" 2>/dev/null ||
  fail "ride --units g failed"
for key in speed_max acceleration_max vibration_a95_pk_pk travel_time; do
  near "$(num $key "$scratch/g.json")" "$(num $key "$scratch/out.json")" 1e-6 ||
    fail "$key differs in g: $(num $key "$scratch/g.json") vs $(num $key "$scratch/out.json")"
done
# (the rest window may hold a fraction of a tone period next to the detected start: 1e-4)
near "$(num offset "$scratch/g.json")" 9.80665 1e-4 || fail "gravity offset $(num offset "$scratch/g.json")"

# irregular time stamps (jitter up to 0.6 ms at 2 ms steps): resampled with a warning
gen 500 22 0.0006 >"$scratch/jitter.csv"
"$bin" ride "$scratch/jitter.csv" --json >"$scratch/j.json" 2>"$scratch/err" || fail "jittered input failed"
grep -q "irregular time stamps" "$scratch/err" || fail "no resampling warning: $(cat "$scratch/err")"
grep -q '"resampled": true' "$scratch/j.json" || fail "JSON does not say resampled"
near "$(num speed_max "$scratch/j.json")" 1.6 0.01 || fail "speed_max after resampling"

# summary text without --json
"$bin" ride "$scratch/travel.csv" >"$scratch/out.txt" 2>&1 || fail "summary failed"
grep -q "vibration (Wk) constant speed: max pk-pk" "$scratch/out.txt" || fail "summary text"

# milli-g: the same A95 (~0.105 m/s^2 from the 6 Hz tone of 0.05 m/s^2, |Wk(6 Hz)| = 1.05) times
# 1000 / 9.80665 (4 significant digits printed)
"$bin" ride "$scratch/travel.csv" --ride-units mg >"$scratch/mg.txt" 2>&1 || fail "--ride-units mg failed"
mg=$(sed -n 's/^vibration (Wk) constant speed: .*A95 \([0-9.]*\) mg.*/\1/p' "$scratch/mg.txt")
si=$(sed -n 's/^vibration (Wk) constant speed: .*A95 \([0-9.]*\) m\/s².*/\1/p' "$scratch/out.txt")
awk -v m="$mg" -v s="$si" 'BEGIN { r = m / (s * 1000 / 9.80665); exit !(s > 0.1 && s < 0.115 && r > 0.999 && r < 1.001) }' ||
  fail "A95 in mg '$mg' against m/s² '$si'"
grep -q "acceleration max [0-9.]* mg" "$scratch/mg.txt" || fail "acceleration not in mg"
# limits: a pass, a fail, the verdict in text and JSON; figure with limit lines
"$bin" ride "$scratch/travel.csv" --limit a95_pk_pk=0.2 --limit jerk_max=100 >"$scratch/lim.txt" 2>&1 ||
  fail "--limit failed"
grep -q "^vibration_a95_pk_pk .* pass" "$scratch/lim.txt" || fail "limit pass row: $(cat "$scratch/lim.txt")"
grep -q "^verdict: pass" "$scratch/lim.txt" || fail "verdict pass"
"$bin" ride "$scratch/travel.csv" --limit vibration_a95_pk_pk=0.05 --json --plot "$scratch/lim.png" \
  >"$scratch/lim.json" 2>&1 || fail "--limit --json failed"
grep -q '"verdict": "fail"' "$scratch/lim.json" || fail "JSON verdict fail"
grep -q '"pass": false' "$scratch/lim.json" || fail "JSON limit row"
[ -s "$scratch/lim.png" ] || fail "no figure with limits"
# no vibration at all: the text says why there is no peak-to-peak value
awk -F, 'NR == 1 { print; next } { t = $1; v = (t > 2 && t < 18) ? 0.05 * sin(2 * atan2(0, -1) * 6 * t) : 0;
  printf "%s,%.9g,%s\n", $1, $2 - v, $3 }' "$scratch/travel.csv" >"$scratch/calm.csv"
"$bin" ride "$scratch/calm.csv" >"$scratch/calm.txt" 2>/dev/null || fail "calm travel failed"
grep -q "constant speed: max pk-pk n/a (below the 0.005 m/s² hysteresis)" "$scratch/calm.txt" ||
  fail "n/a text: $(cat "$scratch/calm.txt")"
grep -q "nan" "$scratch/calm.txt" && fail "nan in the text"

# bad input: exit 2, a message, no figure
bad() { # expected-message args...
  local msg=$1
  shift
  rm -f "$scratch/bad.png"
  "$bin" ride "$@" --plot "$scratch/bad.png" >/dev/null 2>"$scratch/err"
  local rc=$?
  [ $rc = 2 ] || fail "ride $* exited $rc, expected 2"
  grep -q "$msg" "$scratch/err" || fail "ride $*: message lacks '$msg': $(cat "$scratch/err")"
  [ ! -e "$scratch/bad.png" ] || fail "ride $* left a figure"
}
gen 30 22 0 >"$scratch/slow.csv"
bad "too low: ride quality needs at least 40 Hz" "$scratch/slow.csv"
head -500 "$scratch/travel.csv" >"$scratch/short.csv"
bad "too short" "$scratch/short.csv"
bad "no column 'acc'" "$scratch/travel.csv" --column acc
bad "expected m/s2 or g" "$scratch/travel.csv" --units mg
bad "unknown key 'a96'" "$scratch/travel.csv" --limit a96=0.1
bad "expected KEY=VALUE" "$scratch/travel.csv" --limit 0.1
bad "limit jerk_max" "$scratch/travel.csv" --limit jerk_max=-1
bad "expected m/s2 or mg" "$scratch/travel.csv" --ride-units g
bad "needs --vertical-column" "$scratch/travel.csv" --axis x
bad "no input FILE.csv" --json
awk -F, 'NR == 1 || $1 > 5' "$scratch/travel.csv" >"$scratch/late.csv"
bad "only part of a travel" "$scratch/late.csv"

[ $fails = 0 ] && echo "ride CLI: all checks passed"
exit $((fails > 0))
