#!/usr/bin/env bash
# Issue 18 reproducers: hostile and extreme input gives one clear message and exit 2 (or a
# numerical failure, exit 1), memory is bounded before allocation, no NaN/inf is written, and
# no output or temporary is left behind by a failed or interrupted command.
# Usage: robust.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 src=$2 scratch=$3
mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
rm -rf "${scratch:?}"/*
out="$scratch/out"

# expect CODE PATTERN CMD...: exit code CODE, stderr matching PATTERN, nothing left in $scratch/o
expect() {
  local code=$1 pat=$2
  shift 2
  rm -rf "$scratch/o"
  mkdir -p "$scratch/o"
  "$@" >"$out" 2>&1
  local rc=$?
  [ "$rc" = "$code" ] || fail "$* exited $rc, expected $code: $(head -c 600 "$out")"
  grep -Eq -- "$pat" "$out" || fail "$*: message does not match '$pat': $(head -c 600 "$out")"
  [ -z "$(ls -A "$scratch/o")" ] || fail "$*: left $(ls -A "$scratch/o")"
}

# --- item 1: resampling bounded before allocation (was 3.9 GB, 800 GB, size_t overflow)
printf 't,a_car\n0,0\n1e-6,0\n2e-6,0\n100,0\n' >"$scratch/r1.csv"
printf 't,a_car\n0,0\n1e-9,0\n2e-9,0\n100,0\n' >"$scratch/r2.csv"
printf 't,a_car\n0,0\n1e-15,0\n2e-15,0\n1e6,0\n' >"$scratch/r3.csv"
for f in r1 r2 r3; do
  expect 2 "interpolated across gaps" "$bin" ride "$scratch/$f.csv" --json
done

# --- item 3: PSD sizes checked against the signal and the budget before allocating
awk 'BEGIN { print "t,x"; for (i = 0; i < 4096; i++) printf "%.6g,%.6g\n", i / 1000, sin(i / 10) }' \
  >"$scratch/s.csv"
expect 2 "shorter than one segment" "$bin" psd "$scratch/s.csv" --column x --segment 67108864 \
  --csv "$scratch/o/p.csv"
expect 2 "needs about 24 GiB, more than the memory budget of 2 GiB" \
  "$bin" psd "$scratch/s.csv" --column x --nfft 1073741824 --csv "$scratch/o/p.csv"
expect 2 "burg .* needs about .*memory budget of 1 MiB" \
  "$bin" psd "$scratch/s.csv" --column x --method burg --nfft 65536 --max-memory 1M \
  --csv "$scratch/o/p.csv"
expect 2 "max-memory 'lots'" "$bin" psd "$scratch/s.csv" --column x --max-memory lots
# constant signal: no -inf dB
awk 'BEGIN { print "t,x"; for (i = 0; i < 4096; i++) printf "%.6g,3\n", i / 1000 }' >"$scratch/c.csv"
expect 2 "x is constant" "$bin" psd "$scratch/c.csv" --column x --csv "$scratch/o/p.csv"

[ "$fails" -eq 0 ] || { echo "$fails failure(s)" >&2; exit 1; }
echo "robust: all checks passed"
