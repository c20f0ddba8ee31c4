#!/bin/bash
# damping.modal_modes (docs/installation-file.md, docs/model-damping.md): a bad value is an
# input error (exit 2, one "FILE:LINE: damping.modal_modes: ..." line on stderr) for check and
# simulate; a good one is accepted and the simulation runs with it.
bin=$1 src=$2 scratch=$3
mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
good="$src/examples/lab-1to1.yaml"
for bad in 0 2.5 many -1; do
  file="$scratch/modes-$bad.yaml"
  sed "s/^  sheave: 3.0 .*/  sheave: 3.0\n  modal_modes: $bad/" "$good" >"$file"
  for cmd in check simulate; do
    "$bin" $cmd "$file" >/dev/null 2>"$scratch/err"
    rc=$?
    [ $rc -eq 2 ] || fail "$cmd modal_modes $bad: exit $rc, expected 2"
    want="must be a whole number in [1, 10000], got $bad"
    [ "$bad" = many ] && want="expected a number, got the string 'many'"
    grep -qF "$file:25: damping.modal_modes: $want" "$scratch/err" ||
      fail "$cmd modal_modes $bad: stderr: $(cat "$scratch/err")"
    [ "$(wc -l <"$scratch/err")" -eq 1 ] || fail "$cmd modal_modes $bad: expected one line on stderr"
  done
done
file="$scratch/modes-2.yaml"
sed "s/^  sheave: 3.0 .*/  sheave: 3.0\n  modal_modes: 2/" "$good" >"$file"
"$bin" check "$file" >/dev/null 2>"$scratch/err" || fail "check modal_modes 2: $(cat "$scratch/err")"
"$bin" simulate "$file" --duration 1 --json "$scratch/s.json" >/dev/null 2>"$scratch/err" ||
  fail "simulate modal_modes 2: $(cat "$scratch/err")"
"$bin" check "$file" --json >"$scratch/c.json" 2>/dev/null &&
  grep -q '"modal_modes": *2' "$scratch/c.json" || fail "check --json: no modal_modes 2"

# --no-modal-damping: point dampers only in both models. The LPM's JSON then
# reports no modal table, and LPM N = 1 and DPM n = 3 (whose elastic modes the
# 5-DOF model also has) agree closely; with modal damping on, the LPM's
# constant-speed RMS is lower (the excess damps the car-side modes).
rms() { sed -n 's/.*"car_acceleration_rms": *\([-0-9.e+]*\).*/\1/p' "$1"; }
"$bin" simulate --duration 6 --json "$scratch/md.json" >/dev/null 2>&1 || fail "simulate"
"$bin" simulate --duration 6 --no-modal-damping --json "$scratch/pd.json" >/dev/null 2>&1 ||
  fail "simulate --no-modal-damping"
"$bin" simulate --model dpm --modes 3 --duration 6 --no-modal-damping \
  --json "$scratch/pd_dpm.json" >/dev/null 2>&1 || fail "simulate --model dpm --no-modal-damping"
grep -q '"table_nodes": *0' "$scratch/pd.json" || fail "--no-modal-damping: the LPM built a table"
grep -q '"table_nodes": *[1-9]' "$scratch/md.json" || fail "modal damping: no table in the JSON"
awk -v a="$(rms "$scratch/md.json")" -v b="$(rms "$scratch/pd.json")" \
  'BEGIN { exit !(a > 0 && a < b) }' || fail "modal damping did not lower the cruise RMS"
awk -v a="$(rms "$scratch/pd.json")" -v b="$(rms "$scratch/pd_dpm.json")" \
  'BEGIN { d = a - b; if (d < 0) d = -d; exit !(d < 1e-2 * a) }' ||
  fail "point dampers only: LPM N = 1 and DPM n = 3 RMS differ by more than 1 %"
exit $((fails > 0))
