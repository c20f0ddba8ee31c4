/* DPM Galerkin travel: the default 1:1 travel (lab rig, ripple on) with
 * n = 1, 2 and 5 elastic modes (n = 5 also with every mode dynamic, by BDF
 * and by the dense ESDIRK) and the passenger lift with n = 2 and 5, output at
 * 2048 Hz and the CSV written, all timed together (best of 3 wall-clock
 * runs); and the pieces: the modal table alone (built as the simulation
 * builds it) and the CSV writing alone. Each row's time also as a ratio to
 * the baseline, the LPM N = 1 on the same travel (the discrete model the
 * DPM is the reference for). Target: >= 100x real time for lab n = 5
 * (docs/model-travel-dpm.md section 8). */
#include <math.h>
#include <stdio.h>

#include "bench.h"
#include "galerkin/galerkin_internal.h"
#include "liftvib/liftvib.h"

#define REPS 3

/* One timed run: simulation and CSV (best of REPS wall-clock runs, and of
 * the CSV alone); the last run's summary and simulated time. */
typedef struct {
  double best, best_csv, sim;
  lv_travel_summary sum;
} timed;

static lv_status time_travel(const lv_installation *in, const lv_travel_options *o, timed *tm,
                             lv_error *e) {
  const char *csv = "bench_galerkin_tmp.csv";
  tm->best = tm->best_csv = INFINITY;
  for (int rep = 0; rep < REPS; rep++) {
    lv_travel_result r;
    const double w0 = bench_now();
    lv_status st = lv_travel_simulate(in, o, &r, e);
    const double w1 = bench_now();
    if (st != LV_OK) return st;
    st = lv_travel_write_csv(&r, csv, LV_CSV_DEFAULT_DIGITS, e);
    const double w2 = bench_now();
    remove(csv);
    tm->best = fmin(tm->best, w2 - w0);
    tm->best_csv = fmin(tm->best_csv, w2 - w1);
    tm->sim = r.t[r.n - 1];
    tm->sum = r.summary;
    lv_travel_result_free(&r);
    if (st != LV_OK) return st;
  }
  return LV_OK;
}

/* The baseline of the rows: the LPM N = 1 (the discrete model the DPM is
 * the reference for) on the same travel, with its CSV. */
static double lpm_baseline(const lv_installation *in, const char *name) {
  lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_LPM);
  o.masses = 1;
  lv_error e = {0};
  timed tm;
  if (time_travel(in, &o, &tm, &e) != LV_OK) {
    printf("galerkin %s baseline LPM N = 1: failed: %s\n", name, e.message);
    return NAN;
  }
  printf("galerkin %-9s baseline LPM N = 1: %6.2f s with CSV in %6.3f s wall: %6.1fx real time\n",
         name, tm.sim, tm.best, tm.sim / tm.best);
  return tm.best;
}

static void one_with(const lv_installation *in, const char *name, int modes, double qs,
                     lv_travel_integrator integ, double baseline) {
  lv_travel_options o = lv_travel_options_for(LV_TRAVEL_MODEL_DPM);
  o.modes = modes;
  o.quasi_static = qs;
  o.integrator = integ;
  lv_error e = {0};
  timed tm;
  if (time_travel(in, &o, &tm, &e) != LV_OK) {
    printf("galerkin %s n = %d: failed: %s\n", name, modes, e.message);
    return;
  }
  double best_tab = INFINITY;
  lv_galerkin_table_info info = {0};
  for (int rep = 0; rep < REPS; rep++) {
    double lo, hi;
    gk_dpm_table_range(in, &lo, &hi);
    lv_galerkin_table *t = NULL;
    const double w0 = bench_now();
    const lv_status st =
        lv_galerkin_table_build(in, modes, in->travel.from_car_rope, lo, hi, o.table_tol, &t, &e);
    const double w1 = bench_now();
    if (st == LV_OK) {
      best_tab = fmin(best_tab, w1 - w0);
      lv_galerkin_table_get_info(t, &info);
    }
    lv_galerkin_table_free(t);
  }
  const double best = tm.best, best_csv = tm.best_csv, sim = tm.sim;
  printf("galerkin %-9s n = %d (%zu quasi-static, %s): %6.2f s at 2048 Hz with CSV in %6.3f s "
         "wall: %6.1fx real time, %.2fx the baseline's time (%ld steps, %ld RHS, energy residual "
         "%.2g)\n",
         name, modes, tm.sum.quasi_static_modes, lv_travel_integrator_name(integ), sim, best,
         sim / best, best / baseline, tm.sum.steps, tm.sum.rhs_evals, tm.sum.energy_residual_rel);
  printf("    of which table %.3f s (%zu nodes, error %.2g, %zu modal solves), CSV %.3f s, "
         "integration and output %.3f s (%.1fx real time)\n",
         best_tab, info.nodes, info.max_interp_error, info.solves, best_csv,
         best - best_tab - best_csv, sim / (best - best_tab - best_csv));
}

