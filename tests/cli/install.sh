#!/usr/bin/env bash
# `make install` gives a usable library: headers, static and shared library, liftvib.pc, the
# liftvib command and the Python package; a program built with `pkg-config --cflags --libs
# liftvib` runs, and so does `import liftvib` from the installed dist-packages.
# Usage: install.sh LIFTVIB_BINARY SOURCE_DIR SCRATCH_DIR
set -u
bin=$1 scratch=$3
build=$(dirname "$bin")
rm -rf "$scratch" && mkdir -p "$scratch"
prefix="$scratch/prefix"
cmake --install "$build" --prefix "$prefix" >"$scratch/install.log" 2>&1 ||
  { echo "FAIL: cmake --install: $(tail -5 "$scratch/install.log")"; exit 1; }
for f in bin/liftvib include/liftvib/liftvib.h include/liftvib/modal.h; do
  [ -e "$prefix/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
pc=$(find "$prefix" -name liftvib.pc | head -1)
[ -n "$pc" ] || { echo "FAIL: liftvib.pc not installed"; exit 1; }
sed -i "s|^prefix=.*|prefix=$prefix|" "$pc" # the build was configured for another prefix
cat >"$scratch/consumer.c" <<'C'
#include <liftvib/liftvib.h>
#include <stdio.h>
int main(void) {
  lv_installation in;
  lv_installation_default(&in);
  lv_position p;
  lv_network net;
  lv_modes m;
  lv_modal_options o = lv_modal_options_default();
  if (lv_position_from_car_rope(&in, 6.6, &p, NULL) || lv_network_build(&in, &p, &net, NULL) ||
      lv_modal_solve(&net, &o, &m, NULL))
    return 1;
  printf("%.4f\n", m.frequency_hz[1]);
  lv_modal_modes_free(&m);
  return 0;
}
C
flags=$(PKG_CONFIG_PATH=$(dirname "$pc") pkg-config --cflags --libs --static liftvib) ||
  { echo "FAIL: pkg-config liftvib"; exit 1; }
# a sanitizer build installs a sanitized library: the consumer needs the runtime too
grep -q "^LIFTVIB_SANITIZE:BOOL=ON" "$build/CMakeCache.txt" && flags="$flags -fsanitize=address,undefined"
cc -std=c11 "$scratch/consumer.c" -o "$scratch/consumer" $flags 2>"$scratch/cc.log" ||
  { echo "FAIL: consumer does not build: $(head -5 "$scratch/cc.log")"; exit 1; }
libdir=$(dirname "$(find "$prefix" -name 'libliftvib.a' | head -1)")
# -lliftvib links the shared library when it is installed beside the static one
out=$(LD_LIBRARY_PATH="$libdir" "$scratch/consumer") || { echo "FAIL: consumer failed"; exit 1; }
[ "$out" = "9.2499" ] || { echo "FAIL: consumer printed '$out', expected 9.2499"; exit 1; }
"$prefix/bin/liftvib" --version >/dev/null || { echo "FAIL: installed liftvib"; exit 1; }
# The Python package (when the shared library is built): installed into dist-packages, it
# loads the installed library (not the build tree's).
if [ -e "$libdir/libliftvib.so" ] && /usr/bin/python3 -c "import numpy" 2>/dev/null; then
  pkg=$(find "$prefix" -path '*dist-packages/liftvib/__init__.py' | head -1)
  [ -n "$pkg" ] || { echo "FAIL: Python package not installed"; exit 1; }
  grep -q "LIBRARY = \"$libdir/libliftvib.so.0\"" "$(dirname "$pkg")/_paths.py" ||
    { echo "FAIL: installed package loads $(cat "$(dirname "$pkg")/_paths.py")"; exit 1; }
  out=$(cd "$scratch" && PYTHONPATH=$(dirname "$(dirname "$pkg")") /usr/bin/python3 -c "
import liftvib
assert liftvib._lib.lib._name.startswith('$prefix'), liftvib._lib.lib._name
print('%.4f' % liftvib.modes(liftvib.default(), car_rope=6.6)[1]['frequency_hz'])") ||
    { echo "FAIL: installed Python package: $out"; exit 1; }
  [ "$out" = "9.2499" ] || { echo "FAIL: Python printed '$out', expected 9.2499"; exit 1; }
fi
echo "install: all checks passed"
