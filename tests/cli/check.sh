#!/usr/bin/env bash
# liftvib check: every example validates (exit 0), bad files give exit 2 with one message
# "FILE:LINE: key: ..." on stderr, a missing file gives exit 2 naming the path.
# Usage: check.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 src=$2 scratch=$3
mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }

for f in "$src"/examples/lab-1to1.yaml "$src"/examples/lab-2to1.yaml \
         "$src"/examples/passenger-1to1.yaml "$src"/examples/mrl-2to1.yaml; do
  out=$("$bin" check "$f" 2>"$scratch/err") || fail "check $f exited $?: $(cat "$scratch/err")"
  grep -q "^roping:" <<<"$out" || fail "check $f: no summary"
  [ -s "$scratch/err" ] && fail "check $f wrote to stderr: $(cat "$scratch/err")"
done
# the guide-drag warning: mrl-2to1 with its former viscous guides, 500 + 300 kg/s at 1 m/s, 53 %
# of the out-of-balance force (the example now has guide friction and no warning)
sed -e 's/^  car_guides: .*/  car_guides: 500/' -e 's/^  counterweight_guides: .*/  counterweight_guides: 300/' \
  "$src/examples/mrl-2to1.yaml" >"$scratch/mrl-viscous.yaml"
"$bin" check "$scratch/mrl-viscous.yaml" >/dev/null 2>"$scratch/err" || fail "check mrl-viscous exited $?"
grep -q "viscous guide drag.* 53 % of the static out-of-balance" "$scratch/err" ||
  fail "check mrl-viscous: no guide-drag warning: $(cat "$scratch/err")"

# The default and the lab file print the same summary apart from the source line.
a=$("$bin" check | grep -v '^installation:') || fail "check (default) failed"
b=$("$bin" check "$src/examples/lab-1to1.yaml" | grep -v '^installation:')
[ "$a" = "$b" ] || fail "default and examples/lab-1to1.yaml differ"
grep -q "equivalent mass I/r^2 80.12 kg" <<<"$a" || fail "sheave equivalent mass missing"
grep -q "hoist sum:.*11 m" <<<"$("$bin" check "$src/examples/lab-2to1.yaml")" ||
  fail "2:1 hoist sum 11 m missing"

# --json: one object with the derived fields.
json=$("$bin" check --json "$src/examples/lab-2to1.yaml") || fail "check --json failed"
grep -q '"hoist_sum": 11' <<<"$json" || fail "--json lacks hoist_sum 11: $json"
grep -q '"roping": "2:1"' <<<"$json" || fail "--json lacks roping"
if command -v python3 >/dev/null; then
  python3 -c 'import json,sys; json.load(sys.stdin)' <<<"$json" || fail "--json is not valid JSON"
fi

# Bad files: exit 2 and "file:line: key" on stderr.
good="$src/examples/lab-1to1.yaml"
expect_bad() { # name sed-expression expected-stderr-fragment
  local file="$scratch/$1.yaml"
  sed "$2" "$good" >"$file"
  "$bin" check "$file" >/dev/null 2>"$scratch/err"
  local rc=$?
  [ $rc -eq 2 ] || fail "$1: exit $rc, expected 2"
  grep -qF "$file:$3" "$scratch/err" || fail "$1: stderr lacks '$file:$3': $(cat "$scratch/err")"
  [ "$(wc -l <"$scratch/err")" -eq 1 ] || fail "$1: expected one line on stderr"
}
expect_bad typo 's/^  length: 8.6/  lenght: 8.6/' "12: rope.lenght: unknown key 'lenght' (did you mean 'length'?)"
expect_bad negative-mass 's/^  mass: 70.5 /  mass: -70.5 /' "14: car.mass: must be > 0 kg"
expect_bad nan 's/^  radius: 0.065 /  radius: .nan /' "18: sheave.radius: must be a finite number"
expect_bad pulley-1to1 's/^  mass: 33.0 /  mass: 33.0\n  pulley: {radius: 0.08, inertia: 0.0029}/' \
  "17: counterweight.pulley: applies to 2:1 roping only"
expect_bad syntax 's/^rope:/rope: [/' "11: YAML syntax error"

# A missing file: exit 2 and its path in the message.
"$bin" check "$scratch/no-such-file.yaml" >/dev/null 2>"$scratch/err"
rc=$?
[ $rc -eq 2 ] || fail "missing file: exit $rc, expected 2"
grep -qF "$scratch/no-such-file.yaml" "$scratch/err" || fail "missing file: path not named"

# Usage errors.
"$bin" check --bogus >/dev/null 2>&1
[ $? -eq 2 ] || fail "unknown option should exit 2"
"$bin" check --help >/dev/null || fail "--help should exit 0"

[ $fails -eq 0 ] && echo "check.sh: all passed"
exit $((fails > 0))
