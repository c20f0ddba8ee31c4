#!/usr/bin/env bash
# The Python package with Debian's interpreter: `test` runs test_liftvib.py (the binding
# against the CLI), `tour` runs examples/python/tour.py and checks its figures. Exit 77
# (ctest SKIP) when the interpreter, numpy or (for the tour) matplotlib is missing.
# Usage: run.sh test|tour PYTHON PYTHONPATH LIFTVIB_BINARY SOURCE_DIR SCRATCH
set -u
mode=$1 py=$2 pypath=$3 bin=$4 src=$5 scratch=$6
need="numpy" && [ "$mode" = tour ] && need="numpy, matplotlib"
if ! [ -x "$py" ] || ! "$py" -c "import $need" 2>/dev/null; then
  echo "SKIP: $py with $need is needed (Debian: python3 python3-numpy python3-matplotlib)"
  exit 77
fi
rm -rf "$scratch" && mkdir -p "$scratch"
export PYTHONPATH=$pypath MPLCONFIGDIR=$scratch/mpl
if [ "$mode" = test ]; then
  LIFTVIB_CLI=$bin LIFTVIB_SOURCE_DIR=$src LIFTVIB_SCRATCH=$scratch \
    exec "$py" "$src/tests/python/test_liftvib.py" -v
fi
"$py" "$src/examples/python/tour.py" "$scratch/figures" >"$scratch/tour.log" 2>&1 ||
  { echo "FAIL: tour.py: $(tail -5 "$scratch/tour.log")"; exit 1; }
for f in sweep passenger campbell travel psd spectrogram ride; do
  [ -s "$scratch/figures/$f.png" ] || { echo "FAIL: $f.png not written"; exit 1; }
done
grep -q "DPM at car rope 6.6 m: 0, 9.2499, 23.611, 246.21" "$scratch/tour.log" ||
  { echo "FAIL: tour.log: $(head -3 "$scratch/tour.log")"; exit 1; }
echo "tour: all figures written"
