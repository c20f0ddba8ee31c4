#!/usr/bin/env bash
# --mat / --uff outputs and their import: simulate -> MAT/UFF -> import gives the simulation's
# columns bit for bit (binary UFF, MAT) or to 13 digits (ASCII UFF); Octave loads the MAT
# file with the CSV's names and units; analysis commands read UFF and MAT recordings and a
# millisecond time column.
# Usage: exchange.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
s=$scratch
"$bin" simulate --rate 512 --csv "$s/sim.csv" --digits 17 --mat "$s/sim.mat" --uff "$s/sim.uff" \
  >/dev/null 2>&1 || fail "simulate --mat --uff"
"$bin" simulate --rate 512 --uff-ascii "$s/sima.uff" >/dev/null 2>&1 || fail "simulate --uff-ascii"
# bit for bit back (17 digits print every double exactly)
"$bin" import "$s/sim.uff" --csv "$s/from_uff.csv" --digits 17 2>/dev/null || fail "import UFF"
cmp -s "$s/sim.csv" "$s/from_uff.csv" || fail "UFF 58b round trip is not bit for bit"
"$bin" import "$s/sim.mat" --csv "$s/from_mat.csv" --digits 17 2>/dev/null || fail "import MAT"
cmp -s "$s/sim.csv" "$s/from_mat.csv" || fail "MAT round trip is not bit for bit"
"$bin" import "$s/sima.uff" --csv "$s/from_ascii.csv" --digits 17 2>/dev/null || fail "import ASCII UFF"
awk -F, 'NR == FNR { for (j = 1; j <= NF; j++) a[FNR, j] = $j; next }
  FNR > 1 { for (j = 1; j <= NF; j++) { d = $j - a[FNR, j]; if (d < 0) d = -d; m = a[FNR, j]; if (m < 0) m = -m
    if (d > 5.0001e-13 * m) { print "row " FNR " column " j ": " a[FNR, j] " vs " $j; exit 1 } } }' \
  "$s/sim.csv" "$s/from_ascii.csv" || fail "ASCII UFF round trip beyond 13 digits"
