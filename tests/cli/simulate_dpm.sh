#!/bin/bash
# liftvib simulate --model dpm: summary JSON names the model, CSV columns as
# for the LPM, bad --modes (0, 13) rejected with exit 2, n = 12 runs (lab, passenger, office), --compare writes the figure
# with DPM n = 5 on the lab rig; --integrator erk|bdf accepted for the DPM (the
# solver object names it), the structured kinds (LPM only) exit 2 naming the option.
set -euo pipefail
BIN=$1; SRC=$2; OUT=$3
mkdir -p "$OUT"
"$BIN" simulate "$SRC/examples/lab-1to1.yaml" --model dpm --modes 2 --duration 2 \
  --csv "$OUT/dpm.csv" --json "$OUT/dpm.json" > /dev/null
grep -q '"model": "dpm"' "$OUT/dpm.json"
grep -q '"dpm_modes": 2' "$OUT/dpm.json"
head -1 "$OUT/dpm.csv" | grep -q 'a_car'
[ "$(wc -l < "$OUT/dpm.csv")" -gt 4000 ]
set +e
"$BIN" simulate --model dpm --modes 0 > /dev/null 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ]
set +e
"$BIN" simulate --model dpm --modes 13 > /dev/null 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ]
set +e
"$BIN" simulate --modes 3 > /dev/null 2>&1; rc=$?
set -e
[ "$rc" -eq 2 ]
"$BIN" simulate --model dpm --modes 2 --duration 1 --integrator erk --json "$OUT/erk.json" > /dev/null
grep -q '"integrator": "erk"' "$OUT/erk.json"
"$BIN" simulate --model dpm --modes 2 --duration 1 --json "$OUT/auto.json" > /dev/null
grep -q '"integrator": "bdf"' "$OUT/auto.json" # continuous control: BDF
for kind in bdf-structured bdf-gmres dirk-structured; do
  set +e
  "$BIN" simulate --model dpm --duration 1 --integrator $kind > /dev/null 2> "$OUT/err.txt"; rc=$?
  set -e
  [ "$rc" -eq 2 ]
  grep -q 'integrator' "$OUT/err.txt"
done
"$BIN" simulate "$SRC/examples/lab-1to1.yaml" --compare "$OUT/cmp" --duration 2 > "$OUT/cmp.txt" 2>&1
[ -s "$OUT/cmp-compare.png" ]
grep -q 'DPM n = 2' "$OUT/cmp.txt"
# the lab rig's n = 5 table passes the rope-mode near-crossings: no fallback to n = 3
grep -q 'DPM n = 5' "$OUT/cmp.txt"
if grep -q 'instead' "$OUT/cmp.txt"; then exit 1; fi
# quasi-static rope modes (docs/model-travel-dpm.md section 8): n = 5 on the lab rig has
# three by default, none with --quasi-static 0; a negative factor or the LPM exit 2;
# the ESDIRK with dense Newton is accepted for the DPM
"$BIN" simulate --model dpm --modes 5 --duration 0.05 --json "$OUT/qs.json" > /dev/null
grep -q '"dpm_quasi_static_modes": 3' "$OUT/qs.json"
"$BIN" simulate --model dpm --modes 5 --duration 0.05 --quasi-static 0 --integrator dirk \
  --json "$OUT/qs0.json" > /dev/null
grep -q '"dpm_quasi_static_modes": 0' "$OUT/qs0.json"
grep -q '"integrator": "dirk"' "$OUT/qs0.json"
for bad in "--model dpm --quasi-static -1" "--quasi-static 2"; do
  set +e
  "$BIN" simulate $bad --duration 0.05 > /dev/null 2> "$OUT/err.txt"; rc=$?
  set -e
  [ "$rc" -eq 2 ]
  grep -q 'quasi-static' "$OUT/err.txt"
done
# the largest documented count, 12 elastic modes, over the whole lab travel's table
"$BIN" simulate --model dpm --modes 12 --duration 0.05 --json "$OUT/n12.json" > /dev/null
grep -q '"dpm_modes": 12' "$OUT/n12.json"
# and on the passenger and office lifts (their tables over the whole travel: n = 10..12
# failed before the held-rim side modes of the table's basis)
for ex in passenger-1to1 office-45m-1to1; do
  "$BIN" simulate "$SRC/examples/$ex.yaml" --model dpm --modes 12 --duration 0.05 \
    --json "$OUT/n12-$ex.json" > /dev/null
  grep -q '"dpm_modes": 12' "$OUT/n12-$ex.json"
done
echo ok
