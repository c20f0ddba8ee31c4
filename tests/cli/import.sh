#!/usr/bin/env bash
# liftvib import: a recording in other names and units (g, rpm, ms) comes back as the
# liftvib series it was made from; analysis commands read the result.
# Usage: import.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
"$bin" simulate --rate 512 --csv "$scratch/sim.csv" >/dev/null 2>&1 || fail "simulate"
# a "recording": time in ms, car acceleration in g plus gravity, shaft speed in rpm
awk -F, 'NR == 1 { for (i = 1; i <= NF; i++) c[$i] = i; print "time_ms,AccZ,Enc,Extra"; next }
  { printf "%.6f,%.12g,%.12g,7\n", 1000 * $c["t"], 1 + $c["a_car"] / 9.80665, $c["omega_m"] * 60 / (2 * 3.141592653589793) }' \
  "$scratch/sim.csv" >"$scratch/rec.csv"
cat >"$scratch/map.yaml" <<'Y'
file: rec.csv
time_column: time_ms
time_unit: ms
columns:
  a_car: {column: AccZ, unit: g}
  omega_m: {column: Enc, unit: rpm}
Y
"$bin" import --map "$scratch/map.yaml" --csv "$scratch/imp.csv" 2>"$scratch/err" || fail "import yaml: $(cat "$scratch/err")"
head -1 "$scratch/imp.csv" | grep -q "^t,a_car,omega_m" || fail "columns: $(head -1 "$scratch/imp.csv")"
grep -q "Extra" <(head -1 "$scratch/imp.csv") || fail "unmapped column not passed through"
# the same through the command line
"$bin" import "$scratch/rec.csv" --map-column a_car=AccZ:g --map-column omega_m=Enc:rpm \
  --time-column time_ms --time-unit ms --csv "$scratch/imp2.csv" 2>/dev/null || fail "import command line"
cmp -s "$scratch/imp.csv" "$scratch/imp2.csv" || fail "YAML and command-line mappings differ"
if command -v python3 >/dev/null; then
  python3 - "$scratch/sim.csv" "$scratch/imp.csv" <<'PY' || fail "converted values differ from the originals"
import csv, sys
a = list(csv.DictReader(open(sys.argv[1]))); b = list(csv.DictReader(open(sys.argv[2])))
assert len(a) == len(b)
for ra, rb in zip(a[::50], b[::50]):
    assert abs(float(ra["t"]) - float(rb["t"])) < 1e-9
    # a_car carries +1 g now (the sensor sees gravity)
    assert abs(float(ra["a_car"]) + 9.80665 - float(rb["a_car"])) < 1e-8 * 10
    assert abs(float(ra["omega_m"]) - float(rb["omega_m"])) < 1e-8 * max(1, abs(float(ra["omega_m"])))
PY
fi
# ride on the import (gravity offset removed) equals ride on the simulation
"$bin" ride "$scratch/imp.csv" --json >"$scratch/r1.json" 2>/dev/null || fail "ride on the import"
"$bin" ride "$scratch/sim.csv" --no-offset --json >"$scratch/r2.json" 2>/dev/null || fail "ride on the simulation"
if command -v python3 >/dev/null; then
  python3 -c '
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
# The weighted vibration (0.4 Hz high-pass) does not see the offset: equal to rounding.
assert abs(a["vibration_max_pk_pk"] - b["vibration_max_pk_pk"]) <= 1e-3 * b["vibration_max_pk_pk"]
# The rest level (1 g) is estimated from the rest before and after the travel, where the
# simulated car still rings by a few mm/s^2: acceleration and speed agree to that.
assert abs(a["acceleration_max"] - b["acceleration_max"]) <= 0.01, (a["acceleration_max"], b["acceleration_max"])
assert abs(a["speed_max"] - b["speed_max"]) <= 0.01 * b["speed_max"], (a["speed_max"], b["speed_max"])
assert abs(a["travel_time"] - b["travel_time"]) <= 0.05, (a["travel_time"], b["travel_time"])' "$scratch/r1.json" "$scratch/r2.json" ||
    fail "ride of the import differs from ride of the simulation"
fi
# a stated sampling rate instead of a time column
cut -d, -f2,3 "$scratch/rec.csv" >"$scratch/notime.csv"
"$bin" import "$scratch/notime.csv" --map-column a_car=AccZ:g --fs 512 --csv "$scratch/imp3.csv" 2>/dev/null ||
  fail "import --fs"
sed -n 3p "$scratch/imp3.csv" | grep -q "^0.001953125," || fail "t from --fs: $(sed -n 3p "$scratch/imp3.csv")"
# errors: exit 2 and no output
for args in "--map-column a_car=AccZ:furlong" "--map-column a_car=Nope:g" ""; do
  rm -f "$scratch/bad.csv"
  "$bin" import "$scratch/rec.csv" $args --time-column time_ms --csv "$scratch/bad.csv" >/dev/null 2>&1
  [ $? -eq 2 ] || fail "import $args: expected exit 2"
  [ -e "$scratch/bad.csv" ] && fail "import $args left a file"
done
[ "$fails" -eq 0 ] && echo "import: all checks passed"
exit $((fails > 0))
