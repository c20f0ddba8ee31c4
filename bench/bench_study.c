/* Design studies (docs/study.md): the 200-case lab study of
 * bench/study-lab-200.yaml (resonance map and a 2048 Hz N = 1 travel per
 * case). Cases per second with the study runner on 1 and 2 threads, and the
 * bare per-case work (the same library calls on the same installations, no
 * YAML, JSON or files) on one thread: the machinery's overhead is study(1) /
 * bare - 1. Issue 14 targets: 2 threads >= 1.8x one thread, overhead < 5 %.
 * Each study run is repeated (LIFTVIB_BENCH_REPEAT, default 3) and the median shown; since
 * wall times on a shared machine follow its load, the case work is also measured inside the
 * runner (thread CPU time per case, lv_study_progress) and the serial part outside it,
 * giving Amdahl's bound on the 2-core speed-up independently of the load.
 * MPI with 2 ranks is measured with the command line (see the YAML file). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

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

/* The final progress report of a run: the case work summed over the threads. */
static void on_progress(void *ctx, const lv_study_progress *p, bool final) {
  if (final) *(lv_study_progress *)ctx = *p;
}

typedef struct {
  timing t;              /* the whole lv_study_run (cases, case files, results) */
  lv_study_progress p;   /* p.case_wall, p.case_cpu: inside lv_study_case_run */
} study_run;

static study_run run(const lv_study *s, size_t jobs) {
  lv_study_run_options o = lv_study_run_options_default();
  o.out_dir = "bench-study-out";
  o.jobs = jobs;
  study_run r;
  memset(&r, 0, sizeof r);
  o.progress = on_progress;
  o.progress_ctx = &r.p;
  lv_error e;
  double w0 = bench_now(), c0 = bench_cpu();
  lv_status st = lv_study_run(s, &o, NULL, &e);
  r.t = (timing){bench_now() - w0, bench_cpu() - c0};
  if (st != LV_OK) printf("study failed: %s\n", e.message);
  if (system("rm -rf bench-study-out") != 0) printf("could not remove bench-study-out\n");
  return r;
}

static int by_wall(const void *a, const void *b) {
  double x = ((const study_run *)a)->t.wall, y = ((const study_run *)b)->t.wall;
  return (x > y) - (x < y);
}

/* Runs `reps` times; the run of median wall time. */
static study_run median_run(const lv_study *s, size_t jobs, int reps) {
  study_run r[9];
  for (int i = 0; i < reps; i++) r[i] = run(s, jobs);
  qsort(r, (size_t)reps, sizeof r[0], by_wall);
  return r[reps / 2];
}

void bench_study(void) {
  lv_study *s = malloc(sizeof *s);
  lv_error e;
  double w0 = bench_now(), c0 = bench_cpu();
  if (lv_study_load(LIFTVIB_BENCH_DIR "/study-lab-200.yaml", s, &e) != LV_OK) {
    printf("study: %s\n", e.message);
    free(s);
    return;
  }
  timing load = {bench_now() - w0, bench_cpu() - c0};
  const char *rs = getenv("LIFTVIB_BENCH_REPEAT");
  int reps = rs ? atoi(rs) : 3;
  if (reps < 1 || reps > 9) reps = 3;
  printf("load and validate %zu cases: %.3f s wall, %.3f s CPU; %d runs each, the median "
         "shown\n", s->n_cases, load.wall, load.cpu, reps);
  timing b = bare(s);
  study_run r1 = median_run(s, 1, reps), r2 = median_run(s, 2, reps);
  double n = (double)s->n_cases;
  printf("bare per-case work, 1 thread: %7.2f s wall, %7.2f s CPU, %5.2f cases/s\n", b.wall,
         b.cpu, n / b.wall);
  printf("study --jobs 1:               %7.2f s wall, %7.2f s CPU, %5.2f cases/s; overhead "
         "%+.1f %% wall, %+.1f %% CPU\n",
         r1.t.wall, r1.t.cpu, n / r1.t.wall, 100.0 * (r1.t.wall / b.wall - 1.0),
         100.0 * (r1.t.cpu / b.cpu - 1.0));
  printf("study --jobs 2:               %7.2f s wall, %7.2f s CPU, %5.2f cases/s; %.2fx one "
         "thread (wall)\n",
         r2.t.wall, r2.t.cpu, n / r2.t.wall, r1.t.wall / r2.t.wall);
  /* Load-independent: the case work measured inside the runner (thread CPU time), and the
   * serial part, everything of the 1-thread run outside the cases (loading and validating,
   * planning, the case files, merging and writing the results), which no thread count
   * shortens. Amdahl: speed-up on k cores <= 1 / (f + (1 - f) / k). */
  for (int j = 0; j < 2; j++) {
    const study_run *r = j ? &r2 : &r1;
    printf("  jobs %d: case work %7.2f s wall, %7.2f s thread CPU summed over the threads "
           "(%.3f s CPU per case); outside the cases (load included) %.3f s CPU\n",
           j + 1, r->p.case_wall, r->p.case_cpu, r->p.case_cpu / n,
           load.cpu + r->t.cpu - r->p.case_cpu);
  }
  double tw = load.wall + r1.t.wall, tc = load.cpu + r1.t.cpu;
  double fw = (tw - r1.p.case_wall) / tw, fc = (tc - r1.p.case_cpu) / tc;
  printf("serial fraction (1 thread, outside the cases): %.2f %% of the wall time, %.2f %% of "
         "the CPU time\n", 100.0 * fw, 100.0 * fc);
  printf("Amdahl bound on the 2-core speed-up: %.3fx (wall fractions), %.3fx (CPU fractions); "
         "CPU per case 2 threads / 1 thread: %.3f\n",
         1.0 / (fw + (1.0 - fw) / 2.0), 1.0 / (fc + (1.0 - fc) / 2.0),
         r2.p.case_cpu / r1.p.case_cpu);
  printf("study machinery overhead against the bare work: %+.2f %% (CPU: study run + load - "
         "bare, over bare)\n", 100.0 * ((r1.t.cpu + load.cpu) / b.cpu - 1.0));
  double avg[3];
  if (getloadavg(avg, 3) == 3) printf("load average at the end: %.2f\n", avg[0]);
  lv_study_free(s);
  free(s);
}
