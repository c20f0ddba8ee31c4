/* Design studies (docs/study.md): the 200-case lab study of
 * bench/study-lab-200.yaml (resonance map and a 2048 Hz N = 1 travel per
 * case). Cases per second with the study runner on 1 and 2 threads, and the
 * overhead of the study machinery against the bare per-case work (the same
 * library calls on the same installations, no YAML, JSON or files).
 * Issue 14 targets: 2 threads >= 1.8x one thread, overhead < 5 %.
 *
 * On a shared machine the CPU time of the same work drifts by +-20 % from one minute to the
 * next (the caches and the cores' second hyperthread are shared with other sessions), so
 * runs made one after the other cannot be compared to 5 %. The overhead is therefore
 * measured in pairs: case by case, the bare work and lv_study_case_run of the same case
 * back to back on the same thread (which comes first alternates), so that both see the same
 * load; what the runner does outside the cases (planning, the case files, merging and
 * writing the results) is measured inside the study runs (lv_study_progress.case_cpu) and
 * added. The study runs (1 and 2 threads) are repeated (LIFTVIB_BENCH_REPEAT, default 3)
 * in alternation and the median shown. LIFTVIB_BENCH_STUDY_CASES=N runs N cases spread over
 * the design instead of 200, e.g. to count instructions under callgrind, which no load
 * changes: bench_study_bare_case against lv_study_case_run (docs/benchmarks.md).
 * MPI with 2 ranks is measured with the command line (see the YAML file). */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "bench.h"
#include "liftvib/liftvib.h"

typedef struct {
  double wall, cpu;
} timing;

/* The bare work of one case: what the study's compute: [resonance, simulate] does with the
 * study's defaults (400 instants, margin 0.1, 2 closest modes; LPM N = 1 at 2048 Hz with
 * ripple and modal damping, the ride values), without the case's YAML, the JSON or files.
 * Not static, so that callgrind reports it by name. */
void bench_study_bare_case(const lv_installation *in);
void bench_study_bare_case(const lv_installation *in) {
  lv_error e;
  lv_resonance_map map;
  lv_resonance_closest cl[64];
  if (lv_resonance_map_compute(in, 400, 0.0, 0.1, &map, &e) == LV_OK) {
    if (map.freq.n_orders <= 16) {
      lv_resonance_closest_compute(in, &map, 2, false, cl, &e);
      lv_resonance_closest_compute(in, &map, 2, true, cl + 32, &e);
    }
    lv_resonance_map_free(&map);
  }
  lv_travel_options o = lv_travel_options_default();
  o.rate = 2048.0;
  lv_travel_result r;
  lv_ride_result ride;
  if (lv_travel_simulate(in, &o, &r, &e) == LV_OK && lv_travel_ride(&r, &ride, &e) == LV_OK)
    lv_ride_result_free(&ride);
  lv_travel_result_free(&r);
}

/* Case by case on this thread: the bare work and lv_study_case_run back to back. */
static void paired(const lv_study *s, timing *bare, timing *study) {
  lv_installation *in = malloc(sizeof *in);
  lv_error e;
  memset(bare, 0, sizeof *bare);
  memset(study, 0, sizeof *study);
  for (size_t c = 0; c < s->n_cases && in; c++) {
    if (lv_study_case_installation(s, c, in, &e) != LV_OK) break; /* untimed: the input */
    for (int k = 0; k < 2; k++) {
      bool st = (k == (int)(c % 2));
      double w0 = bench_now(), c0 = bench_cpu();
      if (st) {
        char *line = NULL;
        if (lv_study_case_run(s, c, &line, NULL, &e) != LV_OK) printf("case %zu failed\n", c);
        free(line);
      } else {
        bench_study_bare_case(in);
      }
      timing *t = st ? study : bare;
      t->wall += bench_now() - w0;
      t->cpu += bench_cpu() - c0;
    }
  }
  free(in);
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

/* N cases spread evenly over the design (LIFTVIB_BENCH_STUDY_CASES). */
static void thin(lv_study *s, size_t n) {
  if (n == 0 || n >= s->n_cases) return;
  for (size_t i = 0; i < n; i++)
    memmove(s->values + i * s->n_vars, s->values + (i * s->n_cases / n) * s->n_vars,
            s->n_vars * sizeof *s->values);
  s->n_cases = n;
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
  const char *rs = getenv("LIFTVIB_BENCH_REPEAT"), *ns = getenv("LIFTVIB_BENCH_STUDY_CASES");
  int reps = rs ? atoi(rs) : 3;
  if (reps < 1 || reps > 9) reps = 3;
  if (ns) thin(s, (size_t)strtoul(ns, NULL, 10));
  printf("load and validate the cases: %.3f s wall, %.3f s CPU; %zu cases; %d runs each, "
         "the median shown\n", load.wall, load.cpu, s->n_cases, reps);
  timing b, sc;
  paired(s, &b, &sc);
  study_run r1s[9], r2s[9];
  for (int i = 0; i < reps; i++) { /* alternating, so that a change of load hits both */
    r1s[i] = run(s, 1);
    r2s[i] = run(s, 2);
  }
  qsort(r1s, (size_t)reps, sizeof r1s[0], by_wall);
  qsort(r2s, (size_t)reps, sizeof r2s[0], by_wall);
  const study_run r1 = r1s[reps / 2], r2 = r2s[reps / 2];
  double n = (double)s->n_cases;
  printf("paired, case by case on one thread:\n");
  printf("  bare per-case work:     %7.2f s wall, %7.2f s CPU, %5.2f cases/s\n", b.wall, b.cpu,
         n / b.wall);
  printf("  lv_study_case_run:      %7.2f s wall, %7.2f s CPU; %+.2f %% CPU, %+.2f %% wall "
         "(the case's YAML and installation, its JSON line)\n",
         sc.wall, sc.cpu, 100.0 * (sc.cpu / b.cpu - 1.0), 100.0 * (sc.wall / b.wall - 1.0));
  printf("study --jobs 1:           %7.2f s wall, %7.2f s CPU, %5.2f cases/s\n", r1.t.wall,
         r1.t.cpu, n / r1.t.wall);
  printf("study --jobs 2:           %7.2f s wall, %7.2f s CPU, %5.2f cases/s; %.2fx one "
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
  double outside = load.cpu + r1.t.cpu - r1.p.case_cpu;
  printf("study machinery overhead against the bare work: %+.2f %% (CPU: paired case "
         "overhead %+.2f %% plus the %.3f s outside the cases over the bare %.2f s)\n",
         100.0 * ((sc.cpu + outside) / b.cpu - 1.0), 100.0 * (sc.cpu / b.cpu - 1.0), outside,
         b.cpu);
  printf("unpaired, for the record: study --jobs 1 run against the bare work %+.1f %% CPU "
         "(measured minutes apart: follows the load)\n",
         100.0 * ((r1.t.cpu + load.cpu) / b.cpu - 1.0));
  double avg[3];
  if (getloadavg(avg, 3) == 3) printf("load average at the end: %.2f\n", avg[0]);
  lv_study_free(s);
  free(s);
}
