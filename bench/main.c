/* Benchmark runner: `liftvib_bench` runs every benchmark, `liftvib_bench modal
 * signal` the named ones. Figures go to standard output; nothing is asserted. */
#include <stdio.h>
#include <string.h>
#include <time.h>

#include <cblas.h>

#include "bench.h"

double bench_now(void) {
  struct timespec t;
  clock_gettime(CLOCK_MONOTONIC, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

double bench_cpu(void) {
  struct timespec t;
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return (double)t.tv_sec + 1e-9 * (double)t.tv_nsec;
}

static const struct {
  const char *name;
  void (*run)(void);
} benches[] = {
    {"modal", bench_modal},
    {"report", bench_report},
    {"modal_2to1", bench_modal_2to1},
    {"drive", bench_drive},
    {"io", bench_io},
    {"signal", bench_signal},
    {"travel", bench_travel_lpm},
    {"travel_network", bench_travel_network},
    {"identify", bench_identify},
    {"galerkin", bench_galerkin},
    {"galerkin_table", bench_galerkin_table},
    {"study", bench_study},
};

int main(int argc, char **argv) {
  /* the targets are on one core: no OpenBLAS worker threads (they spin
   * between the small LAPACK calls and compete with the measured thread) */
  openblas_set_num_threads(1);
  size_t n = sizeof benches / sizeof benches[0];
  int ran = 0;
  for (size_t i = 0; i < n; i++) {
    int wanted = argc < 2;
    for (int a = 1; a < argc; a++) wanted |= strcmp(argv[a], benches[i].name) == 0;
    if (!wanted) continue;
    printf("== %s\n", benches[i].name);
    fflush(stdout);
    benches[i].run();
    ran++;
  }
  if (!ran) {
    fprintf(stderr, "no such benchmark; available:");
    for (size_t i = 0; i < n; i++) fprintf(stderr, " %s", benches[i].name);
    fprintf(stderr, "\n");
    return 2;
  }
  return 0;
}
