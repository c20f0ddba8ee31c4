/* Design studies (docs/study.md): the 200-case lab study of
 * bench/study-lab-200.yaml (resonance map and a 2048 Hz N = 1 travel per
 * case). Cases per second with the study runner on 1 and 2 threads, and the
 * bare per-case work (the same library calls on the same installations, no
 * YAML, JSON or files) on one thread: the machinery's overhead is study(1) /
 * bare - 1. Issue 14 targets: 2 threads >= 1.8x one thread, overhead < 5 %.
 * MPI with 2 ranks is measured with the command line (see the YAML file). */
#include <stdio.h>
#include <stdlib.h>

#include "bench.h"
#include "liftvib/liftvib.h"

/* Wall and CPU seconds of the bare work (one thread) and of the study runs: on a shared
 * machine the wall times follow the load, the CPU times much less. */
typedef struct {
  double wall, cpu;
} timing;

static timing bare(const lv_study *s) {
  lv_installation *in = malloc(sizeof *in);
  lv_error e;
  timing t = {0.0, 0.0};
  for (size_t c = 0; c < s->n_cases; c++) {
    if (lv_study_case_installation(s, c, in, &e) != LV_OK) break; /* untimed: the input */
    double w0 = bench_now(), c0 = bench_cpu();
    lv_resonance_map map;
    lv_resonance_closest cl[64];
    if (lv_resonance_map_compute(in, 400, 0.0, 0.1, &map, &e) == LV_OK) {
      lv_resonance_closest_compute(in, &map, 2, false, cl, &e);
      lv_resonance_closest_compute(in, &map, 2, true, cl + 32, &e);
      lv_resonance_map_free(&map);
    }
    lv_travel_options o = lv_travel_options_default();
    o.rate = 2048.0;
    lv_travel_result r;
    lv_ride_result ride;
    if (lv_travel_simulate(in, &o, &r, &e) == LV_OK && lv_travel_ride(&r, &ride, &e) == LV_OK)
      lv_ride_result_free(&ride);
    lv_travel_result_free(&r);
    t.wall += bench_now() - w0;
    t.cpu += bench_cpu() - c0;
  }
  free(in);
  return t;
}

static timing run(const lv_study *s, size_t jobs) {
  lv_study_run_options o = lv_study_run_options_default();
  o.out_dir = "bench-study-out";
  o.jobs = jobs;
  lv_error e;
  double w0 = bench_now(), c0 = bench_cpu();
  lv_status st = lv_study_run(s, &o, NULL, &e);
  timing t = {bench_now() - w0, bench_cpu() - c0};
  if (st != LV_OK) printf("study failed: %s\n", e.message);
  if (system("rm -rf bench-study-out") != 0) printf("could not remove bench-study-out\n");
  return t;
}

void bench_study(void) {
  lv_study *s = malloc(sizeof *s);
  lv_error e;
  double w0 = bench_now();
  if (lv_study_load(LIFTVIB_BENCH_DIR "/study-lab-200.yaml", s, &e) != LV_OK) {
    printf("study: %s\n", e.message);
    free(s);
    return;
  }
  printf("load and validate %zu cases: %.3f s\n", s->n_cases, bench_now() - w0);
  timing b = bare(s), t1 = run(s, 1), t2 = run(s, 2);
  double n = (double)s->n_cases;
  printf("bare per-case work, 1 thread: %7.2f s wall, %7.2f s CPU, %5.2f cases/s\n", b.wall,
         b.cpu, n / b.wall);
  printf("study --jobs 1:               %7.2f s wall, %7.2f s CPU, %5.2f cases/s; overhead "
         "%+.1f %% wall, %+.1f %% CPU\n",
         t1.wall, t1.cpu, n / t1.wall, 100.0 * (t1.wall / b.wall - 1.0),
         100.0 * (t1.cpu / b.cpu - 1.0));
  printf("study --jobs 2:               %7.2f s wall, %7.2f s CPU, %5.2f cases/s; %.2fx one "
         "thread (wall)\n",
         t2.wall, t2.cpu, n / t2.wall, t1.wall / t2.wall);
  double load[3];
  if (getloadavg(load, 3) == 3) printf("load average at the end: %.2f\n", load[0]);
  lv_study_free(s);
  free(s);
}
