#!/usr/bin/env bash
# liftvib filter, psd, spectrogram: outputs as documented (columns, band, scaling checked
# against closed forms: tone frequency, Parseval, filter gain), and bad input gives exit 2
# with one message and no output file.
# Usage: signal.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 scratch=$3
mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
rm -f "$scratch"/*.csv "$scratch"/*.png

# 4 s at 2048 Hz: a 50 Hz tone of amplitude 1 plus a 300 Hz tone of amplitude 0.5.
rec="$scratch/rec.csv"
awk 'BEGIN { fs = 2048; pi = atan2(0, -1); print "t,a,b";
  for (i = 0; i < 4 * fs; i++) { t = i / fs;
    printf "%.12g,%.12g,%.12g\n", t, sin(2*pi*50*t) + 0.5*sin(2*pi*300*t), cos(2*pi*10*t) }}' >"$rec"
# the same samples without a time column
cut -d, -f2 "$rec" >"$scratch/nofs.csv"

# --- psd, Welch: peak at 50 Hz; with one rectangular segment the integral of the
# density is exactly the mean square (Parseval): 0.5 + 0.125 = 0.625.
"$bin" psd "$rec" --column a --csv "$scratch/psd.csv" --plot "$scratch/psd.png" >"$scratch/out" 2>&1 ||
  fail "psd welch exited $?: $(cat "$scratch/out")"
head -1 "$scratch/psd.csv" | grep -q '^f,psd,psd_db$' || fail "psd columns: $(head -1 "$scratch/psd.csv")"
peak=$(awk -F, 'NR > 1 && $2 > m { m = $2; f = $1 } END { printf "%.1f", f }' "$scratch/psd.csv")
[ "$peak" = "50.0" ] || fail "psd welch peak at $peak Hz, expected 50"
grep -q "segment 2048" "$scratch/out" || fail "psd did not report its segment: $(cat "$scratch/out")"
head -c 8 "$scratch/psd.png" | grep -q PNG || fail "psd --plot wrote no PNG"
"$bin" psd "$rec" --column a --window rect --segment 8192 --overlap 0 --csv "$scratch/psd1.csv" \
  >/dev/null 2>&1 || fail "psd one segment failed"
awk -F, 'NR > 1 { s += $2; n++ } END { df = 2048 / 8192; v = s * df;
  if (v < 0.625 * (1 - 1e-6) || v > 0.625 * (1 + 1e-6)) { print "integral " v; exit 1 } }' \
  "$scratch/psd1.csv" || fail "Parseval: integral of psd != 0.625"
# --fs instead of a time column gives the same densities
"$bin" psd "$scratch/nofs.csv" --column a --fs 2048 --csv "$scratch/psd2.csv" >/dev/null 2>&1 ||
  fail "psd --fs failed"
cmp -s "$scratch/psd.csv" "$scratch/psd2.csv" || fail "psd with --fs differs from the time column"

# --- psd, Burg, band 0-128 Hz: decimated (q = 4), peak at 50 Hz, last bin <= 128 Hz
"$bin" psd "$rec" --column a --method burg --order 20 --fmax 128 --csv "$scratch/burg.csv" \
  >"$scratch/out" 2>&1 || fail "psd burg exited $?: $(cat "$scratch/out")"
grep -q "decimation 4" "$scratch/out" || fail "psd burg did not report decimation 4: $(cat "$scratch/out")"
awk -F, 'NR > 1 { if ($2 > m) { m = $2; f = $1 } last = $1 } END {
  if (f < 49.5 || f > 50.5 || last > 128) { print f, last; exit 1 } }' "$scratch/burg.csv" ||
  fail "psd burg: peak not at 50 Hz or band beyond 128 Hz"

# --- spectrogram: thesis defaults, band 0-128 Hz
"$bin" spectrogram "$rec" --column a --fmax 128 --csv "$scratch/spec.csv" --plot "$scratch/spec.png" \
  >"$scratch/out" 2>&1 || fail "spectrogram exited $?: $(cat "$scratch/out")"
grep -q "decimation 4 (analysis rate 512 Hz)" "$scratch/out" || fail "spectrogram info: $(cat "$scratch/out")"
head -1 "$scratch/spec.csv" | grep -q '^t,f,psd,psd_db$' || fail "spectrogram columns"
# 2048 samples at 512 Hz, blocks of 200, step 20: 93 blocks; 257 bins (0.5 Hz) up to 128 Hz
rows=$(($(wc -l <"$scratch/spec.csv") - 1))
[ "$rows" = $((93 * 257)) ] || fail "spectrogram rows $rows, expected $((93 * 257))"
awk -F, 'NR > 1 && $2 > m { m = $2 } END { if (m != 128) exit 1 }' "$scratch/spec.csv" ||
  fail "spectrogram top frequency is not 128 Hz"
# first block centre: (199/2) / 512 s
awk -F, 'NR == 2 { d = $1 - 99.5 / 512; if (d > 1e-9 || d < -1e-9) exit 1 }' "$scratch/spec.csv" ||
  fail "first block time is not the block centre"
head -c 8 "$scratch/spec.png" | grep -q PNG || fail "spectrogram --plot wrote no PNG"
"$bin" spectrogram "$rec" --column a --method stft --block 256 --overlap 0.5 --csv "$scratch/stft.csv" \
  >/dev/null 2>&1 || fail "spectrogram stft failed"
# (the --installation overlay is tested in tests/cli/overlay.sh)

# --- filter: low-pass 100 Hz, 8 poles, zero phase: 50 Hz kept (gain |H|^2 =
# 1/(1+(tan(pi 50/2048)/tan(pi 100/2048))^16) = 0.99998), 300 Hz removed (< 1e-7)
"$bin" filter "$rec" --column a --lowpass 100 --order 8 --csv "$scratch/lp.csv" 2>"$scratch/err" ||
  fail "filter exited $?: $(cat "$scratch/err")"
head -1 "$scratch/lp.csv" | grep -q '^t,a$' || fail "filter columns: $(head -1 "$scratch/lp.csv")"
awk -F, 'NR > 1000 && NR < 7000 { pi = atan2(0, -1); d = $2 - 0.99998 * sin(2*pi*50*$1);
  if (d > 1e-4 || d < -1e-4) { print $1, d; exit 1 } }' "$scratch/lp.csv" ||
  fail "low-pass output is not the 50 Hz tone"
"$bin" filter "$rec" --column b --bandpass 5,20 --causal --csv - >/dev/null 2>&1 || fail "filter --causal to stdout"

# --- bad input: exit 2, one message, no output file
expect_bad() { # expected-stderr-fragment args...
  local frag=$1
  shift
  rm -f "$scratch/bad.csv"
  "$bin" "$@" >/dev/null 2>"$scratch/err"
  local rc=$?
  [ $rc = 2 ] || fail "'$*' exited $rc, expected 2"
  grep -q -- "$frag" "$scratch/err" || fail "'$*': stderr lacks '$frag': $(cat "$scratch/err")"
  [ -e "$scratch/bad.csv" ] && fail "'$*' left an output file"
  ls "$scratch" | grep -q '\.tmp' && fail "'$*' left a temporary file"
}
expect_bad "--column NAME is required" psd "$rec" --csv "$scratch/bad.csv"
expect_bad "no column 'zz'" psd "$rec" --column zz --csv "$scratch/bad.csv"
expect_bad "no column 't'" psd "$scratch/nofs.csv" --column a --csv "$scratch/bad.csv"
expect_bad "--method" psd "$rec" --column a --method fft --csv "$scratch/bad.csv"
expect_bad "--overlap" psd "$rec" --column a --overlap 1.5 --csv "$scratch/bad.csv"
expect_bad "above fs/2" psd "$rec" --column a --fmax 5000 --csv "$scratch/bad.csv"
expect_bad "shorter than one segment" psd "$rec" --column a --segment 100000 --csv "$scratch/bad.csv"
expect_bad "no such file\|cannot\|No such" psd "$scratch/missing.csv" --column a --csv "$scratch/bad.csv"
expect_bad "below the block" spectrogram "$rec" --column a --order 300 --csv "$scratch/bad.csv"
expect_bad "--window" spectrogram "$rec" --column a --method stft --window kaiser --csv "$scratch/bad.csv"
expect_bad "exactly one of" filter "$rec" --column a --lowpass 10 --highpass 5 --csv "$scratch/bad.csv"
expect_bad "exactly one of" filter "$rec" --column a --csv "$scratch/bad.csv"
expect_bad "cut-off must be in" filter "$rec" --column a --lowpass 1500 --csv "$scratch/bad.csv"
expect_bad "upper edge" filter "$rec" --column a --bandpass 50,20 --csv "$scratch/bad.csv"
expect_bad "LO,HI" filter "$rec" --column a --bandpass 50 --csv "$scratch/bad.csv"
expect_bad "--order" filter "$rec" --column a --lowpass 10 --order 0 --csv "$scratch/bad.csv"
# a non-uniform time column (one sample missing)
sed '100d' "$rec" >"$scratch/gap.csv"
expect_bad "not uniformly sampled" psd "$scratch/gap.csv" --column a --csv "$scratch/bad.csv"
# an unwritable output is an output failure: exit 1
"$bin" psd "$rec" --column a --csv /dev/null/p.csv >/dev/null 2>&1
[ $? = 1 ] || fail "unwritable --csv did not exit 1"
"$bin" psd --help | grep -q "usage: liftvib psd" || fail "psd --help"
"$bin" spectrogram --help | grep -q "decimated" || fail "spectrogram --help"
"$bin" filter --help | grep -q "zero phase" || fail "filter --help"

[ $fails = 0 ] && echo "signal CLI: all checks passed"
exit $((fails > 0))
