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
exit $((fails > 0))
