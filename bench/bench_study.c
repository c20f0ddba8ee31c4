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

static double bare(const lv_study *s) {
  lv_installation *in = malloc(sizeof *in);
  lv_error e;
  double t = 0.0;
  for (size_t c = 0; c < s->n_cases; c++) {
    if (lv_study_case_installation(s, c, in, &e) != LV_OK) break; /* untimed: the input */
    double w0 = bench_now();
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
    t += bench_now() - w0;
  }
  free(in);
  return t;
}

static double run(const lv_study *s, size_t jobs) {
  lv_study_run_options o = lv_study_run_options_default();
  o.out_dir = "bench-study-out";
  o.jobs = jobs;
  lv_error e;
  double w0 = bench_now();
  lv_status st = lv_study_run(s, &o, NULL, &e);
  double w = bench_now() - w0;
  if (st != LV_OK) printf("study failed: %s\n", e.message);
  if (system("rm -rf bench-study-out") != 0) printf("could not remove bench-study-out\n");
  return w;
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
  double b = bare(s), t1 = run(s, 1), t2 = run(s, 2);
  double n = (double)s->n_cases;
  printf("bare per-case work, 1 thread:  %7.2f s, %6.2f cases/s\n", b, n / b);
  printf("study --jobs 1:                %7.2f s, %6.2f cases/s (overhead %+.1f %%)\n", t1, n / t1,
         100.0 * (t1 / b - 1.0));
  printf("study --jobs 2:                %7.2f s, %6.2f cases/s (%.2fx one thread)\n", t2, n / t2,
         t1 / t2);
  lv_study_free(s);
  free(s);
}