"$bin" import "$s/sim.uff" --list >"$s/list" 2>/dev/null || fail "import --list"
grep -q "a_car .*unit m/s^2" "$s/list" || fail "--list: $(head -3 "$s/list")"
# GNU Octave reads the MAT file: struct simulate, the CSV's names, units, summary
if command -v octave >/dev/null; then
  header=$(head -1 "$s/sim.csv")
  octave --no-gui --quiet --norc --eval "load('$s/sim.mat'); f = fieldnames(simulate);
    assert(strjoin(f(1:end-2)', ','), '$header');
    assert(isequal(f(end-1:end), {'units'; 'summary'}));
    assert(strcmp(simulate.units.a_car, 'm/s^2')); assert(strcmp(simulate.units.t, 's'));
    assert(strcmp(simulate.units.torque, 'N m'));
    assert(size(simulate.a_car, 2) == 1); d = dlmread('$s/sim.csv', ',', 1, 0);
    assert(isequal(simulate.a_car, d(:, 6)));
    j = jsondecode(simulate.summary); assert(abs(j.rate_hz - 512) == 0)" >"$s/oct.log" 2>&1 ||
    fail "Octave load of the simulate MAT file: $(grep -v X11 "$s/oct.log" | head -5)"
else
  fail "octave not installed (Debian: apt-get install octave)"
fi
# analysis commands read UFF and MAT like CSV
"$bin" psd "$s/sim.csv" --column a_car --csv "$s/p_csv.csv" 2>/dev/null || fail "psd csv"
"$bin" psd "$s/sim.uff" --column a_car --csv "$s/p_uff.csv" --mat "$s/p.mat" --uff "$s/p.uff" 2>/dev/null ||
  fail "psd uff"
"$bin" psd "$s/sim.mat" --column a_car --csv "$s/p_mat.csv" 2>/dev/null || fail "psd mat"
cmp -s "$s/p_csv.csv" "$s/p_uff.csv" || fail "psd of the UFF file differs from psd of the CSV"
cmp -s "$s/p_csv.csv" "$s/p_mat.csv" || fail "psd of the MAT file differs from psd of the CSV"
"$bin" import "$s/p.uff" --list 2>/dev/null | grep -q "psd_db .*function type 9" || fail "psd UFF: function type 9"
if command -v octave >/dev/null; then
  octave --no-gui --quiet --norc --eval "load('$s/p.mat'); assert(isequal(fieldnames(psd), {'f'; 'psd'; 'psd_db'; 'units'}));
    assert(strcmp(psd.units.psd, '(m/s^2)^2/Hz')); assert(strcmp(psd.units.f, 'Hz'))" >/dev/null 2>&1 ||
    fail "Octave load of the psd MAT file"
fi
# the other commands' --mat / --uff
"$bin" filter "$s/sim.csv" --column a_car --lowpass 50 --mat "$s/fl.mat" --uff "$s/fl.uff" 2>/dev/null ||
  fail "filter --mat --uff"
"$bin" import "$s/fl.uff" --list 2>/dev/null | grep -q "a_car .*unit m/s^2" || fail "filter UFF"
"$bin" spectrogram "$s/sim.csv" --column a_car --mat "$s/sg.mat" --uff "$s/sg.uff" >/dev/null 2>&1 ||
  fail "spectrogram --mat --uff"
"$bin" sweep --points 5 --mat "$s/sw.mat" >/dev/null 2>&1 || fail "sweep --mat"
"$bin" resonance --points 50 --mat "$s/rs.mat" --json >"$s/rs.json" 2>/dev/null || fail "resonance --mat"
if command -v octave >/dev/null; then
  octave --no-gui --quiet --norc --eval "load('$s/fl.mat'); assert(isfield(filter, 'a_car'));
    load('$s/sg.mat'); assert(isequal(fieldnames(spectrogram), {'t'; 'f'; 'psd'; 'psd_db'; 'units'}));
    load('$s/sw.mat'); assert(strcmp(sweep.units.dpm_f2, 'Hz')); assert(numel(sweep.dpm_f2) == 5);
    load('$s/rs.mat'); j = jsondecode(fileread('$s/rs.json')); r = j.resonances;
    assert(numel(resonance.natural_hz) == numel(r)); assert(numel(r) > 0);
    assert(abs(resonance.natural_hz(1) - r(1).natural_hz) <= 1e-9 * r(1).natural_hz);
    assert(resonance.electrical(1) == strcmp(r(1).reference, 'electrical'))" \
    >/dev/null 2>&1 || fail "Octave load of the filter, spectrogram and sweep MAT files"
fi
# a recording with the time in ms: --time-unit, or the unit in the header
awk -F, 'NR == 1 { print "time_ms,a_car"; next } { printf "%.6f,%s\n", 1000 * $1, $6 }' "$s/sim.csv" >"$s/ms.csv"
"$bin" ride "$s/sim.csv" --no-offset --json >"$s/r_s.json" 2>/dev/null || fail "ride s"
"$bin" ride "$s/ms.csv" --time-column time_ms --time-unit ms --no-offset --json >"$s/r_ms.json" 2>/dev/null ||
  fail "ride --time-unit ms"
sed 's/^time_ms,a_car/t (ms),a_car/' "$s/ms.csv" >"$s/ms_header.csv"
"$bin" ride "$s/ms_header.csv" --no-offset --json >"$s/r_hdr.json" 2>/dev/null || fail "ride 't (ms)' header"
for r in r_ms r_hdr; do
  python3 -c '
import json, sys
a = json.load(open(sys.argv[1])); b = json.load(open(sys.argv[2]))
for k in ("vibration_max_pk_pk", "travel_time", "speed_max"):
    assert abs(a[k] - b[k]) <= 1e-6 * abs(b[k]), (k, a[k], b[k])' "$s/$r.json" "$s/r_s.json" ||
    fail "ride on $r differs from ride in seconds"
done
# semicolons and decimal commas as spreadsheets export them
awk -F, 'NR == 1 { print "# exported\nTime [ms];Accel Z (g)"; next }
  NR <= 200 { x = sprintf("%.6f;%.12g", 1000 * $1, $6 / 9.80665); gsub(/\./, ",", x); print x }' "$s/sim.csv" >"$s/dc.csv"
"$bin" import "$s/dc.csv" --map-column "a_car=Accel Z" --time-column Time --csv "$s/dc_imp.csv" 2>/dev/null ||
  fail "import decimal comma"
[ -n "$(sed -n 101p "$s/dc_imp.csv")" ] || fail "decimal comma import: too few rows"
sed -n 101p "$s/dc_imp.csv" | awk -F, -v t="$(sed -n 101p "$s/sim.csv" | cut -d, -f1)" -v a="$(sed -n 101p "$s/sim.csv" | cut -d, -f6)" \
  '{ if (($1 - t)^2 > 1e-18 || ($2 - a)^2 > 1e-20 + 1e-22 * a * a) exit 1 }' || fail "decimal comma values: $(sed -n 101p "$s/dc_imp.csv")"
# bad input: exit 2, no output
rm -f "$s/bad.mat"
"$bin" simulate --duration 0.1 --mat - >/dev/null 2>&1
[ $? -eq 2 ] || fail "--mat - : expected exit 2"
printf '    -1\n    58\nx\n' >"$s/bad.uff"
"$bin" import "$s/bad.uff" --csv "$s/bad.csv" >/dev/null 2>&1
[ $? -eq 2 ] || fail "truncated UFF: expected exit 2"
[ -e "$s/bad.csv" ] && fail "truncated UFF left an output"
[ "$fails" -eq 0 ] && echo "exchange: all checks passed"
exit $((fails > 0))
