#!/usr/bin/env bash
# liftvib report: files, summary.json fields, and the page rendered by headless Chromium
# (every figure decoded by the browser, and a screenshot). Chromium is required unless
# LIFTVIB_NO_BROWSER=1 (then the browser part is skipped with a message).
# Usage: report.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 src=$2 scratch=$3
rm -rf "$scratch" && mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
out="$scratch/lab"
"$bin" report --out "$out" >"$scratch/stdout" 2>"$scratch/stderr" || fail "report exited $?: $(cat "$scratch/stderr")"
[ "$(cat "$scratch/stdout")" = "$out/index.html" ] || fail "report does not print the index path"
# progress (shown after 2 s, so maybe not at all on a fast machine): every line in its format,
# the last one 100 %
if [ -s "$scratch/stderr" ]; then
  grep -qv '^liftvib report: *[0-9]* %, [0-9.]* \(s\|min\|h\) elapsed' "$scratch/stderr" &&
    fail "stderr holds other lines than progress: $(cat "$scratch/stderr")"
  tail -1 "$scratch/stderr" | grep -q '^liftvib report: 100 %' || fail "progress does not end at 100 %"
fi
for f in index.html summary.json sweep.png sweep.csv shapes-start.png shapes-middle.png shapes-end.png \
  resonance.png travel-speed.png travel-accel.png travel-torque.png travel-compare.png ripple-psd.png spectrogram-car.png \
  spectrogram-cw.png; do
  [ -s "$out/$f" ] || fail "missing $f"
done
for k in liftvib_version installation modal resonances gaps '"order"' '"reference"' '"mode"' \
  '"car_rope"' '"time"' '"excitation_hz"' '"natural_hz"' '"car_acceleration"' '"simulation"' \
  '"vibration_max_pk_pk"' '"energy_balance_residual"' '"simulation_dpm"' \
  '"simulation_dpm5": {'; do
  grep -q "$k" "$out/summary.json" || fail "summary.json lacks $k"
done
if command -v python3 >/dev/null; then
  python3 -c 'import json,sys; d=json.load(open(sys.argv[1])); assert d["resonances"]' "$out/summary.json" ||
    fail "summary.json does not parse or has no resonances"
  # The 2x electrical order runs close to the second natural frequency during the whole
  # constant-speed stage (thesis section 5.3.3): the simulated car acceleration there must be
  # far above that at the brief crossings of the start (every value is an amplitude in m/s^2).
  python3 - "$out/summary.json" <<'PY' || fail "resonance amplitudes not plausible"
import json, sys
d = json.load(open(sys.argv[1]))
near = [r for r in d["resonances"] if r["order"] == 2 and r["reference"] == "electrical" and not r["crossing"]]
assert near and near[0]["car_acceleration"] > 0.1, near
# one spectral component cannot exceed the peak of the whole signal
assert near[0]["car_acceleration"] <= 1.05 * d["simulation"]["car_acceleration_max"], near
assert d["simulation"]["energy_balance_residual"] < 1e-6
PY
fi
ls -a "$out" | grep -q "\.tmp\." && fail "temporary files left in the report"
# a directory whose parents do not exist yet is created (the README's out/report)
"$bin" report --out "$scratch/new/nested/dir" >/dev/null 2>&1 || fail "nested --out not created"
[ -s "$scratch/new/nested/dir/index.html" ] || fail "nested --out: no index"
# 2:1 and a realistic lift work too
"$bin" report "$src/examples/lab-2to1.yaml" --out "$scratch/lab21" >/dev/null 2>&1 || fail "2:1 report"
"$bin" report "$src/examples/passenger-1to1.yaml" --out "$scratch/pass" >/dev/null 2>&1 || fail "passenger report"
# the sweep covers the spectrograms' range (docs/report.md): at 2 m/s the 12x order is at 191 Hz,
# so both run to 225 Hz, and at every position the DPM's highest mode lies above it
if command -v python3 >/dev/null; then
  python3 - "$scratch/pass/summary.json" "$scratch/pass/sweep.csv" <<'PY' || fail "sweep range"
import csv, json, sys
fmax = json.load(open(sys.argv[1]))["spectrogram_fmax"]
assert fmax == 225, fmax
rows = list(csv.DictReader(open(sys.argv[2])))
dpm = sorted((k for k in rows[0] if k.startswith("dpm_f")), key=lambda k: int(k[5:]))
assert len(dpm) > 6, dpm
for r in rows:
    f = [float(r[k]) for k in dpm]
    assert f[-1] > fmax, (r["car_rope"], f[-1], fmax)
PY
fi
# errors
"$bin" report >/dev/null 2>&1; [ $? -eq 2 ] || fail "no --out: expected exit 2"
# the options: help true to them, bad values exit 2 before anything is written
"$bin" report --help >"$scratch/help" || fail "report --help"
for o in --model --lpm-masses --rate --fmax --ride-units --limit --rated-load --quiet; do
  grep -q -- "$o" "$scratch/help" || fail "report --help lacks $o"
done
grep -q "spectrograms" "$scratch/help" || fail "report --help does not describe the travel section"
for bad in "--model fe" "--lpm-masses -1" "--rate 10" "--fmax 0" "--ride-units g" "--limit a96=1" \
  "--rated-load -5"; do
  # shellcheck disable=SC2086
  "$bin" report --out "$scratch/bad" $bad >/dev/null 2>&1; rc=$?
  [ $rc -eq 2 ] || fail "report $bad: exit $rc, expected 2"
  [ -e "$scratch/bad" ] && fail "report $bad wrote $scratch/bad"
