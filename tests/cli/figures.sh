#!/usr/bin/env bash
# Figure formats and output folders (issue 16, item 1): --plot writes PNG, SVG or PDF by the
# extension (checked by the files' magic bytes), any other extension is refused with exit 2
# before anything is computed or written, and every output option creates missing folders.
# Usage: figures.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 scratch=$3
mkdir -p "$scratch"
fails=0
fail() { echo "FAIL: $*" >&2; fails=$((fails + 1)); }
magic() { head -c "${#2}" "$1" 2>/dev/null; }
rm -rf "$scratch/fig"

# --- formats by extension
"$bin" sweep --points 20 --plot "$scratch/fig/s.png" >/dev/null || fail "sweep --plot png"
"$bin" sweep --points 20 --plot "$scratch/fig/s.svg" >/dev/null || fail "sweep --plot svg"
"$bin" sweep --points 20 --plot "$scratch/fig/s.pdf" >/dev/null || fail "sweep --plot pdf"
[ "$(head -c 4 "$scratch/fig/s.png" | tail -c 3)" = "PNG" ] || fail "s.png is no PNG"
case "$(magic "$scratch/fig/s.svg" "<?xml")" in "<?xml" | "<svg"*) ;; *) fail "s.svg is no SVG" ;; esac
grep -q "<svg" "$scratch/fig/s.svg" || fail "s.svg has no <svg element"
[ "$(magic "$scratch/fig/s.pdf" "%PDF")" = "%PDF" ] || fail "s.pdf is no PDF"
# simulate --plot PREFIX.svg: every figure in that format
"$bin" simulate --duration 1.5 --plot "$scratch/fig/sim.svg" >/dev/null 2>&1 || fail "simulate --plot svg"
for w in speed accel torque; do
  [ -f "$scratch/fig/sim-$w.svg" ] || fail "simulate: no sim-$w.svg"
done

# --- refused extensions: exit 2, the option and the valid extensions named, nothing written
for ext in jpg eps svgz txt; do
  "$bin" sweep --points 20 --plot "$scratch/fig/bad.$ext" >/dev/null 2>"$scratch/err"
  rc=$?
  [ $rc = 2 ] || fail "--plot bad.$ext exited $rc, expected 2"
  grep -q -- "--plot .*bad.$ext.*\.png, \.svg or \.pdf" "$scratch/err" || fail "bad.$ext: message: $(cat "$scratch/err")"
  [ -e "$scratch/fig/bad.$ext" ] && fail "bad.$ext was written"
done
"$bin" modes --car-rope 3 --plot "$scratch/fig/m" >/dev/null 2>&1
[ $? = 2 ] || fail "modes --plot without extension did not exit 2"
"$bin" sweep --points 20 --shapes-plot "$scratch/fig/sh.gif" >/dev/null 2>&1
[ $? = 2 ] || fail "sweep --shapes-plot .gif did not exit 2"

# --- missing output folders are created, for every kind of output
rm -rf "$scratch/new"
"$bin" sweep --points 20 --csv "$scratch/new/a/sweep.csv" >/dev/null || fail "sweep --csv into a new folder"
[ -s "$scratch/new/a/sweep.csv" ] || fail "no new/a/sweep.csv"
"$bin" simulate --duration 1 --csv "$scratch/new/b/s.csv" --json "$scratch/new/c/s.json" \
  --mat "$scratch/new/d/s.mat" --uff "$scratch/new/e/s.uff" >/dev/null 2>&1 || fail "simulate outputs into new folders"
for f in b/s.csv c/s.json d/s.mat e/s.uff; do [ -s "$scratch/new/$f" ] || fail "no new/$f"; done
"$bin" modes --car-rope 3 --plot "$scratch/new/f/g/m.pdf" >/dev/null || fail "modes --plot into new folders"
[ "$(magic "$scratch/new/f/g/m.pdf" "%PDF")" = "%PDF" ] || fail "new/f/g/m.pdf"
# a parent that is a file: an output failure (exit 1), named
"$bin" sweep --points 20 --csv /dev/null/x.csv >/dev/null 2>"$scratch/err"
[ $? = 1 ] || fail "--csv under a file did not exit 1"
grep -q "not a directory" "$scratch/err" || fail "under a file: $(cat "$scratch/err")"

# --- --help of every command with a figure option names the three formats, not OUT.png only
for c in compare "identify ea" modes psd resonance ride spectrogram sweep torque simulate; do
  # shellcheck disable=SC2086
  "$bin" $c --help >"$scratch/help" 2>&1 || fail "$c --help"
  grep -q "OUT\.png" "$scratch/help" && fail "$c --help still says OUT.png"
  grep -q "\.svg" "$scratch/help" || fail "$c --help does not name .svg"
  grep -q "\.pdf" "$scratch/help" || fail "$c --help does not name .pdf"
done

[ "$fails" = 0 ] && echo "figures: all passed"
exit "$fails"
