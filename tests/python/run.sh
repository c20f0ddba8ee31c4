#!/usr/bin/env bash
# Runs the Python binding's tests with Debian's interpreter; exit 77 (ctest SKIP) when the
# interpreter or numpy is missing. Usage: run.sh PYTHON PYTHONPATH LIFTVIB_BINARY SOURCE_DIR SCRATCH
set -u
py=$1
if ! [ -x "$py" ] || ! "$py" -c "import numpy" 2>/dev/null; then
  echo "SKIP: $py with numpy is needed (Debian: python3 python3-numpy)"
  exit 77
fi
rm -rf "$5" && mkdir -p "$5"
PYTHONPATH=$2 LIFTVIB_CLI=$3 LIFTVIB_SOURCE_DIR=$4 LIFTVIB_SCRATCH=$5 \
  exec "$py" "$4/tests/python/test_liftvib.py" -v