done
# load cases, milli-g, a limit, a narrower spectrogram, --quiet: lab rig with 20 kg of load
cases="$scratch/cases"
"$bin" report --out "$cases" --rated-load 20 --ride-units mg --limit a95_pk_pk=0.15 --fmax 100 \
  --rate 1024 --model dpm --quiet >/dev/null 2>"$scratch/cases.err" || fail "report with options: $(cat "$scratch/cases.err")"
[ -s "$scratch/cases.err" ] && fail "--quiet: stderr not empty: $(cat "$scratch/cases.err")"
for c in empty-up empty-down full-up full-down; do
  for f in ride accel; do [ -s "$cases/case-$c-$f.png" ] || fail "missing case-$c-$f.png"; done
done
[ -s "$cases/ride.png" ] || fail "missing ride.png"
if command -v python3 >/dev/null; then
  python3 - "$cases/summary.json" <<'PY' || fail "summary.json of the load cases"
import json, sys
d = json.load(open(sys.argv[1]))
c = d["load_cases"]
assert [x["case"] for x in c] == ["empty-up", "empty-down", "full-up", "full-down"], c
assert sum(x["worst"] for x in c) == 1
assert abs(c[2]["car_mass"] - c[0]["car_mass"] - 20) < 1e-9
assert [x["model"] for x in c] == ["dpm"] * 4, c  # --model dpm holds for the load cases too
assert d["spectrogram_fmax"] == 100, d["spectrogram_fmax"]
assert d["ride"]["verdict"] == "fail" and d["ride"]["limits"][0]["key"] == "vibration_a95_pk_pk"
assert d["ride"]["jerk_over_profile"] > 1.5  # the lab's 34 m/s^3 against its 1 m/s^3 profile
PY
fi
grep -q "Worst case:" "$cases/index.html" || fail "index.html does not name the worst case"
grep -q "is the car's vibration in the 10 Hz low-pass band" "$cases/index.html" || fail "no jerk note"
grep -q "<td>mg</td>" "$cases/index.html" || fail "ride table not in mg"
"$bin" report --out /proc/liftvib-cannot >/dev/null 2>&1; [ $? -eq 1 ] || fail "unwritable dir: expected exit 1"

chrome=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$chrome" ]; then
  if [ "${LIFTVIB_NO_BROWSER:-0}" = 1 ]; then
    echo "report: browser check skipped (LIFTVIB_NO_BROWSER=1)"
  else
    fail "chromium not found (install the Debian package chromium, or set LIFTVIB_NO_BROWSER=1)"
  fi
else
  flags=(--headless --no-sandbox --disable-gpu --disable-quic --no-first-run
         --disable-background-networking --disable-component-update --disable-sync)
  dom=$(timeout 120 "$chrome" "${flags[@]}" --user-data-dir="$scratch/profile1" --dump-dom \
        "file://$out/index.html" 2>/dev/null)
  loaded=$(grep -o 'data-figures-loaded="[0-9]*"' <<<"$dom" | grep -o '[0-9]*')
  total=$(grep -o 'data-figures-total="[0-9]*"' <<<"$dom" | grep -o '[0-9]*')
  imgs=$(grep -o '<img ' "$out/index.html" | wc -l)
  [ -n "$loaded" ] && [ "$loaded" = "$imgs" ] && [ "$total" = "$imgs" ] ||
    fail "browser decoded ${loaded:-no} of $imgs figures"
  timeout 120 "$chrome" "${flags[@]}" --user-data-dir="$scratch/profile2" --window-size=1280,2000 \
    --screenshot="$scratch/screenshot.png" "file://$out/index.html" >/dev/null 2>&1
  [ "$(head -c 8 "$scratch/screenshot.png" 2>/dev/null | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] ||
    fail "no screenshot"
  [ "$(stat -c %s "$scratch/screenshot.png" 2>/dev/null || echo 0)" -gt 50000 ] || fail "screenshot looks empty"
fi
# --mat (issue #15): sweep.mat beside sweep.csv, the same columns read back by Octave (an
# independent reader); none without the option
[ ! -e "$out/sweep.mat" ] || fail "sweep.mat written without --mat"
"$bin" report --out "$scratch/mat" --mat >/dev/null 2>"$scratch/stderr" || fail "report --mat exited $?: $(cat "$scratch/stderr")"
[ -s "$scratch/mat/sweep.mat" ] || fail "report --mat wrote no sweep.mat"
if command -v octave >/dev/null; then
  octave --no-gui --quiet --norc --eval "load('$scratch/mat/sweep.mat'); fid = fopen('$scratch/mat/sweep.csv');
    h = strsplit(fgetl(fid), ','); fclose(fid); d = dlmread('$scratch/mat/sweep.csv', ',', 1, 0);
    assert(numel(h) == size(d, 2));
    for k = 1:numel(h), assert(max(abs(sweep.(h{k}) - d(:, k))) <= 1e-9 * max(1, max(abs(d(:, k))))); end
    assert(strcmp(sweep.units.dpm_f2, 'Hz'));" >"$scratch/oct" 2>&1 ||
    fail "report sweep.mat differs from sweep.csv: $(tail -3 "$scratch/oct")"
else
  fail "octave not installed (Debian: apt-get install octave)"
fi
[ "$fails" -eq 0 ] && echo "report: all checks passed"
exit $((fails > 0))
