#!/usr/bin/env bash
# examples/python/tour.py runs and writes its figures; exit 77 (ctest SKIP) without Debian's
# python3, numpy and matplotlib. Usage: tour.sh PYTHON PYTHONPATH SOURCE_DIR SCRATCH
set -u
py=$1
if ! [ -x "$py" ] || ! "$py" -c "import numpy, matplotlib" 2>/dev/null; then
  echo "SKIP: $py with numpy and matplotlib is needed (python3-numpy python3-matplotlib)"
  exit 77
fi
rm -rf "$4" && mkdir -p "$4"
MPLCONFIGDIR=$4/mpl PYTHONPATH=$2 "$py" "$3/examples/python/tour.py" "$4/figures" >"$4/tour.log" 2>&1 ||
  { echo "FAIL: tour.py: $(tail -5 "$4/tour.log")"; exit 1; }
for f in sweep passenger campbell travel psd spectrogram ride; do
  [ -s "$4/figures/$f.png" ] || { echo "FAIL: $f.png not written"; exit 1; }
done
grep -q "DPM at car rope 6.6 m: 0, 9.2499, 23.611, 246.21" "$4/tour.log" ||
  { echo "FAIL: tour.log: $(head -3 "$4/tour.log")"; exit 1; }
echo "tour: all figures written"
