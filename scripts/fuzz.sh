#!/usr/bin/env bash
# libFuzzer harnesses (fuzz/): builds them with clang (ASan + UBSan), replays the checked-in
# seed corpus fuzz/corpus/NAME (every input must pass), then fuzzes each harness for a fixed
# time starting from it. Any crash, leak, undefined behaviour or input slower than 10 s fails.
#   scripts/fuzz.sh            45 s per harness (what scripts/test.sh runs)
#   scripts/fuzz.sh 3600       a longer local run; new inputs collect in build-fuzz/corpus-NAME,
#                              findings in build-fuzz/crash-* (add fixed ones to fuzz/corpus)
# The mutations start from LIFTVIB_FUZZ_SEED (default 1) so that a CI run is reproducible: a
# finding fails every run until it is fixed, not one run in a few. A longer local run should
# set other seeds (LIFTVIB_FUZZ_SEED=0: libFuzzer picks one).
set -euo pipefail
cd "$(dirname "$0")/.."
secs=${1:-45}
seed=${LIFTVIB_FUZZ_SEED:-1}
CC=clang cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DLIFTVIB_FUZZ=ON \
  -DLIFTVIB_TESTS=OFF -DLIFTVIB_BENCH=OFF >/dev/null
cmake --build build-fuzz -j"$(nproc)" --target fuzz_installation fuzz_map fuzz_csv fuzz_uff fuzz_mat fuzz_study
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
for name in installation map csv uff mat study; do
  h=build-fuzz/fuzz/fuzz_$name
  work=build-fuzz/corpus-$name
  mkdir -p "$work"
  "$h" -runs=0 -timeout=10 -artifact_prefix=build-fuzz/ fuzz/corpus/$name
  "$h" -max_total_time="$secs" -seed="$seed" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
    -artifact_prefix=build-fuzz/ -print_final_stats=1 "$work" fuzz/corpus/$name
done
echo "fuzz: all harnesses passed ($secs s each)"