static void one(const lv_installation *in, const char *name, int modes, double baseline) {
  one_with(in, name, modes, LV_TRAVEL_QUASI_STATIC_DEFAULT, LV_TRAVEL_INTEGRATOR_AUTO, baseline);
}

void bench_galerkin(void) {
  lv_installation in;
  lv_installation_default(&in);
  double base = lpm_baseline(&in, "lab");
  one(&in, "lab", 1, base);
  one(&in, "lab", 2, base);
  one(&in, "lab", 5, base);
  /* the alternatives for n = 5 (docs/model-travel-dpm.md section 8; the default above has
   * the rope modes quasi-static): the exact model (every mode dynamic) with BDF and with
   * the dense ESDIRK */
  one_with(&in, "lab", 5, 0.0, LV_TRAVEL_INTEGRATOR_AUTO, base);
  one_with(&in, "lab", 5, 0.0, LV_TRAVEL_INTEGRATOR_DIRK, base);
  lv_error e = {0};
  if (lv_installation_load("examples/passenger-1to1.yaml", &in, &e) == LV_OK) {
    base = lpm_baseline(&in, "passenger");
    one(&in, "passenger", 2, base);
    one(&in, "passenger", 5, base);
  }
}

/* The modal table alone (issue 17, docs/model-travel-dpm.md section 8): lab
 * rig n = 2, 5, 12 and the passenger lift n = 5, 12 elastic modes, on the
 * simulation's range at the default tolerance; nodes, candidate-pool
 * solves and CPU seconds (best of 3; on a loaded machine compare callgrind
 * instruction counts of lv_galerkin_table_build instead). */
static void table_one(const lv_installation *in, const char *name, int modes) {
  double lo, hi, best = INFINITY;
  gk_dpm_table_range(in, &lo, &hi);
  lv_galerkin_table_info info = {0};
  lv_error e = {0};
  for (int rep = 0; rep < REPS; rep++) {
    lv_galerkin_table *t = NULL;
    const double c0 = bench_cpu();
    const lv_status st = lv_galerkin_table_build(in, modes, in->travel.from_car_rope, lo, hi, 1e-6,
                                                 &t, &e);
    const double c1 = bench_cpu();
    if (st != LV_OK) {
      printf("galerkin table %-9s n = %2d: failed after %.2f s CPU: %s\n", name, modes, c1 - c0,
             e.message);
      return;
    }
    best = fmin(best, c1 - c0);
    lv_galerkin_table_get_info(t, &info);
    lv_galerkin_table_free(t);
  }
  printf("galerkin table %-9s n = %2d: %5zu nodes, %6zu solves, error %.2g, %.3f s CPU\n", name,
         modes, info.nodes, info.solves, info.max_interp_error, best);
}

void bench_galerkin_table(void) {
  lv_installation in;
  lv_installation_default(&in);
  table_one(&in, "lab", 2);
  table_one(&in, "lab", 5);
  table_one(&in, "lab", 12);
  lv_error e = {0};
  if (lv_installation_load("examples/passenger-1to1.yaml", &in, &e) == LV_OK) {
    table_one(&in, "passenger", 5);
    table_one(&in, "passenger", 12);
  }
}
