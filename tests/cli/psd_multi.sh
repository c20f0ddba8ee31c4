#!/usr/bin/env bash
# psd with several columns and files: one grid, columns per series, one plot.
# Usage: psd_multi.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
# two tones of known amplitude: a = 1.0 sin(2 pi 50 t), b = 0.5 sin(2 pi 120 t), fs 1024 Hz
awk 'BEGIN { print "t,a,b"; pi = 3.141592653589793;
  for (i = 0; i < 8192; i++) { t = i / 1024; printf "%.9f,%.12f,%.12f\n", t, sin(2*pi*50*t), 0.5*sin(2*pi*120*t) } }' \
  >"$scratch/one.csv"
cp "$scratch/one.csv" "$scratch/two.csv"
"$bin" psd "$scratch/one.csv" --column a,b --csv "$scratch/ab.csv" --plot "$scratch/ab.png" \
  >/dev/null 2>"$scratch/err" || fail "psd two columns: $(cat "$scratch/err")"
head -1 "$scratch/ab.csv" | grep -q '^f,psd_a,psd_db_a,psd_b,psd_db_b$' || fail "header: $(head -1 "$scratch/ab.csv")"
[ -s "$scratch/ab.png" ] || fail "no plot"
# Parseval: sum(psd) * df is the variance, 0.5 for a and 0.125 for b
awk -F, 'NR == 2 { f0 = $1 } NR == 3 { df = $1 - f0 } NR > 1 { sa += $2; sb += $4 }
  END { va = sa * df; vb = sb * df; if (va < 0.49 || va > 0.51 || vb < 0.1225 || vb > 0.1275) exit 1 }' \
  "$scratch/ab.csv" || fail "variances of the two series are not 0.5 and 0.125"
# two files: labels carry the file name
"$bin" psd "$scratch/one.csv" "$scratch/two.csv" --column a --csv "$scratch/files.csv" >/dev/null 2>&1 ||
  fail "psd two files"
head -1 "$scratch/files.csv" | grep -q '^f,psd_one.csv:a,psd_db_one.csv:a,psd_two.csv:a,psd_db_two.csv:a$' ||
  fail "two-file header: $(head -1 "$scratch/files.csv")"
# one series keeps the contract columns
"$bin" psd "$scratch/one.csv" --column a --csv "$scratch/a.csv" >/dev/null 2>&1 || fail "psd one"
head -1 "$scratch/a.csv" | grep -q '^f,psd,psd_db$' || fail "single header"
# different sampling rates cannot share a grid
awk -F, 'NR == 1 || NR % 2 == 0' "$scratch/one.csv" >"$scratch/half.csv"
"$bin" psd "$scratch/one.csv" "$scratch/half.csv" --column a --csv "$scratch/bad.csv" >/dev/null 2>"$scratch/err"
[ $? -eq 2 ] || fail "mixed rates: expected exit 2"
grep -q "sampling rate" "$scratch/err" || fail "mixed rates message: $(cat "$scratch/err")"
[ -e "$scratch/bad.csv" ] && fail "mixed rates left a file"
"$bin" psd "$scratch/one.csv" --column a,nope --csv "$scratch/bad.csv" >/dev/null 2>&1
[ $? -eq 2 ] || fail "missing column: expected exit 2"
[ "$fails" -eq 0 ] && echo "psd multi: all checks passed"
exit $((fails > 0))
